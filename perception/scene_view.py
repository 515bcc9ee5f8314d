"""Perception over the live simulated workshop: places and frames of a ``Scene``.

:func:`scene_layout` reads the places from the scene's own geometry (each part's
inventory spot and delivered-box spot, one slot per role), so perception looks
exactly where the world puts parts. :class:`SceneView` is the plugin view of a running
scene: it renders the world file's cameras on demand and, for the oracle, reads the
ground truth from the scene.
"""

from __future__ import annotations

from collections.abc import Callable

from agr.worlds.scene import Scene

from .cameras import CameraSpec, Frame, Light, camera_from, render
from .layout import Layout, Region

MARGIN = 0.01
"""Room around a part in its place (metres per side): parts are not put down exactly."""


def scene_layout(scene: Scene) -> Layout:
    """The places of a scene: inventory spots, delivered-box spots, hotel slots."""
    world = scene.world
    hotel = world.hotel
    sizes = {part.name: tuple(part.size) for part in hotel.parts}
    shape = world.storage.box
    inner = (shape.size[0] / 2 - shape.wall, shape.size[1] / 2 - shape.wall)
    inventory: list[Region] = []
    for name in hotel.part_names:
        sx, sy, sz = sizes[name]
        spot = scene.inventory_spot(name)
        inventory.append(
            Region(
                f"inventory/{name}",
                "inventory",
                "inventory",
                (name,),
                (spot.x, spot.y, spot.z + sz / 2 + 0.002),
                (sx / 2 + MARGIN, sy / 2 + MARGIN, sz / 2 + 0.004),
                spot.orientation,
            )
        )
    for name in scene.box_parts():
        drop = scene.inventory_drop_pose(name)
        sz = sizes[name][2]
        inventory.append(
            Region(
                f"inventory/{name}/box",
                "inventory",
                "inventory",
                (name,),
                (drop.x, drop.y, drop.z + shape.wall + sz / 2),
                (inner[0], inner[1], sz / 2 + 0.01),
                drop.orientation,
                in_box=True,
            )
        )
    slots: list[Region] = []
    for role in dict.fromkeys(part.role for part in hotel.parts):
        if role not in world.slots:
            continue
        members = tuple(pt.name for pt in hotel.parts if pt.role == role)
        pose = scene.slot_pose(role)
        sx = max(sizes[m][0] for m in members)
        sy = max(sizes[m][1] for m in members)
        sz = max(sizes[m][2] for m in members)
        slots.append(
            Region(
                f"slot/{role}",
                "slot",
                "workspace",
                members,
                (pose.x, pose.y, pose.z + 0.001 + sz / 2),
                (sx / 2 + MARGIN, sy / 2 + MARGIN, sz / 2 + 0.005),
                pose.orientation,
            )
        )
    return Layout(tuple(inventory), tuple(slots))


class SceneView:
    """A running scene as perception sees it (frames rendered when asked).

    ``hotel_type`` gives the worker's true goal (for the oracle only), e.g.
    ``lambda: worker.hotel_type``. :meth:`set_camera` adds or moves a camera that is not
    in the world file, such as the robot's wrist camera from :func:`mounted_camera`.
    """

    def __init__(
        self, scene: Scene, hotel_type: Callable[[], str] | None = None, light: Light | None = None
    ) -> None:
        self.scene = scene
        self._hotel_type = hotel_type
        self.light = light
        self._layout = scene_layout(scene)
        self._cameras: dict[str, CameraSpec] = {
            name: camera_from(spec) for name, spec in scene.cameras.items()
        }

    @property
    def layout(self) -> Layout:
        return self._layout

    def set_camera(self, spec: CameraSpec) -> None:
        self._cameras[spec.name] = spec

    def frame(self, camera: str) -> Frame | None:
        spec = self._cameras.get(camera)
        if spec is None:
            return None
        return render(self.scene.client, spec, self.light)

    def available_parts(self) -> set[str]:
        return self.scene.available_parts()

    def assembled_parts(self) -> set[str]:
        return self.scene.assembled_parts()

    def hotel_type(self) -> str:
        if self._hotel_type is None:
            raise RuntimeError("SceneView: no hotel_type source given (the oracle needs one)")
        return self._hotel_type()
