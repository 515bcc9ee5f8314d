"""A box that cannot be delivered goes back to storage; the hand is free again.

A real run of the quick scenario has something land on the drop spot of the first
carried box's part while the robot carries it, so every ``place_box`` at the inventory
table must fail (the spot is taken) and the delivery gives up. Before this recovery the
robot went on holding the box for good: every later ``pick_box`` failed with "the hand
already holds a box". Now the bring tree puts the box back on its place in storage,
reports the part not delivered (the BRING observation ``BRING_FAILED``: its box can be
fetched later), and the next bring picks up a box again.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pybullet as p
from tampered_run import TamperedRun

from agr import _native
from agr.app import events
from agr.app.runner import ScenarioRun
from agr.app.scenario import load_scenario

QUICK = Path(__file__).resolve().parents[2] / "worlds" / "scenarios" / "quick.yaml"
BLOCK_HALF = (0.12, 0.12, 0.05)  # metres: larger than a box's footprint, as tall as one
HOME_TOLERANCE = 0.03  # metres: a box put back stands this close to its storage place


class _TakeTheSpot:
    """A clock component that puts a block on the first carried part's drop spot, once."""

    def __init__(self, run: ScenarioRun) -> None:
        self.run = run
        self.part: str | None = None
        self.block: int | None = None

    def step(self, now: float, dt: float) -> None:
        gripper = self.run.robot.gripper
        if self.part is not None or gripper.held is None or not gripper.held_part:
            return
        self.part = gripper.held_part
        scene = self.run.scene
        drop = scene.inventory_drop_pose(self.part)
        c = scene.client
        shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=BLOCK_HALF, physicsClientId=c)
        self.block = p.createMultiBody(
            0.0, shape, basePosition=(drop.x, drop.y, drop.z + BLOCK_HALF[2]), physicsClientId=c
        )


class _PutBackRun(TamperedRun):
    """The quick scenario with one drop spot taken, ended when the next box is picked."""

    def tamper(self) -> _TakeTheSpot:
        self.taker = _TakeTheSpot(self)
        return self.taker

    def done(self, event: events.Event) -> bool:
        put_back = (
            isinstance(event, events.SkillFinished)
            and event.skill == "place_box"
            and event.params.get("to") == "storage"
        )
        if put_back and self.taker.part is not None:
            part, scene = self.taker.part, self.scene
            self.box_after_put_back = (
                scene.storage_home_pose(part),
                scene.storage_box_pose(part),
                scene.box_in_storage(part),
                self.robot.gripper.held,
            )
        return (
            isinstance(event, events.SkillFinished)
            and event.skill == "pick_box"
            and event.outcome == "succeeded"
            and any(_is_bring_end(e) for e in self.seen)
        )


def _is_bring_end(event: events.Event) -> bool:
    return isinstance(event, events.TaskFinished) and event.task.startswith("bring")


def _skills(seen: list[Any], skill: str) -> list[Any]:
    return [e for e in seen if isinstance(e, events.SkillFinished) and e.skill == skill]


def test_a_box_that_cannot_be_delivered_is_put_back_and_the_hand_is_free(
    tmp_path: Path,
) -> None:
    run = _PutBackRun(load_scenario(QUICK), tmp_path / "run", progress=lambda _: None)
    run.run()
    part = run.taker.part
    assert part is not None, "no box was ever carried"
    first = next(i for i, e in enumerate(run.seen) if _is_bring_end(e))
    bring, after = run.seen[:first], run.seen[first + 1 :]
    places = _skills(bring, "place_box")
    on_table = [e for e in places if e.params.get("to") == "inventory"]
    back = [e for e in places if e.params.get("to") == "storage"]
    # five tries at the taken spot, each refused before the arm moves, then one put-back
    assert len(on_table) == 5
    assert all(e.outcome == "failed" and e.reason == "collision" for e in on_table)
    assert all("spot is taken" in e.detail for e in on_table)
    assert len(back) == 1 and back[0].outcome == "succeeded", back
    finished = run.seen[first]
    assert isinstance(finished, events.TaskFinished)
    assert finished.observation == int(_native.BRING_FAILED)
    home, now, in_storage, held = run.box_after_put_back
    assert math.dist(now.position[:2], home.position[:2]) < HOME_TOLERANCE
    assert abs(now.z - home.z) < 0.01
    assert in_storage and held is None
    # the hand is free: the next bring's pick succeeded (the run ended on it)
    assert not any(
        e.reason == "collision" and "already holds" in e.detail for e in _skills(after, "pick_box")
    )
    assert _skills(after, "pick_box")[-1].outcome == "succeeded"
