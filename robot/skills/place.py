"""``place_box(part, to)``: put the held box down on its spot on the inventory table,
or back on its own place in storage.

The hand carries the box above the spot (OMPL, with the box in the collision checks),
lowers it until it is a few millimetres above the surface, lets go, and retracts up
and back to the stowed pose. The skill succeeds only when the box is seen to rest at
its spot; on the inventory table its part must also have come with it (in the box or
beside it): a box that arrives without its part (it fell out on the way) fails with
``part_missing``, so the delivery is not reported as one the worker can use.

``to="storage"`` puts a box that could not be delivered back where it was fetched
from, so the hand is free for the next task and the box can be fetched again later.
A spot the held box would collide with (something lies there) fails with
``collision`` before the arm moves.
"""

from __future__ import annotations

import itertools
import math
from typing import TYPE_CHECKING

import pybullet as p

from ..arm_planner import Config
from ..carry import grasp_frame_for_box
from ..collision import saved_state
from ..destination import Destination
from ..grasp import box_geometry
from ..outcome import FailureReason
from .arm_motion import execute, plan_arm
from .base import Behaviour, Skill

if TYPE_CHECKING:
    from ..interface import PlacePose, SceneLike
    from ..robot import Robot

ABOVE = 0.12  # metres above the place pose to come from
RELEASE_GAP = 0.006  # metres between the box bottom and the table at release
PLACE_TOLERANCE = 0.03  # metres: how far from its spot a placed box may rest
SETTLE = 0.4  # seconds for the box to come to rest
CARRY_SPEED = 0.8  # of the arm's limits, up out of the carrying pose (the elbow is folded
# tight there, and a loaded arm overshoots its commanded speeds at full speed)


class PlaceBox(Skill):
    """Place the held box of ``part`` at ``Scene.inventory_drop_pose(part)`` (``to``
    inventory) or ``Scene.storage_home_pose(part)`` (``to`` storage)."""

    name = "place"

    def __init__(self, robot: Robot, part: str, to: Destination = "inventory") -> None:
        super().__init__(robot)
        self.part = part
        self.to = to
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
        already = frozenset(r.scene.reached_bodies(self.part))
        drop = self.spot()
        geometry = box_geometry(m.client, body)
        z_com = drop.z - geometry.bottom_z + RELEASE_GAP
        configs: tuple[Config, Config] | None = None
        reached = False  # IK reached the spot: a failure there is a collision, not reach
        # IK from the stowed pose first (the arm's usual way to the table), then from
        # where the arm is (the carrying pose, low over the deck) and the stop-overs
        starts = (r.stow, m.arm_positions(), *r.vias)
        checker = r.arm_planner.checker
        with saved_state(m.client):
            for start, flip in itertools.product(starts, (0.0, math.pi)):
                box_orn = p.getQuaternionFromEuler((0.0, 0.0, drop.yaw + flip))
                at_pose = grasp_frame_for_box(r, held, (drop.x, drop.y, z_com), box_orn)
                above_pose = grasp_frame_for_box(r, held, (drop.x, drop.y, z_com + ABOVE), box_orn)
                above = m.inverse_kinematics(*above_pose, start)
                if above is None:
                    continue
                at = m.inverse_kinematics(*at_pose, above)
                if at is None:
                    continue
                reached = True
                if checker.valid(above, held=held) and checker.valid(at, held=held):
                    configs = (above, at)
                    break
        if configs is None and reached:
            return self.fail(
                FailureReason.COLLISION,
                f"the {self.to} spot is taken: the held box or the arm would collide there",
            )
        if configs is None:
            return self.fail(FailureReason.NO_PATH, f"the {self.to} spot is out of the arm's reach")
        above, at = configs
        up_off, way_back = r.carry_exit()
        if up_off:
            # out of the carrying pose the way the arm came in, to the stowed pose, from
            # where the way to the table is the arm's usual one
            res = yield from execute(self, up_off, slow=True, trace=self.arm_trace)
            if res is None:
                res = yield from execute(self, way_back, trace=self.arm_trace, speed=CARRY_SPEED)
            if res is not None:
                return res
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
        if self.to == "inventory" and not brought_part(r.scene, self.part, already):
            return self.fail(
                FailureReason.PART_MISSING,
                f"the box is on its spot, but no {self.part} part came with it to the table",
            )
        return None

    def spot(self) -> PlacePose:
        """Where the box goes: the centre of its bottom face on the surface, and heading."""
        scene = self.robot.scene
        if self.to == "storage":
            return scene.storage_home_pose(self.part)
        return scene.inventory_drop_pose(self.part)


def brought_part(scene: SceneLike, part: str, already: frozenset[int]) -> bool:
    """Whether the place brought a body of ``part`` within the worker's reach.

    Called when a placed box has come to rest, to tell a delivery the worker can use
    from an empty box. ``already`` are the part's bodies within reach before the place
    began (a copy the world started with on the table is not a delivered one); a body
    the worker took out of the box while it was being put down counts as delivered.
    This is the simulated check: the scene's ground truth
    (:meth:`SceneLike.reached_bodies`: in the box or loose on the table top, in the
    worker's hands, mounted) stands in for the robot's look at the table.
    """
    return bool(frozenset(scene.reached_bodies(part)) - already)
