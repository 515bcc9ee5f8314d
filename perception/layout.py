"""Where perception looks: the known places of parts, as oriented 3D boxes.

The inventory table has one place per part (its container) and the hotel has one
slot per role. Which part *is* in a place is what perception finds out; *where*
the places are is static geometry of the world, known in advance. Detectors
project a place's box into a camera frame (:func:`pixel_box`) and judge that
crop, so a region is judged the same way from any camera that sees it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .cameras import CameraSpec, project

Kind = Literal["inventory", "slot"]


@dataclass(frozen=True)
class Region:
    """An oriented box in the world where one of ``parts`` may lie.

    ``kind`` says which observation reads it: ``inventory`` (a part's container on the
    inventory table, holding that one part or nothing) or ``slot`` (a hotel slot of one
    role, holding any part of that role or nothing). ``camera`` names the camera that
    watches it.
    """

    name: str
    kind: Kind
    camera: str
    parts: tuple[str, ...]
    center: tuple[float, float, float]
    half_extents: tuple[float, float, float]
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)
    in_box: bool = False
    """The place is the inside of a delivered storage box (its part counts as available)."""

    def corners(self) -> NDArray[np.float64]:
        """The eight corners in the world frame, shape (8, 3) (computed once, then cached)."""
        cached = self.__dict__.get("_corners")
        if cached is not None:
            out_: NDArray[np.float64] = cached
            return out_
        x, y, z, w = self.orientation
        rot = np.array(
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        local = signs * np.asarray(self.half_extents)
        out: NDArray[np.float64] = np.asarray(self.center, dtype=np.float64) + local @ rot.T
        out.setflags(write=False)
        object.__setattr__(self, "_corners", out)
        return out


@dataclass(frozen=True)
class Layout:
    """All places perception knows for one world: inventory containers and hotel slots."""

    inventory: tuple[Region, ...]
    slots: tuple[Region, ...]

    def of_kind(self, kind: Kind) -> tuple[Region, ...]:
        return self.inventory if kind == "inventory" else self.slots

    def slot_of(self, part: str) -> Region | None:
        """The hotel slot a part fills, if any."""
        return next((r for r in self.slots if part in r.parts), None)


PixelBox = tuple[int, int, int, int]
"""x0, y0, x1, y1 in pixels, end exclusive."""


def pixel_box(
    region: Region, camera: CameraSpec, margin: float = 0.25, min_visible: float = 0.6
) -> PixelBox | None:
    """The image box around a region's projection, grown by ``margin`` of its size.

    None when the camera does not see the region: a corner behind the camera, or
    less than ``min_visible`` of the (ungrown) box inside the image.
    """
    return box_of_projection(project(camera, region.corners()), camera, margin, min_visible)


def box_of_projection(
    uvz: NDArray[np.float64], camera: CameraSpec, margin: float = 0.25, min_visible: float = 0.6
) -> PixelBox | None:
    """:func:`pixel_box` from a region's projected corners (``project`` output, (8, 3))."""
    if np.any(uvz[:, 2] <= camera.near):
        return None
    u0, v0 = float(uvz[:, 0].min()), float(uvz[:, 1].min())
    u1, v1 = float(uvz[:, 0].max()), float(uvz[:, 1].max())
    area = max(u1 - u0, 1e-6) * max(v1 - v0, 1e-6)
    cu0, cv0 = max(u0, 0.0), max(v0, 0.0)
    cu1, cv1 = min(u1, float(camera.width)), min(v1, float(camera.height))
    inside = max(cu1 - cu0, 0.0) * max(cv1 - cv0, 0.0)
    if inside / area < min_visible:
        return None
    mu, mv = margin * (u1 - u0), margin * (v1 - v0)
    x0 = int(np.floor(max(u0 - mu, 0.0)))
    y0 = int(np.floor(max(v0 - mv, 0.0)))
    x1 = int(np.ceil(min(u1 + mu, float(camera.width))))
    y1 = int(np.ceil(min(v1 + mv, float(camera.height))))
    if x1 - x0 < 2 or y1 - y0 < 2:
        return None
    return (x0, y0, x1, y1)


def region_boxes(
    regions: Sequence[Region], camera: CameraSpec, margin: float = 0.25
) -> list[PixelBox | None]:
    """:func:`pixel_box` of each region in one camera."""
    if not regions:
        return []
    uvz = project(camera, np.concatenate([r.corners() for r in regions]))
    return [box_of_projection(uvz[8 * i : 8 * i + 8], camera, margin) for i in range(len(regions))]
