"""``pick_box(part)``: take the box of a part from where it stands, from above.

The base must already stand within reach (``bring`` drives to
:meth:`Robot.approach_pose` first). The hand goes above the handle (OMPL), straight
down around it in a straight line, closes until both fingers touch it, and only then
is the box attached (a fixed constraint). The box is lifted off its support, checked
to move with the hand, and brought to the carrying pose just above the deck
(:mod:`agr.robot.carry`), so that a box slipping from the hand lands flat on the deck.
"""

from __future__ import annotations

import itertools
import math
import random
from typing import TYPE_CHECKING

import pybullet as p

from ..arm_planner import Config
from ..carry import carry_configs, straight_line
from ..collision import HeldObject, saved_state
from ..grasp import (
    MAX_TILT_COS,
    UPRIGHT,
    NotGraspableError,
    Quat,
    Vec3,
    aligned_grasp_orientations,
    box_geometry,
    box_up,
    world_grasp,
)
from ..outcome import FailureReason
from .arm_motion import execute, plan_arm
from .base import Behaviour, Skill

if TYPE_CHECKING:
    from ..robot import Robot

PRE_GRASP = 0.12  # metres above the handle
GRASP_DEPTH = 0.004  # how far below the handle's centre the finger centre goes
CLOSE_TIMEOUT = 2.0  # seconds for the fingers to reach the handle
CLEARANCE_Z = 0.85  # metres: a held box whose pre-grasp is lower is raised here to clear the deck
MIN_RISE = 0.06  # metres: the shortest straight way down to a handle (the fingers' length)
IK_RESTARTS = 40  # joint configurations IK restarts from when the arm's own finds nothing
IK_RESTART_SEED = 1  # fixed: the same restarts every time, so picks repeat exactly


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
        up = box_up(m.client, body)
        if up[2] >= UPRIGHT:
            up = (0.0, 0.0, 1.0)  # standing: straight down, as from the storage rack
        if up[2] < MAX_TILT_COS:
            return self.fail(
                FailureReason.NO_PATH,
                f"the box lies tilted by {math.degrees(math.acos(up[2])):.0f}°",
            )
        grasp_pos = _along(centre, up, -GRASP_DEPTH)
        pre_pos = _along(centre, up, PRE_GRASP)
        grasp = self._grasp_configs(pre_pos, grasp_pos, aligned_grasp_orientations(axis, up), body)
        if grasp is None:
            return self.fail(FailureReason.NO_PATH, "the handle is out of the arm's reach")
        descent, found_orn, rise = grasp
        pre = descent[0]
        clear_up = None
        top = _along(grasp_pos, up, rise)
        if top[2] < CLEARANCE_Z:
            with saved_state(m.client):
                clear_up = m.inverse_kinematics((top[0], top[1], CLEARANCE_Z), found_orn, pre)
        r.gripper.open()
        res = yield from self._clear_of(body)
        if res is not None:
            return res
        plan = plan_arm(self, pre, seed)
        if not plan.ok:
            assert plan.failure is not None
            return self.fail(plan.failure, f"to above the handle: {plan.detail}")
        res = yield from execute(self, plan.waypoints, trace=self.arm_trace)
        if res is not None:
            return res
        res = yield from execute(self, descent, frozenset({body}), slow=True, trace=self.arm_trace)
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
        touching = self._support_bodies(body)
        support = touching - {m.body}
        held = r.gripper.attach(body, self.part)
        if m.body in touching:
            # A dropped box resting on the robot's own deck: the planner would call the
            # start a collision (the box touches the base); the hand came straight down
            # to it, so it goes straight back up the same way.
            lift = tuple(reversed(descent))
        else:
            plan = plan_arm(self, pre, seed + 2, ignore=support | {body}, held=held)
            if not plan.ok:
                r.gripper.release()
                assert plan.failure is not None
                return self.fail(plan.failure, f"lifting: {plan.detail}")
            lift = plan.waypoints
        res = yield from execute(self, lift, frozenset({body}), slow=True, trace=self.arm_trace)
        if res is not None:
            return res
        z1 = p.getBasePositionAndOrientation(body, physicsClientId=m.client)[0][2]
        self.box_lift = z1 - z0
        if not r.gripper.holding() or self.box_lift < rise * 0.7:
            r.gripper.release()
            return self.fail(FailureReason.GRASP_SLIPPED, "the box did not come up with the hand")
        goal = r.stow
        plan = plan_arm(self, goal, seed + 3, held=held)
        if not plan.ok and clear_up is not None:
            # A box picked up low (from the floor or the deck) may still touch the base
            # at the lift's end: raise it straight up, clear of the deck, and plan again.
            res = yield from execute(self, (pre, clear_up), frozenset({body}), slow=True)
            if res is not None:
                return res
            plan = plan_arm(self, goal, seed + 4, held=held)
        if not plan.ok:
            assert plan.failure is not None
            r.gripper.release()  # put it down where it is rather than carry it badly
            return self.fail(plan.failure, f"to the carrying pose: {plan.detail}")
        res = yield from execute(self, plan.waypoints, trace=self.arm_trace)
        if res is not None:
            return res
        # from the stowed pose down into the carrying pose, low over the deck
        carry = carry_configs(r, held, geometry)
        way = self._way_into_carry(carry, held, seed + 5) if carry is not None else None
        if carry is not None and way is not None:
            res = yield from execute(self, way, trace=self.arm_trace)
            if res is not None:
                return res
            # the last stretch straight down, to just above the deck
            res = yield from execute(self, carry, slow=True, trace=self.arm_trace)
            if res is not None:
                return res
            r.carry_line, r.carry_approach = carry, way
        if not r.gripper.holding():
            r.gripper.release()
            return self.fail(FailureReason.GRASP_SLIPPED, "the box is not in the hand")
        if slips:
            r.gripper.schedule_slip(self._now + slip_after)
        return None

    def _way_into_carry(
        self, carry: tuple[Config, ...], held: HeldObject, seed: int
    ) -> tuple[Config, ...] | None:
        """Joints from the stowed pose to the top of the way down into the carrying pose.

        The carrying pose lies in a pocket of the arm's workspace (close to the shoulder,
        low over the deck) that OMPL needs about a second to find a way into; the way
        found first is kept on the robot and reused, re-checked, for later boxes.
        """
        r = self.robot
        planner = r.arm_planner
        known = r.carry_approach
        if known:
            way = (*known[:-1], carry[0])
            # the checks move the arm and the held box: the world must come back as it was
            with saved_state(r.model.client):
                clear = all(
                    planner.motion_valid(a, b, frozenset(), held)
                    for a, b in itertools.pairwise(way)
                )
            if clear:
                return way
        plan = plan_arm(self, carry[0], seed, held=held)
        if not plan.ok:
            return None  # carried in the stowed pose, as before
        return plan.waypoints

    def _clear_of(self, body: int) -> Behaviour:
        """Raise the open hand straight up if it is still around the box's handle.

        After a slip in the carrying pose the box lies just below the open fingers; a
        plan cannot start in contact with it, so the hand first backs off the way it
        came down.
        """
        r = self.robot
        m = r.model
        checker = r.arm_planner.checker
        here = m.arm_positions()
        with saved_state(m.client):
            stuck = not checker.valid(here) and checker.valid(here, frozenset({body}))
            pos, orn = m.link_pose(m.grasp_link)
        if not stuck:
            return None
        up_off, way_back = r.carry_exit()
        line: tuple[Config, ...] | None = (*up_off, *way_back[1:])
        if not up_off:
            up = (pos[0], pos[1], pos[2] + PRE_GRASP)
            line = straight_line(r, here, up, (orn[0], orn[1], orn[2], orn[3]), frozenset({body}))
        if line is None:
            return self.fail(FailureReason.COLLISION, "the hand cannot back off the box")
        return (yield from execute(self, line, frozenset({body}), slow=True, trace=self.arm_trace))

    def _support_bodies(self, body: int) -> frozenset[int]:
        """The bodies touching the box (what it stands on; the robot when on its deck)."""
        m = self.robot.model
        gripper = {m.hand_link, *m.finger_links}
        return frozenset(
            c[2]
            for c in p.getContactPoints(bodyA=body, physicsClientId=m.client)
            if not (c[2] == m.body and c[4] in gripper)
        )

    def _grasp_configs(
        self, pre_pos: Vec3, grasp_pos: Vec3, orientations: list[Quat], body: int
    ) -> tuple[tuple[Config, ...], Quat, float] | None:
        """The straight way down to the handle (joints, top first), its hand orientation
        and its height.

        IK solves at the handle, starting from the arm's joints and, where that finds
        nothing (a box on the floor or on the robot's deck, far from the arm's usual
        poses), from a fixed, seeded set of joint configurations; the way down is traced
        up from there towards ``pre_pos``. Close to the shoulder (a box on the deck) the
        elbow stops the line early: the first line rising at least ``MIN_RISE`` is kept
        when none reaches the full height.
        """
        r = self.robot
        m = r.model
        checker = r.arm_planner.checker
        starts: list[Config] = [m.arm_positions()]
        rng = random.Random(IK_RESTART_SEED)
        lo, hi = m.arm_lower, m.arm_upper
        starts += [
            tuple(rng.uniform(a, b) for a, b in zip(lo, hi, strict=True))
            for _ in range(IK_RESTARTS)
        ]
        full = math.dist(pre_pos, grasp_pos)
        fallback: tuple[tuple[Config, ...], Quat, float] | None = None
        ignore = frozenset({body})
        for start in starts:
            for orn in orientations:
                with saved_state(m.client):
                    at = m.inverse_kinematics(grasp_pos, orn, start)
                    if at is None or not checker.valid(at, ignore):
                        continue
                line = straight_line(r, at, pre_pos, orn, ignore, partial=True)
                assert line is not None
                with saved_state(m.client):
                    m.set_arm_joints(line[-1])
                    rise = math.dist(m.link_pose(m.grasp_link)[0], grasp_pos)
                    if not checker.valid(line[-1]):
                        continue  # the top still touches the box
                found = (tuple(reversed(line)), orn, rise)
                if rise >= full - 0.005:
                    return found
                if fallback is None and rise >= MIN_RISE:
                    fallback = found
            if fallback is not None:
                return fallback
        return fallback


def _along(point: Vec3, direction: Vec3, distance: float) -> Vec3:
    return (
        point[0] + distance * direction[0],
        point[1] + distance * direction[1],
        point[2] + distance * direction[2],
    )
