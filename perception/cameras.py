"""Pinhole cameras over a pybullet scene: render RGB + depth, project world points.

Perception sees the world only through :class:`Frame` objects made here. A camera
is described by :class:`CameraSpec`, the same fields as the ``cameras`` section of
a world file (name, position, target, up, width, height, fov_deg, near, far), so
a world camera converts with :func:`camera_from` and a camera carried by the robot
is made from the pose of the link it is mounted on with :func:`mounted_camera`.

Rendering uses pybullet's ``ER_TINY_RENDERER`` (software, ~30–45 ms for 320×240
here); the EGL plugin is software-only on these machines and slower.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Protocol

import numpy as np
import pybullet as p
from numpy.typing import NDArray

Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class Light:
    """Lighting of one render (pybullet tiny-renderer parameters).

    ``direction`` points from the scene towards the light; ``colour`` tints the
    diffuse light; the three coefficients scale ambient, diffuse and specular terms.
    """

    direction: Vec3 = (0.4, -0.5, 1.0)
    colour: Vec3 = (1.0, 1.0, 1.0)
    ambient: float = 0.6
    diffuse: float = 0.5
    specular: float = 0.1
    shadow: bool = False


@dataclass(frozen=True)
class CameraSpec:
    """A pinhole camera in the world frame (``fov_deg`` is the vertical field of view)."""

    name: str
    position: Vec3
    target: Vec3
    up: Vec3 = (0.0, 0.0, 1.0)
    width: int = 320
    height: int = 240
    fov_deg: float = 60.0
    near: float = 0.05
    far: float = 5.0


class CameraLike(Protocol):
    """Anything with the fields of a world file's camera entry."""

    @property
    def name(self) -> str: ...
    @property
    def position(self) -> Sequence[float]: ...
    @property
    def target(self) -> Sequence[float]: ...
    @property
    def up(self) -> Sequence[float]: ...
    @property
    def width(self) -> int: ...
    @property
    def height(self) -> int: ...
    @property
    def fov_deg(self) -> float: ...
    @property
    def near(self) -> float: ...
    @property
    def far(self) -> float: ...


def _vec3(values: Sequence[float] | NDArray[np.float64]) -> Vec3:
    x, y, z = (float(v) for v in values)
    return (x, y, z)


