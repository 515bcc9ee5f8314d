"""The 3D view: the world file's workshop and the robot, mirrored into viser's scene once.

Everything static (room, tables, slots, storage rack) and every body that moves
(parts, storage boxes, the worker, the robot's links) is added once, when the
dashboard starts; after that :meth:`SceneView.update_poses` only sets positions,
orientations and joint angles, so a pose update is a few bytes per body and a new
browser tab gets the scene from viser's own state.

Body names in ``poses`` events are the runner's: ``robot`` (the base link's frame),
``part/NAME/K`` (copy K of a part, in the order the scene creates them: the inventory
copy first, then those in the box) and ``box/NAME`` (a storage box, its bottom's
centre); ``worker`` moves the worker. Joint names are the URDF's.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Final

import numpy as np
import viser
import viser.transforms as vtf

from agr.worlds import layout
from agr.worlds.geometry import Pose2D
from agr.worlds.world import CameraSpec, World

from .urdf import Joint, Robot, Vec3, Visual, quat_from_axis_angle, quat_from_rpy, wxyz_from_xyzw

RGB = tuple[int, int, int]
FLOOR: Final[RGB] = (150, 150, 140)
WALL: Final[RGB] = (210, 205, 190)
RACK: Final[RGB] = (90, 90, 97)
SLOT: Final[RGB] = (235, 235, 230)
PATH: Final[RGB] = (30, 55, 153)
GOAL: Final[RGB] = (255, 60, 200)
CAMERA: Final[RGB] = (20, 20, 20)
CARRIED: Final[RGB] = (255, 140, 0)
TARGET: Final[RGB] = (0, 200, 255)
IN_HAND: Final[RGB] = (255, 0, 0)


ROBOT_CAMERA_LINK: Final = "camera_link"
"""The URDF link of the robot's head camera (looking along its +x, +z up)."""
_OPTICAL = vtf.SO3.from_matrix(
    np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]], dtype=np.float64)
).wxyz
LINK_TO_OPTICAL: Final = (
    float(_OPTICAL[0]),
    float(_OPTICAL[1]),
    float(_OPTICAL[2]),
    float(_OPTICAL[3]),
)
"""Rotation from a robotics camera frame (+x forward, +z up) to viser's (+z fwd, +y down)."""


def rgb(colour: Sequence[float]) -> RGB:
    """0–255 RGB of a colour in [0, 1]."""
    return (round(colour[0] * 255), round(colour[1] * 255), round(colour[2] * 255))


def yaw_wxyz(yaw: float) -> tuple[float, float, float, float]:
    return (math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2))


def camera_wxyz(cam: CameraSpec) -> tuple[float, float, float, float] | None:
    """Orientation of a camera in viser's (OpenCV) convention: +z forward, +y down."""
    basis = cam.basis()
    if basis is None:
        return None
    forward, right, up = basis
    matrix = np.array([right, [-u for u in up], forward], dtype=np.float64).T
    wxyz = vtf.SO3.from_matrix(matrix).wxyz
    return (float(wxyz[0]), float(wxyz[1]), float(wxyz[2]), float(wxyz[3]))


