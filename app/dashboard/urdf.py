"""A small URDF reader for drawing the robot: links with their visuals, and joints.

viser's own URDF helper needs ``yourdfpy``, which the project does not depend on;
drawing needs only each link's visual shapes and the joint tree, which this reads
with the standard library. ``package://NAME/...`` mesh paths resolve against the
given package folders (``franka_panda`` lives in ``pybullet_data``).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
"""A unit quaternion as (w, x, y, z), viser's order."""
Rgba = tuple[float, float, float, float]
DEFAULT_RGBA: Rgba = (0.85, 0.85, 0.87, 1.0)


@dataclass(frozen=True)
class Visual:
    """One visual shape of a link, in the link's frame."""

    geometry: str  # "box" | "cylinder" | "sphere" | "mesh"
    xyz: Vec3
    rpy: Vec3
    rgba: Rgba
    size: Vec3 = (0.0, 0.0, 0.0)
    """Box: its size; cylinder: (radius, length, 0); sphere: (radius, 0, 0)."""
    mesh: Path | None = None
    scale: Vec3 = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class Joint:
    """A joint: its frame in the parent link, its axis and kind."""

    name: str
    type: str  # "revolute" | "continuous" | "prismatic" | "fixed" | ...
    parent: str
    child: str
    xyz: Vec3
    rpy: Vec3
    axis: Vec3


@dataclass(frozen=True)
class Robot:
    """The parsed URDF: links by name, joints in file order, the root link."""

    name: str
    visuals: dict[str, tuple[Visual, ...]]
    joints: tuple[Joint, ...]
    root: str

    def children(self, link: str) -> list[Joint]:
        return [j for j in self.joints if j.parent == link]

    @property
    def movable(self) -> list[str]:
        """Names of the joints a pose event can move."""
        return [j.name for j in self.joints if j.type != "fixed"]


def _vec(text: str | None, default: Vec3 = (0.0, 0.0, 0.0)) -> Vec3:
    if not text:
        return default
    values = [float(v) for v in text.split()]
    return (values[0], values[1], values[2])


def _rgba(element: ET.Element | None) -> Rgba | None:
    if element is None:
        return None
    colour = element.find("color")
    if colour is None or not colour.get("rgba"):
        return None
    v = [float(x) for x in str(colour.get("rgba")).split()]
    return (v[0], v[1], v[2], v[3] if len(v) > 3 else 1.0)


def resolve(filename: str, base: Path, packages: Mapping[str, Path]) -> Path:
    """A mesh file name as a path: ``package://`` via ``packages``, else from ``base``."""
    if filename.startswith("package://"):
        package, _, rest = filename[len("package://") :].partition("/")
        root = packages.get(package)
        if root is None:
            raise FileNotFoundError(f"{filename}: no folder for package '{package}'")
        return root / rest
    if filename.startswith("file://"):
        return Path(filename[len("file://") :])
    path = Path(filename)
    return path if path.is_absolute() else base / path


def load_robot(path: Path, packages: Mapping[str, Path], collision: bool = False) -> Robot:
    """Parse ``path``; raises ValueError for a URDF without links or with a cycle.

    ``collision`` draws each link's collision shapes (coarse meshes, a few thousand
    triangles for the Panda) instead of its visuals: for software-rendered browsers.
    """
    root = ET.parse(path).getroot()
    materials: dict[str, Rgba] = {}
    for material in root.findall("material"):
        rgba = _rgba(material)
        if rgba is not None and material.get("name"):
            materials[str(material.get("name"))] = rgba
    visuals: dict[str, tuple[Visual, ...]] = {}
    for link in root.findall("link"):
        found = []
        for visual in link.findall("visual"):
            parsed = _visual(visual, materials, path.parent, packages)
            if parsed is not None:
                found.append(parsed)
        if collision:
            rgba = found[0].rgba if found else DEFAULT_RGBA
            shapes = [
                _visual(c, materials, path.parent, packages) for c in link.findall("collision")
            ]
            found = [replace(s, rgba=rgba) for s in shapes if s is not None]
        visuals[str(link.get("name"))] = tuple(found)
    joints = tuple(_joint(j) for j in root.findall("joint"))
    children = {j.child for j in joints}
    roots = [name for name in visuals if name not in children]
    if not roots:
        raise ValueError(f"{path}: no root link (a cycle, or no links)")
    return Robot(str(root.get("name", "robot")), visuals, joints, roots[0])


def _visual(
    element: ET.Element, materials: dict[str, Rgba], base: Path, packages: Mapping[str, Path]
) -> Visual | None:
    origin = element.find("origin")
    xyz = _vec(origin.get("xyz") if origin is not None else None)
    rpy = _vec(origin.get("rpy") if origin is not None else None)
    material = element.find("material")
    rgba = _rgba(material)
    if rgba is None and material is not None:
        rgba = materials.get(str(material.get("name")))
    rgba = rgba or DEFAULT_RGBA
    geometry = element.find("geometry")
    if geometry is None or len(geometry) == 0:
        return None
    shape = geometry[0]
    if shape.tag == "box":
        return Visual("box", xyz, rpy, rgba, size=_vec(shape.get("size")))
    if shape.tag == "cylinder":
        r, length = float(shape.get("radius", 0)), float(shape.get("length", 0))
        return Visual("cylinder", xyz, rpy, rgba, size=(r, length, 0.0))
    if shape.tag == "sphere":
        return Visual("sphere", xyz, rpy, rgba, size=(float(shape.get("radius", 0)), 0.0, 0.0))
    if shape.tag == "mesh":
        mesh = resolve(str(shape.get("filename", "")), base, packages)
        return Visual("mesh", xyz, rpy, rgba, mesh=mesh, scale=_vec(shape.get("scale"), (1, 1, 1)))
    return None


def _joint(element: ET.Element) -> Joint:
    origin = element.find("origin")
    axis = element.find("axis")
    parent = element.find("parent")
    child = element.find("child")
    return Joint(
        name=str(element.get("name")),
        type=str(element.get("type", "fixed")),
        parent=str(parent.get("link") if parent is not None else ""),
        child=str(child.get("link") if child is not None else ""),
        xyz=_vec(origin.get("xyz") if origin is not None else None),
        rpy=_vec(origin.get("rpy") if origin is not None else None),
        axis=_vec(axis.get("xyz") if axis is not None else None, (1.0, 0.0, 0.0)),
    )


# -- rotations ------------------------------------------------------------------------------


def quat_from_rpy(rpy: Vec3) -> Quat:
    """URDF roll-pitch-yaw (fixed axes x, y, z) as a (w, x, y, z) quaternion."""
    r, p, y = (a / 2 for a in rpy)
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    return (
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    )


def quat_from_axis_angle(axis: Vec3, angle: float) -> Quat:
    """Rotation by ``angle`` radians about ``axis`` (normalised here)."""
    n = math.sqrt(sum(a * a for a in axis)) or 1.0
    s = math.sin(angle / 2) / n
    return (math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s)


def wxyz_from_xyzw(q: Sequence[float]) -> Quat:
    """pybullet's (x, y, z, w) as viser's (w, x, y, z)."""
    return (float(q[3]), float(q[0]), float(q[1]), float(q[2]))
