"""The world file format: hotel, room, tables, slots, storage, cameras, robot, worker, faults.

Declared once as frozen dataclasses (see :mod:`agr.worlds.schema`): the loader and the
JSON Schema both come from these declarations. Field-level rules (types, bounds, unknown
keys) are checked by the schema; the rules that span sections — a box for every part,
nothing overlapping, every camera looking at a table — live in :meth:`World.check`, so
a bad file fails at load time with file, line and a hint rather than as a strange scene.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from . import layout
from .geometry import Obstacle2D, Pose2D
from .hotel import Colour, HotelSpec
from .schema import spec
from .yamlio import Collector, Document, Path_, did_you_mean

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]

REQUIRED_CAMERAS = ("inventory", "workspace")
"""Cameras every world has: perception looks at the inventory and at the hotel."""


MAX_EXTENT = 100.0
"""Metres: every position lies within ±this of the origin (a room at most 200 m wide)."""
MAX_YAW = 2 * math.pi
"""Radians: headings lie within ±one turn."""
MAX_SEED = 2**63 - 1
"""The largest run seed (seeds are 64-bit in the native core)."""


@dataclass(frozen=True)
class PoseSpec:
    """A planar pose: metres and radians."""

    x: float = spec("x position in metres", ge=-MAX_EXTENT, le=MAX_EXTENT)
    y: float = spec("y position in metres", ge=-MAX_EXTENT, le=MAX_EXTENT)
    yaw: float = spec(
        "heading in radians, counter-clockwise from +x", default=0.0, ge=-MAX_YAW, le=MAX_YAW
    )

    def planar(self) -> Pose2D:
        return Pose2D(self.x, self.y, self.yaw)


@dataclass(frozen=True)
class WallSpec:
    """The walls around the room's floor."""

    height: float = spec("wall height in metres (0: no walls)", default=1.0, ge=0.0, le=5.0)
    thickness: float = spec("wall thickness in metres", default=0.1, gt=0.0, le=1.0)


@dataclass(frozen=True)
class RoomSpec:
    """The floor, centred on the origin, and its walls."""

    size: Vec2 = spec(
        "floor size (x, y) in metres; the room spans ±x/2, ±y/2", gt=0.0, le=2 * MAX_EXTENT
    )
    walls: WallSpec = spec("the walls", default_factory=WallSpec)


@dataclass(frozen=True)
class TableSpec:
    """A table: a solid block whose top is at ``height``."""

    pose: PoseSpec = spec("centre of the table on the floor and its heading")
    size: Vec2 = spec("table top size (x, y) in metres, in the table's frame", gt=0.0, le=10.0)
    height: float = spec("height of the table top in metres", default=0.75, gt=0.0, le=1.5)
    colour: Colour = spec("RGB colour", default=(0.62, 0.45, 0.28), ge=0.0, le=1.0)


@dataclass(frozen=True)
class TablesSpec:
    """The inventory table (parts within the worker's reach) and the workspace (the hotel)."""

    inventory: TableSpec = spec("the table the worker takes parts from")
    workspace: TableSpec = spec("the table the worker builds the hotel on")


@dataclass(frozen=True)
class HandleSpec:
    """The carrying handle: a bar across the top of the box (along its local y).

    A two-finger gripper grasps it from above, closing along the box's local x.
    """

    width: float = spec(
        "bar width along the box's x (what the gripper closes across)",
        default=0.02,
        gt=0.0,
        le=0.07,
    )
    thickness: float = spec("bar thickness in metres", default=0.015, gt=0.0, le=0.1)
    rise: float = spec("height of the bar's centre above the rim", default=0.05, gt=0.0, le=0.5)


@dataclass(frozen=True)
class BoxShapeSpec:
    """The open-top storage box every part colour has, with a handle bar across its top."""

    size: Vec3 = spec("outer size (x, y, z) in metres", default=(0.24, 0.16, 0.10), gt=0.0, le=1.0)
    wall: float = spec("wall and bottom thickness in metres", default=0.008, gt=0.0, le=0.1)
    mass: float = spec("mass in kg", default=1.0, gt=0.0, le=10.0)
    colour: Colour = spec("RGB colour", default=(0.55, 0.57, 0.62), ge=0.0, le=1.0)
    handle: HandleSpec = spec("the handle bar", default_factory=HandleSpec)

    @property
    def inner(self) -> Vec3:
        """Inner size (x, y, z) of the box."""
        x, y, z = self.size
        return (x - 2 * self.wall, y - 2 * self.wall, z - self.wall)


