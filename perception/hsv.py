"""Colour segmentation with OpenCV: each pixel is given to the nearest part colour.

The baseline detector, with no training: the reference colour of every part comes
from the world file. A pixel belongs to part *k* when, in HSV, it is nearer to
part *k*'s colour than to any other and within a tolerance; a morphological
opening removes speckle; a place holds the part that covers the most of it, if
that covers at least ``MIN_COVER`` of the place. It is fast and transparent, and it
fails in known ways: dim light pulls bright colours towards dark ones (bright vs
dark green, anything vs black), tinted light shifts hues (orange vs yellow vs red),
and distractors of a part's colour count as that part.
"""

from __future__ import annotations

import colorsys
from collections.abc import Sequence

import cv2
import numpy as np
from numpy.typing import NDArray

from agr.worlds.hotel import HotelSpec

from .crops import centre_crop
from .layout import Region
from .regions import CROP_MARGIN

EXPOSURE = 1.25
"""Gain from a part's surface colour to its colour in the image under the nominal light
(ambient + diffuse of an upward face); channels clip at 1, which shifts hues (orange
looks more yellow), so references are compared as the camera renders them."""
HUE_TOL = 12.0
"""Hue tolerance in OpenCV units (0–180 for a full turn)."""
SAT_TOL = 80.0
VAL_TOL = 80.0
DARK_VAL_TOL = 40.0
"""Value tolerance of near-black references: shadows on brown or grey are not black."""
ACHROMATIC_SAT = 0.3
"""Reference colours less saturated than this are matched on saturation and value only."""
DARK_VAL = 0.25
"""Reference colours darker than this are matched on value only (noise makes the hue and
saturation of near-black pixels meaningless)."""
MIN_COVER = 0.3
"""Fraction of a place (its ungrown image box) a part must cover to be seen there,
when the place is not known."""
MIN_PART_COVER = 0.35
"""Fraction of a lying part's own image area that must show its colour to be seen."""
MIN_BOX_COVER = 0.015
"""Fraction of the robot camera's view into a box a part must cover to be seen there.

From the look pose of the robot with its arm mount 12 cm further back (the low carrying
pose), a part fills 3.0 % of the view's centre: at 0.03 every reading came out at
confidence 0.498, just below ``find_box``'s 0.5, and no box was ever fetched; at half
that a part reads at 0.67."""

_KERNEL = np.ones((3, 3), dtype=np.uint8)


class HsvClassifier:
    """A :class:`~agr.perception.regions.PlaceClassifier` by nearest HSV reference colour."""

    def __init__(self, hotel: HotelSpec, exposure: float = EXPOSURE) -> None:
        self._sizes = {part.name: tuple(part.size) for part in hotel.parts}
        refs: list[tuple[float, float, float, int]] = []
        for part in hotel.parts:
            r, g, b = (min(1.0, c * exposure) for c in part.colour)
            h, s, v = colorsys.rgb_to_hsv(r, g, b)
            mode = 2 if v < DARK_VAL else 1 if s < ACHROMATIC_SAT else 0
            refs.append((h * 180.0, s * 255.0, v * 255.0, mode))
        self.refs = refs

    def segment(self, rgb: NDArray[np.uint8]) -> NDArray[np.int32]:
        """Per-pixel part index (−1: no part) of an RGB image."""
        hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV).astype(np.float32)
        h, s, v = hsv[..., 0], hsv[..., 1], hsv[..., 2]
        dists = []
        for rh, rs, rv, mode in self.refs:
            d = ((v - rv) / (DARK_VAL_TOL if mode == 2 else VAL_TOL)) ** 2
            if mode < 2:
                d = d + ((s - rs) / SAT_TOL) ** 2
            if mode == 0:
                dh = np.abs(h - rh)
                dh = np.minimum(dh, 180.0 - dh)
                d = d + (dh / HUE_TOL) ** 2
            dists.append(d)
        stack = np.stack(dists)
        best = np.argmin(stack, axis=0)
        near = np.take_along_axis(stack, best[None], axis=0)[0] < 1.0
        labels = np.where(near, best, -1).astype(np.int32)
        out = np.full(labels.shape, -1, dtype=np.int32)
        for k in range(len(self.refs)):
            mask = cv2.morphologyEx((labels == k).astype(np.uint8), cv2.MORPH_OPEN, _KERNEL)
            out[mask > 0] = k
        return out

    def scores(
        self, crops: Sequence[NDArray[np.uint8]], regions: Sequence[Region] | None = None
    ) -> NDArray[np.float32]:
        """Cover of each part per crop, against the cover a lying part gives its place.

        A part fills most of its inventory spot or slot but only a third of a delivered
        box, so the threshold scales with the part's share of the place's footprint.
        """
        n = len(self.refs)
        out = np.zeros((len(crops), n + 1), dtype=np.float32)
        core = 1.0 / (1.0 + 2.0 * CROP_MARGIN) ** 2  # share of the crop that is the place
        for i, rgb in enumerate(crops):
            labels = self.segment(rgb)
            cover = np.bincount(labels[labels >= 0].ravel(), minlength=n)[:n]
            frac = cover / max(labels.size * core, 1.0)
            need = MIN_COVER
            if regions is not None:
                need = MIN_PART_COVER * self._share(regions[i])
            row = np.concatenate([[need], np.minimum(frac, 1.0)]).astype(np.float32)
            out[i] = row / row.sum()
        return out

    def _share(self, region: Region) -> float:
        """Share of a place's footprint that its largest part covers, lying flat."""
        hx, hy = region.half_extents[0], region.half_extents[1]
        area = max(self._sizes[p][0] * self._sizes[p][1] for p in region.parts)
        return min(1.0, area / max(4.0 * hx * hy, 1e-9))

    def box_scores(self, rgb: NDArray[np.uint8]) -> NDArray[np.float32]:
        n = len(self.refs)
        labels = self.segment(centre_crop(rgb))
        cover = np.bincount(labels[labels >= 0].ravel(), minlength=n)[:n]
        frac = cover / max(labels.size, 1)
        row = np.concatenate([[MIN_BOX_COVER], frac]).astype(np.float32)
        out: NDArray[np.float32] = row / row.sum()
        return out
