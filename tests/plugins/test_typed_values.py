"""A planner gets and returns typed values: the :class:`Action` it chose, the decoded
:class:`Observation` it received. Both are ints too, so plugins written for bare ids
(and the native calls) keep working."""

from __future__ import annotations

import copy
import json
import pickle
from typing import Any, ClassVar

import pytest

from agr import _native
from agr.plugins.api import (
    Action,
    BeliefSummary,
    Budget,
    Decision,
    Observation,
    PlannerBase,
    PlannerError,
    Problem,
    check_decision,
)
from agr.plugins.conformance import check_planner
from agr.plugins.planners.native import RagePlanner


def test_an_action_is_its_id_with_a_name(small: Problem) -> None:
    bring = small.bring(small.hotel.part_names[2])
    assert isinstance(bring, int) and bring == bring.id == 5 and hash(bring) == hash(5)
    assert (bring.kind, bring.part, bring.name, str(bring)) == (
        "bring",
        small.hotel.part_names[2],
        f"bring:{small.hotel.part_names[2]}",
        f"bring:{small.hotel.part_names[2]}",
    )
    assert small.actions[bring] is bring and small.action(5) is bring
    for same in (copy.deepcopy(bring), pickle.loads(pickle.dumps(bring))):
        assert same.same(bring) and same.name == bring.name
    assert json.dumps({"action": bring}) == '{"action": 5}'
    with pytest.raises(AttributeError, match="read-only"):
        bring.part = "other"  # type: ignore[misc]


def test_an_observation_is_its_value_decoded(small: Problem) -> None:
    perceive = small.action_named("perceive")
    parts = small.hotel.part_names
    value = small.encode_parts([parts[0], parts[3]])
    seen = small.observation(perceive, value)
    assert isinstance(seen, int) and seen == seen.value == value
    assert seen.action is perceive and seen.parts == {parts[0], parts[3]}
    assert pickle.loads(pickle.dumps(seen)).parts == seen.parts
    delivered = small.observation(small.bring(parts[0]), _native.BRING_DELIVERED)
    assert delivered.delivered and not delivered.lost and delivered.parts is None
    assert "delivered" in delivered.describe()


def test_a_typed_step_decodes_what_the_model_gave(small: Problem) -> None:
    inspect = small.action_named("inspect_inventory")
    state = small.model.sample_initial(_native.Rng(3))
    raw = small.model.step(state.copy(), inspect, _native.Rng(4))  # an Action goes in as is
    step = small.step(state.copy(), inspect, _native.Rng(4))
    assert (step.observation.value, step.reward, step.terminal) == raw
    assert step.observation.action is inspect and step.observation.parts is not None


class Recording(RagePlanner):
    """RAGE that records what its hooks receive."""

    name: ClassVar[str] = "recording"

    def __init__(self) -> None:
        super().__init__()
        self.received: list[tuple[Any, Any]] = []

    def _update(self, action: Action, observation: Observation) -> None:
        self.received.append((action, observation))
        super()._update(action, observation)


def test_update_hands_the_hook_typed_values_even_from_bare_ints(small: Problem) -> None:
    planner = Recording()
    planner.reset(small, 1, 64)
    decision = planner.plan(Budget(simulations=32))
    assert isinstance(decision.action, Action)  # PlannerBase hands on the typed action
    planner.update(int(decision.action), 0)  # an old caller's bare ints
    planner.update(small.observation(decision.action, 0).action, small.observation(0, 1))
    (a, o), (b, p) = planner.received
    assert isinstance(a, Action) and isinstance(o, Observation) and o.action is a
    assert isinstance(b, Action) and isinstance(p, Observation)
    with pytest.raises(ValueError, match="out of range"):
        planner.update(small.action_named("inspect_type"), 99)  # no such observation


def test_a_bare_int_decision_is_accepted_and_made_typed(small: Problem) -> None:
    old = Decision(action=3, name=small.action_name(3), simulations=1, seconds=0.0, particles=0)
    checked = check_decision(small, old, "old")
    assert isinstance(checked.action, Action) and checked.action.same(small.actions[3])
    typed = Decision.of(small.actions[4], simulations=1, seconds=0.0, particles=0)
    assert check_decision(small, typed, "new") is typed and typed.name == small.action_name(4)


def test_an_action_of_another_problem_is_refused(small: Problem, workshop: Problem) -> None:
    # Same id, another part: a planner that kept the actions of an earlier problem.
    theirs = next(a for a in workshop.actions if a.is_bring and not small.actions[a].same(a))
    stale = Decision.of(theirs, simulations=1, seconds=0.0, particles=0)
    with pytest.raises(PlannerError, match="not an action of this problem"):
        check_decision(small, stale, "stale")


class DecodesObservations(PlannerBase):
    """Plans a random look and reads every observation by its typed fields."""

    name: ClassVar[str] = "decodes"

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        self.rng = _native.Rng(seed)
        self.seen: list[str] = []

    def _plan(self, budget: Budget) -> Decision:
        looks = [a for a in self.problem.actions if not a.is_bring]
        return Decision.of(
            looks[self.rng.below(len(looks))], simulations=1, seconds=0.0, particles=0
        )

    def _update(self, action: Action, observation: Observation) -> None:
        assert observation.action is action  # the decision node's and the kit's promise
        self.seen.append(observation.describe())

    def _belief(self) -> BeliefSummary:
        return self.problem.prior()


def test_the_kit_feeds_typed_values(small: Problem) -> None:
    check_planner(DecodesObservations)
