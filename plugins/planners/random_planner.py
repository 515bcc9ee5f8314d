"""``random``: a uniformly random policy, the floor every real planner must beat."""

from __future__ import annotations

import random
import time
from typing import ClassVar

from agr.plugins.api import BeliefSummary, Budget, Decision, PlannerBase
from agr.plugins.pomdp import Problem


class RandomPlanner(PlannerBase):
    """Picks every action uniformly at random; its belief is the prior."""

    name: ClassVar[str] = "random"

    def __init__(self) -> None:
        super().__init__()
        self._rng = random.Random(0)

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        self._rng = random.Random(seed)

    def _plan(self, budget: Budget) -> Decision:
        start = time.perf_counter()
        action = self._rng.randrange(self.problem.num_actions)
        return Decision(
            action=action,
            name=self.problem.action_name(action),
            simulations=0,
            seconds=time.perf_counter() - start,
            particles=0,
        )

    def _update(self, action: int, observation: int) -> None:
        pass  # a random policy ignores what it sees

    def _belief(self) -> BeliefSummary:
        return self.problem.prior()
