"""Randomised renders of a workshop in pybullet: training data, held-out sets, tests.

:class:`SynthWorkshop` stages what the cameras see and renders it with domain
randomisation. It has two geometries:

- :meth:`SynthWorkshop.of_world` builds the real world's :class:`~agr.worlds.scene.Scene`
  (tables, slots, storage boxes, the worker, the world file's cameras) and stages
  parts in it: the places are exactly the scene's inventory spots, delivered-box
  spots and hotel slots. This is what the shipped weights are trained and measured on.
- ``SynthWorkshop(hotel)`` builds a small stand-alone workshop for hotels that have
  no world file (an inventory table with trays, an assembly board with one slot per
  role, one storage box).

Every random choice comes from the ``numpy.random.Generator`` passed in, so a seed
gives the same images. Randomised per sample (:class:`Randomisation`): which parts
are where (in their inventory spot, in a delivered box, mounted, missing), part
colours jittered within each class, part pose within its place, table and floor
colours, light direction, colour and strength, shadows, camera pose noise (frames
keep the *nominal* camera: a real system only knows its calibration), distractor
objects, and a worker-like arm that partially occludes the view (never more than
``max_occlusion`` of any place). The scene's own part bodies are moved out of sight;
the sample's parts are separate bodies, so its ground truth is the :class:`Truth`.
"""

from __future__ import annotations

import colorsys
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import pybullet as p
from numpy.typing import NDArray

from agr.worlds.hotel import HotelSpec
from agr.worlds.scene import Scene
from agr.worlds.world import World

from .cameras import CameraSpec, Frame, Light, camera_from, jitter_camera, render
from .layout import Layout, Region, pixel_box
from .scene_view import scene_layout

HIDDEN = (0.0, 0.0, -50.0)
Quat = tuple[float, float, float, float]
Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Randomisation:
    """Ranges of the domain randomisation (one preset per data split)."""

    ambient: tuple[float, float] = (0.3, 0.9)
    diffuse: tuple[float, float] = (0.2, 0.7)
    tint: float = 0.3
    """Largest per-channel deviation of the light colour from white."""
    shadow_p: float = 0.3
    colour_jitter: float = 0.06
    """σ of the per-channel jitter of a part's colour (scaled by 0.25 + the channel)."""
    brightness: tuple[float, float] = (0.85, 1.1)
    camera_position_m: float = 0.015
    camera_target_m: float = 0.01
    place_jitter_m: float = 0.012
    yaw_jitter_rad: float = 0.25
    distractors: tuple[int, int] = (0, 5)
    occlusion_p: float = 0.35
    max_occlusion: float = 0.4
    wrong_part_p: float = 0.1
    """Chance that the worker mounted a part of another type in a free slot."""
    in_box_p: float = 0.2
    """Chance that an available part lies in a delivered box rather than in its spot."""
    empty_box_p: float = 0.1
    """Chance per part that an emptied delivered box stands at its drop spot."""
    pixel_noise: float = 4.0
    """σ of the Gaussian pixel noise (0–255 scale) added to renders."""

    @staticmethod
    def train() -> Randomisation:
        return Randomisation()

    @staticmethod
    def heldout() -> Randomisation:
        """Held-out conditions: more clutter, more shadows and occlusion than training."""
        return Randomisation(shadow_p=0.5, distractors=(1, 7), occlusion_p=0.5)

    @staticmethod
    def condition(name: str) -> Randomisation:
        """Named stress conditions for evaluation reports.

        ``nominal``: white light of normal strength, no clutter; ``dim``: weak light;
        ``coloured``: strongly tinted light; ``clutter``: many distractors and the arm.
        """
        base = Randomisation.heldout()
        if name == "nominal":
            return replace(
                base,
                ambient=(0.6, 0.8),
                diffuse=(0.4, 0.6),
                tint=0.03,
                shadow_p=0.0,
                distractors=(0, 0),
                occlusion_p=0.0,
            )
        if name == "dim":
            return replace(base, ambient=(0.3, 0.4), diffuse=(0.2, 0.3), tint=0.05)
        if name == "coloured":
            return replace(base, tint=0.3)
        if name == "clutter":
            return replace(base, distractors=(5, 8), occlusion_p=1.0)
        raise ValueError(f"unknown condition '{name}' (nominal, dim, coloured, clutter)")