@dataclass(frozen=True)
class BoxSpec:
    """One storage box: which part it holds, where it stands and how many it holds."""

    part: str = spec("name of the part it holds (one box per part)")
    pose: PoseSpec = spec("pose in the storage area's frame")
    count: int = spec("how many parts of that colour it holds", default=1, ge=0, le=20)


@dataclass(frozen=True)
class StorageSpec:
    """The storage area: a rack (or floor area) holding one box per part colour."""

    pose: PoseSpec = spec("centre of the storage area and its heading")
    size: Vec2 = spec("area size (x, y) in metres", gt=0.0, le=2 * MAX_EXTENT)
    boxes: list[BoxSpec] = spec("one box per part", min_items=1)
    height: float = spec(
        "height the boxes stand at: 0 puts them on the floor, more builds a rack",
        default=0.0,
        ge=0.0,
        le=1.5,
    )
    box: BoxShapeSpec = spec("shape of the boxes", default_factory=BoxShapeSpec)


@dataclass(frozen=True)
class InventorySpec:
    """The parts on the inventory table at the start, and its two rows of spots."""

    parts: list[str] = spec("names of the parts on the inventory table at the start")
    part_spacing: float = spec("distance between part spots in metres", default=0.2, gt=0.0, le=2.0)
    box_spacing: float = spec(
        "distance between delivered-box spots in metres", default=0.2, gt=0, le=2.0
    )


@dataclass(frozen=True)
class CameraSpec:
    """A pinhole camera: pose by position, target and up; intrinsics by fov and image size."""

    name: str = spec("unique camera name; 'inventory' and 'workspace' are required")
    position: Vec3 = spec("camera position in metres", ge=-MAX_EXTENT, le=MAX_EXTENT)
    target: Vec3 = spec("the point it looks at", ge=-MAX_EXTENT, le=MAX_EXTENT)
    up: Vec3 = spec("up direction of the image", default=(0.0, 1.0, 0.0), ge=-1.0, le=1.0)
    width: int = spec("image width in pixels", default=320, ge=16, le=4096)
    height: int = spec("image height in pixels", default=240, ge=16, le=4096)
    fov_deg: float = spec("vertical field of view in degrees", default=60.0, gt=1.0, lt=170.0)
    near: float = spec("near clipping distance in metres", default=0.05, gt=0.0, le=10.0)
    far: float = spec("far clipping distance in metres", default=10.0, gt=0.0, le=1000.0)

    def basis(self) -> tuple[Vec3, Vec3, Vec3] | None:
        """(forward, right, up) unit vectors, or None when ``up`` is parallel to the view."""
        f = _unit(_sub(self.target, self.position))
        if f is None:
            return None
        r = _unit(_cross(f, self.up))
        if r is None:
            return None
        return f, r, _cross(r, f)

    def sees(self, point: Vec3) -> bool:
        """Whether ``point`` lies inside the view frustum (between near and far)."""
        frame = self.basis()
        if frame is None:
            return False
        f, r, u = frame
        d = _sub(point, self.position)
        depth = _dot(d, f)
        if not self.near <= depth <= self.far:
            return False
        tan_v = math.tan(math.radians(self.fov_deg) / 2)
        tan_h = tan_v * self.width / self.height
        return abs(_dot(d, r)) <= depth * tan_h and abs(_dot(d, u)) <= depth * tan_v


@dataclass(frozen=True)
class BaseLimitsSpec:
    """Limits of the robot's mobile base."""

    max_speed: float = spec("top linear speed in m/s", default=0.5, gt=0.0, le=0.5)
    max_accel: float = spec("linear acceleration limit in m/s²", default=0.5, gt=0.0, le=3.0)
    max_yaw_rate: float = spec("top turn rate in rad/s", default=1.0, gt=0.0, le=3.0)
    max_yaw_accel: float = spec("turn acceleration limit in rad/s²", default=1.5, gt=0.0, le=10)


