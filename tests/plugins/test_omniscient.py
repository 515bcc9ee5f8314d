"""The omniscient reference planner: told the truth, it brings what the worker misses."""

from __future__ import annotations

import pytest

from agr.plugins.api import Budget, is_reference, load_planner
from agr.plugins.pomdp import Problem, TrueState, deployed_problem

ARCHETYPAL = TrueState(
    hotel_type="A",
    inventory=frozenset({"red", "purple", "magenta", "orange", "bright_green"}),
    assembled=frozenset(),
    in_storage=frozenset(
        {"bright_green", "dark_green", "magenta", "purple", "red", "yellow", "black", "orange"}
    ),
)


@pytest.fixture(scope="module")
def deployed() -> Problem:
    return deployed_problem("workshop")


def test_it_is_a_registered_reference_planner() -> None:
    assert is_reference(load_planner("omniscient"))
    assert not is_reference(load_planner("rage"))


def test_told_the_truth_it_brings_a_missing_part_at_once(deployed: Problem) -> None:
    planner = load_planner("omniscient")
    planner.reset(deployed, seed=3, particles=4096)
    planner.set_truth(ARCHETYPAL)  # type: ignore[attr-defined]
    decision = planner.plan(Budget(simulations=4096, threads=1))
    assert decision.name in {"bring:yellow", "bring:dark_green"}


def test_it_follows_the_truth_it_is_shown(deployed: Problem) -> None:
    """Type B with black and orange missing: now black is the part to bring."""
    truth = TrueState(
        hotel_type="B",
        inventory=frozenset({"bright_green", "magenta", "purple", "yellow"}),
        assembled=frozenset(),
        in_storage=ARCHETYPAL.in_storage,
    )
    planner = load_planner("omniscient")
    planner.reset(deployed, seed=4, particles=4096)
    planner.set_truth(truth)  # type: ignore[attr-defined]
    decision = planner.plan(Budget(simulations=4096, threads=1))
    assert decision.name in {"bring:black", "bring:orange"}
