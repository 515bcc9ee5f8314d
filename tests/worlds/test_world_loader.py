"""The shipped world files load, say what the paper's scenario says, and are drivable."""

from __future__ import annotations

import math
from collections import deque

import pytest
from world_helpers import SMALL, WORKSHOP, workshop_variant

from agr.worlds import layout
from agr.worlds.geometry import Obstacle2D
from agr.worlds.loader import load_world, world_schema
from agr.worlds.world import World


def test_workshop_is_the_papers_scenario() -> None:
    world = load_world(WORKSHOP)
    assert world.hotel.part_names == [
        "bright_green",
        "dark_green",
        "magenta",
        "purple",
        "red",
        "yellow",
        "black",
        "orange",
    ]
    assert set(world.hotel.types) == {"A", "B"}
    assert set(world.inventory.parts) == {"red", "purple", "magenta", "orange", "bright_green"}
    missing = set(world.hotel.part_names) - set(world.inventory.parts)
    assert missing == {"yellow", "dark_green", "black"}
    assert {b.part for b in world.storage.boxes} == set(world.hotel.part_names)
    assert all(world.box(n).count >= 1 for n in missing)
    assert {c.name for c in world.cameras} >= {"inventory", "workspace"}
    assert world.robot.base.max_speed <= 0.5


def test_small_hotel_loads() -> None:
    world = load_world(SMALL)
    assert len(world.hotel.parts) == 5
    assert set(world.slots) == {p.role for p in world.hotel.parts}


def test_worker_model_defaults_come_from_the_hotel_model() -> None:
    small = load_world(SMALL)
    assert small.worker.expertise is None and small.worker.pause is None
    assert small.worker_pause == small.hotel.model.pause == 0.25
    world = load_world(WORKSHOP)
    assert world.worker_expertise == world.hotel.model.expertise == 0.9
    # The workshop's model is timed: it assumes the pace the simulated person has.
    assert world.worker_pause == world.hotel.model.pause == 0.25
    timing = world.hotel.model.timing
    assert timing is not None and world.worker.pace == timing.pace == 12.5
    tuned = workshop_variant(
        ("  pause: 0.25\n", "  pause: 0.0\n"), ("  pace: 12.5", "  pace: 12.5\n  expertise: 0.6")
    )
    assert (tuned.worker_expertise, tuned.worker_pause) == (0.6, 0.0)
    assert tuned.hotel.model.expertise == 0.9


@pytest.mark.parametrize("path", [WORKSHOP, SMALL], ids=["workshop", "small_hotel"])
def test_overhead_cameras_see_their_tables(path: object) -> None:
    world = load_world(str(path))
    for name in ("inventory", "workspace"):
        table = world.table(name)
        centre = (table.pose.x, table.pose.y, table.height)
        assert world.camera(name).sees(centre)
        corners = layout.corners(layout.table_rect(name, table))
        assert all(world.camera(name).sees((x, y, table.height)) for x, y in corners)


def _drivable(world: World, start: tuple[float, float], goal: tuple[float, float]) -> float | None:
    """Length of a grid path for a disc the size of the robot base, or None if none exists."""
    obstacles: list[Obstacle2D] = [
        layout.table_rect(n, world.table(n)) for n in ("inventory", "workspace")
    ]
    obstacles += [layout.storage_rect(world), layout.worker_rect(world)]
    radius = math.hypot(*world.robot.footprint) / 2
    sx, sy = world.room.size
    cell = 0.1
    nx, ny = round(sx / cell), round(sy / cell)

    def free(i: int, j: int) -> bool:
        x, y = -sx / 2 + (i + 0.5) * cell, -sy / 2 + (j + 0.5) * cell
        if abs(x) > sx / 2 - radius or abs(y) > sy / 2 - radius:
            return False
        return not any(o.contains(x, y, radius) for o in obstacles)

    def index(p: tuple[float, float]) -> tuple[int, int]:
        return int((p[0] + sx / 2) / cell), int((p[1] + sy / 2) / cell)

    s, g = index(start), index(goal)
    assert free(*s) and free(*g), "approach points must be free"
    dist = {s: 0}
    queue = deque([s])
    while queue:
        c = queue.popleft()
        if c == g:
            return dist[c] * cell
        for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1)):
            n = (c[0] + di, c[1] + dj)
            if 0 <= n[0] < nx and 0 <= n[1] < ny and n not in dist and free(*n):
                dist[n] = dist[c] + 1
                queue.append(n)
    return None


@pytest.mark.parametrize("path", [WORKSHOP, SMALL], ids=["workshop", "small_hotel"])
def test_robot_can_drive_between_storage_and_inventory(path: object) -> None:
    world = load_world(str(path))
    reach = math.hypot(*world.robot.footprint) / 2 + 0.15
    area = layout.storage_rect(world)
    table = world.tables.inventory
    # Approach points in front of the rack (−y side) and behind the inventory table (+y side).
    at_storage = (area.cx, area.cy - area.size_y / 2 - reach)
    at_inventory = (table.pose.x, table.pose.y + table.size[1] / 2 + reach)
    length = _drivable(world, at_storage, at_inventory)
    assert length is not None
    assert 4.0 <= length <= 9.0
    straight = math.hypot(area.cx - table.pose.x, area.cy - table.pose.y)
    assert 4.0 <= straight <= 6.5


def test_a_wall_of_boxes_blocks_the_way() -> None:
    """The drivability check above can fail: a storage rack across the room blocks it."""
    world = workshop_variant(
        (
            "pose: {x: 2.0, y: 2.5}\n  size: [2.2, 0.7]",
            "pose: {x: 0.0, y: 0.0, yaw: 1.5708}\n  size: [5.9, 0.7]",
        ),
        ("start: {x: 0.0, y: 0.0", "start: {x: 2.0, y: 1.0"),
    )
    assert _drivable(world, (2.0, 1.0), (-1.9, -1.0)) is None


def test_schema_is_generated_from_the_declarations() -> None:
    schema = world_schema()
    assert schema["title"] == "agr-assist world file"
    assert set(schema["required"]) >= {
        "hotel",
        "room",
        "tables",
        "slots",
        "storage",
        "inventory",
        "cameras",
        "robot",
        "worker",
    }
    assert set(schema["properties"]) >= {"faults", "simulation"}
    base = schema["$defs"]["BaseLimitsSpec"]["properties"]["max_speed"]
    assert base["maximum"] == 0.5
    assert schema["$defs"]["WorkerSpec"]["properties"]["pace"]["default"] == 30.0
    assert schema["$defs"]["WorkerSpec"]["properties"]["mistakes"]["enum"] == ["remove", "keep"]
    assert "HotelSpec" in schema["$defs"]
