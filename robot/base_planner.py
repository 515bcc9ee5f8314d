"""Paths for the mobile base: OMPL in SE(2) over the world's footprint map.

Obstacles are the world's floor rectangles grown by the robot's radius, so the base
is a point in the planner. Before OMPL runs, a coarse occupancy-grid flood fill
decides whether the goal is reachable at all: that is what lets navigation answer
``no_path`` at once instead of waiting out the planning budget (OMPL's sampling
planners cannot prove that no path exists).
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from agr.worlds.geometry import Obstacle2D, Pose2D

from .ompl_util import solve_seeded
from .outcome import FailureReason

GRID_CELL = 0.05  # metres, for the reachability check


@dataclass(frozen=True)
class Bounds2D:
    """The rectangle the base centre may be in (world metres)."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    @staticmethod
    def around(obstacles: Sequence[Obstacle2D], pad: float = 0.0) -> Bounds2D:
        """The box that holds every obstacle (walls included), grown by ``pad``."""
        xs: list[float] = []
        ys: list[float] = []
        for o in obstacles:
            r = math.hypot(o.size_x, o.size_y) / 2
            xs += [o.cx - r, o.cx + r]
            ys += [o.cy - r, o.cy + r]
        return Bounds2D(min(xs) - pad, max(xs) + pad, min(ys) - pad, max(ys) + pad)


@dataclass(frozen=True)
class BasePlan:
    """A collision-free planar path (simplified), or why there is none."""

    waypoints: tuple[Pose2D, ...]
    failure: FailureReason | None
    planning_wall_s: float
    detail: str = ""

    @property
    def ok(self) -> bool:
        return self.failure is None