@functools.lru_cache(maxsize=64)
def _mesh(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, faces) of a mesh file, loaded once per process (meshes are large)."""
    import trimesh

    mesh = trimesh.load(str(path), force="mesh")
    if not isinstance(mesh, trimesh.Trimesh):
        raise ValueError(f"{path}: not a triangle mesh")
    mesh.merge_vertices()
    return (
        np.asarray(mesh.vertices, dtype=np.float32),
        np.asarray(mesh.faces, dtype=np.uint32),
    )


@dataclass
class _JointNode:
    joint: Joint
    handle: viser.FrameHandle


class SceneView:
    """The scene of one world in a viser server; call it from the dashboard's thread."""

    def __init__(self, server: viser.ViserServer, world: World, robot: Robot | None) -> None:
        self.server = server
        self.world = world
        self.scene = server.scene
        self.bodies: dict[str, viser.SceneNodeHandle] = {}
        """Moving bodies by their name in ``poses`` events."""
        self.joints: dict[str, _JointNode] = {}
        self._sent: dict[str, tuple[float, ...]] = {}
        self._sent_joints: dict[str, float] = {}
        self._path: viser.SceneNodeHandle | None = None
        self._goal: viser.SceneNodeHandle | None = None
        self._base_goal: viser.SceneNodeHandle | None = None
        self.labels: dict[str, viser.LabelHandle] = {}
        """Scene labels by node name: one per part, storage box and slot."""
        self._marks: dict[str, tuple[str | None, viser.SceneNodeHandle | None]] = {}
        self.scene.set_up_direction("+z")
        self._room()
        self._tables()
        self._slots()
        self._storage()
        self._parts()
        self._worker()
        self._cameras()
        self._robot(robot)
        self._initial = {
            name: (tuple(h.position), tuple(h.wxyz)) for name, h in self.bodies.items()
        }
        self._markable = {f"/boxes/{b.part}" for b in world.storage.boxes} | {
            f"/parts/{name}" for name in self.bodies if name in world.hotel.part_names
        }

    # -- static things --------------------------------------------------------------------

    def _box(
        self, name: str, size: Vec3, colour: RGB, xyz: Vec3, wxyz: tuple[float, ...] = (1, 0, 0, 0)
    ) -> viser.BoxHandle:
        return self.scene.add_box(
            name,
            color=colour,
            dimensions=size,
            position=xyz,
            wxyz=(wxyz[0], wxyz[1], wxyz[2], wxyz[3]),
        )

    def _room(self) -> None:
        w = self.world
        sx, sy = w.room.size
        self._box("/world/floor", (sx + 0.4, sy + 0.4, 0.02), FLOOR, (0.0, 0.0, -0.01))
        h = w.room.walls.height
        if h > 0:
            for rect in layout.wall_rects(w):
                self._box(
                    f"/world/walls/{rect.name}",
                    (rect.size_x, rect.size_y, h),
                    WALL,
                    (rect.cx, rect.cy, h / 2),
                    yaw_wxyz(rect.yaw),
                )

    def _table(
        self, name: str, size: tuple[float, float], height: float, colour: RGB, pose: Pose2D
    ) -> None:
        frame = f"/world/{name}"
        self.scene.add_frame(
            frame, show_axes=False, position=(pose.x, pose.y, 0.0), wxyz=yaw_wxyz(pose.yaw)
        )
        top, leg = 0.04, 0.05
        sx, sy = size
        self._box(f"{frame}/top", (sx, sy, top), colour, (0.0, 0.0, height - top / 2))
        for i, (kx, ky) in enumerate(((-1, -1), (-1, 1), (1, -1), (1, 1))):
            self._box(
                f"{frame}/leg{i}",
                (leg, leg, height - top),
                colour,
                (kx * (sx / 2 - leg), ky * (sy / 2 - leg), (height - top) / 2),
            )

    def _tables(self) -> None:
        for name in ("inventory", "workspace"):
            t = self.world.table(name)
            self._table(f"table_{name}", t.size, t.height, rgb(t.colour), t.pose.planar())
        s = self.world.storage
        if s.height > 0:
            self._table("rack", s.size, s.height, RACK, s.pose.planar())

    def _slots(self) -> None:
        w = self.world
        top = w.tables.workspace.height
        for role in w.slots:
            sizes = [q.size for q in w.hotel.parts if q.role == role]
            sx = max((s[0] for s in sizes), default=0.1) + 0.02
            sy = max((s[1] for s in sizes), default=0.1) + 0.02
            spot = layout.slot_spot(w, role)
            self._box(
                f"/world/slots/{role}",
                (sx, sy, 0.002),
                SLOT,
                (spot.x, spot.y, top + 0.001),
                yaw_wxyz(spot.yaw),
            )
            self._label(f"/world/slots/{role}/label", f"slot {role}", (0.0, 0.0, 0.01), 0.6)

    def _storage(self) -> None:
        w = self.world
        shape = w.storage.box
        sx, sy, sz = shape.size
        wall = shape.wall
        colour = rgb(shape.colour)
        for box in w.storage.boxes:
            home = layout.box_home(w, box)
            name = f"/boxes/{box.part}"
            self.bodies[f"box:{box.part}"] = self.scene.add_frame(
                name,
                show_axes=False,
                position=(home.x, home.y, w.storage.height),
                wxyz=yaw_wxyz(home.yaw),
            )
            self._box(f"{name}/bottom", (sx, sy, wall), colour, (0.0, 0.0, wall / 2))
            for k in (-1, 1):
                self._box(
                    f"{name}/end{k}", (wall, sy, sz), colour, (k * (sx - wall) / 2, 0.0, sz / 2)
                )
                self._box(
                    f"{name}/side{k}",
                    (sx - 2 * wall, wall, sz),
                    colour,
                    (0.0, k * (sy - wall) / 2, sz / 2),
                )
            handle = shape.handle
            self._box(
                f"{name}/bar",
                (handle.width, sy, handle.thickness),
                colour,
                (0.0, 0.0, sz + handle.rise),
            )
            self._label(f"{name}/label", f"box {box.part}", (0.0, 0.0, sz + 0.12), 0.7)
            part = w.hotel.parts[w.hotel.index(box.part)]
            self._box(
                f"{name}/tag",
                (sx * 0.5, 0.004, sz * 0.5),
                rgb(part.colour),
                (0.0, -sy / 2 - 0.002, sz / 2),
            )

    def _parts(self) -> None:
        w = self.world
        top = w.tables.inventory.height
        for part in w.hotel.parts:
            copies: list[tuple[float, float, float, float]] = []
            half = part.size[2] / 2
            if part.name in w.inventory.parts:
                spot = layout.part_spot(w, part.name)
                copies.append((spot.x, spot.y, top + half, spot.yaw))
            try:
                box = w.box(part.name)
            except KeyError:
                box = None
            if box is not None:
                home = layout.box_home(w, box)
                for k in range(box.count):
                    z = w.storage.height + w.storage.box.wall + (k + 0.5) * part.size[2]
                    copies.append((home.x, home.y, z, home.yaw))
            for k, (x, y, z, yaw) in enumerate(copies):
                key = part.name if k == 0 else f"{part.name}@{k}"
                self.bodies[key] = self._box(
                    f"/parts/{key}", part.size, rgb(part.colour), (x, y, z), yaw_wxyz(yaw)
                )
            if copies:  # one label per part, on its first copy (it moves with it)
                self._label(f"/parts/{part.name}/label", part.name, (0.0, 0.0, half + 0.05), 0.7)

    def _worker(self) -> None:
        spec = self.world.worker
        height = spec.height
        leg_h, torso_h, head_r = 0.47 * height, 0.33 * height, 0.07 * height
        pose = spec.pose
        frame = self.scene.add_frame(
            "/worker", show_axes=False, position=(pose.x, pose.y, 0.0), wxyz=yaw_wxyz(pose.yaw)
        )
        self.bodies["worker"] = frame
        trousers, shirt, skin = (38, 51, 89), (51, 115, 179), (217, 173, 140)
        self._box("/worker/legs", (0.2, 0.36, leg_h), trousers, (0.0, 0.0, leg_h / 2))
        self._box("/worker/torso", (0.22, 0.4, torso_h), shirt, (0.0, 0.0, leg_h + torso_h / 2))
        for k in (-1, 1):
            self._box(
                f"/worker/arm{k}",
                (0.09, 0.09, torso_h * 0.9),
                shirt,
                (0.05, k * 0.245, leg_h + torso_h * 0.5),
            )
        self.scene.add_icosphere(
            "/worker/head", radius=head_r, color=skin, position=(0.0, 0.0, leg_h + torso_h + head_r)
        )

    def _cameras(self) -> None:
        for cam in self.world.cameras:
            wxyz = camera_wxyz(cam)
            if wxyz is None:
                continue
            self.scene.add_camera_frustum(
                f"/cameras/{cam.name}",
                fov=math.radians(cam.fov_deg),
                aspect=cam.width / cam.height,
                scale=0.25,
                color=CAMERA,
                position=cam.position,
                wxyz=wxyz,
            )
            self.scene.add_label(f"/cameras/{cam.name}/label", cam.name, position=(0.0, 0.0, 0.0))

    # -- the robot ------------------------------------------------------------------------

    def _robot(self, robot: Robot | None) -> None:
        start = self.world.robot.start
        base = self.scene.add_frame(
            "/robot", show_axes=False, position=(start.x, start.y, 0.0), wxyz=yaw_wxyz(start.yaw)
        )
        self.bodies["robot"] = base
        if robot is None:
            fx, fy = self.world.robot.footprint
            self._box("/robot/base", (fx, fy, 0.4), (64, 69, 77), (0.0, 0.0, 0.2))
            return
        self._link(robot, robot.root, "/robot", set())

    def _link(self, robot: Robot, link: str, path: str, seen: set[str]) -> None:
        if link in seen:
            return
        seen.add(link)
        for i, visual in enumerate(robot.visuals.get(link, ())):
            self._visual(f"{path}/v{i}", visual)
        if link == ROBOT_CAMERA_LINK:
            self.scene.add_camera_frustum(
                f"{path}/frustum",
                fov=math.radians(60.0),
                aspect=4 / 3,
                scale=0.15,
                color=CAMERA,
                wxyz=LINK_TO_OPTICAL,
            )
        for joint in robot.children(link):
            origin = f"{path}/{joint.name}"
            self.scene.add_frame(
                origin, show_axes=False, position=joint.xyz, wxyz=quat_from_rpy(joint.rpy)
            )
            moving = self.scene.add_frame(f"{origin}/q", show_axes=False)
            if joint.type != "fixed":
                self.joints[joint.name] = _JointNode(joint, moving)
            self._link(robot, joint.child, f"{origin}/q", seen)

    def _visual(self, name: str, v: Visual) -> None:
        colour = rgb(v.rgba)
        wxyz = quat_from_rpy(v.rpy)
        if v.geometry == "box":
            self._box(name, v.size, colour, v.xyz, wxyz)
        elif v.geometry == "cylinder":
            self.scene.add_cylinder(
                name, radius=v.size[0], height=v.size[1], color=colour, position=v.xyz, wxyz=wxyz
            )
        elif v.geometry == "sphere":
            self.scene.add_icosphere(
                name, radius=v.size[0], color=colour, position=v.xyz, wxyz=wxyz
            )
        elif v.geometry == "mesh" and v.mesh is not None and v.mesh.exists():
            vertices, faces = _mesh(v.mesh)
            self.scene.add_mesh_simple(
                name,
                vertices * np.asarray(v.scale, dtype=np.float32),
                faces,
                color=colour,
                position=v.xyz,
                wxyz=wxyz,
            )

    def _label(self, name: str, text: str, position: Vec3, scale: float = 1.0) -> None:
        self.labels[name] = self.scene.add_label(
            name, text, position=position, font_screen_scale=scale
        )

    # -- updates --------------------------------------------------------------------------

    def highlight(self, *, carried: str | None, target: str | None, in_hand: str | None) -> None:
        """Mark the box the robot carries, the box it is after and the worker's part in hand
        (a coloured ball above each; moved only when one changes)."""
        wanted = {
            "carried": (f"/boxes/{carried}" if carried else None, CARRIED, 0.35),
            "target": (f"/boxes/{target}" if target and target != carried else None, TARGET, 0.3),
            "in_hand": (f"/parts/{in_hand}" if in_hand else None, IN_HAND, 0.12),
        }
        for role, (wanted_parent, colour, height) in wanted.items():
            parent = wanted_parent if wanted_parent in self._markable else None
            current, old = self._marks.get(role, (None, None))
            if current == parent:
                continue
            if old is not None:
                old.remove()
            self._marks.pop(role, None)
            if parent is None:
                continue
            handle = self.scene.add_icosphere(
                f"{parent}/{role}_mark", radius=0.045, color=colour, position=(0.0, 0.0, height)
            )
            self._marks[role] = (parent, handle)

    def views(self) -> dict[str, tuple[Vec3, Vec3]]:
        """Camera presets: name → (eye, look-at); ``FOLLOW`` follows the robot instead."""
        w = self.world
        ws, inv, st = w.tables.workspace, w.tables.inventory, w.storage.pose
        return {
            "overview": ((-1.0, -8.0, 6.5), (-0.6, -0.6, 0.4)),
            "workspace": (
                (ws.pose.x - 1.6, ws.pose.y - 1.6, ws.height + 1.6),
                (ws.pose.x, ws.pose.y, ws.height),
            ),
            "inventory": (
                (inv.pose.x - 1.4, inv.pose.y - 1.4, inv.height + 1.4),
                (inv.pose.x, inv.pose.y, inv.height),
            ),
            "storage": ((st.x - 2.0, st.y - 2.5, 2.5), (st.x, st.y, w.storage.height)),
        }

    def follow_view(self, robot: Sequence[float]) -> tuple[Vec3, Vec3]:
        """The follow-cam: behind and above the robot's base, looking at it."""
        x, y = float(robot[0]), float(robot[1])
        qx, qy, qz, qw = (float(v) for v in robot[3:7])
        yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
        eye = (x - 2.2 * math.cos(yaw), y - 2.2 * math.sin(yaw), 1.8)
        return eye, (x, y, 0.5)

    def marked(self) -> dict[str, str]:
        """What is highlighted now: role (carried, target, in_hand) → node path."""
        return {role: parent for role, (parent, _) in self._marks.items() if parent}

    def reset_poses(self) -> None:
        """Put every body back where the world file has it and the joints at zero (a
        replay seeking back to before the first pose update)."""
        for name, (position, wxyz) in self._initial.items():
            handle = self.bodies[name]
            handle.position = (position[0], position[1], position[2])
            handle.wxyz = (wxyz[0], wxyz[1], wxyz[2], wxyz[3])
        for node in self.joints.values():
            node.handle.position = (0.0, 0.0, 0.0)
            node.handle.wxyz = (1.0, 0.0, 0.0, 0.0)
        self._sent.clear()
        self._sent_joints.clear()

    def update_poses(
        self, bodies: Mapping[str, Sequence[float]], joints: Mapping[str, float]
    ) -> None:
        """Move bodies (``[x, y, z, qx, qy, qz, qw]``) and joints; unknown names are skipped.

        Only what moved since the last call is sent to the browsers.
        """
        for name, pose in bodies.items():
            handle = self.bodies.get(name)
            if handle is None:
                handle = self.bodies.get(_alias(name))
            key = tuple(float(v) for v in pose[:7])
            if handle is None or len(key) < 7 or self._sent.get(name) == key:
                continue
            self._sent[name] = key
            handle.position = (key[0], key[1], key[2])
            handle.wxyz = wxyz_from_xyzw(key[3:7])
        for name, value in joints.items():
            node = self.joints.get(name)
            if node is None or self._sent_joints.get(name) == value:
                continue
            self._sent_joints[name] = value
            j = node.joint
            if j.type == "prismatic":
                node.handle.position = (j.axis[0] * value, j.axis[1] * value, j.axis[2] * value)
            else:
                node.handle.wxyz = quat_from_axis_angle(j.axis, value)

    def update_plan(
        self,
        points: Sequence[tuple[float, float]],
        arm_goal: Vec3 | None,
        base_goal: tuple[float, float, float] | None = None,
    ) -> None:
        """Replace the drawn base path, base goal (x, y, yaw) and arm goal."""
        if base_goal is None:
            if self._base_goal is not None:
                self._base_goal.visible = False
        else:
            x, y, yaw = base_goal
            if self._base_goal is None:
                self._base_goal = self.scene.add_frame(
                    "/plan/base_goal", axes_length=0.3, axes_radius=0.015
                )
            self._base_goal.position = (x, y, 0.02)
            self._base_goal.wxyz = yaw_wxyz(yaw)
            self._base_goal.visible = True
        if self._path is not None:
            self._path.remove()
            self._path = None
        if len(points) >= 2:
            pts = np.array([[x, y, 0.03] for x, y in points], dtype=np.float32)
            segments = np.stack([pts[:-1], pts[1:]], axis=1)
            self._path = self.scene.add_line_segments("/plan/path", segments, PATH, thickness=0.03)
        if arm_goal is None:
            if self._goal is not None:
                self._goal.visible = False
        elif self._goal is None:
            self._goal = self.scene.add_icosphere(
                "/plan/arm_goal", radius=0.04, color=GOAL, position=arm_goal
            )
        else:
            self._goal.position = arm_goal
            self._goal.visible = True


def _alias(name: str) -> str:
    """The scene's key for the runner's body names: ``part/NAME/K`` (copy K of a part,
    in the scene's creation order) and ``box/NAME``; ``part:NAME`` is accepted too."""
    if name.startswith("part/"):
        part, _, copy = name[len("part/") :].partition("/")
        return part if copy in ("", "0") else f"{part}@{copy}"
    for prefix, to in (("part:", ""), ("box/", "box:")):
        if name.startswith(prefix):
            return to + name[len(prefix) :]
    return name
