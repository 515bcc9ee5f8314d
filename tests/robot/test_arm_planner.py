"""Arm paths: OMPL around an obstacle, every edge collision-free, the world left untouched."""

from __future__ import annotations

import itertools
import math

import pybullet as p
from robot_helpers import World

from agr.robot.collision import saved_state
from agr.robot.outcome import FailureReason
from agr.robot.robot import Robot

Config = tuple[float, ...]


def _hand_down(robot: Robot, x: float, y: float, z: float) -> Config:
    m = robot.model
    base = m.base_pose()
    c, s = math.cos(base.yaw), math.sin(base.yaw)
    target = (base.x + c * x - s * y, base.y + s * x + c * y, z)
    down = p.getQuaternionFromEuler((math.pi, 0.0, base.yaw + math.pi))
    with saved_state(m.client):
        q = m.inverse_kinematics(target, tuple(down), m.arm_positions())
    assert q is not None
    return q


def _pole_between(robot: Robot, a: Config, b: Config) -> int:
    """A pole standing where the hand passes half-way along the straight joint line."""
    m = robot.model
    mid = tuple((x + y) / 2 for x, y in zip(a, b, strict=True))
    with saved_state(m.client):
        m.reset_arm(mid)
        (x, y, _), _ = m.link_pose(m.hand_link)
    col = p.createCollisionShape(
        p.GEOM_BOX, halfExtents=(0.03, 0.03, 0.8), physicsClientId=m.client
    )
    return int(p.createMultiBody(0, col, basePosition=(x, y, 0.8), physicsClientId=m.client))


def test_plan_goes_around_a_pole_with_every_edge_free(world: World) -> None:
    robot = world.robot()
    a = _hand_down(robot, 0.5, 0.3, 0.95)
    b = _hand_down(robot, 0.5, -0.3, 0.95)
    planner = robot.arm_planner
    assert planner.plan(a, b, seed=1).detail == "straight line"
    _pole_between(robot, a, b)
    before = robot.model.arm_positions()
    plan = planner.plan(a, b, seed=1)
    assert plan.ok, plan.detail
    assert plan.detail == "OMPL RRT-Connect" and len(plan.waypoints) >= 3
    pts = plan.waypoints
    with saved_state(robot.client):
        assert all(
            planner.motion_valid(u, v, frozenset(), None) for u, v in itertools.pairwise(pts)
        )
    assert robot.model.arm_positions() == before  # planning moved nothing for real
    again = planner.plan(a, b, seed=1)
    assert again.waypoints == plan.waypoints  # seeded: the same path


def test_goal_in_collision_is_no_path(world: World) -> None:
    robot = world.robot()
    a = _hand_down(robot, 0.5, 0.3, 0.95)
    goal = _hand_down(robot, 0.5, -0.3, 0.95)
    m = robot.model
    with saved_state(m.client):
        m.reset_arm(goal)
        hand, _ = m.link_pose(m.hand_link)
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=(0.1, 0.1, 0.1), physicsClientId=m.client)
    p.createMultiBody(0, col, basePosition=hand, physicsClientId=m.client)
    assert robot.arm_planner.plan(a, goal, seed=1).failure is FailureReason.NO_PATH
