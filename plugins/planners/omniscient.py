"""``omniscient``: the reference planner, told the true world before every decision.

No robot can beat it: it knows the worker's hotel type, what is in the inventory, on
the hotel and in storage, so it never needs to look and never guesses. It plans with
RAGE on the fully observed model: before each plan its belief becomes copies of one
particle that holds the true world and estimates that are certain of it (as after
many agreeing observations), so the model's rewards judge its deliveries informed.
What it does not know is the future: the worker's next moves stay random in the
search, as for any planner. Its completion time and worker waiting are the line a
real robot is measured against (``agr bench scenario --planner omniscient``).

The decision node shows it the truth (``set_truth``) because it declares
``reference = True``; elsewhere (the conformance kit, a plain episode) it plans from
the last truth it was shown, or from the prior's first particle before any.
"""

from __future__ import annotations

from typing import ClassVar

from agr import _native
from agr.plugins.api import Budget, Decision
from agr.plugins.pomdp import Problem, TrueState

from .native import RagePlanner

CERTAIN = 24
"""Agreeing observations of each kind that make the particle's estimates certain."""


def _mask(problem: Problem, parts: frozenset[str]) -> int:
    mask = 0
    for part in parts:
        mask |= 1 << problem.hotel.index(part)
    return mask


def informed_particle(
    problem: Problem, truth: TrueState, base: _native.AgrState
) -> _native.AgrState:
    """``base`` (a prior particle) with the true world and estimates certain of it."""
    model = problem.model
    state = base.copy()
    state.type = problem.hotel.type_names.index(truth.hotel_type)
    state.available = _mask(problem, truth.inventory)
    state.assembled = _mask(problem, truth.assembled)
    state.stocked = _mask(problem, truth.in_storage)
    state.needed = 0
    for _ in range(CERTAIN):
        model.observe(state, _native.PERCEIVE, model.encode(state.assembled))
        model.observe(state, _native.INSPECT_INVENTORY, model.encode(state.available))
        model.observe(state, _native.INSPECT_TYPE, 1 + state.type)
    return state


class OmniscientPlanner(RagePlanner):
    """RAGE on the true world: the reference a robot cannot beat."""

    name: ClassVar[str] = "omniscient"
    reference: ClassVar[bool] = True

    def __init__(self, *, exploration: float = 30.0) -> None:
        super().__init__(exploration=exploration, reuse=False)
        self._particles = 0
        self._prior: _native.AgrState | None = None

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        super()._reset(problem, seed, particles)
        self._particles = particles
        self._prior = problem.model.sample_initial(_native.Rng(seed))

    def _plan(self, budget: Budget) -> Decision:
        truth = self.truth
        if truth is not None and self._prior is not None:
            particle = informed_particle(self.problem, truth, self._prior)
            self.native.set_particles(particle, self._particles)
        return super()._plan(budget)

    def _update(self, action: int, observation: int) -> None:
        """Nothing to learn: the next plan starts from the truth again."""
        if self.truth is None:
            super()._update(action, observation)
