"""Injected faults: a slipping grasp, extra delays, and seeded runs that repeat exactly."""

from __future__ import annotations

import math
from collections.abc import Callable

import pybullet as p
import pytest
from robot_helpers import World

from agr.robot.faults import FaultInjector, SkillFaults
from agr.robot.grasp import box_up
from agr.robot.model import DECK_TOP
from agr.robot.outcome import FailureReason
from agr.robot.skills import run_skill


def test_slipping_grasp_fails_the_transport_and_leaves_the_world_consistent(
    world: World,
) -> None:
    scene, c = world.scene, world.scene.client
    robot = world.robot(faults=FaultInjector(2, {"pick": SkillFaults(grasp_slip=1.0)}))
    outcome = run_skill(robot.bring("yellow"), world.clock)
    assert outcome.reason is FailureReason.GRASP_SLIPPED, outcome.detail
    skills = [(k.skill, k.succeeded) for k in outcome.children]
    assert skills == [("navigate", True), ("pick", True), ("navigate", False)]
    assert outcome.children[-1].reason is FailureReason.GRASP_SLIPPED
    # nothing holds the box any more; it falls and comes to rest
    assert robot.gripper.held is None and p.getNumConstraints(physicsClientId=c) == 0
    stopped = robot.model.base_pose()
    world.clock.run_for(3.0)
    assert min(robot.model.finger_openings()) > 0.03  # the hand opened
    box = scene.box_body("yellow")
    (_x, _y, z), _ = p.getBasePositionAndOrientation(box, physicsClientId=c)
    lin, ang = p.getBaseVelocity(box, physicsClientId=c)
    assert max(map(abs, lin)) < 0.01 and max(map(abs, ang)) < 0.05
    # carried low over the deck, it dropped a centimetre or two and stands upright there
    on_deck = any(
        q[2] == robot.model.body for q in p.getContactPoints(bodyA=box, physicsClientId=c)
    )
    assert on_deck and box_up(c, box)[2] > math.cos(math.radians(2))
    assert DECK_TOP - 0.01 < z < DECK_TOP + 0.02  # the box frame is at its bottom
    assert robot.model.base_pose() == stopped  # the base stopped where it lost the box
    assert "yellow" not in scene.available_parts()
    # the box lies where it fell, not inside the robot
    deep = [
        q for q in p.getClosestPoints(box, robot.model.body, 0.0, physicsClientId=c) if q[8] < -0.01
    ]
    assert not deep


def test_no_slip_without_the_fault(world: World) -> None:
    robot = world.robot(faults=FaultInjector(2, {"pick": SkillFaults(grasp_slip=0.0)}))
    assert run_skill(robot.bring("yellow"), world.clock).succeeded


def test_faults_come_from_the_world_file(world: World) -> None:
    robot = world.robot()
    spec = world.scene.world.faults
    assert robot.faults.seed == world.scene.world.simulation.seed
    for skill, fault in spec.skills().items():
        assert robot.faults.for_skill(skill) == SkillFaults.of(fault)


def test_extra_delay_lengthens_the_skill_by_exactly_that(make_world: Callable[[], World]) -> None:
    durations = []
    for delay in (0.0, 2.0):
        world = make_world()
        robot = world.robot(faults=FaultInjector(1, {"pick": SkillFaults(extra_delay=delay)}))
        durations.append(run_skill(robot.pick_box("no_such_part"), world.clock).duration_s)
    assert abs(durations[1] - durations[0] - 2.0) < 0.01


@pytest.mark.parametrize("seed", [4, 7])
def test_seeded_bring_with_faults_repeats_exactly(
    make_world: Callable[[], World], seed: int
) -> None:
    results = []
    for _ in range(2):
        world = make_world()
        faults = FaultInjector(
            seed, {"pick": SkillFaults(grasp_slip=0.5), "navigate": SkillFaults(path_blocked=0.5)}
        )
        robot = world.robot(faults=faults)
        outcome = run_skill(robot.bring("black"), world.clock)
        box = p.getBasePositionAndOrientation(
            world.scene.box_body("black"), physicsClientId=world.scene.client
        )
        results.append((outcome.reason, [(k.duration_s, k.detail) for k in outcome.children], box))
    assert results[0] == results[1]
    reason, children, _ = results[0]
    if seed == 4:  # this seed's grasp slips ...
        assert reason is FailureReason.GRASP_SLIPPED
    else:  # ... and this one's first path is blocked
        assert reason is None and "re-planned" in children[0][1]
