"""The simulated workshop: one pybullet world built from a :class:`~agr.worlds.world.World`.

The robot, perception, the worker and the scenario runner all act on and read the same
:class:`Scene`. Each scene owns its own pybullet client (``p.DIRECT``, never the default
client), so tests and benchmark workers can hold several at once. Ground truth (which
parts are available, which are assembled) is read from body positions, never from a
bookkeeping copy, so whatever moves a part — the worker, the robot, a test — is seen.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

import pybullet as p

from . import bodies, layout
from .geometry import Obstacle2D, Pose2D, Pose3D
from .loader import load_world
from .world import CameraSpec, World

PART_MASS = 0.05
"""Mass of one hotel part in kg (a small wooden board)."""
SLOT_RADIUS = 0.1
"""A part within this planar distance of its slot's centre counts as mounted."""
STORAGE_TOLERANCE = 0.3
"""How far (metres) a box may stand from its storage place and still count as stored."""
ON_SURFACE = 0.35
"""A body whose frame is at most this far above a table top lies on that table."""
BELOW_FLOOR = 0.05
"""A body whose centre is this far below the floor's top has passed through the floor."""
OUTSIDE_ROOM = 0.02
"""A body whose centre is this far beyond the outer face of a wall has left the room."""
_MARKER_COLOUR = (0.9, 0.9, 0.88)
_FLOOR_COLOUR = (0.55, 0.55, 0.52)
_WALL_COLOUR = (0.82, 0.8, 0.75)
_RACK_COLOUR = (0.35, 0.35, 0.38)


@dataclass(frozen=True)
class EscapedBody:
    """A part or box where nothing can ever fetch it from: under the floor, out of the room."""

    name: str
    """``part/<name>/<copy>`` or ``box/<part>``, as the run's pose events name bodies."""
    body: int
    position: tuple[float, float, float]
    where: str
    """``below the floor`` or ``outside the room``."""