@dataclass(frozen=True)
class RobotSpec:
    """The mobile manipulator: which model, where it starts, how fast its base may go."""

    model: str = spec("robot model name, resolved by agr.robot")
    start: PoseSpec = spec("start pose of the base")
    footprint: Vec2 = spec("base size (x, y) in metres", default=(0.6, 0.5), gt=0.0, le=2.0)
    base: BaseLimitsSpec = spec("base limits", default_factory=BaseLimitsSpec)


@dataclass(frozen=True)
class WorkerSpec:
    """The simulated worker: where they stand, their pace and how they handle mistakes."""

    pose: PoseSpec = spec("where the worker stands, facing the workspace")
    pace: float = spec(
        "seconds between two steps of the task model", default=30.0, gt=0.0, le=3600.0
    )
    carry_time: float = spec(
        "seconds a part takes from table to slot", default=2.0, gt=0.0, le=3600.0
    )
    expertise: float | None = spec(
        "probability of picking a part of the right type and of noticing a wrong part; "
        "default: hotel.model.expertise",
        default=None,
        ge=0.0,
        le=1.0,
    )
    pause: float | None = spec(
        "probability that a step is a pause; default: hotel.model.pause",
        default=None,
        ge=0.0,
        le=1.0,
    )
    mistakes: Literal["remove", "keep"] = spec(
        "'remove': a noticed wrong part goes back to the inventory; 'keep': never removed",
        default="remove",
    )
    height: float = spec("body height in metres", default=1.75, ge=1.0, le=2.2)


MAX_DELAY_S = 600.0
"""The longest injected delay of one skill run (seconds)."""


@dataclass(frozen=True)
class FaultSpec:
    """Injected faults of one robot skill (all off by default)."""

    grasp_slip: float = spec("probability that a grasp slips", default=0.0, ge=0.0, le=1.0)
    path_blocked: float = spec("probability that a path is blocked", default=0.0, ge=0, le=1)
    extra_delay: float = spec(
        "seconds added to each run of the skill", default=0.0, ge=0.0, le=MAX_DELAY_S
    )


@dataclass(frozen=True)
class PerceptionFaultSpec:
    """Injected faults of the cameras (off by default)."""

    dropout: float = spec(
        "probability that an observation's camera frame is lost (the observation fails)",
        default=0.0,
        ge=0.0,
        le=1.0,
    )


@dataclass(frozen=True)
class FaultsSpec:
    """Fault injection, per robot skill and for the cameras (on when a scenario says so)."""

    navigate: FaultSpec = spec("faults of navigate", default_factory=FaultSpec)
    pick: FaultSpec = spec(
        "faults of pick (grasp_slip: the box slips while carried)", default_factory=FaultSpec
    )
    place: FaultSpec = spec("faults of place", default_factory=FaultSpec)
    look: FaultSpec = spec("faults of look (extra_delay)", default_factory=FaultSpec)
    perception: PerceptionFaultSpec = spec(
        "faults of the cameras", default_factory=PerceptionFaultSpec
    )

    def skills(self) -> dict[str, FaultSpec]:
        """The faults of each robot skill, by skill name."""
        return {
            "navigate": self.navigate,
            "pick": self.pick,
            "place": self.place,
            "look": self.look,
        }


@dataclass(frozen=True)
class SimulationSpec:
    """Physics time step and the run's seed."""

    time_step: float = spec("physics time step in seconds", default=1 / 240, gt=0.0, le=0.05)
    seed: int = spec("seed of every random source of a run", default=0, ge=0, le=MAX_SEED)
    real_time_factor: float | None = spec(
        "simulated seconds per wall second; null runs as fast as possible",
        default=None,
        gt=0.0,
        le=1e4,
    )


