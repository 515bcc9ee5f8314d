"""The mobile manipulator model: joints, published limits, camera, stowed arm."""

from __future__ import annotations

import math

import pybullet as p
from robot_helpers import World

from agr.robot.model import (
    BASE_LENGTH,
    BASE_WIDTH,
    PANDA_MAX_ACCELERATION,
    PANDA_MAX_JERK,
    PANDA_MAX_VELOCITY,
)
from agr.worlds.geometry import Pose2D


def test_robot_loads_with_arm_fingers_head_and_limits(world: World) -> None:
    robot = world.robot()
    m = robot.model
    assert len(m.arm_joints) == 7 and len(m.finger_joints) == 2 and len(m.head_joints) == 2
    start = world.scene.world.robot.start
    assert m.base_pose().x == start.x and m.base_pose().y == start.y
    # the URDF carries Franka's published velocity limits; timing uses fractions of them
    for j, vmax in zip(m.arm_joints, PANDA_MAX_VELOCITY, strict=True):
        assert p.getJointInfo(m.body, j, physicsClientId=m.client)[11] == vmax
    for lim, hw in (
        (m.arm_limits.velocity, PANDA_MAX_VELOCITY),
        (m.arm_limits.acceleration, PANDA_MAX_ACCELERATION),
        (m.arm_limits.jerk, PANDA_MAX_JERK),
    ):
        assert all(0 < a <= b for a, b in zip(lim, hw, strict=True))
    spec = world.scene.world.robot.base
    assert m.base_limits.linear_velocity == spec.max_speed <= 0.5
    assert m.base_limits.linear_acceleration == spec.max_accel


def test_stowed_hand_is_over_the_deck_and_camera_on_the_mast(world: World) -> None:
    robot = world.robot()
    m = robot.model
    base = m.base_pose()
    (x, y, z), _ = m.link_pose(m.grasp_link)
    c, s = math.cos(-base.yaw), math.sin(-base.yaw)
    lx, ly = c * (x - base.x) - s * (y - base.y), s * (x - base.x) + c * (y - base.y)
    assert abs(lx) < BASE_LENGTH / 2 and abs(ly) < BASE_WIDTH / 2 and z > 0.9
    (cx, cy, cz), _ = m.camera_pose()
    assert cz > 1.4 and math.hypot(cx - base.x, cy - base.y) < m.radius
    assert len(m.camera_view_matrix()) == 16


def test_moving_the_base_keeps_the_robot_on_the_floor(world: World) -> None:
    robot = world.robot()
    m = robot.model
    (_, _, cam_z), _ = m.camera_pose()
    (_, _, hand_z), _ = m.link_pose(m.grasp_link)
    robot.move_base(Pose2D(1.0, -0.5, 2.0))
    pos, _ = p.getBasePositionAndOrientation(m.body, physicsClientId=m.client)
    assert pos == (1.0, -0.5, 0.0)
    assert abs(m.camera_pose()[0][2] - cam_z) < 1e-9
    assert abs(m.link_pose(m.grasp_link)[0][2] - hand_z) < 1e-9
