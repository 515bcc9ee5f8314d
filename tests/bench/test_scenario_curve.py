"""``agr bench scenario --sims``: the compute-resilience curve on a real short scenario."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.bench.scenario import OMNISCIENT, installed_planners
from agr.app.cli import main


@pytest.mark.slow
def test_the_curve_has_a_point_per_planner_and_budget_and_a_png(
    short_scenario: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "curve"
    args = ["bench", "scenario", "--scenario", str(short_scenario), "--runs", "1"]
    args += ["--planners", "rage", "--sims", "256,1024", "--quiet", "--out", str(out)]
    assert main([*args, "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    points = {(r["planner"], r["simulations"]) for r in result["rows"]}
    expected = {("rage", 256), ("rage", 1024)}
    if OMNISCIENT in installed_planners():  # the reference line comes with the curve
        expected |= {(OMNISCIENT, 256), (OMNISCIENT, 1024)}
    assert points == expected
    for run in result["per_run"]:  # budgets in simulations, a fixed charge per decision
        assert (run["time_limit"], run["charge"]) == (0.0, 1.0) and run["error"] is None
    for row in result["rows"]:
        assert {"mean_completion_time", "mean_worker_waiting_time"} <= set(row)
        assert row["wrong_deliveries"] >= 0 and row["redundant_deliveries"] >= 0
    png = Path(result["png"])
    assert png == out / "scenario-curve.png" and png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_the_reference_line_may_be_left_out(
    short_scenario: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["bench", "scenario", "--scenario", str(short_scenario), "--runs", "1", "--quiet"]
    args += ["--planners", "rage", "--sims", "256", "--no-omniscient", "--out", str(tmp_path)]
    assert main([*args, "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert {(r["planner"], r["simulations"]) for r in result["rows"]} == {("rage", 256)}