@dataclass(frozen=True)
class World:
    """A world file: the hotel and the simulated workshop it is built in."""

    hotel: HotelSpec = spec("parts, hotel types and model parameters")
    room: RoomSpec = spec("the room")
    tables: TablesSpec = spec("the inventory and workspace tables")
    slots: dict[str, PoseSpec] = spec(
        "one slot per part role: a pose on the workspace table, relative to its centre",
        min_items=1,
    )
    storage: StorageSpec = spec("the storage area and its boxes")
    inventory: InventorySpec = spec("the initial inventory")
    cameras: list[CameraSpec] = spec("cameras; 'inventory' and 'workspace' are required")
    robot: RobotSpec = spec("the mobile manipulator")
    worker: WorkerSpec = spec("the simulated worker")
    faults: FaultsSpec = spec(
        "injected faults per robot skill and of the cameras", default_factory=FaultsSpec
    )
    simulation: SimulationSpec = spec("time step and seed", default_factory=SimulationSpec)
    _boxes: dict[str, BoxSpec] = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def worker_expertise(self) -> float:
        """The worker's expertise: its own setting, else the hotel model's."""
        e = self.worker.expertise
        return self.hotel.model.expertise if e is None else e

    @property
    def worker_pause(self) -> float:
        """The worker's pause probability: its own setting, else the hotel model's."""
        p = self.worker.pause
        return self.hotel.model.pause if p is None else p

    @property
    def roles(self) -> list[str]:
        """Roles used by the parts, in part order, each once."""
        return list(dict.fromkeys(p.role for p in self.hotel.parts))

    def box(self, part: str) -> BoxSpec:
        """The storage box of a part (KeyError for an unknown part)."""
        if not self._boxes:
            self._boxes.update({b.part: b for b in self.storage.boxes})
        return self._boxes[part]

    def table(self, name: str) -> TableSpec:
        """``'inventory'`` or ``'workspace'``."""
        table: TableSpec = getattr(self.tables, name)
        return table

    def camera(self, name: str) -> CameraSpec:
        for cam in self.cameras:
            if cam.name == name:
                return cam
        raise KeyError(name)

    def check(self, doc: Document, path: Path_) -> None:
        """Cross-section rules: the first broken rule of each section, all sections."""
        found = Collector()
        for rule in (_check_inventory, _check_slots, _check_storage, _check_layout):
            with found.check():
                rule(self, doc, path)
        with found.check():
            _check_cameras(self, doc, path)
        if self.worker.carry_time >= self.worker.pace:
            found.errors.append(
                doc.error(
                    (*path, "worker", "carry_time"),
                    f"carry_time {self.worker.carry_time} s must be shorter than the pace "
                    f"({self.worker.pace} s)",
                    "a step must finish before the next one starts",
                )
            )
        found.raise_any()


def _known(world: World, doc: Document, where: Path_, name: str, what: str) -> None:
    names = world.hotel.part_names
    if name not in names:
        raise doc.error(
            where,
            f"{what} names unknown part '{name}'",
            did_you_mean(name, names) or f"known parts: {', '.join(names)}",
        )


def _check_inventory(world: World, doc: Document, path: Path_) -> None:
    parts = world.inventory.parts
    for i, name in enumerate(parts):
        where = (*path, "inventory", "parts", i)
        _known(world, doc, where, name, "the inventory")
        if name in parts[:i]:
            raise doc.error(where, f"part '{name}' is listed twice", "each part exists once")


def _check_slots(world: World, doc: Document, path: Path_) -> None:
    roles = world.roles
    orphans = [p for p in world.hotel.parts if p.role not in world.slots]
    for role in world.slots:
        if role not in roles:
            # A close role without a slot: one of the two names is misspelt, and the
            # role is as likely as the slot; suggest the role but say both ways out.
            close = did_you_mean(role, [p.role for p in orphans])
            part = next((p for p in orphans if close and f"'{p.role}'" in close), None)
            raise doc.error(
                (*path, "slots", role),
                f"no part has the role '{role}'",
                f"part '{part.name}' has the role '{part.role}', which has no slot: "
                f"rename one of the two so they match"
                if part is not None
                else did_you_mean(role, roles) or f"roles used by the parts: {', '.join(roles)}",
            )
    for i, part in enumerate(world.hotel.parts):
        if part.role not in world.slots:
            raise doc.error(
                (*path, "hotel", "parts", i, "role"),
                f"part '{part.name}' has role '{part.role or '(none)'}' but there is no slot "
                "for it",
                f"add 'slots: {{{part.role or 'ROLE'}: {{x: ..., y: ...}}}}'"
                if part.role
                else "give the part a role that has a slot",
            )
    ws = world.tables.workspace
    top = Obstacle2D("top", 0.0, 0.0, ws.size[0], ws.size[1])
    for role, slot in world.slots.items():
        if not top.contains(slot.x, slot.y):
            raise doc.error(
                (*path, "slots", role),
                f"slot '{role}' at ({slot.x}, {slot.y}) is off the workspace table top "
                f"({ws.size[0]} × {ws.size[1]} m)",
                "slot poses are relative to the workspace table's centre",
            )


