"""``bring(part)``: fetch the box of a part from storage to the inventory table.

The convenience the benchmark and simple scripts use: navigate to the storage box,
pick it, navigate to the inventory table, place it. Behavior trees compose the same
skills themselves; this one stops at the first failure and reports it, with every
child skill's outcome attached.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pybullet as p

from ..outcome import FailureReason
from .base import Behaviour, Skill
from .navigate import NavigateTo
from .pick import PickBox
from .place import PlaceBox

if TYPE_CHECKING:
    from ..robot import Robot


class Bring(Skill):
    """Navigate → pick → navigate → place for one part."""

    name = "bring"

    def __init__(self, robot: Robot, part: str) -> None:
        super().__init__(robot)
        self.part = part

    def behaviour(self) -> Behaviour:
        yield
        r = self.robot
        if self.part not in r.scene.box_parts():
            return self.fail(FailureReason.TARGET_MISSING, f"no box of '{self.part}' in the world")
        box = r.scene.box_body(self.part)
        pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=r.client)
        approach = r.approach_pose((pos[0], pos[1]))
        if approach is None:
            return self.fail(FailureReason.NO_PATH, "no base pose reaches the storage box")
        fetch: tuple[Skill, ...] = (NavigateTo(r, approach), PickBox(r, self.part))
        for child in fetch:
            outcome = yield from self.run_child(child)
            if not outcome.succeeded:
                assert outcome.reason is not None
                return self.fail(outcome.reason, f"{outcome.skill}: {outcome.detail}")
        drop = r.scene.inventory_drop_pose(self.part)
        approach = r.approach_pose((drop.x, drop.y))
        if approach is None:
            return self.fail(FailureReason.NO_PATH, "no base pose reaches the drop spot")
        deliver: tuple[Skill, ...] = (NavigateTo(r, approach), PlaceBox(r, self.part))
        for child in deliver:
            outcome = yield from self.run_child(child)
            if not outcome.succeeded:
                assert outcome.reason is not None
                return self.fail(outcome.reason, f"{outcome.skill}: {outcome.detail}")
        return None
