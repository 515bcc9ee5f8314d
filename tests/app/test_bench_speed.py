"""``agr bench speed`` prints figures for every planner and budget."""

from __future__ import annotations

import json

import pytest

from agr.app.cli import main


def test_speed_json(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        ["bench", "speed", "--sims", "64,128", "--decisions", "4", "--memory-sims", "256", "--json"]
    )
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    rows = {(r["planner"], r["simulations"]) for r in result["rows"]}
    assert rows == {(p, s) for p in ("pomcp", "rage", "rocksample-pomcp") for s in (64, 128)}
    for row in result["rows"]:
        assert row["simulations_per_second"] > 1000 and row["decisions"] == 4
    assert set(result["peak_memory_mb"]) == {"pomcp", "rage", "rocksample-pomcp"}
    for figures in result["peak_memory_mb"].values():
        assert 0 < figures["baseline_mb"] <= figures["peak_mb"] < 1024


def test_speed_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "speed", "--sims", "32", "--decisions", "2", "--no-memory"]) == 0
    text = capsys.readouterr().out
    assert "sims/s" in text and "rocksample-pomcp" in text
