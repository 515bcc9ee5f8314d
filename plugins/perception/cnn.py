"""The ``cnn`` perception plugin: a small learned classifier of known places.

The weights ship in ``perception/weights/cnn-<world>.pt`` and are regenerated with
``agr perception train``; see :mod:`agr.perception.model` for why a per-place
classifier. Inference runs on one CPU thread unless told otherwise.
"""

from __future__ import annotations

from pathlib import Path

import torch

from agr.perception.checkpoint import NetInfo, find_weights, load_net
from agr.perception.model import NetClassifier
from agr.worlds.hotel import HotelSpec

from ._vision import VisionPerception


class CnnPerception(VisionPerception):
    """Which parts lie where, by a CNN over crops of the places.

    ``weights``: a weights file; by default the shipped file trained for the hotel's
    parts. A missing, corrupt or mismatched file raises ``WeightsError`` in setup.
    """

    name = "cnn"

    def __init__(self, weights: str | Path | None = None, threads: int | None = 1) -> None:
        super().__init__()
        self.weights = Path(weights) if weights is not None else None
        self.threads = threads
        self.info: NetInfo | None = None

    def setup(self, hotel: HotelSpec, seed: int) -> None:
        """Load the weights for this hotel (``seed`` is unused: inference is deterministic)."""
        if self.threads is not None:
            torch.set_num_threads(self.threads)
        path = self.weights or find_weights(hotel)
        net, self.info = load_net(path, hotel)
        self.weights = path
        self._hotel = hotel
        self._classifier = NetClassifier(net)
