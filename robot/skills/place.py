"""``place_box(part)``: put the held box down on its spot on the inventory table.

The hand carries the box above the spot (OMPL, with the box in the collision checks),
lowers it until it is a few millimetres above the table top, lets go, and retracts up
and back to the stowed pose. The skill succeeds only when the box is seen to rest on
the table at its spot.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import pybullet as p

from ..arm_planner import Config
from ..collision import HeldObject, saved_state
from ..grasp import box_geometry
from ..outcome import FailureReason
from .arm_motion import execute, plan_arm
from .base import Behaviour, Skill

if TYPE_CHECKING:
    from ..robot import Robot

ABOVE = 0.12  # metres above the place pose to come from
RELEASE_GAP = 0.006  # metres between the box bottom and the table at release
PLACE_TOLERANCE = 0.03  # metres: how far from its spot a placed box may rest
SETTLE = 0.4  # seconds for the box to come to rest


class PlaceBox(Skill):
    """Place the held box of ``part`` at ``Scene.inventory_drop_pose(part)``."""

    name = "place"

    def __init__(self, robot: Robot, part: str) -> None:
        super().__init__(robot)
        self.part = part
        self.arm_trace: list[tuple[float, tuple[float, ...]]] = []
        self.error_m = math.inf

    def behaviour(self) -> Behaviour:
        yield
        r = self.robot
        m = r.model
        faults, _, seed = r.faults.next_run("place")
        if faults.extra_delay > 0:
            yield from self.wait(faults.extra_delay)
        held = r.gripper.held
        if held is None or r.gripper.held_part != self.part:
            return self.fail(FailureReason.TARGET_MISSING, f"the hand holds no box of {self.part}")
        if not r.gripper.holding():
            r.gripper.release()
            return self.fail(FailureReason.GRASP_SLIPPED, "the box is not in the hand")
        body = held.body
        drop = r.scene.inventory_drop_pose(self.part)
        geometry = box_geometry(m.client, body)
        z_com = drop.z - geometry.bottom_z + RELEASE_GAP
        configs: tuple[Config, Config] | None = None
        current = m.arm_positions()
        with saved_state(m.client):
            for flip in (0.0, math.pi):
                box_orn = p.getQuaternionFromEuler((0.0, 0.0, drop.yaw + flip))
                at_pose = self._grasp_pose((drop.x, drop.y, z_com), box_orn, held)
                above_pose = self._grasp_pose((drop.x, drop.y, z_com + ABOVE), box_orn, held)
                above = m.inverse_kinematics(*above_pose, current)
                if above is None:
                    continue
                at = m.inverse_kinematics(*at_pose, above)
                checker = r.arm_planner.checker
                if (
                    at is not None
                    and checker.valid(above, held=held)
                    and checker.valid(at, held=held)
                ):
                    configs = (above, at)
                    break
        if configs is None:
            return self.fail(FailureReason.NO_PATH, "the drop spot is out of the arm's reach")
        above, at = configs
        plan = plan_arm(self, above, seed, held=held)
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"to above the spot: {plan.detail}")
        res = yield from execute(self, plan.waypoints, trace=self.arm_trace)
        if res is not None:
            return res
        plan = plan_arm(self, at, seed + 1, held=held)
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"down to the table: {plan.detail}")
        res = yield from execute(self, plan.waypoints, slow=True, trace=self.arm_trace)
        if res is not None:
            return res
        r.gripper.release()
        yield from self.wait(SETTLE)
        plan = plan_arm(self, above, seed + 2, ignore=frozenset({body}))
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"retracting: {plan.detail}")
        res = yield from execute(
            self, plan.waypoints, frozenset({body}), slow=True, trace=self.arm_trace
        )
        if res is not None:
            return res
        plan = plan_arm(self, r.stow, seed + 3)
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"to the stowed pose: {plan.detail}")
        res = yield from execute(self, plan.waypoints, trace=self.arm_trace)
        if res is not None:
            return res
        pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=m.client)
        bottom = pos[2] + geometry.bottom_z
        self.error_m = math.hypot(pos[0] - drop.x, pos[1] - drop.y)
        if self.error_m > PLACE_TOLERANCE or abs(bottom - drop.z) > 0.01:
            return self.fail(
                FailureReason.COLLISION,
                f"the box came to rest {self.error_m:.3f} m from its spot, bottom at "
                f"{bottom:.3f} m for a table at {drop.z:.3f} m",
            )
        return None

    def _grasp_pose(
        self, box_pos: tuple[float, float, float], box_orn: tuple[float, ...], held: HeldObject
    ) -> tuple[tuple[float, float, float], tuple[float, ...]]:
        """Where the grasp frame must be for the held box to be at ``box_pos``/``box_orn``."""
        m = self.robot.model
        # hand = box * inverse(hand->box); grasp frame = hand * (hand->grasp)
        inv_pos, inv_orn = p.invertTransform(held.position, held.orientation)
        hand_pos, hand_orn = p.multiplyTransforms(box_pos, box_orn, inv_pos, inv_orn)
        hand_now = m.link_pose(m.hand_link)
        grasp_now = m.link_pose(m.grasp_link)
        hinv_pos, hinv_orn = p.invertTransform(*hand_now)
        rel_pos, rel_orn = p.multiplyTransforms(hinv_pos, hinv_orn, *grasp_now)
        g_pos, g_orn = p.multiplyTransforms(hand_pos, hand_orn, rel_pos, rel_orn)
        return tuple(g_pos), tuple(g_orn)
