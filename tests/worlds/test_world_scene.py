"""The pybullet scene matches its world file, and its ground truth follows the bodies."""

from __future__ import annotations

import math
from collections.abc import Callable

import pybullet as p
import pytest
from world_helpers import SMALL, WORKSHOP

from agr.worlds.clock import SimClock
from agr.worlds.geometry import Pose3D
from agr.worlds.loader import load_world
from agr.worlds.scene import Scene
from agr.worlds.world import World

MakeScene = Callable[[World], Scene]


@pytest.mark.parametrize("path", [WORKSHOP, SMALL], ids=["workshop", "small_hotel"])
def test_shipped_worlds_build_and_stay_put(path: object, scene_of: MakeScene) -> None:
    world = load_world(str(path))
    scene = scene_of(world)
    expected = set(world.inventory.parts)
    assert scene.available_parts() == expected
    assert scene.assembled_parts() == set()
    for box in world.storage.boxes:
        copies = (1 if box.part in expected else 0) + box.count
        assert len(scene.part_bodies(box.part)) == copies
    SimClock.for_scene(scene).run_for(2.0)
    # Nothing falls, slides or bounces: the ground truth and the box poses still hold.
    assert scene.available_parts() == expected
    assert scene.assembled_parts() == set()
    for box in world.storage.boxes:
        now, home = scene.storage_box_pose(box.part), scene.storage_home_pose(box.part)
        assert math.dist(now.position, home.position) < 0.005
        assert abs(math.remainder(now.yaw - home.yaw, 2 * math.pi)) < 0.01


def test_parts_lie_where_the_file_says(scene_of: MakeScene) -> None:
    world = load_world(WORKSHOP)
    scene = scene_of(world)
    top = world.tables.inventory.height
    for name in world.inventory.parts:
        pose = scene.body_pose(scene.part_body(name))
        spot = scene.inventory_spot(name)
        assert math.dist(pose.position[:2], spot.position[:2]) < 1e-6
        assert pose.z == pytest.approx(top + 0.01, abs=1e-3)
    for name in ("yellow", "dark_green", "black"):
        part = scene.body_pose(scene.part_body(name))
        box = scene.storage_box_pose(name)
        assert math.dist(part.position[:2], box.position[:2]) < 1e-6
        assert box.z < part.z < box.z + world.storage.box.size[2]


def test_colours_come_from_the_hotel_section(scene_of: MakeScene) -> None:
    world = load_world(WORKSHOP)
    scene = scene_of(world)
    for spec in world.hotel.parts:
        shape = p.getVisualShapeData(scene.part_body(spec.name), physicsClientId=scene.client)[0]
        assert shape[7][:3] == pytest.approx(spec.colour)


def test_a_delivered_box_makes_its_part_available(scene_of: MakeScene) -> None:
    scene = scene_of(load_world(WORKSHOP))
    clock = SimClock.for_scene(scene)
    box, part = scene.box_body("yellow"), scene.part_body("yellow")
    drop = scene.inventory_drop_pose("yellow")
    offset = scene.body_pose(part).z - scene.body_pose(box).z
    scene.set_body_pose(box, Pose3D((drop.x, drop.y, drop.z + 0.002), drop.orientation))
    scene.set_body_pose(part, Pose3D((drop.x, drop.y, drop.z + offset + 0.002), drop.orientation))
    clock.run_for(1.0)
    assert "yellow" in scene.available_parts()
    assert scene.storage_box_pose("yellow").z == pytest.approx(drop.z, abs=0.005)
    assert not scene.box_in_storage("yellow") and scene.box_in_storage("black")
    assert all(o.name != "box_yellow" for o in scene.footprints())
    assert "box_black" in {o.name for o in scene.footprints()}