class Scene:
    """The pybullet bodies of one world and the ground truth read from them.

    Build one per run (``Scene(world)`` or :meth:`from_file`) and :meth:`close` it (or use
    it as a context manager). Step it with a :class:`~agr.worlds.clock.SimClock`.
    """

    def __init__(self, world: World) -> None:
        self.world = world
        self.client: int = int(p.connect(p.DIRECT))
        self.cameras: dict[str, CameraSpec] = {c.name: c for c in world.cameras}
        self.tables: dict[str, int] = {}
        self.rack: int | None = None
        self.walls: list[int] = []
        self.slot_markers: dict[str, int] = {}
        self._parts: dict[str, list[int]] = {}
        self._part_of: dict[int, str] = {}
        self._boxes: dict[str, int] = {}
        self._held: set[int] = set()
        self._closed = False
        cid = self.client
        p.setGravity(0, 0, -9.81, physicsClientId=cid)
        p.setTimeStep(world.simulation.time_step, physicsClientId=cid)
        self._build_room()
        self._build_furniture()
        self._build_slots()
        self._build_boxes_and_parts()
        self.worker_body = bodies.worker(
            cid, Pose3D.from_yaw(*_xy_yaw(world.worker.pose.planar(), 0.0)), world.worker.height
        )

    @classmethod
    def from_file(cls, path: str | Path) -> Scene:
        """Load a world file and build its scene."""
        return cls(load_world(path))

    # -- building -------------------------------------------------------------------------

    def _build_room(self) -> None:
        sx, sy = self.world.room.size
        cid = self.client
        self.floor = bodies.slab(
            cid, (sx + 0.4, sy + 0.4, 0.02), _FLOOR_COLOUR, Pose3D((0.0, 0.0, -0.01))
        )
        h = self.world.room.walls.height
        if h > 0:
            for rect in layout.wall_rects(self.world):
                self.walls.append(
                    bodies.slab(
                        cid,
                        (rect.size_x, rect.size_y, h),
                        _WALL_COLOUR,
                        Pose3D.from_yaw(rect.cx, rect.cy, h / 2, rect.yaw),
                    )
                )

    def _build_furniture(self) -> None:
        for name in ("inventory", "workspace"):
            t = self.world.table(name)
            self.tables[name] = bodies.table(
                self.client,
                t.size,
                t.height,
                t.colour,
                Pose3D.from_yaw(t.pose.x, t.pose.y, 0.0, t.pose.yaw),
            )
        s = self.world.storage
        if s.height > 0:
            self.rack = bodies.table(
                self.client,
                s.size,
                s.height,
                _RACK_COLOUR,
                Pose3D.from_yaw(s.pose.x, s.pose.y, 0.0, s.pose.yaw),
            )

    def _build_slots(self) -> None:
        """Flat, visual-only markers on the workspace where each role's part goes."""
        for role in self.world.slots:
            sizes = [q.size for q in self.world.hotel.parts if q.role == role]
            sx = max((s[0] for s in sizes), default=0.1) + 0.02
            sy = max((s[1] for s in sizes), default=0.1) + 0.02
            pose = self.slot_pose(role)
            vis = p.createVisualShape(
                p.GEOM_BOX,
                halfExtents=[sx / 2, sy / 2, 0.0005],
                rgbaColor=[*_MARKER_COLOUR, 1.0],
                physicsClientId=self.client,
            )
            self.slot_markers[role] = int(
                p.createMultiBody(
                    0.0,
                    -1,
                    vis,
                    [pose.x, pose.y, pose.z + 0.0005],
                    list(pose.orientation),
                    physicsClientId=self.client,
                )
            )

    def _build_boxes_and_parts(self) -> None:
        w = self.world
        shape = w.storage.box
        handle = (shape.handle.width, shape.handle.thickness, shape.handle.rise)
        for part in w.hotel.parts:
            self._parts[part.name] = []
        for name in w.inventory.parts:
            spot = self.inventory_spot(name)
            self._add_part(name, _lift(spot, self._half_height(name)))
        for box in w.storage.boxes:
            home = self.storage_home_pose(box.part)
            body = bodies.open_box(
                self.client, shape.size, shape.wall, handle, shape.colour, home, shape.mass
            )
            self._settle_to_sleep(body, 0.9)
            self._boxes[box.part] = body
            thickness = 2 * self._half_height(box.part)
            for k in range(box.count):
                z = shape.wall + (k + 0.5) * thickness
                pos, orn = p.multiplyTransforms(
                    home.position,
                    home.orientation,
                    (0.0, 0.0, z),
                    (0, 0, 0, 1),
                    physicsClientId=self.client,
                )
                self._add_part(box.part, Pose3D(_v3(pos), _q4(orn)))

    def _settle_to_sleep(self, body: int, friction: float) -> None:
        """Let a body sleep once at rest: a resting scene then costs almost nothing to step.

        Bullet wakes a sleeping body on contact with a moving one (the gripper, a carried
        box) and :meth:`set_body_pose` wakes it explicitly.
        """
        p.changeDynamics(
            body,
            -1,
            lateralFriction=friction,
            activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
            physicsClientId=self.client,
        )

    def _half_height(self, part: str) -> float:
        return self.world.hotel.parts[self.world.hotel.index(part)].size[2] / 2

    def _add_part(self, name: str, pose: Pose3D) -> int:
        spec = self.world.hotel.parts[self.world.hotel.index(name)]
        body = bodies.slab(self.client, spec.size, spec.colour, pose, PART_MASS)
        self._settle_to_sleep(body, 0.8)
        self._parts[name].append(body)
        self._part_of[body] = name
        return body

    # -- places ---------------------------------------------------------------------------

    def table_top(self, name: str) -> float:
        """Height of a table's top (``'inventory'`` or ``'workspace'``)."""
        return self.world.table(name).height

    def inventory_spot(self, part_name: str) -> Pose3D:
        """A part's own place on the inventory table (on the top surface, worker side)."""
        return Pose3D.from_yaw(
            *_xy_yaw(layout.part_spot(self.world, part_name), self.table_top("inventory"))
        )

    def inventory_drop_pose(self, part_name: str) -> Pose3D:
        """Where a delivered box of ``part_name`` goes on the inventory table.

        The centre of the box's bottom face (on the table top) and its heading; the row of
        drop spots runs along the table's robot (+y) side, next to the worker's part row.
        """
        return Pose3D.from_yaw(
            *_xy_yaw(layout.drop_spot(self.world, part_name), self.table_top("inventory"))
        )

    def slot_pose(self, role: str) -> Pose3D:
        """The centre of a hotel slot on the workspace table top, and its heading."""
        return Pose3D.from_yaw(
            *_xy_yaw(layout.slot_spot(self.world, role), self.table_top("workspace"))
        )

    def storage_home_pose(self, part_name: str) -> Pose3D:
        """Where the box of ``part_name`` stands in storage (centre of its bottom face)."""
        home = layout.box_home(self.world, self.world.box(part_name))
        return Pose3D.from_yaw(*_xy_yaw(home, self.world.storage.height))

    def storage_box_pose(self, part_name: str) -> Pose3D:
        """Where the box of ``part_name`` is now (centre of its bottom face)."""
        return self.body_pose(self._boxes[part_name])

    def box_in_storage(self, part_name: str) -> bool:
        """Whether the box of ``part_name`` is still near its storage place (not delivered)."""
        now, home = self.storage_box_pose(part_name), self.storage_home_pose(part_name)
        return math.dist(now.position[:2], home.position[:2]) < STORAGE_TOLERANCE

    def box_grasp_pose(self, part_name: str) -> Pose3D:
        """Centre of the box's handle bar now; a gripper closes along the pose's x axis."""
        shape = self.world.storage.box
        box = self.storage_box_pose(part_name)
        pos, orn = p.multiplyTransforms(
            box.position,
            box.orientation,
            (0.0, 0.0, shape.size[2] + shape.handle.rise),
            (0, 0, 0, 1),
            physicsClientId=self.client,
        )
        return Pose3D(_v3(pos), _q4(orn))

    # -- bodies ---------------------------------------------------------------------------

    def box_parts(self) -> list[str]:
        """The parts that have a storage box in the scene, in hotel order."""
        return [n for n in self.world.hotel.part_names if n in self._boxes]

    def box_body(self, part_name: str) -> int:
        """The body id of the storage box of ``part_name`` (KeyError if it has none)."""
        return self._boxes[part_name]

    def part_bodies(self, part_name: str) -> list[int]:
        """Every body of a part (one per physical copy), in creation order."""
        return list(self._parts[part_name])

    def part_body(self, part_name: str) -> int:
        """The first body of a part: the inventory copy if it started there, else the boxed one."""
        found = self._parts[part_name]
        if not found:
            raise KeyError(f"part '{part_name}' has no body in this scene")
        return found[0]

    def part_of(self, body: int) -> str | None:
        """The part name of a body, or None when it is not a part."""
        return self._part_of.get(body)

    def body_pose(self, body: int) -> Pose3D:
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return Pose3D(_v3(pos), _q4(orn))

    def set_body_pose(self, body: int, pose: Pose3D) -> None:
        """Teleport a body and stop it (for kinematic carrying and test set-ups)."""
        cid = self.client
        p.resetBasePositionAndOrientation(
            body, pose.position, pose.orientation, physicsClientId=cid
        )
        p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=cid)
        p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=cid)

    def remove_body(self, body: int) -> None:
        """Delete a body from the world and from the scene's part and box lists."""
        p.removeBody(body, physicsClientId=self.client)
        self._held.discard(body)
        name = self._part_of.pop(body, None)
        if name is not None:
            self._parts[name].remove(body)
        for part, box in list(self._boxes.items()):
            if box == body:
                del self._boxes[part]

    def hold(self, body: int) -> None:
        """Mark a body as in someone's hands (the worker's, the robot's gripper).

        A held part is neither available nor assembled, wherever it is, until
        :meth:`release`: a part lifted off the table is no longer in the inventory.
        """
        self._held.add(body)

    def release(self, body: int) -> None:
        self._held.discard(body)

    def is_held(self, body: int) -> bool:
        return body in self._held

    # -- ground truth ---------------------------------------------------------------------

    def on_table(self, body: int, table: str) -> bool:
        """Whether a body's frame lies over a table and at most :data:`ON_SURFACE` above it."""
        pose = self.body_pose(body)
        rect = layout.table_rect(table, self.world.table(table))
        top = self.table_top(table)
        return rect.contains(pose.x, pose.y) and top - 0.01 <= pose.z <= top + ON_SURFACE

    def available_bodies(self, part_name: str) -> list[int]:
        """Bodies of a part lying on the inventory table (loose or in a delivered box)."""
        found = self._parts[part_name]
        return [b for b in found if b not in self._held and self.on_table(b, "inventory")]

    def reached_bodies(self, part_name: str) -> list[int]:
        """Bodies of a part the worker can get or has got: on the inventory table (loose
        or in a box), in someone's hands, or mounted in the hotel.

        What a delivery must add to: a part the worker takes out of the box while the
        robot is still putting it down was delivered all the same.
        """
        found = self._parts[part_name]
        return [
            b for b in found if b in self._held or self.on_table(b, "inventory") or self.mounted(b)
        ]

    def mounted(self, body: int) -> bool:
        """Whether a part body lies in the hotel slot of its role."""
        name = self._part_of.get(body)
        if name is None or body in self._held or not self.on_table(body, "workspace"):
            return False
        role = self.world.hotel.parts[self.world.hotel.index(name)].role
        slot = self.slot_pose(role)
        pose = self.body_pose(body)
        return math.hypot(pose.x - slot.x, pose.y - slot.y) <= SLOT_RADIUS

    def available_parts(self) -> set[str]:
        """Parts with a body on the inventory table, including inside a delivered box."""
        return {n for n in self._parts if self.available_bodies(n)}

    def assembled_parts(self) -> set[str]:
        """Parts with a body mounted in its slot on the workspace."""
        return {n for n, found in self._parts.items() if any(self.mounted(b) for b in found)}

    def escaped_bodies(self) -> list[EscapedBody]:
        """Parts and boxes whose centre lies below the floor or beyond the walls.

        Nothing in the real workshop can put a part there, and nothing in the
        simulated one can bring it back: a body found there means the physics went
        wrong (a body thrown or tunnelled through the world's shell), so whoever steps
        the scene (the scenario runner) checks this and stops trusting the run.
        """
        sx, sy = self.world.room.size
        rim = (self.world.room.walls.thickness if self.walls else 0.2) + OUTSIDE_ROOM
        named = [
            (f"part/{name}/{i}", body)
            for name in self.world.hotel.part_names
            for i, body in enumerate(self._parts[name])
        ]
        named += [(f"box/{name}", body) for name, body in self._boxes.items()]
        out = []
        for name, body in named:
            x, y, z = self.body_pose(body).position
            if z < -BELOW_FLOOR:
                where = "below the floor"
            elif abs(x) > sx / 2 + rim or abs(y) > sy / 2 + rim:
                where = "outside the room"
            else:
                continue
            out.append(EscapedBody(name, body, (x, y, z), where))
        return out

    def footprints(self) -> list[Obstacle2D]:
        """What the robot base must keep out of: walls, tables, rack, worker, standing boxes.

        A box counts while it stands on the floor or on the rack; one on a table or held
        by the robot does not.
        """
        w = self.world
        out = list(layout.wall_rects(w)) if w.room.walls.height > 0 else []
        out += [layout.table_rect(n, w.table(n)) for n in ("inventory", "workspace")]
        rack = layout.storage_rect(w)
        if self.rack is not None:
            out.append(
                Obstacle2D("storage_rack", rack.cx, rack.cy, rack.size_x, rack.size_y, rack.yaw)
            )
        out.append(layout.worker_rect(w))
        sx, sy = layout.box_outer_size(w)
        for part, body in self._boxes.items():
            pose = self.body_pose(body)
            on_floor = pose.z < 0.02
            on_rack = rack.contains(pose.x, pose.y) and abs(pose.z - w.storage.height) < 0.02
            if on_floor or on_rack:
                out.append(Obstacle2D(f"box_{part}", pose.x, pose.y, sx, sy, pose.yaw))
        return out

    # -- life cycle -----------------------------------------------------------------------

    def close(self) -> None:
        """Disconnect the pybullet client (idempotent)."""
        if not self._closed:
            self._closed = True
            p.disconnect(physicsClientId=self.client)

    def __enter__(self) -> Scene:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _xy_yaw(pose: Pose2D, z: float) -> tuple[float, float, float, float]:
    return (pose.x, pose.y, z, pose.yaw)


def _lift(pose: Pose3D, dz: float) -> Pose3D:
    return Pose3D((pose.x, pose.y, pose.z + dz), pose.orientation)


def _v3(v: Sequence[float]) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))


def _q4(q: Sequence[float]) -> tuple[float, float, float, float]:
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))
