"""Finding a body in a camera frame: where the pixels of one body are, in the world.

Used to find a dropped box with the robot's own camera: the frame is rendered with
pybullet's segmentation mask (the simulation's stand-in for an object detector, as
the oracle perception plugin uses it), and the pixels of the body are back-projected
with the depth image to one world point on its visible surface.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cameras import Frame, Intrinsics, camera_axes

MIN_PIXELS = 30  # fewer pixels of the body than this is not a sighting


@dataclass(frozen=True)
class Sighting:
    """Where a body was seen: a world point on its visible surface, and how much of it."""

    position: tuple[float, float, float]
    pixels: int


def locate_body(frame: Frame, body: int, min_pixels: int = MIN_PIXELS) -> Sighting | None:
    """The body's visible centre in world coordinates, or None if the frame misses it."""
    if frame.segmentation is None:
        raise ValueError("locate_body needs a frame rendered with its segmentation mask")
    rows, cols = np.nonzero(frame.segmentation == body)
    if rows.size < min_pixels:
        return None
    k = Intrinsics.of(frame.camera)
    depth = frame.depth[rows, cols].astype(np.float64)
    # camera coordinates of every pixel of the body, then their median in the world
    cam = np.stack(
        [(cols + 0.5 - k.cx) / k.fx * depth, (rows + 0.5 - k.cy) / k.fy * depth, depth], axis=1
    )
    world = cam @ camera_axes(frame.camera) + np.asarray(frame.camera.position, dtype=np.float64)
    x, y, z = (float(v) for v in np.median(world, axis=0))
    return Sighting((x, y, z), int(rows.size))
