"""The README's example planner is real: it passes the kit, runs a scenario, and the
README's code is the file's code."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.plugins.api import PLANNER_GROUP, load_plugin
from agr.plugins.conformance import check_planner
from agr.plugins.planners.examples import rollout
from agr.plugins.planners.examples.rollout import RolloutPlanner
from agr.worlds.hotel import builtin_world

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = """scenario: example
world: {world}
planner: {{name: rage, simulations: 128, time_limit: 0, charge: 0.5}}
perception: {{plugin: oracle}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 4
limits: {{sim_seconds: 60}}
"""


def test_the_example_passes_the_conformance_kit() -> None:
    check_planner(RolloutPlanner)


def test_the_example_is_installed_under_its_name() -> None:
    assert load_plugin(PLANNER_GROUP, "rollout") is RolloutPlanner


def test_the_example_runs_a_scenario(tmp_path: Path) -> None:
    scenario = tmp_path / "example.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop")))
    out = tmp_path / "run"
    assert main(["run", str(scenario), "--planner", "rollout", "--out", str(out), "--quiet"]) in (
        0,
        1,
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["planner"] == "rollout" and summary["decisions"] >= 5
    assert summary["reference"] is False  # an ordinary planner: not a reference run
    assert summary["fallbacks"] == 0 and summary["belief_updates"] >= summary["decisions"] - 1
    # The decision node never does more than 50 ms of work in a tick (CPU time of the
    # tick thread net of the VM's steal: the wall time of a tick on a shared machine
    # includes preemption, see agr.app.workclock).
    assert summary["max_decision_tick_work_seconds"] < 0.05
    assert summary["max_tick_work_seconds"] <= 0.05  # and the whole tree's


def test_the_readme_shows_the_file() -> None:
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## Writing a planner plugin") :]
    assert "plugins/planners/examples/rollout.py" in section
    code = re.search(r"```python\n(.*?)```", section, re.S)
    assert code is not None
    source = Path(rollout.__file__).read_text()
    for line in code.group(1).splitlines():
        text = line.split("#")[0].strip()
        if text and "..." not in text:
            assert text in source, f"README line not in rollout.py: {text!r}"


def test_the_example_plays_the_figure_experiment(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "fig"
    args = ["bench", "figure", "--planners", "rollout", "--accuracies", "0.85", "--sims", "16"]
    assert main([*args, "--runs", "2", "--jobs", "1", "--quiet", "--out", str(out), "--json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)["rows"]
    assert (row["planner"], row["episodes"]) == ("rollout", 2)
    assert row["mean_steps"] >= 1


def test_the_example_is_timed_by_bench_speed(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["bench", "speed", "--planner", "rollout", "--world", "workshop", "--sims", "16"]
    assert main([*args, "--decisions", "2", "--threads", "1", "--no-memory", "--json"]) == 0
    (row,) = json.loads(capsys.readouterr().out)["rows"]
    assert (row["planner"], row["decisions"]) == ("rollout", 2)


def test_the_example_is_in_the_dashboards_planner_menu() -> None:
    from agr.app.dashboard.server import plugin_names

    assert "rollout" in plugin_names(PLANNER_GROUP)


@pytest.mark.slow
def test_the_example_runs_in_bench_scenario(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = tmp_path / "example.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop")))
    args = ["bench", "scenario", "--scenario", str(scenario), "--planner", "rollout"]
    args += ["--runs", "1", "--jobs", "1", "--quiet", "--out", str(tmp_path / "b"), "--json"]
    assert main(args) == 0
    result = json.loads(capsys.readouterr().out)
    (run,) = result["per_run"]
    assert run["planner"] == "rollout" and result["runs"] == 1
