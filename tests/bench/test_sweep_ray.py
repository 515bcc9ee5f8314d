"""The Ray backend on a local Ray instance (2 CPUs): the same outputs as the local one.

Slow (a Ray instance starts in seconds, scenario runs take tens of seconds); CI runs
them. Each test starts and stops its own instance through the command itself.
"""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from agr.app.bench._scenario_runs import without_timings
from agr.app.bench.sweep.journal import JOURNAL
from agr.app.bench.sweep.worker import CRASH_ONCE_ENV
from agr.app.cli import main

REPO = Path(__file__).resolve().parents[2]
FIGURE = ["bench", "figure", "--planners", "pomcp,rage", "--accuracies", "0.85,0.95"]
FIGURE += ["--sims", "8,64", "--runs", "4", "--chunk", "2", "--jobs", "2", "--quiet"]


def _rows(out: Path) -> list[dict[str, str]]:
    with (out / "figure.csv").open() as f:
        return [
            {k: v for k, v in r.items() if k != "seconds_per_episode"} for r in csv.DictReader(f)
        ]


@pytest.mark.slow
def test_a_figure_sweep_on_ray_equals_the_local_one_even_with_a_crashed_worker(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main([*FIGURE, "--out", str(tmp_path / "local")]) == 0
    capsys.readouterr()
    marker = tmp_path / "crashed-once"
    monkeypatch.setenv(CRASH_ONCE_ENV, f"rage|0.95|64|0|1@{marker}")
    assert main([*FIGURE, "--backend", "ray", "--out", str(tmp_path / "ray"), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert marker.exists(), "the test hook did not crash a Ray worker"
    assert result["sweep"]["backend"] == "ray" and result["sweep"]["failed"] == []
    assert result["sweep"]["cpus"] == 2
    assert len(result["rows"]) == 8 and {r["episodes"] for r in result["rows"]} == {4}
    assert _rows(tmp_path / "ray") == _rows(tmp_path / "local")


def _scenario(path: Path, out: Path, *extra: str) -> None:
    args = ["bench", "scenario", "--scenario", str(path), "--runs", "2", "--jobs", "2"]
    assert main([*args, "--quiet", "--out", str(out), *extra]) == 0


def _per_run(out: Path) -> list[dict[str, object]]:
    rows = [json.loads(line) for line in (out / JOURNAL).read_text().splitlines()]
    assert all(r["status"] == "ok" for r in rows)
    return sorted((without_timings(r["result"]["summary"]) for r in rows), key=lambda s: s["seed"])


@pytest.mark.slow
def test_a_scenario_sweep_on_ray_equals_the_local_one_and_resumes(
    short_scenario: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    elsewhere = tmp_path / "driver"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # neither the driver nor the workers start in the repo
    _scenario(short_scenario, tmp_path / "local")
    _scenario(short_scenario, tmp_path / "ray", "--backend", "ray")
    local, ray = _per_run(tmp_path / "local"), _per_run(tmp_path / "ray")
    assert [s["seed"] for s in ray] == [1, 2] and all(s["completed"] for s in ray)
    assert ray == local
    journal = (tmp_path / "ray" / JOURNAL).read_text().splitlines()
    for row in map(json.loads, journal):
        cwd = Path(row["worker"]["cwd"])
        # Ray unpacked the scenario's folder (the job's working_dir) somewhere of its own.
        assert not cwd.is_relative_to(REPO) and cwd != short_scenario.parent
        assert row["result"]["folder"]["intact"]
    # Interrupted after its first run, in the middle of journaling the second: --resume
    # runs only the second (here on the local backend) and the results are the same.
    (tmp_path / "ray" / JOURNAL).write_text(journal[0] + "\n" + journal[1][:40])
    _scenario(short_scenario, tmp_path / "ray", "--resume")
    lines = (tmp_path / "ray" / JOURNAL).read_text().splitlines()
    assert len(lines) == 2 and lines[0] == journal[0]  # the finished run was not redone
    assert json.loads(lines[1])["worker"]["cwd"] == str(elsewhere)
    assert _per_run(tmp_path / "ray") == local


@pytest.mark.slow
def test_a_ray_task_past_its_timeout_is_cancelled_and_reported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["bench", "figure", "--planners", "rage", "--accuracies", "0.85", "--sims", "4,262144"]
    # 4 episodes at 262 144 simulations per decision take far longer than 8 s.
    args += ["--runs", "4", "--chunk", "4", "--timeout", "8", "--backend", "ray", "--quiet"]
    assert main([*args, "--out", str(tmp_path), "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    (failure,) = result["sweep"]["failed"]
    assert failure["key"] == "rage|0.85|262144|0|1" and failure["params"]["seed"] == 1
    assert failure["error"] == "timed out after 8 s"
    assert [(r["simulations"], r["episodes"]) for r in result["rows"]] == [(4, 4)]
