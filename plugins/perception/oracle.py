"""The ``oracle`` perception plugin: ground truth through the noise model of spec §4.

It stands in for a real sensor of known accuracy α (the world's
``model.accuracy`` unless given): PERCEIVE and INSPECT_INVENTORY report the true
bit vector, except that with probability 1 − α one uniformly chosen bit is
flipped; INSPECT_TYPE answers 0 when the assembled type-specific parts are
ambiguous, otherwise 1 + the true type with probability α, else 1 + another type.
Seeded: the same seed and calls give the same answers. It needs a
:class:`~agr.plugins.perception.api.TruthView`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from agr.perception.cameras import Frame
from agr.perception.observations import (
    BoxReading,
    Observation,
    ObservationKind,
    bits_of,
    encode_bits,
    type_informative,
    type_value,
)
from agr.worlds.hotel import HotelSpec

from .api import PerceptionView, TruthView


class OraclePerception:
    """Ground truth with seeded noise of accuracy ``alpha``."""

    name = "oracle"
    simulated = True
    """Not a camera: evaluation checks it but records no calibrated α for it."""
    judges_true_type = True
    """INSPECT_TYPE names the worker's true type (spec §4), not the type the parts suggest."""

    def __init__(self, alpha: float | None = None) -> None:
        if alpha is not None and not 0.0 <= alpha <= 1.0:
            raise ValueError(f"oracle accuracy must be in [0, 1], got {alpha}")
        self._alpha_override = alpha
        self.alpha = 1.0 if alpha is None else alpha
        self._hotel: HotelSpec | None = None
        self._rng = np.random.default_rng(0)

    def setup(self, hotel: HotelSpec, seed: int) -> None:
        """Take α from the hotel's model unless given, and seed the noise."""
        self._hotel = hotel
        self.alpha = hotel.model.accuracy if self._alpha_override is None else self._alpha_override
        self._rng = np.random.default_rng(seed)

    def _ready(self) -> HotelSpec:
        if self._hotel is None:
            raise RuntimeError("perception plugin 'oracle': call setup(hotel, seed) first")
        return self._hotel

    @staticmethod
    def _truth(view: PerceptionView) -> TruthView | None:
        needed = ("available_parts", "assembled_parts", "hotel_type")
        if all(callable(getattr(view, name, None)) for name in needed):
            return view  # type: ignore[return-value]
        return None

    def _bits(self, kind: ObservationKind, view: PerceptionView) -> Observation:
        hotel = self._ready()
        truth = self._truth(view)
        if truth is None:
            return Observation.failed(
                kind,
                hotel.part_names,
                "the oracle needs a view with ground truth (simulation only)",
            )
        present = truth.assembled_parts() if kind == "perceive" else truth.available_parts()
        bits = list(bits_of(hotel, present))
        if self._rng.random() >= self.alpha:
            i = int(self._rng.integers(len(bits)))
            bits[i] = not bits[i]
        return Observation(kind, encode_bits(bits), tuple(hotel.part_names), tuple(bits))

    def perceive(self, view: PerceptionView) -> Observation:
        return self._bits("perceive", view)

    def inspect_inventory(self, view: PerceptionView) -> Observation:
        return self._bits("inspect_inventory", view)

    def inspect_type(self, view: PerceptionView) -> Observation:
        hotel = self._ready()
        truth = self._truth(view)
        if truth is None:
            return Observation.failed(
                "inspect_type",
                hotel.part_names,
                "the oracle needs a view with ground truth (simulation only)",
            )
        assembled = truth.assembled_parts()
        bits = bits_of(hotel, assembled)
        parts = tuple(hotel.part_names)
        if not type_informative(hotel, assembled):
            return Observation("inspect_type", 0, parts, bits)
        types = hotel.type_names
        true = types.index(truth.hotel_type())
        answer = true
        if self._rng.random() >= self.alpha:
            others = [k for k in range(len(types)) if k != true]
            answer = others[int(self._rng.integers(len(others)))]
        return Observation("inspect_type", type_value(answer), parts, bits)

    def classify_box(
        self, image: NDArray[np.uint8] | Frame | None, *, truth: str | None = None
    ) -> BoxReading:
        """The true content of the box (``truth``); a failed reading without it."""
        hotel = self._ready()
        if truth is None:
            return BoxReading(None, 0.0, False, "the oracle needs the true box content")
        if truth not in hotel.part_names:
            return BoxReading(None, 0.0, False, f"unknown part '{truth}'")
        return BoxReading(truth, 1.0)
