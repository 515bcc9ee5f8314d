"""No tick of the tree takes more than 50 ms: renders, classification and the skills'
planning are done between ticks, and the simulated run does not change for it.

The figure checked is the runner's ``max_tick_cpu_seconds``: the CPU time of the runner
thread over one tick of the whole tree (``time.thread_time``), the slowest of the run.
CPU time, not wall time, because CI runs these tests two at a time on shared cores,
where a tick that does 3 ms of work can wait 100 ms for a core; the work a tick does
is what ``update()`` must keep short. The wall figure (``max_tick_seconds``) is in the
summary too, for a look on an idle machine.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from agr.app.cli import main
from agr.app.events import read_events
from agr.worlds.hotel import builtin_world

TICK_CPU_LIMIT = 0.05
"""Seconds of CPU time the slowest tick of the tree may take (issue 11's target)."""

QUICK = """scenario: ticks
world: {world}
tree: assist
planner: {{name: rage, simulations: 2048, time_limit: 0, charge: 0.5}}
perception: {{plugin: {perception}}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
faults: false
limits: {{sim_seconds: {seconds}}}
"""
"""``worlds/scenarios/quick.yaml``, cut short: its first 60 s look at the workspace and
bring a box (navigate, look_at, find_box, pick_box, place_box)."""


def run(tmp_path: Path, perception: str = "oracle", seconds: float = 60) -> dict[str, Any]:
    scenario = tmp_path / "ticks.yaml"
    text = QUICK.format(world=builtin_world("workshop"), perception=perception, seconds=seconds)
    scenario.write_text(text)
    out = tmp_path / "run"
    assert main(["run", str(scenario), "--out", str(out), "--quiet"]) in (0, 1)
    summary: dict[str, Any] = json.loads((out / "summary.json").read_text())
    summary["events"] = list(read_events(out / "events.jsonl"))
    return summary


def skills_run(summary: dict[str, Any]) -> set[str]:
    return {e.data["skill"] for e in summary["events"] if e.kind == "skill_finished"}


def test_no_tick_of_a_short_scenario_takes_more_than_50_ms(tmp_path: Path) -> None:
    summary = run(tmp_path)
    # The run did the slow things: observations (renders of the camera images it
    # logs), a box found with the robot camera, planned drives and arm motions.
    assert {"navigate", "look_at", "pick_box", "place_box"} <= skills_run(summary)
    seen = [e.data for e in summary["events"] if e.kind == "observation"]
    assert any(o["action"] == "find_box" and o["ok"] for o in seen)
    assert any(o["action"] == "workspace" for o in seen)
    assert any(e.kind == "camera" for e in summary["events"])
    assert summary["off_tick_jobs"] >= 5  # each of them was done between ticks
    assert 0 < summary["max_tick_cpu_seconds"] <= TICK_CPU_LIMIT, summary["max_tick_cpu_seconds"]


@pytest.mark.slow
def test_with_a_camera_plugin_no_tick_takes_more_than_50_ms(tmp_path: Path) -> None:
    """The ``hsv`` plugin renders the overhead cameras and segments them for every look,
    and classifies the robot camera's frame of a box."""
    summary = run(tmp_path, perception="hsv")
    seen = [e.data for e in summary["events"] if e.kind == "observation"]
    assert any(o["action"] == "workspace" and o["ok"] for o in seen)
    assert any(o["action"] == "find_box" and o["seen"] for o in seen)
    assert 0 < summary["max_tick_cpu_seconds"] <= TICK_CPU_LIMIT, summary["max_tick_cpu_seconds"]
