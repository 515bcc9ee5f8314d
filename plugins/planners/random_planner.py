"""``random``: a uniformly random policy, the floor every real planner must beat.

It picks uniformly among the model's legal actions. To know them it steps one sampled
state with every real action: the boxes left in storage follow the deliveries, which
every state of the belief agrees on.
"""

from __future__ import annotations

import random
import time
from typing import ClassVar

from agr import _native
from agr.plugins.api import BeliefSummary, Budget, Decision, PlannerBase
from agr.plugins.pomdp import Problem


class RandomPlanner(PlannerBase):
    """Picks every action uniformly at random; its belief is the prior."""

    name: ClassVar[str] = "random"

    def __init__(self) -> None:
        super().__init__()
        self._rng = random.Random(0)
        self._model_rng = _native.Rng(0)
        self._state = _native.AgrState()

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        self._rng = random.Random(seed)
        self._model_rng = _native.Rng(seed)
        self._state = problem.model.sample_initial(self._model_rng)

    def _plan(self, budget: Budget) -> Decision:
        start = time.perf_counter()
        legal = self.problem.legal_actions(self._state)
        action = legal[self._rng.randrange(len(legal))].id
        return Decision(
            action=action,
            name=self.problem.action_name(action),
            simulations=0,
            seconds=time.perf_counter() - start,
            particles=0,
        )

    def _update(self, action: int, observation: int) -> None:
        # A random policy ignores what it sees; the sample only tracks the storage.
        self.problem.model.step(self._state, action, self._model_rng)

    def _belief(self) -> BeliefSummary:
        return self.problem.prior()