CONDITIONS = ("nominal", "dim", "coloured", "clutter")


@dataclass(frozen=True)
class Truth:
    """What is really in the scene of one sample."""

    available: frozenset[str]
    assembled: frozenset[str]
    hotel_type: str
    box_content: str | None
    in_box: frozenset[str] = frozenset()
    """Available parts that lie in a delivered box (the others lie in their spots)."""
    empty_boxes: frozenset[str] = frozenset()
    """Parts whose delivered box stands empty at its drop spot."""


@dataclass
class Sample:
    """The frames of one randomised scene and its ground truth."""

    frames: dict[str, Frame]
    truth: Truth
    light: Light
    meta: dict[str, float] = field(default_factory=dict)


@dataclass
class _BoxView:
    """A storage box the robot camera can look into: bodies, bottom-centre pose, inner size."""

    part: str | None
    bodies: list[int]
    position: Vec3
    yaw: float
    inner: tuple[float, float]


def open_workshop(hotel: HotelSpec, world: World | None = None) -> SynthWorkshop:
    """The world's real scene when there is a world, else the stand-alone workshop."""
    return SynthWorkshop.of_world(world) if world is not None else SynthWorkshop(hotel)


def _quat_yaw(yaw: float) -> Quat:
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def _grid(n: int, cols: int, dx: float, dy: float) -> list[tuple[float, float]]:
    rows = math.ceil(n / cols)
    out = []
    for i in range(n):
        r, c = divmod(i, cols)
        out.append(((c - (cols - 1) / 2.0) * dx, ((rows - 1) / 2.0 - r) * dy))
    return out


def _box(client: int, half: Sequence[float], rgba: Sequence[float], pos: Sequence[float]) -> int:
    vs = p.createVisualShape(
        p.GEOM_BOX, halfExtents=list(half), rgbaColor=list(rgba), physicsClientId=client
    )
    return int(
        p.createMultiBody(
            baseMass=0.0, baseVisualShapeIndex=vs, basePosition=list(pos), physicsClientId=client
        )
    )


def _shape(client: int, kind: int, size: float) -> int:
    grey = [0.5, 0.5, 0.5, 1.0]
    if kind == p.GEOM_BOX:
        vs = p.createVisualShape(
            kind, halfExtents=[size] * 3, rgbaColor=grey, physicsClientId=client
        )
    elif kind == p.GEOM_SPHERE:
        vs = p.createVisualShape(kind, radius=size, rgbaColor=grey, physicsClientId=client)
    else:
        vs = p.createVisualShape(
            kind, radius=size, length=2.5 * size, rgbaColor=grey, physicsClientId=client
        )
    return int(
        p.createMultiBody(
            baseMass=0.0, baseVisualShapeIndex=vs, basePosition=list(HIDDEN), physicsClientId=client
        )
    )


def _region_yaw(region: Region) -> float:
    x, y, z, w = region.orientation
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


