"""Moving the arm inside a skill: plan (OMPL), time (ruckig), execute (position control).

Shared by pick and place. Execution streams ruckig's positions and velocities to
pybullet's joint motors each physics step and watches for contacts the plan did not
allow; every executed joint velocity is recorded so tests can hold the arm to its
limits.
"""

from __future__ import annotations

from collections.abc import Generator
from typing import TYPE_CHECKING

import pybullet as p

from ..arm_planner import ArmPlan, Config
from ..collision import HeldObject
from ..model import JointLimits
from ..outcome import FailureReason
from ..trajectory import JointTrajectory

if TYPE_CHECKING:
    from .base import Skill

SETTLE_TOLERANCE = 0.01  # rad, tracking error at the end of a motion
SETTLE_TIMEOUT = 1.0  # s
SLOW = 0.25  # speed factor for moves in contact range (descend, place)


def plan_arm(
    skill: Skill,
    goal: Config,
    seed: int,
    ignore: frozenset[int] = frozenset(),
    held: HeldObject | None = None,
) -> ArmPlan:
    """Plan from the arm's current joints to ``goal`` and book the planning time."""
    r = skill.robot
    plan = r.arm_planner.plan(r.model.arm_positions(), goal, seed, ignore, held, r.vias)
    skill.planning_wall_s += plan.planning_wall_s
    return plan


def execute(
    skill: Skill,
    waypoints: tuple[Config, ...],
    allowed: frozenset[int] = frozenset(),
    slow: bool = False,
    trace: list[tuple[float, tuple[float, ...]]] | None = None,
    speed: float = 1.0,
) -> Generator[None, float, FailureReason | None]:
    """Run the arm through ``waypoints``; fail on an unplanned contact or a lost box.

    ``slow`` moves at ``SLOW`` of the arm's limits (in contact range); ``speed`` at any
    other fraction of them.
    """
    r = skill.robot
    m = r.model
    limits: JointLimits = m.arm_limits
    if slow:
        speed = min(speed, SLOW)
    if speed < 1.0:
        limits = limits.scaled(speed, speed, speed)
    traj = JointTrajectory(waypoints, limits)
    t0 = skill.now
    holding = r.gripper.held is not None
    arm_links = set(m.arm_links)
    while True:
        t = skill.now - t0
        q, qd = traj.sample(t)
        m.command_arm(q, qd)
        if trace is not None:
            trace.append((skill.now, m.arm_velocities()))
        if holding:
            r.gripper.step(skill.now)
            if r.gripper.slipped:
                return skill.fail(FailureReason.GRASP_SLIPPED, "the box slipped from the hand")
        ok = allowed
        if r.gripper.held is not None:
            ok = ok | r.gripper.held.riders | {r.gripper.held.body}
        for c in p.getContactPoints(bodyA=m.body, physicsClientId=m.client):
            if c[3] in arm_links and c[2] not in ok and c[8] < -0.002:
                return skill.fail(FailureReason.COLLISION, f"the arm touched body {c[2]}")
        if t >= traj.duration:
            break
        yield
    end = traj.waypoints[-1]
    deadline = skill.now + SETTLE_TIMEOUT
    while skill.now < deadline:
        err = max(abs(a - b) for a, b in zip(m.arm_positions(), end, strict=True))
        if err < SETTLE_TOLERANCE:
            break
        if trace is not None:
            trace.append((skill.now, m.arm_velocities()))
        yield
    return None
