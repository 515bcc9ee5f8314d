"""``navigate_to(pose)``: drive the base to a planar pose, around whatever is in the way.

The base is planned as a disc (OMPL, see :mod:`agr.robot.base_planner`) and follows the
path on jerk-limited ruckig segments, moved kinematically every physics step. Goals
closer to a table than the disc allows (docking at a rack or table) are reached by a
straight final stretch checked with the base's rectangle; leaving such a pose starts
with the reverse stretch. While driving, the remaining path is re-checked against the
current obstacles: when something blocks it, the base brakes within its limits and
re-plans; when no path is left, the skill fails with ``no_path``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Generator
from typing import TYPE_CHECKING

from agr.worlds.geometry import Obstacle2D, Pose2D

from ..base_planner import BasePlanner
from ..model import RECT_MARGIN
from ..outcome import FailureReason
from ..trajectory import BaseTrajectory
from .base import Behaviour, Skill

if TYPE_CHECKING:
    from ..robot import Robot

CHECK_PERIOD = 0.25  # seconds between checks of the path ahead
SAFETY_PERIOD = 0.1  # seconds between collision and grasp checks
MAX_REPLANS = 5
SENSING_RANGE = 3.0  # metres of path ahead that are watched for obstacles
BLOCK_SIZE = 0.5  # metres, the side of an injected obstacle
_BLOCKED = "blocked"


class NavigateTo(Skill):
    """Drive to ``goal``; fails with no_path, planning_timeout, collision or grasp_slipped."""

    name = "navigate"

    def __init__(self, robot: Robot, goal: Pose2D) -> None:
        super().__init__(robot)
        self.goal = goal
        self.planner = BasePlanner(robot.model.radius)
        self.replans = 0
        self.trace: list[tuple[float, Pose2D]] = []
        self.paths: list[tuple[Pose2D, ...]] = []
        self.injected: Obstacle2D | None = None
        self._holding = False

    def behaviour(self) -> Behaviour:
        yield
        r = self.robot
        faults, rng, seed = r.faults.next_run("navigate")
        if faults.extra_delay > 0:
            yield from self.wait(faults.extra_delay)
        block = rng.random() < faults.path_blocked
        self._holding = r.gripper.held is not None
        try:
            return (yield from self._navigate(seed, block, rng.uniform(0.4, 0.6)))
        finally:
            if self.injected is not None:
                r.remove_temporary_obstacle(self.injected.name)

    def _navigate(self, seed: int, block: bool, block_at: float) -> Behaviour:
        r = self.robot
        limits = r.model.base_limits
        start = r.model.base_pose()
        fmap = r.footprint_map()
        if not fmap.free(start.x, start.y):
            out = self._straight_out(start, directions=(-1.0, 1.0))
            if out is None:
                return self.fail(FailureReason.COLLISION, "cannot drive out of the start pose")
            res = yield from self._drive(BaseTrajectory([start, out], limits), watch=False)
            if res is not None:
                assert isinstance(res, FailureReason)
                return res
            start = out
        goal = self.goal
        if not r.rect_free(goal):
            return self.fail(FailureReason.NO_PATH, "the goal pose is in an obstacle")
        dock = None
        if not fmap.free(goal.x, goal.y):
            dock = self._straight_out(goal)
            if dock is None:
                return self.fail(FailureReason.NO_PATH, "the goal cannot be reached straight in")
        main_goal = dock or goal
        here = start
        while True:
            plan = self.planner.plan(here, main_goal, r.obstacles(), seed + self.replans, r.bounds)
            self.planning_wall_s += plan.planning_wall_s
            if not plan.ok:
                assert plan.failure is not None
                return self.fail(plan.failure, plan.detail)
            self.paths.append(plan.waypoints)
            if block and self.injected is None:
                self._inject_block(plan.waypoints, block_at)
            res = yield from self._drive(BaseTrajectory(plan.waypoints, limits), watch=True)
            if res == _BLOCKED:
                self.replans += 1
                if self.replans > MAX_REPLANS:
                    return self.fail(FailureReason.NO_PATH, "blocked again and again")
                here = r.model.base_pose()
                continue
            if res is not None:
                assert isinstance(res, FailureReason)
                return res
            break
        if dock is not None:
            res = yield from self._drive(BaseTrajectory([dock, goal], limits), watch=False)
            if res is not None:
                assert isinstance(res, FailureReason)
                return res
        if self.replans:
            self.detail = f"re-planned {self.replans} time(s) around a blocked path"
        return None

    def _straight_out(self, pose: Pose2D, directions: tuple[float, ...] = (-1.0,)) -> Pose2D | None:
        """The nearest disc-free pose straight behind (-1) or ahead (+1) of ``pose``.

        The heading stays, and every pose on the way keeps the base rectangle free.
        """
        r = self.robot
        free = r.footprint_map().free
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        for sign in directions:
            for k in range(1, 41):
                d = 0.025 * k * sign
                out = Pose2D(pose.x + c * d, pose.y + s * d, pose.yaw)
                if not r.rect_free(out):
                    break
                if free(out.x, out.y):
                    return out
        return None

    def _inject_block(self, path: tuple[Pose2D, ...], fraction: float) -> None:
        """Fault: put a block across the path ahead, once the robot has set off."""
        lengths = [a.distance_to(b) for a, b in itertools.pairwise(path)]
        total = sum(lengths)
        if total < 2.0:
            return
        at = min(max(fraction * total, 1.2), total - 0.9)
        for a, b, d in zip(path, path[1:], lengths, strict=False):
            if at <= d:
                x = a.x + (b.x - a.x) * at / d
                y = a.y + (b.y - a.y) * at / d
                yaw = math.atan2(b.y - a.y, b.x - a.x)
                self.injected = Obstacle2D("injected_block", x, y, BLOCK_SIZE, BLOCK_SIZE, yaw)
                return
            at -= d

    def _drive(
        self, traj: BaseTrajectory, watch: bool
    ) -> Generator[None, float, FailureReason | str | None]:
        """Follow ``traj``; with ``watch``, stop and report when the path ahead is blocked."""
        r = self.robot
        t0 = self._now
        next_check = t0 + CHECK_PERIOD
        next_safety = t0
        appear_at = t0 + 0.5
        braking: BaseTrajectory | None = None
        brake_t0 = 0.0
        while True:
            t = self._now - t0
            current = braking or traj
            sample = current.sample(t if braking is None else t - brake_t0)
            r.move_base(sample.pose)
            self.trace.append((self._now, sample.pose))
            if (
                self.injected is not None
                and self._now >= appear_at
                and self.injected.name not in {o.name for o in r.obstacles()}
            ):
                r.add_temporary_obstacle(self.injected)
            if self._holding:
                r.gripper.step(self._now)
                if r.gripper.slipped:
                    return self.fail(FailureReason.GRASP_SLIPPED, "the box slipped while driving")
            if self._now >= next_safety:
                next_safety += SAFETY_PERIOD
                if not r.rect_free(sample.pose, _touching(r.obstacles())):
                    return self.fail(FailureReason.COLLISION, "the base touched an obstacle")
                if self._holding and not r.gripper.holding():
                    return self.fail(FailureReason.GRASP_SLIPPED, "the box is not in the hand")
            if braking is not None:
                if t - brake_t0 >= braking.duration:
                    return _BLOCKED
            elif t >= traj.duration:
                return None
            elif watch and self._now >= next_check:
                next_check += CHECK_PERIOD
                if self._blocked_ahead(traj, t):
                    braking = traj.braking(t)
                    brake_t0 = t
            yield

    def _blocked_ahead(self, traj: BaseTrajectory, t: float) -> bool:
        """Whether the path within sensing range ahead runs into an obstacle now."""
        fmap = self.robot.footprint_map()
        here = traj.sample(t).pose
        points = [here, *traj.waypoints[traj.segment_end(t) :]]
        left = SENSING_RANGE
        for a, b in itertools.pairwise(points):
            d = a.distance_to(b)
            if d > left:
                f = left / d
                b = Pose2D(a.x + (b.x - a.x) * f, a.y + (b.y - a.y) * f, b.yaw)
            if not fmap.segment_free(a, b, step=0.05):
                return True
            left -= d
            if left <= 0:
                break
        return False


def _touching(obstacles: list[Obstacle2D]) -> list[Obstacle2D]:
    """Obstacles shrunk by the rectangle margin: a strict touch test for the base."""
    return [
        Obstacle2D(
            o.name,
            o.cx,
            o.cy,
            max(o.size_x - 2 * RECT_MARGIN, 0.0),
            max(o.size_y - 2 * RECT_MARGIN, 0.0),
            o.yaw,
        )
        for o in obstacles
    ]
