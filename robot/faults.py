"""Fault injection for the skills, seeded per skill so a faulty run repeats exactly.

Faults come from the world file's ``faults`` section (``navigate``, ``pick``, ``place``,
``look``, each with ``grasp_slip``, ``path_blocked`` and ``extra_delay``, and
``perception.dropout``) or are given directly.
Every run of a skill draws from its own generator, seeded from the run seed, the skill's
name and how many times that skill has run, so adding a navigate never changes what a
later pick draws.
"""

from __future__ import annotations

import random
import zlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class SkillFaults:
    """The faults of one skill: probabilities per run and a delay in seconds."""

    grasp_slip: float = 0.0
    path_blocked: float = 0.0
    extra_delay: float = 0.0

    @staticmethod
    def of(spec: Any) -> SkillFaults:
        """From any object with the same attribute names (e.g. the world's FaultSpec)."""
        return SkillFaults(
            float(getattr(spec, "grasp_slip", 0.0)),
            float(getattr(spec, "path_blocked", 0.0)),
            float(getattr(spec, "extra_delay", 0.0)),
        )


@dataclass
class FaultInjector:
    """Hands each skill run its faults and a seeded random generator."""

    seed: int = 0
    faults: Mapping[str, SkillFaults] = field(default_factory=dict)
    dropout: float = 0.0
    """Probability that a camera frame is lost (``faults.perception.dropout``)."""
    _runs: dict[str, int] = field(default_factory=dict)

    @staticmethod
    def from_world(world: Any, seed: int | None = None) -> FaultInjector:
        """From a loaded world: its ``faults`` section and its ``simulation.seed``."""
        spec = getattr(world, "faults", None)
        base = seed if seed is not None else int(getattr(world.simulation, "seed", 0))
        if spec is None:
            return FaultInjector(base)
        skills = {k: SkillFaults.of(v) for k, v in spec.skills().items()}
        return FaultInjector(base, skills, float(spec.perception.dropout))

    def frame_lost(self) -> bool:
        """Whether the next camera frame is lost (drawn from its own seeded generator)."""
        if self.dropout <= 0.0:
            return False
        _, rng, _ = self.next_run("perception")
        return rng.random() < self.dropout

    def for_skill(self, skill: str) -> SkillFaults:
        return self.faults.get(skill, SkillFaults())

    def next_run(self, skill: str) -> tuple[SkillFaults, random.Random, int]:
        """The faults, a generator and a planner seed for the next run of ``skill``."""
        n = self._runs.get(skill, 0)
        self._runs[skill] = n + 1
        key = zlib.crc32(f"{self.seed}:{skill}:{n}".encode())
        rng = random.Random(key)
        return self.for_skill(skill), rng, key