class FootprintMap:
    """Inflated floor obstacles: point queries and an occupancy grid."""

    def __init__(self, obstacles: Sequence[Obstacle2D], radius: float, bounds: Bounds2D) -> None:
        self.obstacles = list(obstacles)
        self.radius = radius
        self.bounds = bounds
        # per obstacle: centre, rotation into its frame, inflated half sizes (the same
        # test as Obstacle2D.contains, without recomputing the rotation per query)
        self._rects = [
            (
                o.cx,
                o.cy,
                math.cos(-o.yaw),
                math.sin(-o.yaw),
                o.size_x / 2 + radius,
                o.size_y / 2 + radius,
            )
            for o in self.obstacles
        ]
        arr = np.array(self._rects, dtype=float).reshape(-1, 6)
        self._arr = arr

    def free(self, x: float, y: float) -> bool:
        b = self.bounds
        if not (b.x_min <= x <= b.x_max and b.y_min <= y <= b.y_max):
            return False
        for cx, cy, c, s, hx, hy in self._rects:
            dx, dy = x - cx, y - cy
            if abs(c * dx - s * dy) <= hx and abs(s * dx + c * dy) <= hy:
                return False
        return True

    def segment_free(self, a: Pose2D, b: Pose2D, step: float = 0.02) -> bool:
        """Whether every point of the straight segment (sampled every ``step``) is free."""
        n = max(math.ceil(a.distance_to(b) / step), 1)
        t = np.linspace(0.0, 1.0, n + 1)
        x = a.x + (b.x - a.x) * t
        y = a.y + (b.y - a.y) * t
        bd = self.bounds
        if x.min() < bd.x_min or x.max() > bd.x_max or y.min() < bd.y_min or y.max() > bd.y_max:
            return False
        r = self._arr
        dx = x[:, None] - r[None, :, 0]
        dy = y[:, None] - r[None, :, 1]
        lx = r[None, :, 2] * dx - r[None, :, 3] * dy
        ly = r[None, :, 3] * dx + r[None, :, 2] * dy
        inside = (np.abs(lx) <= r[None, :, 4]) & (np.abs(ly) <= r[None, :, 5])
        return not bool(inside.any())

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The free-cell mask and the cell centres along x and y."""
        b = self.bounds
        xs = np.arange(b.x_min + GRID_CELL / 2, b.x_max, GRID_CELL)
        ys = np.arange(b.y_min + GRID_CELL / 2, b.y_max, GRID_CELL)
        gx, gy = np.meshgrid(xs, ys, indexing="ij")
        free = np.ones(gx.shape, dtype=bool)
        for o in self.obstacles:
            c, s = math.cos(-o.yaw), math.sin(-o.yaw)
            dx, dy = gx - o.cx, gy - o.cy
            lx, ly = c * dx - s * dy, s * dx + c * dy
            free &= ~(
                (np.abs(lx) <= o.size_x / 2 + self.radius)
                & (np.abs(ly) <= o.size_y / 2 + self.radius)
            )
        return free, xs, ys

    def reachable(self, start: Pose2D, goal: Pose2D) -> bool:
        """Whether the grid connects the cells of ``start`` and ``goal`` (4-neighbours)."""
        free, xs, ys = self.grid()
        nx, ny = free.shape

        def cell(p: Pose2D) -> tuple[int, int]:
            i = int(np.clip(np.searchsorted(xs, p.x) - 0.5, 0, nx - 1))
            j = int(np.clip(np.searchsorted(ys, p.y) - 0.5, 0, ny - 1))
            return i, j

        s, g = cell(start), cell(goal)
        free[s] = free[g] = True  # the exact end points were checked already
        seen = np.zeros_like(free)
        seen[s] = True
        queue = deque([s])
        while queue:
            i, j = queue.popleft()
            if (i, j) == g:
                return True
            for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
                if 0 <= a < nx and 0 <= b < ny and free[a, b] and not seen[a, b]:
                    seen[a, b] = True
                    queue.append((a, b))
        return False


class BasePlanner:
    """Plans base paths with OMPL RRT-Connect plus shortcutting; one instance per robot."""

    def __init__(self, radius: float, time_budget_s: float = 1.0) -> None:
        self.radius = radius
        self.time_budget_s = time_budget_s

    def plan(
        self,
        start: Pose2D,
        goal: Pose2D,
        obstacles: Sequence[Obstacle2D],
        seed: int,
        bounds: Bounds2D | None = None,
    ) -> BasePlan:
        t0 = time.perf_counter()
        bounds = bounds or Bounds2D.around(obstacles)
        fmap = FootprintMap(obstacles, self.radius, bounds)

        def done(failure: FailureReason | None, pts: Sequence[Pose2D], detail: str) -> BasePlan:
            return BasePlan(tuple(pts), failure, time.perf_counter() - t0, detail)

        if not fmap.free(start.x, start.y):
            return done(FailureReason.COLLISION, (), "the base start pose is in an obstacle")
        if not fmap.free(goal.x, goal.y):
            return done(FailureReason.NO_PATH, (), "the goal is inside an obstacle")
        if fmap.segment_free(start, goal):
            return done(None, (start, goal), "straight line")
        if not fmap.reachable(start, goal):
            return done(FailureReason.NO_PATH, (), "the goal is not connected to the start")

        space = ob.SE2StateSpace()
        rb = ob.RealVectorBounds(2)
        rb.setLow(0, bounds.x_min)
        rb.setHigh(0, bounds.x_max)
        rb.setLow(1, bounds.y_min)
        rb.setHigh(1, bounds.y_max)
        space.setBounds(rb)
        setup = og.SimpleSetup(space)
        setup.setStateValidityChecker(lambda s: fmap.free(s.getX(), s.getY()))
        si = setup.getSpaceInformation()
        si.setStateValidityCheckingResolution(0.02 / si.getMaximumExtent())
        setup.setPlanner(og.RRTConnect(si))
        a, b = space.allocState(), space.allocState()
        a.setXY(start.x, start.y)
        a.setYaw(math.atan2(math.sin(start.yaw), math.cos(start.yaw)))
        b.setXY(goal.x, goal.y)
        b.setYaw(math.atan2(math.sin(goal.yaw), math.cos(goal.yaw)))
        setup.setStartAndGoalStates(a, b)
        path = solve_seeded(setup, seed, self.time_budget_s, 0.2)
        if path is None:
            return done(FailureReason.PLANNING_TIMEOUT, (), f"OMPL: {setup.getLastPlannerStatus()}")
        pts = [start]
        for i in range(1, path.getStateCount() - 1):
            s = path.getState(i)
            pts.append(Pose2D(s.getX(), s.getY(), s.getYaw()))
        pts.append(goal)
        return done(None, _shortcut(pts, fmap), "OMPL RRT-Connect")


def _shortcut(points: list[Pose2D], fmap: FootprintMap) -> list[Pose2D]:
    """Greedy shortcutting: from each kept point jump to the farthest visible one."""
    out = [points[0]]
    i = 0
    while i < len(points) - 1:
        j = len(points) - 1
        while j > i + 1 and not fmap.segment_free(points[i], points[j]):
            j -= 1
        out.append(points[j])
        i = j
    return out
