"""Delivery rewards, checked in the spec's order (§6), and the delivery quirk (§5)."""

from __future__ import annotations

from agr import _native
from agr.plugins.pomdp import Problem

COMMON, A_ONLY, B_ONLY = 0, 1, 4


def informed_state(problem: Problem, type_answers: tuple[int, ...] = ()) -> _native.AgrState:
    """Nothing assembled, nothing available, and two consistent answers of each kind."""
    model = problem.model
    state = model.sample_initial(_native.Rng(3))
    state.available = 0
    state.assembled = 0
    state.type = 0
    for _ in range(2):
        model.observe(state, _native.INSPECT_INVENTORY, model.encode(0))
        model.observe(state, _native.PERCEIVE, model.encode(0))
    for answer in type_answers:
        model.observe(state, _native.INSPECT_TYPE, answer)
    return state


def test_uninformed_delivery_costs_ten(small: Problem) -> None:
    state = small.model.sample_initial(_native.Rng(1))
    state.available = 0
    state.needed = 1 << COMMON
    assert small.model.bring_reward(state, COMMON) == -10.0


def test_needed_common_part_is_the_ideal_delivery(small: Problem) -> None:
    state = informed_state(small)
    state.needed = 1 << COMMON
    assert small.model.bring_reward(state, COMMON) == 2.0


def test_anticipated_common_part(small: Problem) -> None:
    state = informed_state(small)
    assert small.model.bring_reward(state, COMMON) == -2.0


def test_part_already_there_costs_ten(small: Problem) -> None:
    state = informed_state(small)
    state.available = 1 << COMMON
    assert small.model.bring_reward(state, COMMON) == -10.0
    state.available, state.assembled = 0, 1 << COMMON
    assert small.model.bring_reward(state, COMMON) == -10.0


def test_type_specific_part_needs_the_assumed_type(small: Problem) -> None:
    state = informed_state(small)
    state.needed = 1 << A_ONLY
    assert small.model.bring_reward(state, A_ONLY) == -10.0  # type not assumed yet
    believes_a = informed_state(small, type_answers=(1, 1))
    believes_a.needed = 1 << A_ONLY
    assert small.model.bring_reward(believes_a, A_ONLY) == 2.0
    assert small.model.bring_reward(believes_a, B_ONLY) == -10.0  # type A does not use it
    believes_b = informed_state(small, type_answers=(2, 2))
    assert small.model.bring_reward(believes_b, B_ONLY) == -2.0


def test_second_delivery_before_inspection_is_uninformed(small: Problem) -> None:
    """Quirk: a delivery sets P(empty) to exactly 0, which is not reliable."""
    model = small.model
    state = informed_state(small)
    state.needed = 1 << COMMON
    assert model.bring_reward(state, COMMON) == 2.0
    model.step(state, _native.FIRST_BRING + COMMON, _native.Rng(5))
    assert model.estimates(state)["p_empty"][COMMON] == 0.0
    assert not (state.needed >> COMMON) & 1
    state.available &= ~(1 << COMMON)  # the worker used it
    state.needed = 1 << COMMON
    assert model.bring_reward(state, COMMON) == -10.0