def _check_storage(world: World, doc: Document, path: Path_) -> None:
    storage = world.storage
    shape = storage.box
    where = (*path, "storage")
    if 2 * shape.wall >= min(shape.size[0], shape.size[1]) or shape.wall >= shape.size[2]:
        raise doc.error((*where, "box", "wall"), "the box walls leave no room inside")
    inner = shape.inner
    seen: dict[str, int] = {}
    for i, box in enumerate(storage.boxes):
        here = (*where, "boxes", i)
        _known(world, doc, (*here, "part"), box.part, "a storage box")
        if box.part in seen:
            raise doc.error(
                (*here, "part"),
                f"part '{box.part}' has two storage boxes (also boxes[{seen[box.part]}])",
                "one box per part colour",
            )
        seen[box.part] = i
        part = world.hotel.parts[world.hotel.index(box.part)]
        if part.size[0] > inner[0] or part.size[1] > inner[1]:
            raise doc.error(
                (*where, "box", "size"),
                f"part '{part.name}' ({part.size[0]} × {part.size[1]} m) does not fit in a box "
                f"with inner size {inner[0]:.3f} × {inner[1]:.3f} m",
                "parts lie flat, their x along the box's x",
            )
        if box.count * part.size[2] > inner[2]:
            raise doc.error(
                (*here, "count"),
                f"{box.count} parts of {part.size[2]} m do not fit in a box {inner[2]:.3f} m deep",
            )
    for i, part in enumerate(world.hotel.parts):
        if part.name not in seen:
            raise doc.error(
                (*where, "boxes"),
                f"part '{part.name}' (hotel.parts[{i}]) has no storage box",
                f"add '- {{part: {part.name}, pose: {{x: ..., y: ...}}}}'",
            )


def _check_layout(world: World, doc: Document, path: Path_) -> None:
    room = layout.room_rect(world)
    area = layout.storage_rect(world)
    tables = {
        name: layout.table_rect(name, world.table(name)) for name in ("inventory", "workspace")
    }
    placed: list[tuple[Path_, Obstacle2D, str]] = [
        ((*path, "tables", name), rect, f"the {name} table") for name, rect in tables.items()
    ]
    placed.append(((*path, "storage", "pose"), area, "the storage area"))
    placed.append(((*path, "worker", "pose"), layout.worker_rect(world), "the worker"))
    placed.append(((*path, "robot", "start"), layout.robot_rect(world), "the robot's start pose"))
    sx, sy = world.room.size
    for where, rect, what in placed:
        if not layout.inside(rect, room):
            raise doc.error(
                where,
                f"{what} lies outside the room ({sx} × {sy} m, centred on the origin)",
                "move it inside, or make room.size larger",
            )
    # Solid things must not overlap (the storage area only when it is a rack).
    solids = placed[:2] + ([placed[2]] if world.storage.height > 0 else []) + placed[3:]
    for i, (where, a, what_a) in enumerate(solids):
        for _, b, what_b in solids[:i]:
            if layout.overlap(a, b):
                raise doc.error(where, f"{what_a} overlaps {what_b}", "move one of them")
    for i, box in enumerate(world.storage.boxes):
        where = (*path, "storage", "boxes", i, "pose")
        rect = layout.box_rect(world, box)
        if not layout.inside(rect, area):
            raise doc.error(
                where,
                f"the box of '{box.part}' sticks out of the storage area",
                "box poses are relative to the storage area's centre",
            )
        for name, table in tables.items():
            if layout.overlap(rect, table):
                raise doc.error(where, f"the box of '{box.part}' overlaps the {name} table")
        for _, body, what in placed[3:]:
            if layout.overlap(rect, body):
                raise doc.error(where, f"the box of '{box.part}' overlaps {what}")
        for other in world.storage.boxes[:i]:
            if layout.overlap(rect, layout.box_rect(world, other)):
                raise doc.error(
                    where,
                    f"the box of '{box.part}' overlaps the box of '{other.part}'",
                    "leave a gap between boxes",
                )
    _check_rows(world, doc, path)


