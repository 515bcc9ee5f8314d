"""A misbehaving planner plugin never stops a run: each failure is a fallback that is
logged (with the plugin's traceback) and printed, and the belief is kept.

The plugins (``tests/plugins/faulty/faulty_planners.py``) are installed the way a
third-party package is: a dist-info with entry points on the path, found by the same
lookup as the built-ins, and run through ``agr run --planner NAME`` on a short scenario.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.events import read_events
from agr.plugins.api import PLANNER_GROUP, available
from agr.worlds.hotel import builtin_world

PLUGINS = (
    "faulty-raises",
    "faulty-illegal",
    "faulty-type",
    "faulty-belief",
    "faulty-sleeps",
    "faulty-hangs",
)
"""One misbehaving planner per failure (installed by the ``installed`` fixture)."""

SCENARIO = """scenario: faulty
world: {world}
planner: {{name: rage, simulations: 1024, time_limit: 0.2, charge: 0.5}}
perception: {{plugin: oracle}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 2
limits: {{sim_seconds: 70}}
"""


FAST = ("faulty-raises", "faulty-hangs")
"""Run by default; the other four are slow tests (each is a scenario run of ~10 s)."""


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=() if n in FAST else pytest.mark.slow) for n in PLUGINS]
)
def test_a_faulty_plugin_runs_the_scenario_to_the_end(
    name: str, installed: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert name in available(PLANNER_GROUP)
    scenario = tmp_path / "faulty.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop")))
    out = tmp_path / "run"
    code = main(["run", str(scenario), "--planner", name, "--out", str(out)])
    captured = capsys.readouterr()
    assert code in (0, 1)  # completed or not within the short limit; never a crash
    assert "Traceback" not in captured.out + captured.err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["planner"] == name and summary["decisions"] >= 5
    assert summary["fallbacks"] >= 1 and summary["belief_resets"] == 0
    assert summary["belief_updates"] >= summary["decisions"] - 2  # the belief went on
    printed = [line for line in captured.err.splitlines() if "warning:" in line]
    assert printed and all(f"'{name}'" in line for line in printed)
    events = list(read_events(out / "events.jsonl"))
    warnings = [e for e in events if e.kind == "log" and e.data.get("level") == "warning"]
    assert warnings and f"'{name}'" in warnings[0].data["message"]
    if name == "faulty-raises":
        assert "ZeroDivisionError" in warnings[0].data["traceback"]
    if name == "faulty-hangs":
        assert summary["plans_left_behind"] == 1
