"""From a camera frame to a POMDP observation, for any per-place classifier.

Both vision detectors (HSV and CNN) answer the same question — *which part, if
any, lies in this place?* — for the places of the :class:`~agr.perception.layout.Layout`
that a camera watches. This module does everything around that question, once:
frame checks, projecting places into the image, occlusion by depth, restricting
each answer to the parts that can be in that place, and the bit-vector and type
encodings. A detector only implements :class:`PlaceClassifier`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from agr.worlds.hotel import HotelSpec

from .cameras import Frame, project
from .crops import crop
from .frames import BLACK_MEAN, OCCLUDED_FRACTION, UNIFORM_STD, frame_problem, occluded
from .layout import Kind, Layout, PixelBox, Region, box_of_projection
from .observations import (
    BoxReading,
    Detection,
    Observation,
    ObservationKind,
    bits_of,
    encode_bits,
    indicated_type,
    type_value,
)

CROP_MARGIN = 0.25
"""Context around a place that the classifiers see (a fraction of its size)."""


class PlaceClassifier(Protocol):
    """Scores, for each crop, the classes ``[empty, part_0, …, part_{N−1}]``."""

    def scores(
        self, crops: Sequence[NDArray[np.uint8]], regions: Sequence[Region] | None = None
    ) -> NDArray[np.float32]:
        """Shape (len(crops), N + 1), probabilities (rows sum to 1).

        ``regions``: the places the crops show, for classifiers that use their geometry.
        """
        ...

    def box_scores(self, rgb: NDArray[np.uint8]) -> NDArray[np.float32]:
        """Shape (N + 1,): the classes for a robot-camera view into a storage box."""
        ...


class FrameSource(Protocol):
    """Where frames come from (the view protocol, see ``agr.plugins.perception.api``)."""

    @property
    def layout(self) -> Layout: ...

    def frame(self, camera: str) -> Frame | None: ...


@dataclass(frozen=True)
class PlaceReading:
    """A classifier's answer for one place."""

    region: Region
    box: PixelBox
    part: str | None
    confidence: float


def restrict(scores: NDArray[np.float32], allowed: Sequence[int]) -> tuple[int, float]:
    """Best class among ``allowed`` (0 = empty) and its renormalised probability."""
    sub = scores[list(allowed)]
    total = float(sub.sum())
    best = int(np.argmax(sub))
    return int(allowed[best]), float(sub[best] / total) if total > 0 else 0.0


def read_places(
    hotel: HotelSpec, classifier: PlaceClassifier, frame: Frame, regions: Sequence[Region]
) -> tuple[list[PlaceReading], str | None]:
    """Classify every place in ``frame``; the readings, or a reason for failing."""
    boxes: list[PixelBox] = []
    unseen: list[str] = []
    hidden: list[str] = []
    # one projection of every corner of every place: the geometry costs more than the net
    uvz = project(frame.camera, np.concatenate([r.corners() for r in regions]))
    for i, region in enumerate(regions):
        mine = uvz[8 * i : 8 * i + 8]
        box = box_of_projection(mine, frame.camera, CROP_MARGIN)
        core = box_of_projection(mine, frame.camera, 0.0)
        if box is None or core is None:
            unseen.append(region.name)
            continue
        if occluded(frame, region, core, float(mine[:, 2].min())) > OCCLUDED_FRACTION:
            hidden.append(region.name)
        boxes.append(box)
    camera = frame.camera.name
    if unseen:
        if len(unseen) == len(regions):
            return [], f"camera '{camera}' sees none of the {len(regions)} places it should watch"
        return [], f"camera '{camera}' does not see {', '.join(unseen)}"
    if hidden:
        return [], f"something in front of camera '{camera}' hides {', '.join(hidden)}"
    scores = classifier.scores([crop(frame.rgb, b) for b in boxes], regions)
    index = {name: i for i, name in enumerate(hotel.part_names)}
    out = []
    for region, box, row in zip(regions, boxes, scores, strict=True):
        allowed = [0, *(1 + index[p] for p in region.parts)]
        cls, conf = restrict(row, allowed)
        part = None if cls == 0 else hotel.part_names[cls - 1]
        out.append(PlaceReading(region, box, part, conf))
    return out, None


def _detections(readings: Sequence[PlaceReading], camera: str) -> tuple[Detection, ...]:
    return tuple(Detection(r.region.name, r.part, r.confidence, r.box, camera) for r in readings)


def observe_places(
    hotel: HotelSpec, classifier: PlaceClassifier, source: FrameSource, kind: Kind
) -> Observation:
    """The PERCEIVE (``slot``) or INSPECT_INVENTORY (``inventory``) observation."""
    obs_kind: ObservationKind = "perceive" if kind == "slot" else "inspect_inventory"
    parts = hotel.part_names
    regions = source.layout.of_kind(kind)
    if not regions:
        return Observation.failed(obs_kind, parts, f"the world defines no {kind} places")
    cameras = list(dict.fromkeys(r.camera for r in regions))
    present: set[str] = set()
    detections: list[Detection] = []
    for camera in cameras:
        frame = source.frame(camera)
        problem = frame_problem(frame, camera)
        if problem is not None:
            return Observation.failed(obs_kind, parts, problem, camera)
        assert isinstance(frame, Frame)
        mine = [r for r in regions if r.camera == camera]
        readings, problem = read_places(hotel, classifier, frame, mine)
        if problem is not None:
            return Observation.failed(obs_kind, parts, problem, camera)
        detections.extend(_detections(readings, camera))
        present.update(r.part for r in readings if r.part is not None)
    bits = bits_of(hotel, present)
    return Observation(
        obs_kind, encode_bits(bits), tuple(parts), bits, tuple(detections), camera=",".join(cameras)
    )


def observe_type(hotel: HotelSpec, classifier: PlaceClassifier, source: FrameSource) -> Observation:
    """INSPECT_TYPE from the type-specific parts seen assembled (spec §4)."""
    seen = observe_places(hotel, classifier, source, "slot")
    if not seen.ok:
        return Observation.failed("inspect_type", seen.parts, seen.reason, seen.camera)
    value = type_value(indicated_type(hotel, seen.present()))
    return Observation(
        "inspect_type", value, seen.parts, seen.bits, seen.detections, camera=seen.camera
    )


def read_box(hotel: HotelSpec, classifier: PlaceClassifier, image: object) -> BoxReading:
    """What lies in a storage box, from a robot-camera image (an RGB array or a Frame)."""
    rgb = image.rgb if isinstance(image, Frame) else image
    if not isinstance(rgb, np.ndarray) or rgb.size == 0:
        return BoxReading(None, 0.0, False, "no image from the robot camera")
    if rgb.ndim != 3 or rgb.shape[2] != 3 or min(rgb.shape[:2]) < 8:
        return BoxReading(None, 0.0, False, f"malformed image: shape {tuple(rgb.shape)}")
    grey = rgb.astype(np.float32).mean(axis=2)
    if float(grey.mean()) < BLACK_MEAN:
        return BoxReading(None, 0.0, False, "the robot camera image is black")
    if float(grey.std()) < UNIFORM_STD:
        return BoxReading(None, 0.0, False, "the robot camera image is uniform: it sees nothing")
    row = classifier.box_scores(np.ascontiguousarray(rgb, dtype=np.uint8))
    cls, conf = restrict(row, list(range(len(hotel.part_names) + 1)))
    return BoxReading(None if cls == 0 else hotel.part_names[cls - 1], conf)