def _check_rows(world: World, doc: Document, path: Path_) -> None:
    """The inventory table must hold a spot per part and a delivered-box spot per part."""
    table = world.tables.inventory
    n = len(world.hotel.parts)
    inv = world.inventory
    part_x = max(p.size[0] for p in world.hotel.parts)
    part_y = max(p.size[1] for p in world.hotel.parts)
    box_x, box_y = world.storage.box.size[1], layout.box_outer_size(world)[0]
    where = (*path, "tables", "inventory", "size")
    if inv.part_spacing < part_x + 0.01:
        raise doc.error(
            (*path, "inventory", "part_spacing"),
            f"part_spacing {inv.part_spacing} m is less than a part plus 1 cm ({part_x + 0.01} m)",
        )
    if inv.box_spacing < box_x + 0.01:
        raise doc.error(
            (*path, "inventory", "box_spacing"),
            f"box_spacing {inv.box_spacing} m is less than a box plus 1 cm ({box_x + 0.01} m)",
        )
    need_x = max((n - 1) * inv.part_spacing + part_x, (n - 1) * inv.box_spacing + box_x)
    need_y = layout.ROW_MARGIN + part_y / 2 + 0.02 + box_y + 0.01
    if need_x > table.size[0] or need_y > table.size[1]:
        raise doc.error(
            where,
            f"the inventory table ({table.size[0]} × {table.size[1]} m) cannot hold a row of "
            f"{n} parts and a row of {n} delivered boxes (needs {need_x:.2f} × {need_y:.2f} m)",
            "make the table larger or the spacings smaller",
        )


def _check_cameras(world: World, doc: Document, path: Path_) -> None:
    seen: dict[str, int] = {}
    surfaces = [
        (f"the {name} table", layout.table_rect(name, world.table(name)), world.table(name).height)
        for name in ("inventory", "workspace")
    ]
    surfaces.append(("the storage area", layout.storage_rect(world), world.storage.height))
    room = layout.room_rect(world)
    for i, cam in enumerate(world.cameras):
        where = (*path, "cameras", i)
        if cam.name in seen:
            raise doc.error(
                (*where, "name"),
                f"camera '{cam.name}' is defined twice (also cameras[{seen[cam.name]}])",
                "camera names must be unique",
            )
        seen[cam.name] = i
        if cam.near >= cam.far:
            raise doc.error(
                (*where, "far"), f"far ({cam.far}) must be greater than near ({cam.near})"
            )
        if cam.basis() is None:
            raise doc.error(
                (*where, "up"),
                f"camera '{cam.name}': up {list(cam.up)} is parallel to its view direction "
                "(or target equals position)",
                "an overhead camera needs a horizontal up, e.g. [0, 1, 0]",
            )
        if not room.contains(cam.position[0], cam.position[1]) or cam.position[2] <= 0:
            raise doc.error((*where, "position"), f"camera '{cam.name}' is outside the room")
        if not any(_sees_surface(cam, rect, h) for _, rect, h in surfaces):
            raise doc.error(
                (*where, "target"),
                f"camera '{cam.name}' is looking at nothing: no table or storage area is in "
                "its view",
                "point its target at a table top (check near/far and fov_deg too)",
            )
    for name in REQUIRED_CAMERAS:
        if name not in seen:
            raise doc.error(
                (*path, "cameras"),
                f"there is no '{name}' camera",
                "perception needs an overhead 'inventory' and a 'workspace' camera",
            )


def _sees_surface(cam: CameraSpec, rect: Obstacle2D, height: float, n: int = 5) -> bool:
    """Whether any point of a horizontal rectangle at ``height`` is in the camera's view."""
    c, s = math.cos(rect.yaw), math.sin(rect.yaw)
    for i in range(n):
        for j in range(n):
            dx = (i / (n - 1) - 0.5) * rect.size_x
            dy = (j / (n - 1) - 0.5) * rect.size_y
            point = (rect.cx + c * dx - s * dy, rect.cy + s * dx + c * dy, height)
            if cam.sees(point):
                return True
    return False


def _sub(a: Vec3, b: Vec3) -> Vec3:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(a: Vec3) -> Vec3 | None:
    n = math.sqrt(_dot(a, a))
    if n < 1e-9:
        return None
    return (a[0] / n, a[1] / n, a[2] / n)
