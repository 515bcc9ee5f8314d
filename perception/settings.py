"""Defaults of training and evaluation, kept free of torch so the CLI starts fast."""

from __future__ import annotations

from dataclasses import dataclass

EVAL_SEED = 1000
"""Seed of the held-out evaluation scenes (training uses other seeds)."""


@dataclass(frozen=True)
class TrainConfig:
    """Size of the data set and the optimisation (defaults: the shipped weights)."""

    scenes: int = 1200
    epochs: int = 10
    batch: int = 128
    lr: float = 3e-3
    width: int = 16
    seed: int = 0
    threads: int = 1
