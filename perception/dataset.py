"""Labelled crops for the place classifier, rendered from the synthetic workshop.

Each randomised scene gives one crop per place (inventory containers from the
inventory camera, hotel slots from the workspace camera) and one view into a
storage box from the robot camera, each labelled ``0`` (empty) or ``1 + k``
(part ``k``). Crops are cut with the *nominal* camera while the scene was shot
with a jittered one, so the net learns to tolerate calibration error.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from agr.worlds.hotel import HotelSpec
from agr.worlds.world import World

from .crops import centre_crop, crop
from .layout import pixel_box
from .model import PATCH, to_patch
from .regions import CROP_MARGIN
from .synth import Randomisation, Sample, SynthWorkshop, open_workshop


@dataclass
class Dataset:
    """Patches (n, PATCH, PATCH, 3) uint8 and labels (n,) int64."""

    x: NDArray[np.uint8]
    y: NDArray[np.int64]

    def __len__(self) -> int:
        return int(self.y.shape[0])


def sample_patches(
    workshop: SynthWorkshop, sample: Sample
) -> tuple[list[NDArray[np.uint8]], list[int]]:
    """The labelled patches of one rendered sample."""
    hotel = workshop.hotel
    patches: list[NDArray[np.uint8]] = []
    labels: list[int] = []
    truth = sample.truth
    for region in (*workshop.layout.inventory, *workshop.layout.slots):
        frame = sample.frames.get(region.camera)
        if frame is None:
            continue
        box = pixel_box(region, frame.camera, CROP_MARGIN)
        if box is None:
            continue
        if region.kind == "slot":
            inside = [name for name in region.parts if name in truth.assembled]
        elif region.in_box:
            inside = [name for name in region.parts if name in truth.in_box]
        else:
            inside = [n for n in region.parts if n in truth.available and n not in truth.in_box]
        labels.append(1 + hotel.index(inside[0]) if inside else 0)
        patches.append(to_patch(crop(frame.rgb, box)))
    robot = sample.frames.get("robot")
    if robot is not None:
        content = truth.box_content
        labels.append(0 if content is None else 1 + hotel.index(content))
        patches.append(to_patch(centre_crop(robot.rgb)))
    return patches, labels


def render_dataset(
    hotel: HotelSpec,
    scenes: int,
    rng: np.random.Generator,
    cfg: Randomisation | None = None,
    progress: Callable[[int, int], None] | None = None,
    world: World | None = None,
) -> Dataset:
    """Render ``scenes`` randomised scenes into a labelled :class:`Dataset`.

    With a ``world`` the scenes are staged in its real scene, else in the stand-alone one.
    """
    cfg = cfg or Randomisation.train()
    xs: list[NDArray[np.uint8]] = []
    ys: list[int] = []
    with open_workshop(hotel, world) as workshop:
        for i in range(scenes):
            patches, labels = sample_patches(workshop, workshop.sample(rng, cfg))
            xs.extend(patches)
            ys.extend(labels)
            if progress is not None:
                progress(i + 1, scenes)
    x = np.stack(xs) if xs else np.zeros((0, PATCH, PATCH, 3), dtype=np.uint8)
    return Dataset(x.astype(np.uint8), np.asarray(ys, dtype=np.int64))
