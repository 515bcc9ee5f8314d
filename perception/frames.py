"""Checks that a frame is usable before any detector looks at it.

A camera that is unplugged, covered, pointed away or delivering garbage must give
a failed observation with a reason, never a crash nor a confident wrong answer.
:func:`frame_problem` says what is wrong with a frame as a whole; :func:`occluded`
uses the depth image to tell when something stands between the camera and a place
(the worker leaning over the table), which no colour detector can see through.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .cameras import Frame, project
from .layout import PixelBox, Region

BLACK_MEAN = 6.0
"""Mean brightness (0–255) below which a frame counts as black."""
UNIFORM_STD = 1.5
"""Brightness standard deviation below which a frame shows nothing at all."""
OCCLUDER_M = 0.08
"""How much nearer than a place a surface must be to count as an occluder."""
OCCLUDED_FRACTION = 0.6
"""Fraction of a place's image box covered by occluders that makes it unreadable."""


def frame_problem(frame: Any, camera: str) -> str | None:
    """Why ``frame`` cannot be used (None when it can)."""
    if frame is None:
        return f"no frame from camera '{camera}'"
    rgb = getattr(frame, "rgb", None)
    if not isinstance(rgb, np.ndarray) or rgb.size == 0:
        return f"empty frame from camera '{camera}'"
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.shape[0] < 8 or rgb.shape[1] < 8:
        return f"malformed frame from camera '{camera}': shape {tuple(rgb.shape)}, want (H, W, 3)"
    if not isinstance(frame, Frame):
        return f"frame from camera '{camera}' is a {type(frame).__name__}, not a Frame"
    if (rgb.shape[1], rgb.shape[0]) != (frame.camera.width, frame.camera.height):
        return (
            f"frame from camera '{camera}' is {rgb.shape[1]}×{rgb.shape[0]} but its camera "
            f"is {frame.camera.width}×{frame.camera.height}"
        )
    grey = rgb[::4, ::4].astype(np.float32).mean(axis=2)  # a sample is plenty to judge this
    mean, std = float(grey.mean()), float(grey.std())
    if mean < BLACK_MEAN:
        return f"frame from camera '{camera}' is black (mean brightness {mean:.1f}/255)"
    if std < UNIFORM_STD:
        return f"frame from camera '{camera}' is uniform (std {std:.2f}): the camera sees nothing"
    return None


def occluded(frame: Frame, region: Region, box: PixelBox, nearest: float | None = None) -> float:
    """Fraction of ``box`` whose depth is well in front of the place (0 without depth).

    ``nearest``: the place's nearest depth in this camera, if already projected.
    """
    depth = frame.depth
    if depth is None or depth.shape != frame.rgb.shape[:2]:
        return 0.0
    if nearest is None:
        nearest = float(project(frame.camera, region.corners())[:, 2].min())
    x0, y0, x1, y1 = box
    patch = depth[y0:y1, x0:x1]
    if patch.size == 0:
        return 0.0
    return float(np.mean(patch < nearest - OCCLUDER_M))
