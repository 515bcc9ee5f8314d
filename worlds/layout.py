"""Where things are in a world: planar footprints and placements derived from a world file.

A world file gives table poses, a storage area and poses relative to them; this module
turns them into world-frame rectangles and spots. The loader uses it for its overlap and
containment checks, and :class:`~agr.worlds.scene.Scene` uses the same functions to place
bodies, so a check and the scene it guards can never disagree. Pure Python: no pybullet.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .geometry import Obstacle2D, Pose2D

if TYPE_CHECKING:
    from .world import BoxSpec, PoseSpec, TableSpec, World

WORKER_FOOTPRINT = (0.6, 0.4)
"""Floor size (across the shoulders, front to back) of the simulated worker's body."""
ROW_MARGIN = 0.1
"""Distance from a table edge to the centre line of its row of part spots."""


def compose(frame: Pose2D, x: float, y: float, yaw: float = 0.0) -> Pose2D:
    """The world pose of a pose given in ``frame``'s local coordinates."""
    c, s = math.cos(frame.yaw), math.sin(frame.yaw)
    return Pose2D(frame.x + c * x - s * y, frame.y + s * x + c * y, frame.yaw + yaw)


def pose_of(p: PoseSpec) -> Pose2D:
    return Pose2D(p.x, p.y, p.yaw)


def corners(o: Obstacle2D) -> list[tuple[float, float]]:
    """The four corners of an oriented rectangle, counter-clockwise."""
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    hx, hy = o.size_x / 2, o.size_y / 2
    return [
        (o.cx + c * dx - s * dy, o.cy + s * dx + c * dy)
        for dx, dy in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))
    ]


def overlap(a: Obstacle2D, b: Obstacle2D, tolerance: float = 1e-6) -> bool:
    """Whether two oriented rectangles overlap by more than ``tolerance`` (separating axes)."""
    ca, cb = corners(a), corners(b)
    for yaw in (a.yaw, a.yaw + math.pi / 2, b.yaw, b.yaw + math.pi / 2):
        ax, ay = math.cos(yaw), math.sin(yaw)
        pa = [x * ax + y * ay for x, y in ca]
        pb = [x * ax + y * ay for x, y in cb]
        if max(pa) <= min(pb) + tolerance or max(pb) <= min(pa) + tolerance:
            return False
    return True


def _corner_array(rects: np.ndarray) -> np.ndarray:
    """Corners (n, 4, 2), counter-clockwise, of rectangles given as rows (cx, cy, sx, sy, yaw)."""
    c, s = np.cos(rects[:, 4:5]), np.sin(rects[:, 4:5])
    dx = np.array([-0.5, 0.5, 0.5, -0.5]) * rects[:, 2:3]
    dy = np.array([-0.5, -0.5, 0.5, 0.5]) * rects[:, 3:4]
    return np.stack((rects[:, 0:1] + c * dx - s * dy, rects[:, 1:2] + s * dx + c * dy), axis=-1)


def overlaps_any(
    rects: np.ndarray, obstacles: Sequence[Obstacle2D], tolerance: float = 1e-6
) -> np.ndarray:
    """Whether each rectangle row (cx, cy, sx, sy, yaw) overlaps any obstacle.

    :func:`overlap`'s separating-axis test, on every pair at once: a search over a few hundred
    candidate poses (a docking pose, chosen on the tick) costs a millisecond, not tens.
    """
    n = len(rects)
    if n == 0 or not obstacles:
        return np.zeros(n, dtype=bool)
    obs = np.array([(o.cx, o.cy, o.size_x, o.size_y, o.yaw) for o in obstacles])
    ca, cb = _corner_array(np.asarray(rects, dtype=float)), _corner_array(obs)
    yaw_a, yaw_b = rects[:, 4], obs[:, 4]
    axes_a = np.stack((yaw_a, yaw_a + math.pi / 2), axis=1)  # (n, 2)
    axes_b = np.stack((yaw_b, yaw_b + math.pi / 2), axis=1)  # (m, 2)
    separated = np.zeros((n, len(obs)), dtype=bool)
    for axes, per_rect in ((axes_a, True), (axes_b, False)):
        ux, uy = np.cos(axes), np.sin(axes)
        for k in range(2):
            if per_rect:  # axis of each candidate: shape (n, 1) against all obstacles
                ax, ay = ux[:, k][:, None, None], uy[:, k][:, None, None]
            else:  # axis of each obstacle: shape (1, m)
                ax, ay = ux[:, k][None, :, None], uy[:, k][None, :, None]
            pa = ca[:, None, :, 0] * ax + ca[:, None, :, 1] * ay  # (n, m|1, 4)
            pb = cb[None, :, :, 0] * ax + cb[None, :, :, 1] * ay  # (n|1, m, 4)
            separated |= (pa.max(-1) <= pb.min(-1) + tolerance) | (
                pb.max(-1) <= pa.min(-1) + tolerance
            )
    return np.logical_not(separated).any(axis=1, keepdims=False).astype(bool)


