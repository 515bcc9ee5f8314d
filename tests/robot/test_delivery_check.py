"""A delivered box must bring its part: an empty box on the table is no delivery.

``bring`` (and ``place_box`` in it) once succeeded as soon as the box rested on its
spot, even when its part had fallen out on the way; the planner then took the part as
at hand while the worker could never get it. These tests run a real ``bring`` in the
workshop and, once the box is in the hand, knock its part out onto the floor.
"""

from __future__ import annotations

import pybullet as p
import pytest
from robot_helpers import World

from agr.robot.outcome import FailureReason, Outcome, SkillStatus
from agr.robot.skills.bring import Bring
from agr.robot.skills.place import brought_part
from agr.worlds.geometry import Pose3D

PART = "yellow"
FLOOR_SPOT = (4.6, -2.6)  # a free corner of the workshop, away from every way the robot drives


def _bring(world: World, knock_out: bool) -> Outcome:
    """A real bring of ``PART``; with ``knock_out`` its part is put on the floor once picked."""
    scene = world.scene
    robot = world.robot()
    (body,) = scene.part_bodies(PART)  # not on the table at the start: one body, boxed
    skill = Bring(robot, PART)
    skill.start()
    skill.step(world.clock.now)
    knocked = False
    while skill.step(world.clock.step()) is SkillStatus.RUNNING:
        if knock_out and not knocked and robot.gripper.held is not None:
            knocked = True
            z = scene.body_pose(body).position[2]
            scene.set_body_pose(body, Pose3D((*FLOOR_SPOT, 0.05)))
            assert z > 0.1  # it was in the box, up in the rack
    assert knocked == knock_out
    assert skill.outcome is not None
    world.clock.run_for(1.0)
    return skill.outcome


@pytest.mark.parametrize("knock_out", [False, True])
def test_a_box_without_its_part_is_not_delivered(world: World, knock_out: bool) -> None:
    outcome = _bring(world, knock_out)
    scene = world.scene
    assert scene.on_table(scene.box_body(PART), "inventory")  # the box arrives either way
    if not knock_out:
        assert outcome.succeeded, outcome.detail
        assert PART in scene.available_parts()
        return
    assert not outcome.succeeded
    assert outcome.reason is FailureReason.PART_MISSING
    assert "no yellow part came with it" in outcome.detail
    place = outcome.children[-1]
    assert place.skill == "place" and place.reason is FailureReason.PART_MISSING
    assert PART not in scene.available_parts()
    (body,) = scene.part_bodies(PART)
    pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=scene.client)
    assert pos[2] < 0.1  # it stayed on the floor, not dragged along with the box


def test_a_part_the_worker_took_from_the_box_counts_as_brought(world: World) -> None:
    scene = world.scene
    (body,) = scene.part_bodies(PART)
    assert not brought_part(scene, PART, frozenset())  # in its box in the rack
    scene.hold(body)  # the worker took it out while the box was being put down
    assert brought_part(scene, PART, frozenset())
    scene.release(body)
    spot = scene.inventory_spot(PART)
    scene.set_body_pose(body, Pose3D((spot.x, spot.y, spot.z + 0.02)))
    assert brought_part(scene, PART, frozenset())  # loose on the table top
    assert not brought_part(scene, PART, frozenset({body}))  # it was there before
