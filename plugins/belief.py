"""Belief updaters: keeping a belief apart from the search that uses it.

As in POMDPs.jl, planning (choosing an action from a belief) and belief updating
(turning a belief, an action and an observation into the next belief) are separate
roles. :class:`BeliefUpdater` is the updater's protocol; :class:`ParticleFilter` is the
native core's particle filter behind it, so a planner written in Python can pair its
own search with a belief that is updated at native speed (see
``agr.plugins.planners.examples.rollout``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

from agr import _native
from agr.plugins.pomdp import Action, BeliefSummary, Observation, Problem


@runtime_checkable
class BeliefUpdater(Protocol):
    """A belief over the model's states that follows the actions and observations."""

    def reset(self, problem: Problem, seed: int, particles: int) -> None:
        """Start from the prior with ``particles`` samples, seeded by ``seed``."""
        ...

    def update(self, action: Action, observation: Observation) -> None:
        """Move the belief to what it is after ``action`` gave ``observation`` (typed;
        bare ints are accepted as well)."""
        ...

    @property
    def particles(self) -> Sequence[_native.AgrState]:
        """The current samples (read-only: copy one before stepping it)."""
        ...

    def summary(self) -> BeliefSummary:
        """The belief by name."""
        ...


class ParticleFilter:
    """The native rejection particle filter (``agr._native.filter_particles``).

    Each update keeps as many particles as before, drawn from the particles that
    explain the observation. When none does (the observation was impossible under
    every particle), the filter restarts from the prior conditioned on that one
    observation and counts it in :attr:`restarts`.
    """

    def __init__(self, attempts: int = 1000) -> None:
        self.attempts = attempts
        self.restarts = 0
        self._problem: Problem | None = None
        self._rng = _native.Rng(0)
        self._particles: list[_native.AgrState] = []
        self._size = 0

    @property
    def problem(self) -> Problem:
        if self._problem is None:
            raise RuntimeError("ParticleFilter: call reset(problem, seed, particles) first")
        return self._problem

    def reset(self, problem: Problem, seed: int, particles: int) -> None:
        if particles <= 0:
            raise ValueError(f"particles: must be > 0, got {particles}")
        self._problem = problem
        self._rng = _native.Rng(seed)
        self._size = particles
        self._particles = self._prior()
        self.restarts = 0

    def _prior(self) -> list[_native.AgrState]:
        model = self.problem.model
        return [model.sample_initial(self._rng) for _ in range(self._size)]

    def update(self, action: int, observation: int) -> None:
        """Keep the particles that explain ``observation`` after ``action`` (an
        :class:`Action` and :class:`Observation`, or their bare ints)."""
        model = self.problem.model
        self.problem.observation(action, observation)  # a clear error for a bad value
        after = _native.filter_particles(
            model, self._particles, action, observation, self._size, self.attempts, self._rng
        )
        if not after:
            self.restarts += 1
            after = _native.filter_particles(
                model, self._prior(), action, observation, self._size, self.attempts, self._rng
            )
        self._particles = after or self._prior()

    @property
    def particles(self) -> Sequence[_native.AgrState]:
        return self._particles

    def sample(self) -> _native.AgrState:
        """A copy of a uniformly drawn particle (to step in a simulation)."""
        return self._particles[self._rng.below(len(self._particles))].copy()

    def summary(self) -> BeliefSummary:
        return self.problem.summarise(self._particles)
