"""Cutting the pieces of an image that the place classifiers look at."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .layout import PixelBox

BOX_VIEW_FRACTION = 0.7
"""Share of a robot-camera image (per side) that shows the inside of a storage box."""


def crop(rgb: NDArray[np.uint8], box: PixelBox) -> NDArray[np.uint8]:
    """The pixels of ``box`` (x0, y0, x1, y1, end exclusive), contiguous."""
    x0, y0, x1, y1 = box
    return np.ascontiguousarray(rgb[y0:y1, x0:x1])


def centre_crop(rgb: NDArray[np.uint8], fraction: float = BOX_VIEW_FRACTION) -> NDArray[np.uint8]:
    """The middle of an image: what the robot camera sees of a box's inside."""
    h, w = rgb.shape[:2]
    ch, cw = max(2, int(h * fraction)), max(2, int(w * fraction))
    y0, x0 = (h - ch) // 2, (w - cw) // 2
    return np.ascontiguousarray(rgb[y0 : y0 + ch, x0 : x0 + cw])
