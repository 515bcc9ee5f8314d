"""The learned place classifier: a small CNN over 32×32 crops of known places.

Why a per-place classifier and not a detector: the places where parts can be (one
container per part on the inventory table, one slot per role on the hotel) are
fixed geometry the world already knows, so the question per place is only *which
of the few parts allowed here, or nothing?* A classifier over crops answers it with
~0.1 M parameters, trains in minutes on the CPU from renders, runs all places of a
frame as one batch far below the 15 ms budget, and its errors stay per place
(a detector would add localisation errors and need box labels). The crops keep
some context around each place (table, tray) so the net can judge colours
relative to their surroundings under tinted or dim light.

Output classes: ``0`` empty, ``1 + k`` part ``k`` of the hotel. The same net also
reads a robot-camera image of a storage box's inside (its central crop).
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np
import torch
from numpy.typing import NDArray
from torch import nn

from .crops import centre_crop
from .layout import Region

PATCH = 32
"""Side of the square crop the net sees, in pixels."""


class PlaceNet(nn.Module):
    """Three conv blocks (16, 32, 64 channels) and a two-layer head."""

    def __init__(self, classes: int, width: int = 16) -> None:
        super().__init__()
        w = width

        def block(cin: int, cout: int) -> nn.Sequential:
            return nn.Sequential(
                nn.Conv2d(cin, cout, 3, padding=1, bias=False),
                nn.BatchNorm2d(cout),
                nn.ReLU(inplace=True),
                nn.MaxPool2d(2),
            )

        self.features = nn.Sequential(block(3, w), block(w, 2 * w), block(2 * w, 4 * w))
        side = PATCH // 8
        self.head = nn.Sequential(
            nn.Flatten(),
            nn.Dropout(0.2),
            nn.Linear(4 * w * side * side, 64),
            nn.ReLU(inplace=True),
            nn.Linear(64, classes),
        )

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        out: torch.Tensor = self.head(self.features(x))
        return out


def to_patch(rgb: NDArray[np.uint8]) -> NDArray[np.uint8]:
    """A crop resized to PATCH×PATCH (area interpolation: no aliasing of small crops)."""
    return np.asarray(cv2.resize(rgb, (PATCH, PATCH), interpolation=cv2.INTER_AREA), dtype=np.uint8)


def to_tensor(patches: NDArray[np.uint8]) -> torch.Tensor:
    """(n, PATCH, PATCH, 3) uint8 → (n, 3, PATCH, PATCH) float in [−1, 1]."""
    x = torch.from_numpy(np.ascontiguousarray(patches)).permute(0, 3, 1, 2).float()
    return x.div_(127.5).sub_(1.0)


class NetClassifier:
    """A :class:`~agr.perception.regions.PlaceClassifier` backed by a trained net."""

    def __init__(self, net: PlaceNet) -> None:
        self.net = net.eval()

    def scores(
        self, crops: Sequence[NDArray[np.uint8]], regions: Sequence[Region] | None = None
    ) -> NDArray[np.float32]:
        if not crops:
            return np.zeros((0, 0), dtype=np.float32)
        batch = np.stack([to_patch(c) for c in crops])
        with torch.inference_mode():
            probs = torch.softmax(self.net(to_tensor(batch)), dim=1)
        return np.asarray(probs.numpy(), dtype=np.float32)

    def box_scores(self, rgb: NDArray[np.uint8]) -> NDArray[np.float32]:
        row: NDArray[np.float32] = self.scores([centre_crop(rgb)])[0]
        return row
