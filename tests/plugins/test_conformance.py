"""Every registered planner passes the conformance kit, and the kit catches what it must."""

from __future__ import annotations

import random
import time
from collections.abc import Callable

import pytest

from agr.plugins import conformance
from agr.plugins.api import (
    PLANNER_GROUP,
    BeliefSummary,
    Budget,
    Decision,
    Problem,
    available,
    load_plugin,
)
from agr.plugins.planners.random_planner import RandomPlanner

BUILT_INS = ["omniscient", "pomcp", "python-pomcp", "rage", "random", "rollout"]


def test_built_ins_are_registered_through_entry_points() -> None:
    assert set(BUILT_INS) <= set(available(PLANNER_GROUP))


@pytest.mark.parametrize("name", BUILT_INS)
@pytest.mark.parametrize("check", conformance.CHECKS, ids=lambda c: c.__name__)
def test_planner_conforms(name: str, check: Callable[..., None]) -> None:
    factory = load_plugin(PLANNER_GROUP, name)
    check(factory)


class Unseeded(RandomPlanner):
    name = "unseeded"

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        super()._reset(problem, seed, particles)
        self._rng = random.Random()


class Constant(RandomPlanner):
    name = "constant"

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        super()._reset(problem, 0, particles)


class NoBelief(RandomPlanner):
    """The README's old example: its _belief() was `...` (returns None)."""

    name = "always-perceive"

    def _belief(self) -> BeliefSummary:
        return None  # type: ignore[return-value]


class Overruns(RandomPlanner):
    name = "overruns"

    def _plan(self, budget: Budget) -> Decision:
        time.sleep(0.8)
        return super()._plan(budget)


class Greedy(RandomPlanner):
    """Always brings the last part: illegal once its box is gone."""

    name = "greedy"

    def _plan(self, budget: Budget) -> Decision:
        action = self.problem.actions[-1]
        return Decision(action.id, action.name, 0, 0.0, 0)


class Misnamed(RandomPlanner):
    name = "misnamed"

    def _plan(self, budget: Budget) -> Decision:
        return Decision(0, "look", 0, 0.0, 0)


class Deaf(RandomPlanner):
    """Sleeps through a stop request."""

    name = "deaf"

    def _plan(self, budget: Budget) -> Decision:
        if budget.simulations and budget.simulations > 10**6:
            time.sleep(2.0)
        return super()._plan(budget)


class Unsaid(RandomPlanner):
    """Ages nothing and does not say so."""

    name = "unsaid"

    def elapse(self, action: int) -> object:
        return None


@pytest.mark.parametrize(
    ("check", "planner", "message"),
    [
        (conformance.check_determinism, Unseeded, "same seed gave different actions"),
        (conformance.check_seeds_matter, Constant, "seeds 0-5 gave the same"),
        (conformance.check_belief, NoBelief, "belief\\(\\) returned NoneType"),
        (conformance.check_budget, Overruns, "timed by the kit"),
        (conformance.check_legal_actions, Greedy, "does not allow there"),
        (conformance.check_legal_actions, Misnamed, "is not the name of action 0"),
        (conformance.check_stop, Deaf, "after stop\\(\\)"),
        (conformance.check_elapse, Unsaid, "elapse\\(\\) must return True"),
    ],
    ids=lambda v: getattr(v, "__name__", ""),
)
def test_the_kit_fails_with_a_sentence_that_says_what_to_fix(
    check: Callable[..., None], planner: type[RandomPlanner], message: str
) -> None:
    with pytest.raises(AssertionError, match=message) as info:
        check(planner)
    assert f"planner '{planner.name}'" in str(info.value)
