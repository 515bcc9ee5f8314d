"""Base paths: collision-free over the inflated footprint map, repeatable, honest failures."""

from __future__ import annotations

import itertools

from agr.robot.base_planner import BasePlanner, Bounds2D, FootprintMap
from agr.robot.outcome import FailureReason
from agr.worlds.geometry import Obstacle2D, Pose2D

ROOM = Bounds2D(-5.0, 5.0, -3.0, 3.0)
# a wall across the room with a 1.4 m gap at its north end
WALL = [Obstacle2D("wall", 0.0, -0.7, 0.2, 4.6)]
RADIUS = 0.42


def test_path_goes_around_and_every_edge_is_free() -> None:
    planner = BasePlanner(RADIUS)
    start, goal = Pose2D(-3.0, -2.0), Pose2D(3.0, -2.0, 1.0)
    plan = planner.plan(start, goal, WALL, seed=3, bounds=ROOM)
    assert plan.ok, plan.detail
    assert plan.waypoints[0] == start and plan.waypoints[-1] == goal
    assert len(plan.waypoints) >= 3  # the straight line is blocked
    fmap = FootprintMap(WALL, RADIUS, ROOM)
    pts = plan.waypoints
    assert all(fmap.segment_free(a, b, step=0.01) for a, b in itertools.pairwise(pts))
    assert max(p.y for p in pts) > 1.6 - RADIUS  # it went through the gap


def test_same_seed_same_path_other_seed_may_differ() -> None:
    planner = BasePlanner(RADIUS)
    args = (Pose2D(-3.0, -2.0), Pose2D(3.0, -2.0), WALL)
    a = planner.plan(*args, seed=11, bounds=ROOM)
    b = planner.plan(*args, seed=11, bounds=ROOM)
    assert a.waypoints == b.waypoints


def test_goal_cut_off_is_no_path_at_once() -> None:
    closed = [Obstacle2D("wall", 0.0, 0.0, 0.2, 6.0)]
    plan = BasePlanner(RADIUS, time_budget_s=5.0).plan(
        Pose2D(-3.0, 0.0), Pose2D(3.0, 0.0), closed, seed=1, bounds=ROOM
    )
    assert plan.failure is FailureReason.NO_PATH
    assert plan.planning_wall_s < 1.0  # decided by the grid, not by waiting out OMPL


def test_goal_inside_an_obstacle_is_no_path_and_start_inside_is_collision() -> None:
    planner = BasePlanner(RADIUS)
    block = [Obstacle2D("block", 2.0, 0.0, 1.0, 1.0)]
    assert (
        planner.plan(Pose2D(-2, 0), Pose2D(2, 0), block, 1, ROOM).failure is FailureReason.NO_PATH
    )
    assert (
        planner.plan(Pose2D(2, 0), Pose2D(-2, 0), block, 1, ROOM).failure is FailureReason.COLLISION
    )
