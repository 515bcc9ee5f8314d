"""A box placed without its part: the tree reports the part lost, not delivered.

A real run of the quick scenario has the part of the first carried box knocked onto the
floor; the box still reaches its spot on the inventory table. ``place_box`` must fail
with ``part_missing``, the log must warn of it, the recovery must not pick the empty
box up again, and the bring task must report the part lost (the BRING observation
``BRING_LOST``), never delivered.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from tampered_run import TamperedRun

from agr import _native
from agr.app import events
from agr.app.runner import ScenarioRun
from agr.app.scenario import load_scenario
from agr.worlds.geometry import Pose3D

QUICK = Path(__file__).resolve().parents[2] / "worlds" / "scenarios" / "quick.yaml"
FLOOR_SPOT = (4.6, -2.6, 0.05)  # a free corner of the workshop


class _KnockOut:
    """A clock component that puts the first carried box's part on the floor, once."""

    def __init__(self, run: ScenarioRun) -> None:
        self.run = run
        self.part: str | None = None

    def step(self, now: float, dt: float) -> None:
        gripper = self.run.robot.gripper
        if self.part is None and gripper.held is not None and gripper.held_part:
            self.part = gripper.held_part
            # the copy in the carried box (a part may also lie on the table already)
            (body,) = set(self.run.scene.part_bodies(self.part)) & gripper.held.riders
            self.run.scene.set_body_pose(body, Pose3D(FLOOR_SPOT))


class _EmptyBoxRun(TamperedRun):
    """The quick scenario, knocked out once, ended when the first task has finished."""

    def tamper(self) -> _KnockOut:
        self.knock = _KnockOut(self)
        return self.knock

    def done(self, event: events.Event) -> bool:
        return isinstance(event, events.TaskFinished) and self.knock.part is not None


def _bring_events(run: _EmptyBoxRun) -> list[Any]:
    """The events from the knocked-out bring task's start to its end."""
    start = max(
        i
        for i, e in enumerate(run.seen)
        if isinstance(e, events.TaskStarted) and e.task.startswith("bring")
    )
    return run.seen[start:]


def test_a_box_placed_without_its_part_is_reported_lost(tmp_path: Path) -> None:
    run = _EmptyBoxRun(load_scenario(QUICK), tmp_path / "run", progress=lambda _: None)
    run.run()
    part = run.knock.part
    assert part is not None, "no box was ever carried"
    bring = _bring_events(run)
    places = [e for e in bring if isinstance(e, events.SkillFinished) and e.skill == "place_box"]
    assert len(places) == 1 and places[0].outcome == "failed"
    assert places[0].reason == "part_missing"
    warnings = [e for e in bring if isinstance(e, events.LogMessage) and e.level == "warning"]
    assert any(f"the box of {part} was placed without its part" in w.message for w in warnings)
    # the empty box is not looked for and picked up again from the table
    assert not any(isinstance(e, events.SkillStarted) and e.skill == "locate_box" for e in bring)
    (finished,) = [e for e in bring if isinstance(e, events.TaskFinished)]
    assert finished.outcome == "failed"
    assert finished.observation == int(_native.BRING_LOST)
    assert finished.reason is not None and "part_missing" in finished.reason