def camera_from(camera: CameraLike) -> CameraSpec:
    """A :class:`CameraSpec` from a world file's camera entry (or any look-alike)."""
    return CameraSpec(
        name=str(camera.name),
        position=_vec3(camera.position),
        target=_vec3(camera.target),
        up=_vec3(camera.up),
        width=int(camera.width),
        height=int(camera.height),
        fov_deg=float(camera.fov_deg),
        near=float(camera.near),
        far=float(camera.far),
    )


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics in pixels (square pixels, principal point at the centre)."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    @staticmethod
    def of(spec: CameraSpec) -> Intrinsics:
        fy = spec.height / (2.0 * math.tan(math.radians(spec.fov_deg) / 2.0))
        return Intrinsics(fy, fy, spec.width / 2.0, spec.height / 2.0, spec.width, spec.height)

    def matrix(self) -> NDArray[np.float64]:
        """The 3×3 matrix K."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])


def camera_axes(spec: CameraSpec) -> NDArray[np.float64]:
    """Rows: right, down, forward unit vectors of the camera in the world frame.

    Raises ``ValueError`` for a degenerate camera (target at the eye, or ``up``
    parallel to the viewing direction).
    """
    eye = np.asarray(spec.position, dtype=np.float64)
    forward = np.asarray(spec.target, dtype=np.float64) - eye
    norm = float(np.linalg.norm(forward))
    if norm < 1e-9:
        raise ValueError(f"camera '{spec.name}': target equals position")
    forward /= norm
    right = np.cross(forward, np.asarray(spec.up, dtype=np.float64))
    rnorm = float(np.linalg.norm(right))
    if rnorm < 1e-9:
        raise ValueError(f"camera '{spec.name}': 'up' is parallel to the viewing direction")
    right /= rnorm
    down = np.cross(forward, right)
    return np.stack([right, down, forward])


def project(spec: CameraSpec, points: NDArray[np.float64]) -> NDArray[np.float64]:
    """Pixel coordinates (u, v, depth) of world points, shape (n, 3).

    ``u`` grows to the right and ``v`` downwards, as in the image arrays; depth is
    the distance along the optical axis (negative: behind the camera).
    """
    k = Intrinsics.of(spec)
    axes = camera_axes(spec)
    rel = np.atleast_2d(points) - np.asarray(spec.position, dtype=np.float64)
    cam = rel @ axes.T
    z = cam[:, 2]
    safe = np.where(np.abs(z) < 1e-9, 1e-9, z)
    u = k.cx + k.fx * cam[:, 0] / safe
    v = k.cy + k.fy * cam[:, 1] / safe
    return np.stack([u, v, z], axis=1)


@dataclass(frozen=True)
class Frame:
    """One rendered image: RGB (H, W, 3) uint8, depth in metres (H, W) float32.

    ``segmentation`` holds pybullet body ids per pixel (−1 background) when the
    renderer produced it; detectors never read it, only the data generator does.
    """

    camera: CameraSpec
    rgb: NDArray[np.uint8]
    depth: NDArray[np.float32]
    segmentation: NDArray[np.int32] | None = field(default=None, repr=False)

    @property
    def intrinsics(self) -> Intrinsics:
        return Intrinsics.of(self.camera)

    def project(self, points: NDArray[np.float64]) -> NDArray[np.float64]:
        """Pixel coordinates of world points in this frame (see :func:`project`)."""
        return project(self.camera, points)

    def with_rgb(self, rgb: NDArray[np.uint8]) -> Frame:
        """The same frame with other pixels (augmentation, tests of bad input)."""
        return replace(self, rgb=rgb)


def linear_depth(buffer: NDArray[Any], near: float, far: float) -> NDArray[np.float32]:
    """Metric depth from an OpenGL depth buffer in [0, 1]."""
    d = np.asarray(buffer, dtype=np.float64)
    return (far * near / (far - (far - near) * d)).astype(np.float32)


def render(
    client: int,
    spec: CameraSpec,
    light: Light | None = None,
    *,
    segmentation: bool = False,
) -> Frame:
    """Render ``spec`` in the pybullet ``client`` (always the given client, never the default)."""
    light = light or Light()
    view = p.computeViewMatrix(
        cameraEyePosition=spec.position,
        cameraTargetPosition=spec.target,
        cameraUpVector=spec.up,
        physicsClientId=client,
    )
    proj = p.computeProjectionMatrixFOV(
        fov=spec.fov_deg,
        aspect=spec.width / spec.height,
        nearVal=spec.near,
        farVal=spec.far,
        physicsClientId=client,
    )
    flags = 0 if segmentation else p.ER_NO_SEGMENTATION_MASK
    _, _, rgba, depth, seg = p.getCameraImage(
        spec.width,
        spec.height,
        viewMatrix=view,
        projectionMatrix=proj,
        renderer=p.ER_TINY_RENDERER,
        lightDirection=light.direction,
        lightColor=light.colour,
        lightAmbientCoeff=light.ambient,
        lightDiffuseCoeff=light.diffuse,
        lightSpecularCoeff=light.specular,
        shadow=int(light.shadow),
        flags=flags,
        physicsClientId=client,
    )
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(spec.height, spec.width, 4)[:, :, :3]
    depth_m = linear_depth(np.asarray(depth).reshape(spec.height, spec.width), spec.near, spec.far)
    mask = None
    if segmentation:
        raw = np.asarray(seg, dtype=np.int64).reshape(spec.height, spec.width)
        # low 24 bits: body id (pybullet packs the link index above them); -1 stays -1
        mask = np.where(raw < 0, -1, raw & ((1 << 24) - 1)).astype(np.int32)
    return Frame(spec, np.ascontiguousarray(rgb), depth_m, mask)


def _rotate(quaternion: Sequence[float], vector: Sequence[float]) -> NDArray[np.float64]:
    x, y, z, w = (float(q) for q in quaternion)
    m = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    rotated: NDArray[np.float64] = m @ np.asarray(vector, dtype=np.float64)
    return rotated


def mounted_camera(
    name: str,
    link_position: Sequence[float],
    link_orientation: Sequence[float],
    *,
    offset: Sequence[float] = (0.0, 0.0, 0.0),
    forward: Sequence[float] = (1.0, 0.0, 0.0),
    up: Sequence[float] = (0.0, 0.0, 1.0),
    width: int = 320,
    height: int = 240,
    fov_deg: float = 60.0,
    near: float = 0.02,
    far: float = 3.0,
) -> CameraSpec:
    """A camera rigidly mounted on a robot link, from the link's world pose.

    ``link_orientation`` is a pybullet quaternion (x, y, z, w); ``offset``, ``forward``
    and ``up`` are in the link frame (the camera looks along ``forward``).
    """
    eye = np.asarray(link_position, dtype=np.float64) + _rotate(link_orientation, offset)
    look = _rotate(link_orientation, forward)
    up_w = _rotate(link_orientation, up)
    target = eye + look
    return CameraSpec(
        name=name,
        position=_vec3(eye),
        target=_vec3(target),
        up=_vec3(up_w),
        width=width,
        height=height,
        fov_deg=fov_deg,
        near=near,
        far=far,
    )


def jitter_camera(
    spec: CameraSpec, rng: np.random.Generator, position_m: float, target_m: float
) -> CameraSpec:
    """The camera moved by Gaussian noise (σ in metres) on eye and target: pose noise."""
    eye = np.asarray(spec.position) + rng.normal(0.0, position_m, 3)
    tgt = np.asarray(spec.target) + rng.normal(0.0, target_m, 3)
    return replace(spec, position=_vec3(eye), target=_vec3(tgt))
