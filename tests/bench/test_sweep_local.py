"""The local sweep backend on real work items: retries, timeouts, failures, progress."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from agr.app.bench.sweep import Outcome
from agr.app.bench.sweep.progress import Progress
from agr.app.bench.sweep.worker import CRASH_ONCE_ENV
from agr.app.cli import main

FIGURE = ["bench", "figure", "--planners", "pomcp,rage", "--accuracies", "0.85", "--sims", "4,32"]


def _rows(out: Path) -> list[dict[str, str]]:
    with (out / "figure.csv").open() as f:
        return [
            {k: v for k, v in r.items() if k != "seconds_per_episode"} for r in csv.DictReader(f)
        ]


def test_a_worker_that_dies_is_retried_and_the_table_is_complete(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    marker = tmp_path / "crashed-once"
    monkeypatch.setenv(CRASH_ONCE_ENV, f"rage|0.85|32|2|1@{marker}")
    crashed = tmp_path / "crashed"
    args = [*FIGURE, "--runs", "4", "--chunk", "2", "--jobs", "2", "--json"]
    assert main([*args, "--out", str(crashed)]) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    assert marker.exists(), "the test hook did not crash a worker"
    assert "worker died (exit code 70) on rage|0.85|32|2|1: retrying" in captured.err
    assert result["sweep"]["failed"] == []
    assert {r["episodes"] for r in result["rows"]} == {4} and len(result["rows"]) == 4
    monkeypatch.delenv(CRASH_ONCE_ENV)
    plain = tmp_path / "plain"
    assert main([*args, "--out", str(plain), "--quiet"]) == 0
    capsys.readouterr()
    assert _rows(crashed) == _rows(plain)


def test_an_item_whose_worker_keeps_dying_is_reported_with_its_parameters(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv(CRASH_ONCE_ENV, f"pomcp|0.85|4|0|1@{tmp_path / 'marker'}")
    args = [*FIGURE, "--runs", "2", "--chunk", "2", "--max-retries", "0", "--quiet", "--json"]
    assert main([*args, "--out", str(tmp_path / "out")]) == 0
    result = json.loads(capsys.readouterr().out)
    (failure,) = result["sweep"]["failed"]
    assert failure["key"] == "pomcp|0.85|4|0|1"
    assert failure["params"]["seed"] == 1 and failure["params"]["simulations"] == 4
    assert "worker died (exit code 70)" in failure["error"]
    assert {(r["planner"], r["simulations"]) for r in result["rows"]} == {
        ("pomcp", 32),
        ("rage", 4),
        ("rage", 32),
    }
    # --resume runs the failed item again, and only it.
    monkeypatch.delenv(CRASH_ONCE_ENV)
    assert main([*args, "--out", str(tmp_path / "out"), "--resume"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["sweep"]["failed"] == [] and again["sweep"]["reused"] == 3
    assert len(again["rows"]) == 4


def test_an_item_past_its_timeout_is_killed_and_reported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # 4 episodes at 262 144 simulations per decision take far longer than 8 s.
    args = ["bench", "figure", "--planners", "rage", "--accuracies", "0.85", "--sims", "4,262144"]
    args += ["--runs", "4", "--chunk", "4", "--timeout", "8", "--out", str(tmp_path / "o")]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "1 item(s) FAILED" in text
    assert "rage|0.85|262144|0|1: timed out after 8 s" in text and "seed=1" in text
    assert "rage     0.85     4" in text  # the other point is in the table


def test_progress_is_a_bar_on_a_terminal_and_a_line_per_item_in_a_log() -> None:
    ok = Outcome("a|1", {"seed": 1}, ok=True, result={}, seconds=0.5)
    bad = Outcome("b|2", {"seed": 2}, ok=False, error="timed out after 3 s")
    log = io.StringIO()
    progress = Progress(3, already=1, label="figure", stream=log, tty=False)
    progress.start()
    progress.item(ok)
    progress.item(bad)
    lines = log.getvalue().splitlines()
    assert lines[0] == "figure: 3 items, 1 already done"
    assert lines[1].startswith("figure: 2/3 items, ") and "ETA" in lines[1] and "a|1 ok" in lines[1]
    assert "3/3 items, 1 failed" in lines[2] and "b|2 FAILED (timed out after 3 s)" in lines[2]
    screen = io.StringIO()
    bar = Progress(2, label="suite", stream=screen, tty=True)
    bar.start()
    bar.item(ok)
    drawn = screen.getvalue()
    assert drawn.startswith("\r\033[K[") and "1/2 items" in drawn and "/min" in drawn
    assert "ETA" in drawn and "#" * 12 in drawn


def test_sweep_flags_are_checked(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base = ["bench", "scenario", "--out", str(tmp_path)]
    assert main([*base, "--planners", "rag"]) == 2
    err = capsys.readouterr().err
    assert "unknown planner 'rag'" in err and "rage" in err
    assert main([*base, "--sims", "0"]) == 2
    assert "error: --sims" in capsys.readouterr().err
    assert main([*base, "--timeout", "-1"]) == 2
    assert "error: argument --timeout" in capsys.readouterr().err
    assert main([*base, "--backend", "ray", "--runtime-env", "{nope"]) == 2
    assert "error: --runtime-env: not JSON" in capsys.readouterr().err
    assert main([*base, "--scenario", "nowhere.yaml"]) == 2
    assert "error: --scenario" in capsys.readouterr().err


def test_without_ray_the_command_says_how_to_install_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "ray", None)  # as if Ray were not installed
    args = [*FIGURE, "--runs", "2", "--backend", "ray", "--out", str(tmp_path)]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "error: --backend ray needs Ray" in err
    assert "pip install 'agr-assist[cluster]'" in err and "2.60.0" in err


def test_a_scenario_run_past_its_timeout_is_reported_with_its_seed(
    tmp_path: Path, short_scenario: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # A run of the short scenario takes tens of seconds: killed after 1 s (issue 12).
    args = ["bench", "scenario", "--scenario", str(short_scenario), "--runs", "2", "--seed", "5"]
    assert main([*args, "--timeout", "1", "--quiet", "--out", str(tmp_path / "o"), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    failed = result["sweep"]["failed"]
    assert sorted(f["params"]["seed"] for f in failed) == [5, 6]
    assert {f["error"] for f in failed} == {"timed out after 1 s"}
    (row,) = result["rows"]
    assert (row["runs"], row["failed"], row["completed"]) == (2, 2, 0)
