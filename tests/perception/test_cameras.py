"""Cameras: rendered RGB and depth, intrinsics and projection agree with the scene."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from agr.perception.cameras import (
    CameraSpec,
    Intrinsics,
    camera_from,
    mounted_camera,
    project,
    render,
)


@pytest.fixture()
def client() -> object:
    cid = p.connect(p.DIRECT)
    yield cid
    p.disconnect(physicsClientId=cid)


def _cube(cid: int, pos: tuple[float, float, float], half: float = 0.05) -> int:
    vs = p.createVisualShape(
        p.GEOM_BOX, halfExtents=[half] * 3, rgbaColor=[1, 0, 0, 1], physicsClientId=cid
    )
    return int(
        p.createMultiBody(
            baseMass=0, baseVisualShapeIndex=vs, basePosition=list(pos), physicsClientId=cid
        )
    )


def test_frame_shapes_and_intrinsics(client: int) -> None:
    spec = CameraSpec("c", (0.0, -1.0, 0.5), (0.0, 0.0, 0.0), width=320, height=240, fov_deg=60)
    frame = render(client, spec)
    assert frame.rgb.shape == (240, 320, 3) and frame.rgb.dtype == np.uint8
    assert frame.depth.shape == (240, 320) and frame.depth.dtype == np.float32
    k = frame.intrinsics
    assert k.cx == 160 and k.cy == 120
    assert k.fy == pytest.approx(120 / math.tan(math.radians(30)))
    assert k.matrix().shape == (3, 3)


def test_depth_is_metric_and_projection_hits_the_body(client: int) -> None:
    body = _cube(client, (0.3, 0.2, 0.0))
    spec = CameraSpec("top", (0.3, 0.2, 1.0), (0.3, 0.2, 0.0), up=(0.0, 1.0, 0.0))
    frame = render(client, spec, segmentation=True)
    u, v, z = project(spec, np.array([[0.3, 0.2, 0.05]]))[0]
    assert z == pytest.approx(0.95)
    assert frame.segmentation is not None
    assert frame.segmentation[int(v), int(u)] == body
    assert float(frame.depth[int(v), int(u)]) == pytest.approx(0.95, abs=0.01)
    # a point to the camera's right (+x in the image, with up = +y) lands right of centre
    u2, v2, _ = project(spec, np.array([[0.5, 0.2, 0.0]]))[0]
    assert u2 > u and abs(v2 - v) < 1e-6
    off = _cube(client, (0.5, 0.2, 0.0), half=0.02)
    again = render(client, spec, segmentation=True)
    assert again.segmentation is not None and again.segmentation[int(v2), int(u2)] == off


def test_mounted_camera_looks_along_the_link(client: int) -> None:
    yaw90 = p.getQuaternionFromEuler([0, 0, math.pi / 2])
    cam = mounted_camera("wrist", (1.0, 2.0, 0.5), yaw90, offset=(0.1, 0.0, 0.0))
    assert cam.position == pytest.approx((1.0, 2.1, 0.5))
    direction = np.subtract(cam.target, cam.position)
    assert direction == pytest.approx((0.0, 1.0, 0.0), abs=1e-9)
    body = _cube(client, (1.0, 2.8, 0.5))
    frame = render(client, cam, segmentation=True)
    assert frame.segmentation is not None
    assert frame.segmentation[120, 160] == body


def test_world_camera_entries_convert() -> None:
    class Entry:
        name = "inventory"
        position = (1, 2, 3)
        target = (1, 2, 0)
        up = (0, 1, 0)
        width, height, fov_deg, near, far = 160, 120, 50.0, 0.1, 4.0

    spec = camera_from(Entry())
    assert spec.position == (1.0, 2.0, 3.0) and spec.width == 160
    assert Intrinsics.of(spec).cx == 80


def test_degenerate_camera_is_rejected() -> None:
    spec = CameraSpec("bad", (0.0, 0.0, 1.0), (0.0, 0.0, 0.0), up=(0.0, 0.0, 1.0))
    with pytest.raises(ValueError, match="parallel"):
        project(spec, np.zeros((1, 3)))