def test_a_part_in_its_slot_counts_as_assembled(scene_of: MakeScene) -> None:
    scene = scene_of(load_world(WORKSHOP))
    clock = SimClock.for_scene(scene)
    slot = scene.slot_pose("floor")
    purple = scene.part_body("purple")
    scene.set_body_pose(purple, Pose3D((slot.x, slot.y, slot.z + 0.012)))
    red = scene.part_body("red")  # on the workspace, but far from the right_wall slot
    ws = scene.world.tables.workspace
    scene.set_body_pose(red, Pose3D((ws.pose.x, ws.pose.y + 0.3, slot.z + 0.012)))
    clock.run_for(0.5)
    assert scene.assembled_parts() == {"purple"}
    assert "purple" not in scene.available_parts()
    assert "red" not in scene.available_parts()


def test_grasp_pose_is_on_the_handle_bar(scene_of: MakeScene) -> None:
    world = load_world(WORKSHOP)
    scene = scene_of(world)
    box = scene.storage_box_pose("yellow")
    grasp = scene.box_grasp_pose("yellow")
    assert grasp.position[:2] == pytest.approx(box.position[:2], abs=1e-6)
    assert grasp.z - box.z == pytest.approx(
        world.storage.box.size[2] + world.storage.box.handle.rise
    )
    # A ray straight down onto the grasp point hits the box itself.
    hit = p.rayTest(
        [grasp.x, grasp.y, grasp.z + 0.2],
        [grasp.x, grasp.y, grasp.z - 0.001],
        physicsClientId=scene.client,
    )[0]
    assert hit[0] == scene.box_body("yellow")


def test_footprints_cover_furniture_and_leave_the_start_free(scene_of: MakeScene) -> None:
    world = load_world(WORKSHOP)
    scene = scene_of(world)
    names = {o.name for o in scene.footprints()}
    assert {"inventory_table", "workspace_table", "storage_rack", "worker"} <= names
    assert {"wall_north", "wall_south", "wall_east", "wall_west"} <= names
    start = world.robot.start
    assert not any(o.contains(start.x, start.y, 0.4) for o in scene.footprints())
    rack = next(o for o in scene.footprints() if o.name == "storage_rack")
    home = scene.storage_home_pose("red")
    assert rack.contains(home.x, home.y)


def test_scenes_are_independent(scene_of: MakeScene) -> None:
    a = scene_of(load_world(WORKSHOP))
    b = scene_of(load_world(SMALL))
    assert a.client != b.client
    body = a.part_body("red")
    a.remove_body(body)
    assert body not in a.part_bodies("red")
    assert len(a.part_bodies("red")) == 1  # the spare red in its storage box
    assert "red" not in a.available_parts()
    assert b.available_parts() == set(b.world.inventory.parts)
    a.close()
    a.close()  # idempotent
    SimClock.for_scene(b).run_for(0.1)
    assert b.available_parts() == set(b.world.inventory.parts)


def test_cameras_are_exposed_by_name(scene_of: MakeScene) -> None:
    world = load_world(WORKSHOP)
    scene = scene_of(world)
    assert set(scene.cameras) == {"inventory", "workspace"}
    assert scene.cameras["inventory"] is world.camera("inventory")


def test_a_body_below_the_floor_or_beyond_the_walls_is_reported_escaped(
    scene_of: MakeScene,
) -> None:
    world = load_world(str(WORKSHOP))
    scene = scene_of(world)
    SimClock.for_scene(scene).run_for(1.0)
    assert scene.escaped_bodies() == []  # a scene at rest: no false alarm
    red = scene.part_bodies("red")[0]
    scene.set_body_pose(red, Pose3D((-1.0, 0.5, -0.2)))  # tunnelled through the floor
    sy = world.room.size[1]
    box = scene.box_body("yellow")
    scene.set_body_pose(box, Pose3D((0.0, sy / 2 + 0.5, 0.0)))  # thrown over the north wall
    found = {(e.name, e.where) for e in scene.escaped_bodies()}
    assert found == {("part/red/0", "below the floor"), ("box/yellow", "outside the room")}
