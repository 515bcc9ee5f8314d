"""Arm paths: OMPL around an obstacle, every edge collision-free, the world left untouched."""

from __future__ import annotations

import itertools
import math

import pybullet as p
from robot_helpers import World

from agr.robot.arm_planner import ESCAPE
from agr.robot.collision import HeldObject, saved_state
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


HELD_HALF = (0.05, 0.05, 0.05)


def _held_box(robot: Robot, q: Config) -> HeldObject:
    """A box held at the grasp point (only the arm and a held box count as collisions:
    the fingers touch what they pick)."""
    m = robot.model
    with saved_state(m.client):
        m.reset_arm(q)
        hand = m.link_pose(m.hand_link)
        grasp = m.link_pose(m.grasp_link)
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=HELD_HALF, physicsClientId=m.client)
    body = int(p.createMultiBody(0.2, col, basePosition=grasp[0], physicsClientId=m.client))
    inverse = p.invertTransform(*hand)
    position, orientation = p.multiplyTransforms(*inverse, grasp[0], (0.0, 0.0, 0.0, 1.0))
    return HeldObject(body, tuple(position), tuple(orientation))  # type: ignore[arg-type]


def _block_under(robot: Robot, q: Config, sink: float, half: float) -> int:
    """A static block under the held box at ``q``, its top ``sink`` metres above the
    box's bottom (``sink`` > 0: the box is that far into it)."""
    m = robot.model
    with saved_state(m.client):
        m.reset_arm(q)
        (x, y, z), _ = m.link_pose(m.grasp_link)
    col = p.createCollisionShape(
        p.GEOM_BOX, halfExtents=(half, half, half), physicsClientId=m.client
    )
    centre = (x, y, z - HELD_HALF[2] + sink - half)
    return int(p.createMultiBody(0, col, basePosition=centre, physicsClientId=m.client))


def test_a_start_just_in_collision_is_left_first(world: World) -> None:
    """A held box 3 mm into a block (a placing that came to rest against a neighbour):
    the plan begins at the stuck start, moves a short way out, and every later edge is
    free."""
    robot = world.robot()
    a = _hand_down(robot, 0.5, 0.3, 0.95)
    b = _hand_down(robot, 0.5, -0.3, 0.95)
    planner = robot.arm_planner
    held = _held_box(robot, a)
    _block_under(robot, a, sink=0.003, half=0.03)
    with saved_state(robot.client):
        assert not planner.checker.valid(a, frozenset(), held)
    plan = planner.plan(a, b, seed=1, held=held)
    assert plan.ok, plan.detail
    assert plan.detail.endswith("after leaving a start in collision")
    pts = plan.waypoints
    assert pts[0] == a and pts[-1] == b
    out = pts[1]
    assert max(abs(x - y) for x, y in zip(a, out, strict=True)) <= ESCAPE + 1e-9
    with saved_state(robot.client):
        assert planner.checker.valid(out, frozenset(), held)
        assert all(
            planner.motion_valid(u, v, frozenset(), held) for u, v in itertools.pairwise(pts[1:])
        )
    assert planner.plan(a, b, seed=1, held=held).waypoints == pts  # seeded: the same escape


def test_a_start_deep_in_collision_is_still_refused(world: World) -> None:
    """Nothing near the start is free (the held box deep in a large block): a collision."""
    robot = world.robot()
    a = _hand_down(robot, 0.5, 0.3, 0.95)
    b = _hand_down(robot, 0.5, -0.3, 0.95)
    held = _held_box(robot, a)
    _block_under(robot, a, sink=0.2, half=0.4)
    plan = robot.arm_planner.plan(a, b, seed=1, held=held)
    assert plan.failure is FailureReason.COLLISION
    assert "start is in collision" in plan.detail