def inside(inner: Obstacle2D, outer: Obstacle2D, tolerance: float = 1e-6) -> bool:
    """Whether every corner of ``inner`` lies within ``outer``."""
    return all(outer.contains(x, y, tolerance) for x, y in corners(inner))


def room_rect(world: World) -> Obstacle2D:
    """The floor inside the walls, centred on the origin."""
    sx, sy = world.room.size
    return Obstacle2D("room", 0.0, 0.0, sx, sy)


def wall_rects(world: World) -> list[Obstacle2D]:
    """The four walls, standing just outside the room's floor rectangle."""
    sx, sy = world.room.size
    t = world.room.walls.thickness
    return [
        Obstacle2D("wall_south", 0.0, -(sy + t) / 2, sx + 2 * t, t),
        Obstacle2D("wall_north", 0.0, (sy + t) / 2, sx + 2 * t, t),
        Obstacle2D("wall_west", -(sx + t) / 2, 0.0, t, sy),
        Obstacle2D("wall_east", (sx + t) / 2, 0.0, t, sy),
    ]


def table_rect(name: str, table: TableSpec) -> Obstacle2D:
    return Obstacle2D(
        f"{name}_table", table.pose.x, table.pose.y, table.size[0], table.size[1], table.pose.yaw
    )


def storage_rect(world: World) -> Obstacle2D:
    s = world.storage
    return Obstacle2D("storage", s.pose.x, s.pose.y, s.size[0], s.size[1], s.pose.yaw)


def box_outer_size(world: World) -> tuple[float, float]:
    """Floor size (local x, y) of a storage box."""
    size = world.storage.box.size
    return size[0], size[1]


def box_home(world: World, box: BoxSpec) -> Pose2D:
    """Where a storage box stands in the storage area (world frame)."""
    return compose(pose_of(world.storage.pose), box.pose.x, box.pose.y, box.pose.yaw)


def box_rect(world: World, box: BoxSpec) -> Obstacle2D:
    home = box_home(world, box)
    sx, sy = box_outer_size(world)
    return Obstacle2D(f"box_{box.part}", home.x, home.y, sx, sy, home.yaw)


def _row_offset(index: int, count: int, spacing: float) -> float:
    return (index - (count - 1) / 2) * spacing


def part_spot(world: World, part: str) -> Pose2D:
    """A part's own place on the inventory table: a row along the worker's (local −y) edge."""
    table = world.tables.inventory
    n = len(world.hotel.parts)
    x = _row_offset(world.hotel.index(part), n, world.inventory.part_spacing)
    y = -table.size[1] / 2 + ROW_MARGIN
    return compose(pose_of(table.pose), x, y)


def drop_spot(world: World, part: str) -> Pose2D:
    """Where a delivered box of ``part`` goes: a row along the inventory table's +y edge.

    The box's long axis (local x) points across the table, toward the robot's side.
    """
    table = world.tables.inventory
    n = len(world.hotel.parts)
    x = _row_offset(world.hotel.index(part), n, world.inventory.box_spacing)
    y = table.size[1] / 2 - box_outer_size(world)[0] / 2 - 0.01
    return compose(pose_of(table.pose), x, y, math.pi / 2)


def slot_spot(world: World, role: str) -> Pose2D:
    """The world pose of the hotel slot for ``role`` on the workspace table."""
    slot = world.slots[role]
    return compose(pose_of(world.tables.workspace.pose), slot.x, slot.y, slot.yaw)


def worker_rect(world: World) -> Obstacle2D:
    p = world.worker.pose
    sx, sy = WORKER_FOOTPRINT
    # The body's width runs across its heading: local y is the shoulder line.
    return Obstacle2D("worker", p.x, p.y, sy, sx, p.yaw)


def robot_rect(world: World) -> Obstacle2D:
    p = world.robot.start
    return Obstacle2D("robot", p.x, p.y, world.robot.footprint[0], world.robot.footprint[1], p.yaw)
