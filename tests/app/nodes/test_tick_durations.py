"""No tick of the tree takes more than 50 ms: renders, classification and the skills'
planning are done between ticks, and the simulated run does not change for it.

The figure checked is the runner's ``max_tick_work_seconds``: the CPU time of the
runner thread over one tick of the whole tree (``time.thread_time``) less the steal
the VM's kernel counted meanwhile (``agr.app.workclock``), the slowest of the run.
CPU time, not wall time, because CI runs these tests two at a time on shared cores,
where a tick that does 3 ms of work can wait 100 ms for a core; net of steal because
this VM's kernel charges the time its host takes away to the thread that was
running (spikes of 60-100 ms on 1 ms of work). The work a tick does is what
``update()`` must keep short. The raw CPU and wall figures (``max_tick_cpu_seconds``,
``max_tick_seconds``) are in the summary too.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from agr.app.cli import main
from agr.app.events import read_events
from agr.app.nodes.decision import AgrDecision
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
    assert 0 < summary["max_tick_work_seconds"] <= TICK_CPU_LIMIT, summary["max_tick_work_seconds"]


@pytest.mark.slow
def test_with_a_camera_plugin_no_tick_takes_more_than_50_ms(tmp_path: Path) -> None:
    """The ``hsv`` plugin renders the overhead cameras and segments them for every look,
    and classifies the robot camera's frame of a box."""
    summary = run(tmp_path, perception="hsv")
    seen = [e.data for e in summary["events"] if e.kind == "observation"]
    assert any(o["action"] == "workspace" and o["ok"] for o in seen)
    # the box's part is read with the confidence find_box needs, so it is fetched
    assert any(o["action"] == "find_box" and o["ok"] for o in seen)
    assert "pick_box" in skills_run(summary)
    assert 0 < summary["max_tick_work_seconds"] <= TICK_CPU_LIMIT, summary["max_tick_work_seconds"]


def test_the_collector_never_runs_inside_a_tick_and_starts_frozen(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A collection runs in the thread whose allocation triggers it and walks every
    young object, the planner thread's too; and a process that ran runs before holds
    their objects again (each unfreezes them at its end), which the first full
    collection walks (80 ms of CPU in a decision's first tick in a sweep). So the
    runner collects and freezes before the first tick, and turns the collector off
    during each tick (``runner.COLLECTOR``, ``runner.FREEZE``)."""
    import gc

    seen: list[tuple[bool, int]] = []
    update = AgrDecision.update

    def probed(self: AgrDecision) -> Any:
        seen.append((gc.isenabled(), gc.get_freeze_count()))
        return update(self)

    gc.unfreeze()  # as a run before this one leaves the process
    monkeypatch.setattr(AgrDecision, "update", probed)
    summary = run(tmp_path, seconds=5)
    assert summary["decisions"] >= 1 and len(seen) >= 10
    assert not any(enabled for enabled, _ in seen)
    assert seen[0][1] > 0  # the first tick already finds the earlier objects frozen
    assert gc.isenabled()  # and the collector is back on after the run
