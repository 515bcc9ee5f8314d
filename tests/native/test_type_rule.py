"""The K-type rule switch consistent_types: INSPECT_TYPE and informed deliveries for K types."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from agr import _native
from agr.perception.observations import type_informative
from agr.plugins.pomdp import Problem, load_problem, make_problem
from agr.worlds.hotel import HotelSpec, load_hotel

WORLDS = Path(__file__).resolve().parents[2] / "worlds"


@pytest.fixture(scope="module", params=["workshop_3types", "workshop_4types"])
def k_world(request: pytest.FixtureRequest) -> Problem:
    return load_problem(WORLDS / f"{request.param}.yaml")


def with_rule(hotel: HotelSpec, on: bool) -> HotelSpec:
    """The hotel with the K-type rule switch set."""
    rules = replace(hotel.model.rules, consistent_types=on)
    return replace(hotel, model=replace(hotel.model, rules=rules))


def names(hotel: HotelSpec, mask: int) -> list[str]:
    return [p for i, p in enumerate(hotel.part_names) if mask >> i & 1]


def test_python_and_native_agree_on_informative_answers(k_world: Problem) -> None:
    hotel, model = k_world.hotel, k_world.model
    assert hotel.model.rules.consistent_types
    for mask in range(2 ** len(hotel.parts)):
        assert model.type_informative(mask) == type_informative(hotel, names(hotel, mask)), mask


def test_for_two_types_both_rules_answer_alike(workshop: Problem) -> None:
    consistent = with_rule(workshop.hotel, True)
    other = make_problem(consistent).model
    for mask in range(256):
        assert workshop.model.type_informative(mask) == other.type_informative(mask)


def test_a_type_without_parts_of_its_own_can_be_named() -> None:
    """Type C of the 3-type world: the published rule never answers, the K-type rule does."""
    hotel = load_hotel(WORLDS / "workshop_3types.yaml")
    published = make_problem(with_rule(hotel, False))
    consistent = make_problem(hotel)
    c_parts = sum(1 << i for i in hotel.type_parts("C"))
    assert not published.model.type_informative(c_parts)
    assert consistent.model.type_informative(c_parts)
    assert consistent.model.consistent_types(c_parts) == 0b100


def test_a_delivery_is_informed_when_every_likely_type_uses_the_part() -> None:
    problem = load_problem(WORLDS / "workshop_4types.yaml")
    model, hotel = problem.model, problem.hotel
    state = model.sample_initial(_native.Rng(1))
    red = hotel.index("red")
    dark_green, black = hotel.index("dark_green"), hotel.index("black")
    state.type = 0  # A: dark green + red
    state.assembled = 1 << red
    state.available = 0
    for _ in range(4):  # the hotel and the inventory seen clearly
        model.observe(state, _native.PERCEIVE, model.encode(1 << red))
        model.observe(state, _native.INSPECT_INVENTORY, model.encode(0))
    uninformed = hotel.model.rewards.bring_uninformed
    # red leaves A and D; neither dark green (A) nor black (D) is used by both
    assert model.type_informative(state.assembled)
    assert model.bring_reward(state, dark_green) == uninformed
    unused = hotel.model.rewards.bring_unused  # black is not A's, whatever is believed
    assert model.bring_reward(state, black) == uninformed + unused
    # INSPECT_TYPE answers A twice: D is no longer likely, dark green is informed
    for _ in range(2):
        model.observe(state, _native.INSPECT_TYPE, 1)
    assert model.estimates(state)["p_type"][0] > 0.89
    assert model.bring_reward(state, dark_green) == hotel.model.rewards.bring_anticipated
    assert model.bring_reward(state, black) == uninformed + unused  # D is no longer likely


def test_the_published_rule_keeps_its_sticky_assumption(workshop: Problem) -> None:
    model, hotel = workshop.model, workshop.hotel
    state = model.sample_initial(_native.Rng(2))
    state.type, state.assembled, state.available = 0, 0, 0
    dark_green = hotel.index("dark_green")
    for _ in range(4):
        model.observe(state, _native.PERCEIVE, model.encode(0))
        model.observe(state, _native.INSPECT_INVENTORY, model.encode(0))
    model.observe(state, _native.INSPECT_TYPE, 1)
    assert model.bring_reward(state, dark_green) == hotel.model.rewards.bring_anticipated
    model.observe(state, _native.INSPECT_TYPE, 2)  # the estimate drifts back to 0.5 ...
    assert model.estimates(state)["type_assumed"]  # ... but 'assumed' sticks (spec §4)
    # and the believed type of a tie is the later one (B), which has no dark green
    assert model.bring_reward(state, dark_green) == hotel.model.rewards.bring_uninformed
