"""The perception plugin protocol (re-exported by ``agr.plugins.api``).

A perception plugin turns what the robot sees into the POMDP's observations. The
runtime creates it from the ``agr.perception`` entry point, calls
:meth:`Perception.setup` once with the world's hotel and a seed, then one method
per perception action, each returning an :class:`Observation` (``ok`` False with a
``reason`` instead of raising when it cannot see). Inputs come through a
:class:`PerceptionView`: frames by camera name and the static layout of places.
Only the oracle reads ground truth, through the wider :class:`TruthView`.

Built-ins: ``oracle`` (ground truth + the noise of spec §4), ``hsv`` (OpenCV colour
segmentation), ``cnn`` (a small learned per-place classifier).
"""

from __future__ import annotations

from collections.abc import Collection
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from agr.perception.cameras import Frame
from agr.perception.checkpoint import WeightsError
from agr.perception.layout import Layout, Region
from agr.perception.observations import (
    FAILED,
    BoxReading,
    Detection,
    Observation,
    ObservationKind,
    decode_bits,
    encode_bits,
)
from agr.worlds.hotel import HotelSpec

__all__ = [
    "FAILED",
    "BoxReading",
    "Detection",
    "Frame",
    "Layout",
    "Observation",
    "ObservationKind",
    "Perception",
    "PerceptionView",
    "Region",
    "TruthView",
    "WeightsError",
    "decode_bits",
    "encode_bits",
]


class PerceptionView(Protocol):
    """What a perception plugin may look at.

    ``frame(camera)`` renders (or grabs) the current image of a named camera
    (``inventory``, ``workspace``, ``robot``, …) and returns None when there is none;
    ``layout`` lists the places (inventory containers, hotel slots) and which camera
    watches each.
    """

    @property
    def layout(self) -> Layout: ...

    def frame(self, camera: str) -> Frame | None: ...


class TruthView(PerceptionView, Protocol):
    """A view that also reveals the ground truth (simulation only; the oracle uses it)."""

    def available_parts(self) -> Collection[str]: ...

    def assembled_parts(self) -> Collection[str]: ...

    def hotel_type(self) -> str: ...


@runtime_checkable
class Perception(Protocol):
    """A perception plugin: observations for PERCEIVE, INSPECT_INVENTORY, INSPECT_TYPE."""

    name: str

    def setup(self, hotel: HotelSpec, seed: int) -> None:
        """Prepare for a world (load weights, seed noise); raises ``WeightsError`` / ConfigError."""
        ...

    def perceive(self, view: PerceptionView) -> Observation:
        """PERCEIVE: which parts are assembled in the hotel slots (workspace camera)."""
        ...

    def inspect_inventory(self, view: PerceptionView) -> Observation:
        """INSPECT_INVENTORY: which parts lie in their containers (inventory camera)."""
        ...

    def inspect_type(self, view: PerceptionView) -> Observation:
        """INSPECT_TYPE: 0 ambiguous, 1 + type index, from the type-specific parts seen."""
        ...

    def classify_box(
        self, image: NDArray[np.uint8] | Frame | None, *, truth: str | None = None
    ) -> BoxReading:
        """Which part a storage box holds, from the robot camera looking into it.

        The image is the robot camera's view straight down into the box, the box centred
        and 0.4–0.5 m away (``SynthWorkshop.robot_camera`` is the reference pose); its
        central 70 % is judged. ``truth`` is the true content, read only by the oracle.
        """
        ...
