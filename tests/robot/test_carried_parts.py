"""The part in a carried box stays in it: real deliveries, and the queries that once threw it.

A run on the suite scenario ``b-specific-only`` lost the orange part 50 m below the
floor: a collision check of the way into the carrying pose teleported the held box
40 cm down (without the part lying in it) and left it there; the grasp constraint
pulled the box back up under the part, which flew over the wall. These tests drive
the real skills at the robot's real speeds and watch every physics step.
"""

from __future__ import annotations

import pybullet as p
from robot_helpers import World

from agr.robot.model import TUCKED
from agr.robot.outcome import SkillStatus
from agr.robot.robot import Robot
from agr.robot.skills import run_skill
from agr.robot.skills.base import Skill
from agr.robot.world_state import inside_saved_state, saved_state
from agr.worlds.geometry import Pose2D, Pose3D

Vec3 = tuple[float, float, float]


def _in_box(world: World, part_body: int, box: int) -> Vec3 | None:
    """The part's centre in the box frame, or None when it lies inside the box's walls."""
    c = world.scene.client
    shape = world.scene.world.storage.box
    box_pos, box_orn = p.getBasePositionAndOrientation(box, physicsClientId=c)
    pos, _ = p.getBasePositionAndOrientation(part_body, physicsClientId=c)
    inv = p.invertTransform(box_pos, box_orn)
    local, _ = p.multiplyTransforms(*inv, pos, (0.0, 0.0, 0.0, 1.0))
    half_x, half_y = shape.size[0] / 2 - shape.wall, shape.size[1] / 2 - shape.wall
    inside = abs(local[0]) < half_x and abs(local[1]) < half_y and 0.0 < local[2] < shape.size[2]
    return None if inside else (local[0], local[1], local[2])


def _run_watching(world: World, skill: Skill, part: str) -> list[str]:
    """Run ``skill`` to its end; every physics step, where the part left its box or the
    room (below the floor)."""
    scene = world.scene
    box = scene.box_body(part)
    (body,) = scene.part_bodies(part)  # a part that is not on the table: one body, boxed
    problems: list[str] = []
    skill.start()
    skill.step(world.clock.now)
    while skill.step(world.clock.step()) is SkillStatus.RUNNING:
        if len(problems) >= 3:
            continue
        outside = _in_box(world, body, box)
        if outside is not None:
            problems.append(
                f"t={world.clock.now:.3f} s: {part} at {tuple(round(v, 3) for v in outside)} "
                "in its box's frame"
            )
        for other in scene.world.hotel.part_names:
            for b in scene.part_bodies(other):
                z = p.getBasePositionAndOrientation(b, physicsClientId=scene.client)[0][2]
                if z < -0.01:
                    problems.append(f"t={world.clock.now:.3f} s: {other} below the floor")
    return problems


def test_the_parts_stay_in_their_boxes_over_three_deliveries(world: World) -> None:
    """The second and third picks re-check the known way into the carrying pose, where
    the box had been left teleported."""
    robot = world.robot()
    world.clock.run_for(1.0)
    for part in ("dark_green", "yellow", "black"):
        bring = robot.bring(part)
        problems = _run_watching(world, bring, part)
        assert bring.outcome is not None and bring.outcome.succeeded, bring.outcome
        assert not problems, f"bring {part}: " + "; ".join(problems)


def _holding(world: World, part: str) -> Robot:
    """A robot that has picked up the box of ``part`` and holds it in the carrying pose."""
    robot = world.robot()
    world.clock.run_for(1.0)
    box = world.scene.box_body(part)
    pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=world.scene.client)
    goal = robot.approach_pose((pos[0], pos[1]))
    assert goal is not None
    for skill in (robot.navigate_to(goal), robot.pick_box(part)):
        assert not _run_watching(world, skill, part)
        assert skill.outcome is not None and skill.outcome.succeeded, skill.outcome
    return robot


def test_a_collision_check_outside_a_saved_state_leaves_the_held_box_in_the_hand(
    world: World,
) -> None:
    part = "yellow"
    robot = _holding(world, part)
    held = robot.gripper.held
    assert held is not None
    c = world.scene.client
    assert not inside_saved_state(c)
    before = p.getBasePositionAndOrientation(held.body, physicsClientId=c)[0]
    # the stowed pose: the box 60 cm higher there than in the carrying pose
    robot.arm_planner.checker.valid(robot.stow, held=held)
    after = p.getBasePositionAndOrientation(held.body, physicsClientId=c)[0]
    assert max(abs(a - b) for a, b in zip(before, after, strict=True)) < 1e-6
    robot.hold_still()
    world.clock.run_for(1.0)
    assert robot.gripper.holding()
    (body,) = world.scene.part_bodies(part)
    assert _in_box(world, body, held.body) is None


def test_inverse_kinematics_outside_a_saved_state_moves_neither_joints_nor_motors(
    world: World,
) -> None:
    robot = world.robot()
    m = robot.model
    world.clock.run_for(0.5)
    before = m.arm_positions()
    pos, orn = m.link_pose(m.grasp_link)
    target = (pos[0] + 0.15, pos[1], pos[2] - 0.2)
    assert m.inverse_kinematics(target, orn, TUCKED) is not None
    assert max(abs(a - b) for a, b in zip(before, m.arm_positions(), strict=True)) < 1e-9
    world.clock.run_for(1.0)  # the motors still hold the stowed pose
    assert max(abs(a - b) for a, b in zip(before, m.arm_positions(), strict=True)) < 0.01


def test_saved_state_blocks_nest_and_close() -> None:
    client = p.connect(p.DIRECT)
    try:
        assert not inside_saved_state(client)
        with saved_state(client):
            with saved_state(client):
                assert inside_saved_state(client)
            assert inside_saved_state(client)
        assert not inside_saved_state(client)
    finally:
        p.disconnect(client)


def test_a_part_that_left_the_carried_box_stays_where_it_fell_while_the_robot_drives(
    world: World,
) -> None:
    """Carried kinematically with the base, a thrown-out part had circled 50 m below
    the floor under the robot; one lying on the floor must stay there."""
    part = "yellow"
    robot = _holding(world, part)
    c = world.scene.client
    (body,) = world.scene.part_bodies(part)
    base = robot.model.base_pose()
    on_floor = (base.x, base.y - 0.8, 0.011)  # beside the robot, on the floor
    world.scene.set_body_pose(body, Pose3D(on_floor))
    world.clock.run_for(0.5)
    rest = p.getBasePositionAndOrientation(body, physicsClientId=c)[0]
    drive = robot.navigate_to(Pose2D(base.x - 1.5, base.y - 0.3, base.yaw))
    outcome = run_skill(drive, world.clock)
    assert outcome.succeeded, outcome.detail
    assert robot.gripper.holding()
    now = p.getBasePositionAndOrientation(body, physicsClientId=c)[0]
    assert max(abs(a - b) for a, b in zip(rest, now, strict=True)) < 0.01
    held = robot.gripper.held
    assert held is not None and body not in held.riders
