"""``pick_box(part)``: take the box of a part from where it stands, from above.

The base must already stand within reach (``bring`` drives to
:meth:`Robot.approach_pose` first). The hand goes above the handle (OMPL), straight
down around it, closes until both fingers touch it, and only then is the box attached
(a fixed constraint). The box is lifted off its support, checked to move with the
hand, and carried to the stowed pose above the deck.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import pybullet as p

from ..arm_planner import Config
from ..collision import saved_state
from ..grasp import NotGraspableError, box_geometry, top_grasp_orientations, world_grasp
from ..outcome import FailureReason
from .arm_motion import execute, plan_arm
from .base import Behaviour, Skill

if TYPE_CHECKING:
    from ..robot import Robot

PRE_GRASP = 0.12  # metres above the handle
LIFT = PRE_GRASP  # the lift goes back up to the pre-grasp pose
GRASP_DEPTH = 0.004  # how far below the handle's centre the finger centre goes
CLOSE_TIMEOUT = 2.0  # seconds for the fingers to reach the handle


class PickBox(Skill):
    """Pick the box of ``part``; fails with target_missing, no_path, collision …"""

    name = "pick"

    def __init__(self, robot: Robot, part: str) -> None:
        super().__init__(robot)
        self.part = part
        self.arm_trace: list[tuple[float, tuple[float, ...]]] = []
        self.box_lift = 0.0

    def behaviour(self) -> Behaviour:
        yield
        r = self.robot
        m = r.model
        faults, rng, seed = r.faults.next_run("pick")
        if faults.extra_delay > 0:
            yield from self.wait(faults.extra_delay)
        slips = rng.random() < faults.grasp_slip
        slip_after = rng.uniform(0.5, 3.0)
        if r.gripper.held is not None:
            return self.fail(FailureReason.COLLISION, "the hand already holds a box")
        if self.part not in r.scene.box_parts():
            return self.fail(FailureReason.TARGET_MISSING, f"no box of '{self.part}' in the world")
        body = r.scene.box_body(self.part)
        try:
            geometry = box_geometry(m.client, body)
        except NotGraspableError as exc:
            return self.fail(FailureReason.TARGET_MISSING, str(exc))
        centre, axis = world_grasp(m.client, body, geometry)
        grasp_pos = (centre[0], centre[1], centre[2] - GRASP_DEPTH)
        pre_pos = (centre[0], centre[1], centre[2] + PRE_GRASP)
        # IK for above and at the handle, for both ways round the hand can close
        found: tuple[Config, Config] | None = None
        current = m.arm_positions()
        with saved_state(m.client):
            for orn in top_grasp_orientations(axis):
                pre = m.inverse_kinematics(pre_pos, orn, current)
                if pre is None:
                    continue
                at = m.inverse_kinematics(grasp_pos, orn, pre)
                if at is None:
                    continue
                checker = r.arm_planner.checker
                if checker.valid(pre) and checker.valid(at, frozenset({body})):
                    found = (pre, at)
                    break
        if found is None:
            return self.fail(FailureReason.NO_PATH, "the handle is out of the arm's reach")
        pre, at = found
        r.gripper.open()
        plan = plan_arm(self, pre, seed)
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"to above the handle: {plan.detail}")
        res = yield from execute(self, plan.waypoints, trace=self.arm_trace)
        if res is not None:
            return res
        plan = plan_arm(self, at, seed + 1, ignore=frozenset({body}))
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"down to the handle: {plan.detail}")
        res = yield from execute(
            self, plan.waypoints, frozenset({body}), slow=True, trace=self.arm_trace
        )
        if res is not None:
            return res
        # close until both fingers touch the handle
        r.gripper.close()
        deadline = self._now + CLOSE_TIMEOUT
        while True:
            yield
            left, right = r.gripper.touching(body)
            if left and right:
                break
            if self._now > deadline or max(m.finger_openings()) < 0.002:
                r.gripper.open()
                return self.fail(FailureReason.TARGET_MISSING, "the fingers closed on nothing")
        yield from self.wait(0.2)  # let the grip force build up
        z0 = p.getBasePositionAndOrientation(body, physicsClientId=m.client)[0][2]
        # what the box stands on may touch it while it is lifted off
        support = frozenset(
            c[2] for c in p.getContactPoints(bodyA=body, physicsClientId=m.client) if c[2] != m.body
        )
        held = r.gripper.attach(body, self.part)
        plan = plan_arm(self, pre, seed + 2, ignore=support | {body}, held=held)
        if not plan.ok:
            r.gripper.release()
            assert plan.failure is not None
            return self.fail(plan.failure, f"lifting: {plan.detail}")
        res = yield from execute(
            self, plan.waypoints, frozenset({body}), slow=True, trace=self.arm_trace
        )
        if res is not None:
            return res
        z1 = p.getBasePositionAndOrientation(body, physicsClientId=m.client)[0][2]
        self.box_lift = z1 - z0
        if not r.gripper.holding() or self.box_lift < LIFT * 0.7:
            r.gripper.release()
            return self.fail(FailureReason.GRASP_SLIPPED, "the box did not come up with the hand")
        plan = plan_arm(self, r.stow, seed + 3, held=held)
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"to the stowed pose: {plan.detail}")
        res = yield from execute(self, plan.waypoints, trace=self.arm_trace)
        if res is not None:
            return res
        if not r.gripper.holding():
            r.gripper.release()
            return self.fail(FailureReason.GRASP_SLIPPED, "the box is not in the hand")
        if slips:
            r.gripper.schedule_slip(self._now + slip_after)
        return None
