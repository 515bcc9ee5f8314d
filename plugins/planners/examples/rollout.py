"""``rollout``: the README's example planner, in plain Python against the plugin API.

For each legal action it simulates, from particles of its belief, that action followed
by a few looks at the workspace ("act, then watch"), and takes the action with the best
mean discounted return. It speaks the typed values of the plugin API: actions are
:class:`~agr.plugins.api.Action` values of ``problem.actions`` (``Decision.of(action,
...)`` names the decision after its action), and ``_update`` receives the action taken
and the decoded :class:`~agr.plugins.api.Observation`. The belief is the native
particle filter (:class:`agr.plugins.belief.ParticleFilter`): the planner has its own
search and leaves belief updating to the core. It is a readable baseline, not a strong planner.
"""

from __future__ import annotations

import math
import time
from typing import ClassVar

from agr import _native
from agr.plugins.api import (
    Action,
    ActionValue,
    BeliefSummary,
    Budget,
    Decision,
    Observation,
    PlannerBase,
    Problem,
)
from agr.plugins.belief import ParticleFilter

WATCH_STEPS = 8
"""Looks simulated after the candidate action."""


class RolloutPlanner(PlannerBase):
    """One-step lookahead over the legal actions with "watch" rollouts."""

    name: ClassVar[str] = "rollout"

    def __init__(self) -> None:
        super().__init__()
        self.filter = ParticleFilter()
        self.rng = _native.Rng(0)
        self.last_seen: Observation | None = None
        """The last observation, decoded (its description goes into the diagnostics)."""

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        self.filter.reset(problem, seed, particles)
        self.rng = _native.Rng(seed + 1)  # every random choice comes from the run's seed
        self.last_seen = None

    def _plan(self, budget: Budget) -> Decision:
        problem, start = self.problem, time.perf_counter()
        # Every particle agrees on which boxes are left, so any one gives the legal set.
        legal = problem.legal_actions(self.filter.particles[0])
        totals = dict.fromkeys(legal, 0.0)  # keyed by Action: each is its int id
        counts = dict.fromkeys(legal, 0)
        done = 0
        while not self._out_of_budget(budget, done, start):
            action = legal[done % len(legal)]  # round robin: each action gets its share
            totals[action] += self._simulate(self.filter.sample(), action)
            counts[action] += 1
            done += 1

        def mean(a: Action) -> float:
            return totals[a] / counts[a] if counts[a] else -math.inf

        best = max(legal, key=mean)
        return Decision.of(
            best,  # an Action of the problem: the decision is named by it
            simulations=done,
            seconds=time.perf_counter() - start,
            particles=len(self.filter.particles),
            actions=tuple(ActionValue.of(a, counts[a], mean(a)) for a in legal),
            extra={"after": self.last_seen.describe() if self.last_seen else "the prior"},
        )

    def _out_of_budget(self, budget: Budget, done: int, start: float) -> bool:
        if self.stop_requested:  # the caller gave up on this plan: end it now
            return True
        if budget.simulations is not None and done >= budget.simulations:
            return True
        late = budget.time_limit is not None and time.perf_counter() - start >= budget.time_limit
        return late and done > 0

    def _simulate(self, state: _native.AgrState, action: Action) -> float:
        """Discounted return of ``action`` then ``WATCH_STEPS`` looks, from ``state``.

        Rollouts call the raw ``model.step`` (observation, reward, terminal): the fast
        path, which takes an Action as it is, an int id.
        """
        model = self.problem.model
        _, total, terminal = model.step(state, action, self.rng)
        discount = model.discount(action)
        perceive = self.problem.action_named("perceive")
        for _ in range(WATCH_STEPS):
            if terminal:
                break
            _, reward, terminal = model.step(state, perceive, self.rng)
            total += discount * reward
            discount *= model.discount(perceive)
        return total

    def _update(self, action: Action, observation: Observation) -> None:
        # Typed and decoded: observation.parts after a look, .delivered after a bring, ...
        self.last_seen = observation
        self.filter.update(action, observation)

    def _belief(self) -> BeliefSummary:
        return self.filter.summary()