class SynthWorkshop:
    """Staged, randomised renders of one hotel's workshop in its own pybullet client.

    :meth:`sample` re-poses and re-colours the same bodies for each sample, which is
    much cheaper than rebuilding. Call :meth:`close` (or use ``with``) when done.
    """

    def __init__(
        self, hotel: HotelSpec, width: int = 320, height: int = 240, world: World | None = None
    ) -> None:
        self.hotel = hotel
        self.width, self.height = width, height
        self.parts = hotel.part_names
        self.roles = list(dict.fromkeys(part.role or part.name for part in hotel.parts))
        self._sizes = {part.name: tuple(part.size) for part in hotel.parts}
        self._colours = {part.name: tuple(part.colour) for part in hotel.parts}
        self._surfaces: list[tuple[int, str]] = []
        self._drop_boxes: dict[str, int] = {}
        self._drop_homes: dict[str, tuple[Vec3, Quat]] = {}
        self._drop_poses: dict[str, tuple[Vec3, float]] = {}
        self._box_wall = 0.008
        self._box_views: list[_BoxView] = []
        self._surface_z: dict[str, float] = {}
        self.scene: Scene | None = None
        self.cameras: dict[str, CameraSpec] = {}
        if world is None:
            self.client = int(p.connect(p.DIRECT))
            self.layout = self._build_standalone()
        else:
            self.layout = self._build_world(world)
        self._build_movables()

    @classmethod
    def of_world(cls, world: World) -> SynthWorkshop:
        """Stage samples in the real scene of a :class:`~agr.worlds.world.World`."""
        return cls(world.hotel, world=world)

    # ---------------------------------------------------------------- building
    def _build_standalone(self) -> Layout:
        c = self.client
        n = len(self.parts)
        cols = max(2, math.ceil(n / 2))
        inv_xy = _grid(n, cols, 0.21, 0.17)
        inv_w = cols * 0.21 + 0.2
        ix, iy, iz = 1.6, 0.0, 0.72
        floor = _box(c, (4.0, 4.0, 0.01), (0.5, 0.5, 0.5, 1), (0.8, 0.8, -0.01))
        self._surfaces += [
            (floor, "floor"),
            (_box(c, (inv_w / 2, 0.3, iz / 2), (0.6, 0.45, 0.3, 1), (ix, iy, iz / 2)), "wood"),
        ]
        for x, y in inv_xy:
            self._surfaces.append(
                (
                    _box(c, (0.08, 0.06, 0.002), (0.8, 0.8, 0.8, 1), (ix + x, iy + y, iz + 0.002)),
                    "light",
                )
            )
        inventory = []
        for name, (x, y) in zip(self.parts, inv_xy, strict=True):
            sx, sy, sz = self._sizes[name]
            inventory.append(
                Region(
                    f"inventory/{name}",
                    "inventory",
                    "inventory",
                    (name,),
                    (ix + x, iy + y, iz + 0.004 + sz / 2),
                    (sx / 2 + 0.01, sy / 2 + 0.01, sz / 2 + 0.004),
                )
            )
        r = len(self.roles)
        rcols = max(2, math.ceil(r / 2))
        slot_xy = _grid(r, rcols, 0.2, 0.17)
        bx, by, bz = 0.0, 0.0, 0.72
        board_w = rcols * 0.2 + 0.16
        rows = math.ceil(r / rcols)
        self._surfaces += [
            (
                _box(c, (board_w / 2 + 0.15, 0.4, bz / 2), (0.55, 0.4, 0.25, 1), (bx, by, bz / 2)),
                "wood",
            ),
            (
                _box(
                    c,
                    (board_w / 2, rows * 0.08 + 0.04, 0.005),
                    (0.75, 0.6, 0.4, 1),
                    (bx, by, bz + 0.005),
                ),
                "board",
            ),
        ]
        slots = []
        for role, (x, y) in zip(self.roles, slot_xy, strict=True):
            members = tuple(pt.name for pt in self.hotel.parts if (pt.role or pt.name) == role)
            sx = max(self._sizes[m][0] for m in members)
            sy = max(self._sizes[m][1] for m in members)
            sz = max(self._sizes[m][2] for m in members)
            slots.append(
                Region(
                    f"slot/{role}",
                    "slot",
                    "workspace",
                    members,
                    (bx + x, by + y, bz + 0.01 + sz / 2),
                    (sx / 2 + 0.01, sy / 2 + 0.01, sz / 2 + 0.005),
                )
            )
        ox, oy, oz = 0.0, 1.6, 0.40
        walls = [
            _box(c, (0.18, 0.13, 0.005), (0.7, 0.55, 0.35, 1), (ox, oy, oz)),
            _box(c, (0.18, 0.005, 0.08), (0.7, 0.55, 0.35, 1), (ox, oy - 0.13, oz + 0.08)),
            _box(c, (0.18, 0.005, 0.08), (0.7, 0.55, 0.35, 1), (ox, oy + 0.13, oz + 0.08)),
            _box(c, (0.005, 0.13, 0.08), (0.7, 0.55, 0.35, 1), (ox - 0.18, oy, oz + 0.08)),
            _box(c, (0.005, 0.13, 0.08), (0.7, 0.55, 0.35, 1), (ox + 0.18, oy, oz + 0.08)),
        ]
        self._box_views.append(_BoxView(None, walls, (ox, oy, oz + 0.005), 0.0, (0.17, 0.12)))
        height = max(0.55, 0.21 * cols * 0.75)
        w, h = self.width, self.height
        self.cameras = {
            "inventory": CameraSpec(
                "inventory",
                (ix, iy - 0.02, iz + height),
                (ix, iy, iz),
                (0.0, 1.0, 0.0),
                w,
                h,
                60.0,
                0.05,
                3.0,
            ),
            "workspace": CameraSpec(
                "workspace",
                (bx, by - 0.32, bz + 0.5),
                (bx, by + 0.02, bz),
                (0.0, 0.0, 1.0),
                w,
                h,
                60.0,
                0.05,
                3.0,
            ),
        }
        return Layout(tuple(inventory), tuple(slots))

    def _build_world(self, world: World) -> Layout:
        scene = Scene(world)
        self.scene = scene
        self.client = scene.client
        c = self.client
        for name in self.parts:
            for body in scene.part_bodies(name):
                p.resetBasePositionAndOrientation(
                    body, list(HIDDEN), [0, 0, 0, 1], physicsClientId=c
                )
        self._surfaces.append((scene.floor, "floor"))
        self._surfaces += [(b, "wood") for b in scene.tables.values()]
        self._surfaces += [(b, "light") for b in scene.slot_markers.values()]
        self._surfaces += [(b, "wall") for b in scene.walls]
        for name, spec in scene.cameras.items():
            self.cameras[name] = camera_from(spec)
        shape = world.storage.box
        self._box_wall = shape.wall
        inner = (shape.size[0] / 2 - shape.wall, shape.size[1] / 2 - shape.wall)
        layout = scene_layout(scene)
        for name in scene.box_parts():
            box = scene.box_body(name)
            self._drop_boxes[name] = box
            home = scene.storage_home_pose(name)
            self._drop_homes[name] = (home.position, home.orientation)
            self._box_views.append(_BoxView(name, [box], home.position, home.yaw, inner))
            drop = scene.inventory_drop_pose(name)
            self._drop_poses[name] = (drop.position, drop.yaw)
            self._surface_z[f"inventory/{name}/box"] = drop.z
        return layout

    def _build_movables(self) -> None:
        c = self.client

        def slab(name: str) -> int:
            half = [s / 2 for s in self._sizes[name]]
            return _box(c, half, (*self._colours[name], 1), HIDDEN)

        self.inv_bodies = {name: slab(name) for name in self.parts}
        self.slot_bodies = {name: slab(name) for name in self.parts}
        self.drop_pieces = {name: slab(name) for name in self._drop_boxes}
        self.box_pieces = {name: [slab(name) for _ in range(2)] for name in self.parts}
        kinds = [p.GEOM_BOX, p.GEOM_SPHERE, p.GEOM_CYLINDER] * 3
        self.distractors = [_shape(c, k, 0.025) for k in kinds]
        arm_vs = p.createVisualShape(
            p.GEOM_CAPSULE,
            radius=0.045,
            length=0.45,
            rgbaColor=[0.85, 0.65, 0.5, 1],
            physicsClientId=c,
        )
        self.arm = int(
            p.createMultiBody(
                baseMass=0.0,
                baseVisualShapeIndex=arm_vs,
                basePosition=list(HIDDEN),
                physicsClientId=c,
            )
        )

    def close(self) -> None:
        """Disconnect the pybullet client (idempotent)."""
        if self.scene is not None:
            self.scene.close()
            self.scene = None
            self.client = -1
        elif self.client >= 0:
            p.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> SynthWorkshop:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ---------------------------------------------------------------- sampling
    def _place(self, body: int, pos: Sequence[float], quat: Sequence[float]) -> None:
        p.resetBasePositionAndOrientation(body, list(pos), list(quat), physicsClientId=self.client)

    def _hide(self, body: int) -> None:
        self._place(body, HIDDEN, (0, 0, 0, 1))

    def _colour(self, body: int, rgb: Sequence[float] | NDArray[np.float64]) -> None:
        rgba = [float(rgb[0]), float(rgb[1]), float(rgb[2]), 1.0]
        p.changeVisualShape(body, -1, rgbaColor=rgba, physicsClientId=self.client)
        for link in range(p.getNumJoints(body, physicsClientId=self.client)):
            p.changeVisualShape(body, link, rgbaColor=rgba, physicsClientId=self.client)

    def _part_colour(self, name: str, rng: np.random.Generator, cfg: Randomisation) -> list[float]:
        base = np.asarray(self._colours[name])
        # channel noise grows with the channel, so dark classes (black) stay dark and hue-less
        noise = rng.normal(0.0, cfg.colour_jitter, 3) * (0.25 + base)
        rgb = base * rng.uniform(*cfg.brightness) + noise
        return [float(v) for v in np.clip(rgb, 0.0, 1.0)]

    def random_truth(self, rng: np.random.Generator, cfg: Randomisation) -> Truth:
        """A plausible scene state: a partial hotel of a random type and a random inventory."""
        types = self.hotel.type_names
        hotel_type = types[int(rng.integers(len(types)))]
        own = list(self.hotel.types[hotel_type])
        slot_roles = {r.name.removeprefix("slot/") for r in self.layout.slots}
        filled: dict[str, str] = {}
        for name in own:
            role = self.hotel.parts[self.hotel.index(name)].role or name
            if role in slot_roles and role not in filled and rng.random() < 0.5:
                filled[role] = name
        if rng.random() < cfg.wrong_part_p:
            others = [n for n in self.parts if n not in own]
            if others:
                name = others[int(rng.integers(len(others)))]
                role = self.hotel.parts[self.hotel.index(name)].role or name
                if role in slot_roles:
                    filled.setdefault(role, name)
        assembled = frozenset(filled.values())
        available = frozenset(n for n in self.parts if n not in assembled and rng.random() < 0.5)
        # iterate in part order, never over a set: set order changes between processes
        boxed = frozenset(
            n
            for n in self.parts
            if n in available and n in self._drop_boxes and rng.random() < cfg.in_box_p
        )
        empty = frozenset(
            n for n in self._drop_boxes if n not in boxed and rng.random() < cfg.empty_box_p
        )
        box = None if rng.random() < 0.12 else self.parts[int(rng.integers(len(self.parts)))]
        return Truth(available, assembled, hotel_type, box, boxed, empty)

    def _light(self, rng: np.random.Generator, cfg: Randomisation) -> Light:
        az = rng.uniform(0, 2 * math.pi)
        el = rng.uniform(math.radians(35), math.radians(90))
        direction = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))
        tint = np.clip(1.0 + rng.uniform(-cfg.tint, cfg.tint, 3), 0.0, 1.5)
        return Light(
            direction=(float(direction[0]), float(direction[1]), float(direction[2])),
            colour=(float(tint[0]), float(tint[1]), float(tint[2])),
            ambient=float(rng.uniform(*cfg.ambient)),
            diffuse=float(rng.uniform(*cfg.diffuse)),
            specular=float(rng.uniform(0.0, 0.3)),
            shadow=bool(rng.random() < cfg.shadow_p),
        )

    def _pose_in(
        self, region: Region, rng: np.random.Generator, cfg: Randomisation, size: Sequence[float]
    ) -> tuple[list[float], Quat]:
        cx, cy, _ = region.center
        j = cfg.place_jitter_m
        z = region.center[2] - region.half_extents[2] + 0.002 + size[2] / 2
        pos = [cx + float(rng.uniform(-j, j)), cy + float(rng.uniform(-j, j)), z]
        yaw = _region_yaw(region) + float(rng.uniform(-cfg.yaw_jitter_rad, cfg.yaw_jitter_rad))
        if rng.random() < 0.5:
            yaw += math.pi
        return pos, _quat_yaw(yaw)

    def _recolour_surfaces(self, rng: np.random.Generator) -> None:
        light_v = float(rng.uniform(0.6, 0.95))
        for body, material in self._surfaces:
            if material == "floor":
                grey = float(rng.uniform(0.25, 0.75))
                self._colour(body, np.clip(grey + rng.normal(0, 0.05, 3), 0, 1))
            elif material == "wood":
                self._colour(
                    body,
                    colorsys.hsv_to_rgb(
                        rng.uniform(0.05, 0.12), rng.uniform(0.1, 0.55), rng.uniform(0.35, 0.8)
                    ),
                )
            elif material == "board":
                self._colour(
                    body,
                    colorsys.hsv_to_rgb(
                        rng.uniform(0.05, 0.13), rng.uniform(0.2, 0.5), rng.uniform(0.6, 0.85)
                    ),
                )
            elif material == "light":
                self._colour(body, (light_v, light_v, light_v * float(rng.uniform(0.9, 1.0))))
            else:  # walls
                v = float(rng.uniform(0.6, 0.9))
                self._colour(body, (v, v * 0.98, v * 0.92))

    def _apply(self, truth: Truth, rng: np.random.Generator, cfg: Randomisation) -> _BoxView:
        self._recolour_surfaces(rng)
        for region in self.layout.inventory:
            name = region.parts[0]
            if region.in_box:
                self._apply_drop_box(region, name, truth, rng, cfg)
                continue
            body = self.inv_bodies[name]
            if name in truth.available and name not in truth.in_box:
                pos, quat = self._pose_in(region, rng, cfg, self._sizes[name])
                self._place(body, pos, quat)
                self._colour(body, self._part_colour(name, rng, cfg))
            else:
                self._hide(body)
        for name, body in self.slot_bodies.items():
            slot = self.layout.slot_of(name)
            if name in truth.assembled and slot is not None:
                pos, quat = self._pose_in(slot, rng, cfg, self._sizes[name])
                self._place(body, pos, quat)
                self._colour(body, self._part_colour(name, rng, cfg))
            else:
                self._hide(body)
        view = self._apply_box_view(truth, rng, cfg)
        self._apply_distractors(rng, cfg)
        return view

    def _box_colour(self, rng: np.random.Generator) -> tuple[float, float, float]:
        return colorsys.hsv_to_rgb(
            rng.uniform(0.0, 1.0), rng.uniform(0.1, 0.6), rng.uniform(0.3, 0.8)
        )

    def _apply_drop_box(
        self, region: Region, name: str, truth: Truth, rng: np.random.Generator, cfg: Randomisation
    ) -> None:
        box, piece = self._drop_boxes[name], self.drop_pieces[name]
        full = name in truth.in_box
        (x, y, z), yaw = self._drop_poses[name]
        if full or name in truth.empty_boxes:
            yaw += float(rng.uniform(-0.05, 0.05))
            self._place(box, [x, y, z], _quat_yaw(yaw))
            self._colour(box, self._box_colour(rng))
        else:
            home, quat = self._drop_homes[name]
            self._place(box, home, quat)
        if full:
            sx, sy, sz = self._sizes[name]
            c, s = math.cos(yaw), math.sin(yaw)
            lx = float(rng.uniform(-1, 1)) * max(region.half_extents[0] - sx / 2, 0.0)
            ly = float(rng.uniform(-1, 1)) * max(region.half_extents[1] - sy / 2, 0.0)
            piece_yaw = yaw + float(rng.uniform(-0.2, 0.2)) + (math.pi if rng.random() < 0.5 else 0)
            self._place(
                piece,
                [x + c * lx - s * ly, y + s * lx + c * ly, z + self._box_wall + sz / 2 + 0.001],
                _quat_yaw(piece_yaw),
            )
            self._colour(piece, self._part_colour(name, rng, cfg))
        else:
            self._hide(piece)

    def _apply_box_view(
        self, truth: Truth, rng: np.random.Generator, cfg: Randomisation
    ) -> _BoxView:
        free = [
            v
            for v in self._box_views
            if v.part is None or (v.part not in truth.in_box and v.part not in truth.empty_boxes)
        ]
        view = free[int(rng.integers(len(free)))]
        if view.part is not None:
            self._place(view.bodies[0], view.position, _quat_yaw(view.yaw))
        colour = self._box_colour(rng)
        for body in view.bodies:
            self._colour(body, colour)
        c, s = math.cos(view.yaw), math.sin(view.yaw)
        for name, pieces in self.box_pieces.items():
            count = int(rng.integers(1, len(pieces) + 1)) if name == truth.box_content else 0
            for k, body in enumerate(pieces):
                if k >= count:
                    self._hide(body)
                    continue
                sx, sy, sz = self._sizes[name]
                lx = float(rng.uniform(-1, 1)) * max(view.inner[0] - sx / 2, 0.0)
                ly = float(rng.uniform(-1, 1)) * max(view.inner[1] - sy / 2, 0.0)
                x = view.position[0] + c * lx - s * ly
                y = view.position[1] + s * lx + c * ly
                z = view.position[2] + self._box_wall + sz * (k + 0.5) + 0.001
                yaw = view.yaw + float(rng.uniform(-0.3, 0.3)) + (math.pi if k else 0.0)
                self._place(body, [x, y, z], _quat_yaw(yaw))
                self._colour(body, self._part_colour(name, rng, cfg))
        return view

    def robot_camera(self, view: _BoxView, rng: np.random.Generator | None = None) -> CameraSpec:
        """The robot's wrist camera above a storage box, looking down into it.

        The arm brings the camera 0.40–0.50 m above the box bottom (random when ``rng``
        is given), the image's up along the box's long axis.
        """
        h = 0.45 if rng is None else float(rng.uniform(0.40, 0.50))
        x, y, z = view.position
        up = (math.cos(view.yaw), math.sin(view.yaw), 0.0)
        return CameraSpec(
            "robot", (x, y, z + h), (x, y, z), up, self.width, self.height, 60.0, 0.02, 3.0
        )

    def _apply_distractors(self, rng: np.random.Generator, cfg: Randomisation) -> None:
        count = int(rng.integers(cfg.distractors[0], cfg.distractors[1] + 1))
        order = rng.permutation(len(self.distractors))
        regions = [*self.layout.inventory, *self.layout.slots]
        for k, idx in enumerate(order):
            body = self.distractors[int(idx)]
            if k >= count:
                self._hide(body)
                continue
            anchor = regions[int(rng.integers(len(regions)))]
            hx, hy = anchor.half_extents[0], anchor.half_extents[1]
            reach = max(hx, hy) + 0.06
            dx = dy = 0.0
            for _ in range(10):  # beside a place, not on top of its middle
                dx, dy = rng.uniform(-reach, reach), rng.uniform(-reach, reach)
                if abs(dx) > hx + 0.01 or abs(dy) > hy + 0.01:
                    break
            base = self._surface_z.get(anchor.name, anchor.center[2] - anchor.half_extents[2])
            self._place(
                body,
                [anchor.center[0] + dx, anchor.center[1] + dy, base + 0.027],
                _quat_yaw(float(rng.uniform(0, math.pi))),
            )
            h, s, v = rng.uniform(0, 1), rng.uniform(0.0, 1.0), rng.uniform(0.1, 1.0)
            self._colour(body, colorsys.hsv_to_rgb(h, s, v))

    def _place_arm(self, camera: str, rng: np.random.Generator, cfg: Randomisation) -> bool:
        """Put the worker's arm into the view of ``camera``; False when not this time."""
        regions = [r for r in (*self.layout.inventory, *self.layout.slots) if r.camera == camera]
        if not regions or rng.random() >= cfg.occlusion_p:
            self._hide(self.arm)
            return False
        anchor = regions[int(rng.integers(len(regions)))]
        yaw = float(rng.uniform(0, 2 * math.pi))
        reach = float(rng.uniform(0.08, 0.22))
        hx = anchor.center[0] + math.cos(yaw) * reach
        hy = anchor.center[1] + math.sin(yaw) * reach
        z = anchor.center[2] + float(rng.uniform(0.12, 0.3))
        # the capsule's axis is its local z: lay it horizontal along the yaw direction
        q = p.getQuaternionFromEuler([0.0, math.pi / 2, yaw], physicsClientId=self.client)
        self._place(self.arm, [hx, hy, z], q)
        self._colour(
            self.arm,
            colorsys.hsv_to_rgb(
                rng.uniform(0.0, 1.0), rng.uniform(0.1, 0.7), rng.uniform(0.3, 0.9)
            ),
        )
        return True

    def _occlusion(self, frame: Frame, regions: Sequence[Region]) -> float:
        """Largest fraction of a place's image box covered by the arm (segmentation)."""
        assert frame.segmentation is not None
        worst = 0.0
        for region in regions:
            box = pixel_box(region, frame.camera, margin=0.0)
            if box is None:
                continue
            x0, y0, x1, y1 = box
            patch = frame.segmentation[y0:y1, x0:x1]
            worst = max(worst, float(np.mean(patch == self.arm)))
        return worst

    def _render(
        self, nominal: CameraSpec, light: Light, rng: np.random.Generator, cfg: Randomisation
    ) -> Frame:
        regions = [
            r for r in (*self.layout.inventory, *self.layout.slots) if r.camera == nominal.name
        ]
        shot = jitter_camera(nominal, rng, cfg.camera_position_m, cfg.camera_target_m)
        arm = self._place_arm(nominal.name, rng, cfg)
        frame = render(self.client, shot, light, segmentation=arm)
        if arm and self._occlusion(replace(frame, camera=shot), regions) > cfg.max_occlusion:
            self._hide(self.arm)
            frame = render(self.client, shot, light)
        self._hide(self.arm)
        rgb = frame.rgb.astype(np.float32)
        if cfg.pixel_noise > 0:
            rgb += rng.normal(0.0, cfg.pixel_noise, rgb.shape).astype(np.float32)
        out = np.clip(rgb, 0, 255).astype(np.uint8)
        return Frame(nominal, out, frame.depth, None)

    def sample(
        self,
        rng: np.random.Generator,
        cfg: Randomisation | None = None,
        cameras: Sequence[str] = ("inventory", "workspace", "robot"),
        truth: Truth | None = None,
    ) -> Sample:
        """One randomised scene (``truth`` random unless given), rendered by ``cameras``."""
        cfg = cfg or Randomisation.train()
        truth = truth or self.random_truth(rng, cfg)
        view = self._apply(truth, rng, cfg)
        light = self._light(rng, cfg)
        frames = {}
        for name in cameras:
            spec = self.robot_camera(view, rng) if name == "robot" else self.cameras[name]
            frames[name] = self._render(spec, light, rng, cfg)
        return Sample(frames, truth, light)
