"""Joint-space paths for the arm: OMPL RRT-Connect with pybullet collision checks.

A plan is tried as a straight joint-space line first (most short moves are free),
then with RRT-Connect, then shortcut. All collision checks move the real robot's
joints, so the whole plan runs inside :func:`~agr.robot.collision.saved_state` and the
simulation is unchanged afterwards.

A start in collision is left first, as MoveIt's start-state fixing does: the physics
can leave the arm, or the box in its hand, a few millimetres into the collision
margin of something (a box set down next to another), and a planner that refused
every motion from there left the robot holding that box for good (a suite run,
`a-most-missing` seed 3: five failed placings, then every later pick refused with the
hand full). The plan then starts with a short move to the nearest free configuration
found (:data:`ESCAPE`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from .collision import ArmCollisionChecker, HeldObject, saved_state
from .model import MobileManipulator
from .ompl_util import solve_seeded
from .outcome import FailureReason

Config = tuple[float, ...]
STEP = 0.04  # radians between collision checks along a motion
ESCAPE = 0.12
"""Radians (largest joint change) a plan may move to leave a start in collision."""
ESCAPE_SAMPLES = 64
"""Random nearby configurations tried per radius when no straight escape is free."""


@dataclass(frozen=True)
class ArmPlan:
    """A collision-free joint path (start first), or why there is none."""

    waypoints: tuple[Config, ...]
    failure: FailureReason | None
    planning_wall_s: float
    checks: int
    detail: str = ""

    @property
    def ok(self) -> bool:
        return self.failure is None


class ArmPlanner:
    """Plans arm motions for one robot; holds no OMPL objects between plans."""

    def __init__(self, robot: MobileManipulator, time_budget_s: float = 2.0) -> None:
        self.robot = robot
        self.checker = ArmCollisionChecker(robot)
        self.time_budget_s = time_budget_s
        # joint limits shrunk a little, so position control never hits the stops
        self.lower = tuple(v + 0.02 for v in robot.arm_lower)
        self.upper = tuple(v - 0.02 for v in robot.arm_upper)

    def motion_valid(
        self, a: Config, b: Config, ignore: frozenset[int], held: HeldObject | None
    ) -> bool:
        n = max(math.ceil(max(abs(x - y) for x, y in zip(a, b, strict=True)) / STEP), 1)
        for k in range(n + 1):
            q = tuple(x + (y - x) * k / n for x, y in zip(a, b, strict=True))
            if not self.checker.valid(q, ignore, held):
                return False
        return True

    def plan(
        self,
        start: Config,
        goal: Config,
        seed: int,
        ignore: frozenset[int] = frozenset(),
        held: HeldObject | None = None,
        via: Sequence[Config] = (),
    ) -> ArmPlan:
        """A path from ``start`` to ``goal``; ``ignore`` lists bodies it may touch.

        Before OMPL runs, the straight line and then two straight lines through each of
        ``via`` are tried (the robot's usual stop-overs between reaching out and
        stowing), which answers the common moves in a few milliseconds.
        """
        t0 = time.perf_counter()
        checks0 = self.checker.checks
        start = self._clamp(start)
        goal = self._clamp(goal)

        def done(failure: FailureReason | None, pts: Sequence[Config], detail: str) -> ArmPlan:
            return ArmPlan(
                tuple(pts),
                failure,
                time.perf_counter() - t0,
                self.checker.checks - checks0,
                detail,
            )

        with saved_state(self.robot.client):
            stuck = start
            if not self.checker.valid(start, ignore, held):
                escape = self._escape(start, (goal, *via), seed, ignore, held)
                if escape is None:
                    detail = f"the arm's start is in collision, nothing within {ESCAPE} rad is free"
                    return done(FailureReason.COLLISION, (), detail)
                start = escape
            if not self.checker.valid(goal, ignore, held):
                return done(FailureReason.NO_PATH, (), "the arm's goal is in collision")
            plan = self._plan_free(start, goal, seed, ignore, held, via)
            if stuck != start and plan.ok:
                detail = f"{plan.detail}, after leaving a start in collision"
                return done(None, (stuck, *plan.waypoints), detail)
            return done(plan.failure, plan.waypoints, plan.detail)

    def _plan_free(
        self,
        start: Config,
        goal: Config,
        seed: int,
        ignore: frozenset[int],
        held: HeldObject | None,
        via: Sequence[Config],
    ) -> ArmPlan:
        """:meth:`plan` between two free configurations (inside its saved state)."""

        def done(failure: FailureReason | None, pts: Sequence[Config], detail: str) -> ArmPlan:
            return ArmPlan(tuple(pts), failure, 0.0, 0, detail)

        if self.motion_valid(start, goal, ignore, held):
            return done(None, (start, goal), "straight line")
        for v in via:
            v = self._clamp(v)
            if (
                self.checker.valid(v, ignore, held)
                and self.motion_valid(start, v, ignore, held)
                and self.motion_valid(v, goal, ignore, held)
            ):
                return done(None, (start, v, goal), "straight lines via a stop-over")
        dim = len(start)
        space = ob.RealVectorStateSpace(dim)
        bounds = ob.RealVectorBounds(dim)
        for i in range(dim):
            bounds.setLow(i, self.lower[i])
            bounds.setHigh(i, self.upper[i])
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        setup.setStateValidityChecker(
            lambda s: self.checker.valid(tuple(s[i] for i in range(dim)), ignore, held)
        )
        si = setup.getSpaceInformation()
        si.setStateValidityCheckingResolution(STEP / si.getMaximumExtent())
        setup.setPlanner(og.RRTConnect(si))
        a, b = space.allocState(), space.allocState()
        for i in range(dim):
            a[i] = start[i]
            b[i] = goal[i]
        setup.setStartAndGoalStates(a, b)
        path = solve_seeded(setup, seed, self.time_budget_s, 0.3)
        if path is None:
            return done(FailureReason.PLANNING_TIMEOUT, (), f"OMPL: {setup.getLastPlannerStatus()}")
        pts = [tuple(path.getState(k)[i] for i in range(dim)) for k in range(path.getStateCount())]
        pts[0], pts[-1] = start, goal
        pts = self._shortcut(pts, ignore, held)
        return done(None, pts, "OMPL RRT-Connect")

    def _shortcut(
        self, pts: list[Config], ignore: frozenset[int], held: HeldObject | None
    ) -> list[Config]:
        out = [pts[0]]
        i = 0
        while i < len(pts) - 1:
            j = len(pts) - 1
            while j > i + 1 and not self.motion_valid(pts[i], pts[j], ignore, held):
                j -= 1
            out.append(pts[j])
            i = j
        return out

    def _escape(
        self,
        start: Config,
        toward: Sequence[Config],
        seed: int,
        ignore: frozenset[int],
        held: HeldObject | None,
    ) -> Config | None:
        """The nearest free configuration found within :data:`ESCAPE` of ``start``.

        First along the straight lines toward the goal and the stop-overs (one of them
        usually backs out of a placing), one :data:`STEP` further at a time; then among
        seeded random configurations at growing radii.
        """
        lines = [tuple(self._clamp(t)) for t in toward]
        rng = np.random.default_rng(seed)
        radius = STEP
        while radius <= ESCAPE + 1e-9:
            for target in lines:
                gap = max(abs(x - y) for x, y in zip(start, target, strict=True))
                if gap > 0:
                    f = min(1.0, radius / gap)
                    q = self._clamp(
                        tuple(x + (y - x) * f for x, y in zip(start, target, strict=True))
                    )
                    if self.checker.valid(q, ignore, held):
                        return q
            for _ in range(ESCAPE_SAMPLES):
                jiggle = rng.uniform(-radius, radius, size=len(start))
                q = self._clamp(tuple(float(x + d) for x, d in zip(start, jiggle, strict=True)))
                if self.checker.valid(q, ignore, held):
                    return q
            radius += STEP
        return None

    def _clamp(self, q: Config) -> Config:
        return tuple(
            min(max(v, lo), hi) for v, lo, hi in zip(q, self.lower, self.upper, strict=True)
        )
