"""The ``hsv`` perception plugin: OpenCV colour segmentation, no training.

See :mod:`agr.perception.hsv` for how it decides and where it fails; its measured
accuracy (``agr perception eval --plugin hsv``) is the α to give the planner.
"""

from __future__ import annotations

from agr.perception.hsv import HsvClassifier
from agr.worlds.hotel import HotelSpec

from ._vision import VisionPerception


class HsvPerception(VisionPerception):
    """Which parts lie where, by nearest part colour in HSV."""

    name = "hsv"

    def setup(self, hotel: HotelSpec, seed: int) -> None:
        """Colour references from the hotel's parts (``seed`` unused: it is deterministic)."""
        self._hotel = hotel
        self._classifier = HsvClassifier(hotel)
