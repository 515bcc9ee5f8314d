"""The part the two camera-based plugins share: any place classifier → observations."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from agr.perception.cameras import Frame
from agr.perception.observations import BoxReading, Observation
from agr.perception.regions import PlaceClassifier, observe_places, observe_type, read_box
from agr.worlds.hotel import HotelSpec

from .api import PerceptionView


class VisionPerception:
    """Base of the ``hsv`` and ``cnn`` plugins; subclasses build ``classifier`` in setup."""

    name = "vision"

    def __init__(self) -> None:
        self._hotel: HotelSpec | None = None
        self._classifier: PlaceClassifier | None = None

    def _ready(self) -> tuple[HotelSpec, PlaceClassifier]:
        if self._hotel is None or self._classifier is None:
            raise RuntimeError(f"perception plugin '{self.name}': call setup(hotel, seed) first")
        return self._hotel, self._classifier

    def perceive(self, view: PerceptionView) -> Observation:
        hotel, classifier = self._ready()
        return observe_places(hotel, classifier, view, "slot")

    def inspect_inventory(self, view: PerceptionView) -> Observation:
        hotel, classifier = self._ready()
        return observe_places(hotel, classifier, view, "inventory")

    def inspect_type(self, view: PerceptionView) -> Observation:
        hotel, classifier = self._ready()
        return observe_type(hotel, classifier, view)

    def classify_box(
        self, image: NDArray[np.uint8] | Frame | None, *, truth: str | None = None
    ) -> BoxReading:
        hotel, classifier = self._ready()
        return read_box(hotel, classifier, image)
