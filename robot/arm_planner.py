"""Joint-space paths for the arm: OMPL RRT-Connect with pybullet collision checks.

A plan is tried as a straight joint-space line first (most short moves are free),
then with RRT-Connect, then shortcut. All collision checks move the real robot's
joints, so the whole plan runs inside :func:`~agr.robot.collision.saved_state` and the
simulation is unchanged afterwards.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

from ompl import base as ob
from ompl import geometric as og

from .collision import ArmCollisionChecker, HeldObject, saved_state
from .model import MobileManipulator
from .ompl_util import seed_ompl, solved_exactly
from .outcome import FailureReason

Config = tuple[float, ...]
STEP = 0.04  # radians between collision checks along a motion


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
            if not self.checker.valid(start, ignore, held):
                return done(FailureReason.COLLISION, (), "the arm's start is in collision")
            if not self.checker.valid(goal, ignore, held):
                return done(FailureReason.NO_PATH, (), "the arm's goal is in collision")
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
            seed_ompl(seed)
            status = setup.solve(self.time_budget_s)
            if not solved_exactly(setup, status):
                return done(FailureReason.PLANNING_TIMEOUT, (), f"OMPL: {status}")
            setup.simplifySolution(0.3)
            path = setup.getSolutionPath()
            pts = [
                tuple(path.getState(k)[i] for i in range(dim)) for k in range(path.getStateCount())
            ]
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

    def _clamp(self, q: Config) -> Config:
        return tuple(
            min(max(v, lo), hi) for v, lo, hi in zip(q, self.lower, self.upper, strict=True)
        )
