"""pick_box / place_box / bring: the box really travels from the rack to its table spot."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest
from robot_helpers import START_POSES, World

from agr.robot.outcome import FailureReason
from agr.robot.skills import run_skill
from agr.robot.skills.pick import PickBox
from agr.robot.skills.place import PlaceBox
from agr.worlds.geometry import Pose2D


def _box_pose(world: World, part: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    return p.getBasePositionAndOrientation(
        world.scene.box_body(part), physicsClientId=world.scene.client
    )


def _within_joint_limits(
    robot_skills: list[PickBox | PlaceBox], limits: tuple[float, ...]
) -> float:
    """The largest executed joint speed as a fraction of its limit."""
    worst = 0.0
    for skill in robot_skills:
        qd = np.array([v for _, v in skill.arm_trace])
        worst = max(worst, float(np.max(np.abs(qd) / np.array(limits))))
    return worst


@pytest.mark.parametrize(
    ("start", "part"),
    [(START_POSES[0], "yellow"), (START_POSES[1], "bright_green"), (START_POSES[2], "orange")],
)
def test_bring_puts_the_box_on_its_spot_from_several_starts(
    world: World, start: Pose2D, part: str
) -> None:
    robot = world.robot(start=start)
    scene = world.scene
    assert not scene.on_table(scene.box_body(part), "inventory")
    rack_pos, _ = _box_pose(world, part)
    bring = robot.bring(part)
    outcome = run_skill(bring, world.clock)
    assert outcome.succeeded, outcome.detail
    assert [c.skill for c in outcome.children] == ["navigate", "pick", "navigate", "place"]
    assert all(c.succeeded and c.duration_s > 0 for c in outcome.children)
    assert math.isclose(
        outcome.duration_s, sum(c.duration_s for c in outcome.children), abs_tol=0.1
    )
    world.clock.run_for(1.0)  # nothing moves any more once the box is down
    pos, orn = _box_pose(world, part)
    drop = scene.inventory_drop_pose(part)
    assert math.hypot(pos[0] - drop.x, pos[1] - drop.y) < 0.02
    assert abs(pos[2] - rack_pos[2] - (drop.z - scene.world.storage.height)) < 0.01
    yaw = p.getEulerFromQuaternion(orn)[2]
    assert abs(math.remainder(yaw - drop.yaw, math.pi)) < 0.05  # either way round
    lin, _ = p.getBaseVelocity(scene.box_body(part), physicsClientId=scene.client)
    assert max(abs(v) for v in lin) < 1e-3
    assert scene.on_table(scene.box_body(part), "inventory")  # as the world sees it
    assert part in scene.available_parts()
    assert p.getNumConstraints(physicsClientId=scene.client) == 0
    assert robot.gripper.held is None


def test_pick_and_place_keep_joint_speeds_within_limits(world: World) -> None:
    robot = world.robot()
    part = "black"
    pos, _ = _box_pose(world, part)
    approach = robot.approach_pose((pos[0], pos[1]))
    assert approach is not None
    assert run_skill(robot.navigate_to(approach), world.clock).succeeded
    pick = robot.pick_box(part)
    outcome = run_skill(pick, world.clock)
    assert outcome.succeeded, outcome.detail
    assert pick.box_lift > 0.1  # it came up off the rack with the hand
    assert robot.gripper.held is not None and robot.gripper.holding()
    assert p.getNumConstraints(physicsClientId=world.scene.client) == 1
    drop = world.scene.inventory_drop_pose(part)
    approach = robot.approach_pose((drop.x, drop.y))
    assert approach is not None
    assert run_skill(robot.navigate_to(approach), world.clock).succeeded
    place = robot.place_box(part)
    outcome = run_skill(place, world.clock)
    assert outcome.succeeded, outcome.detail
    assert place.error_m < 0.02
    worst = _within_joint_limits([pick, place], robot.model.arm_limits.velocity)
    assert 0.2 < worst <= 1.05  # it moves briskly, and never beyond the limits


def test_unknown_part_and_empty_hand_are_target_missing(world: World) -> None:
    robot = world.robot()
    outcome = run_skill(robot.pick_box("no_such_part"), world.clock)
    assert outcome.reason is FailureReason.TARGET_MISSING
    outcome = run_skill(robot.place_box("yellow"), world.clock)
    assert outcome.reason is FailureReason.TARGET_MISSING


def test_box_out_of_reach_is_no_path(world: World) -> None:
    robot = world.robot()  # at the room centre, 2.5 m from the rack
    outcome = run_skill(robot.pick_box("yellow"), world.clock)
    assert outcome.reason is FailureReason.NO_PATH
    assert robot.gripper.held is None
