"""look_at: the mast camera ends up pointing at the target."""

from __future__ import annotations

import math

import pybullet as p
import pytest
from robot_helpers import START_POSES, World

from agr.robot.outcome import FailureReason
from agr.robot.skills import run_skill
from agr.worlds.geometry import Pose2D


@pytest.mark.parametrize("start", [START_POSES[0], START_POSES[2]])
def test_camera_points_at_boxes_and_tables(world: World, start: Pose2D) -> None:
    robot = world.robot(start=start)
    box = world.scene.box_body("yellow")
    pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=world.scene.client)
    drop = world.scene.inventory_drop_pose("yellow")
    for target in (tuple(pos), (drop.x, drop.y, drop.z), (1.0, -0.5, 0.0)):
        look = robot.look_at(target)  # type: ignore[arg-type]
        outcome = run_skill(look, world.clock)
        assert outcome.succeeded, outcome.detail
        assert look.camera_error() < math.radians(1.0)
        assert outcome.duration_s > 0


def test_target_above_the_head_is_out_of_range(world: World) -> None:
    robot = world.robot()
    (x, y, z), _ = robot.model.camera_pose()
    outcome = run_skill(robot.look_at((x + 0.1, y, z + 3.0)), world.clock)
    assert outcome.reason is FailureReason.NO_PATH
