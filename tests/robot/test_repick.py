"""Picking a box up again where it lies (the floor, the deck), and the carrying pose."""

from __future__ import annotations

import math

import pybullet as p
from robot_helpers import World

from agr.robot.faults import FaultInjector, SkillFaults
from agr.robot.grasp import box_up
from agr.robot.model import DECK_TOP
from agr.robot.outcome import FailureReason
from agr.robot.skills import run_skill
from agr.worlds.geometry import Pose2D


def _move_box_with_its_parts(world: World, part: str, x: float, y: float, yaw: float) -> None:
    """Put the box of ``part`` (and what lies in it) upright on the floor at (x, y)."""
    c = world.scene.client
    box = world.scene.box_body(part)
    old = p.getBasePositionAndOrientation(box, physicsClientId=c)
    new = ((x, y, 0.001), p.getQuaternionFromEuler((0.0, 0.0, yaw)))
    inv = p.invertTransform(*old)
    for body in (box, *world.scene.part_bodies(part)):
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
        local = p.multiplyTransforms(*inv, pos, orn)
        moved = p.multiplyTransforms(*new, *local)
        p.resetBasePositionAndOrientation(body, *moved, physicsClientId=c)
        p.resetBaseVelocity(body, (0, 0, 0), (0, 0, 0), physicsClientId=c)
    world.clock.run_for(1.0)


def test_a_box_upright_on_the_floor_is_picked_up_and_carried_low_over_the_deck(
    world: World,
) -> None:
    robot = world.robot(start=Pose2D(0.0, 0.0, 0.0))
    part = "yellow"
    _move_box_with_its_parts(world, part, 1.1, 0.2, 0.4)
    c = world.scene.client
    box = world.scene.box_body(part)
    goal = robot.approach_pose((1.1, 0.2), robot.floor_reach)
    assert goal is not None
    assert run_skill(robot.navigate_to(goal), world.clock).succeeded
    before, _ = p.getBasePositionAndOrientation(box, physicsClientId=c)
    pick = robot.pick_box(part)
    outcome = run_skill(pick, world.clock)
    assert outcome.succeeded, outcome.detail
    assert pick.box_lift > 0.05
    assert robot.gripper.held is not None and robot.gripper.holding()
    # carried level, just above the deck, within the base's outline
    world.clock.run_for(0.5)
    pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=c)
    lo, _ = p.getAABB(box, physicsClientId=c)
    assert 0.005 < lo[2] - DECK_TOP < 0.04
    assert box_up(c, box)[2] > math.cos(math.radians(2))
    base = robot.model.base_pose()
    assert math.hypot(pos[0] - base.x, pos[1] - base.y) < 0.32
    assert math.hypot(before[0] - 1.1, before[1] - 0.2) < 0.01  # it had not been pushed


def test_a_box_that_slipped_onto_the_deck_is_picked_up_again_and_delivered_with_its_part(
    world: World,
) -> None:
    scene = world.scene
    faults = FaultInjector(0, {"pick": SkillFaults(grasp_slip=1.0)})
    robot = world.robot(faults=faults)
    part = "yellow"
    outcome = run_skill(robot.bring(part), world.clock)
    assert outcome.reason is FailureReason.GRASP_SLIPPED, outcome.detail
    world.clock.run_for(2.0)
    faults.faults = {}
    # picked up where it lies on the deck (the way into the carrying pose the first
    # pick planned is re-checked and reused), then delivered
    assert run_skill(robot.pick_box(part), world.clock).succeeded
    drop = scene.inventory_drop_pose(part)
    goal = robot.approach_pose((drop.x, drop.y))
    assert goal is not None
    assert run_skill(robot.navigate_to(goal), world.clock).succeeded
    assert run_skill(robot.place_box(part), world.clock).succeeded
    world.clock.run_for(1.0)
    assert part in scene.available_parts()  # its part came along, in the box
