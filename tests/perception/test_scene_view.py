"""Perception on the live workshop scene (not staged): the world's initial state."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from agr.perception.scene_view import SceneView, scene_layout
from agr.plugins.perception.cnn import CnnPerception
from agr.plugins.perception.hsv import HsvPerception
from agr.plugins.perception.oracle import OraclePerception
from agr.worlds.geometry import Pose3D
from agr.worlds.scene import Scene
from agr.worlds.world import World


@pytest.fixture(scope="module")
def scene(world: World) -> Iterator[Scene]:
    with Scene(world) as live:
        yield live


def test_layout_has_every_place(scene: Scene) -> None:
    layout = scene_layout(scene)
    parts = scene.world.hotel.part_names
    assert [r.parts[0] for r in layout.inventory if not r.in_box] == parts
    assert sorted(r.parts[0] for r in layout.inventory if r.in_box) == sorted(scene.box_parts())
    assert {r.name for r in layout.slots} == {f"slot/{role}" for role in scene.world.slots}


@pytest.mark.parametrize("plugin_class", [HsvPerception, CnnPerception])
def test_camera_plugins_read_the_initial_workshop(scene: Scene, plugin_class: type) -> None:
    view = SceneView(scene, hotel_type=lambda: "A")
    plugin = plugin_class()
    plugin.setup(scene.world.hotel, 0)
    inventory = plugin.inspect_inventory(view)
    assert inventory.ok, inventory.reason
    assert inventory.present() == set(scene.world.inventory.parts) == scene.available_parts()
    hotel = plugin.perceive(view)
    assert hotel.ok and hotel.present() == set() == scene.assembled_parts()
    assert plugin.inspect_type(view).value == 0  # nothing assembled: ambiguous


def test_mounted_parts_are_seen(scene: Scene) -> None:
    view = SceneView(scene)
    plugin = CnnPerception()
    plugin.setup(scene.world.hotel, 0)
    hotel = scene.world.hotel
    body = scene.part_body("red")
    start = scene.body_pose(body)
    slot = scene.slot_pose(hotel.parts[hotel.index("red")].role)
    scene.set_body_pose(body, Pose3D((slot.x, slot.y, slot.z + 0.011), slot.orientation))
    try:
        assert scene.assembled_parts() == {"red"}
        assert plugin.perceive(view).present() == {"red"}
        assert "red" not in plugin.inspect_inventory(view).present()
        assert plugin.inspect_type(view).value == 1  # red is A-only
    finally:
        scene.set_body_pose(body, start)


def test_oracle_reads_the_scene_truth(scene: Scene) -> None:
    oracle = OraclePerception(alpha=1.0)
    oracle.setup(scene.world.hotel, 0)
    view = SceneView(scene, hotel_type=lambda: "B")
    assert oracle.inspect_inventory(view).present() == scene.available_parts()
    assert not SceneView(scene).frame("no-such-camera")
