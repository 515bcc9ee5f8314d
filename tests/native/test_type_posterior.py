"""A planner's posterior as the running type estimate (AgrModel.set_type_posterior).

Why it exists: when every part that tells the types apart is missing, no INSPECT_TYPE
answer can be informative, so under the published estimate a delivery of those parts
stays "uninformed" however sure the exact belief is; bayes-rage (informed="posterior")
makes the estimate its root states carry the posterior instead.
"""

from __future__ import annotations

import pytest

from agr import _native
from agr.plugins.pomdp import Problem


def seen_clearly(problem: Problem, assembled: int, available: int) -> _native.AgrState:
    """A state of type B whose hotel and inventory the robot has looked at four times."""
    model = problem.model
    state = model.sample_initial(_native.Rng(5))
    state.type, state.assembled, state.available = 1, assembled, available
    for _ in range(4):
        model.observe(state, _native.PERCEIVE, model.encode(assembled))
        model.observe(state, _native.INSPECT_INVENTORY, model.encode(available))
    return state


def test_a_sure_posterior_makes_a_type_specific_delivery_informed(workshop: Problem) -> None:
    model, hotel = workshop.model, workshop.hotel
    rewards = hotel.model.rewards
    shared = sum(1 << hotel.index(p) for p in ("bright_green", "magenta", "purple", "yellow"))
    state = seen_clearly(workshop, shared, 0)
    black = hotel.index("black")
    assert not model.type_informative(state.assembled)  # no answer can tell the type
    assert model.bring_reward(state, black) == rewards.bring_uninformed
    model.set_type_posterior(state, [0.06, 0.94])
    assert model.estimates(state)["p_type"] == pytest.approx([0.06, 0.94], rel=1e-6)
    assert model.estimates(state)["type_assumed"]
    assert model.bring_reward(state, black) == rewards.bring_anticipated


def test_an_unsure_posterior_leaves_it_uninformed(workshop: Problem) -> None:
    model, hotel = workshop.model, workshop.hotel
    state = seen_clearly(workshop, 0, 0)
    model.set_type_posterior(state, [0.3, 0.7])  # below the entropy test's 0.89
    assert not model.estimates(state)["type_assumed"]
    black = hotel.index("black")
    assert model.bring_reward(state, black) == hotel.model.rewards.bring_uninformed


def test_later_answers_combine_with_the_posterior_by_bayes(workshop: Problem) -> None:
    model = workshop.model
    alpha = workshop.hotel.model.accuracy
    state = seen_clearly(workshop, 0, 0)
    model.observe(state, _native.INSPECT_TYPE, 1)  # one answer "A" already counted
    # the posterior already holds that answer: the estimate is the posterior itself
    model.set_type_posterior(state, [0.9, 0.1])
    assert model.estimates(state)["p_type"] == pytest.approx([0.9, 0.1], rel=1e-6)
    model.observe(state, _native.INSPECT_TYPE, 2)  # then one answer "B"
    a = 0.9 * (1 - alpha)
    b = 0.1 * alpha
    assert model.estimates(state)["p_type"] == pytest.approx([a / (a + b), b / (a + b)], rel=1e-6)


def test_a_wrong_length_is_refused(workshop: Problem) -> None:
    state = workshop.model.sample_initial(_native.Rng(1))
    with pytest.raises(ValueError, match="p_type"):
        workshop.model.set_type_posterior(state, [1.0])


def test_the_omniscient_reference_brings_exactly_the_missing_parts(workshop: Problem) -> None:
    """The native episodes' reference robot: the true type's missing parts, nothing else."""
    hotel = workshop.hotel
    params = _native.SearchParams()
    inventory = ("red", "purple", "magenta", "orange", "bright_green")  # the archetypal one
    available = sum(1 << hotel.index(p) for p in inventory)
    [episode] = _native.run_quality_episodes(
        workshop.model, params, True, 1, [4], 200, 0, available, omniscient=True
    )
    assert episode["terminated"]
    assert episode["deliveries"] == 2  # yellow and dark green
    assert episode["redundant"] == episode["wrong_type"] == 0
    assert episode["seconds_to_complete"] > 0.0
    everything = (1 << len(hotel.parts)) - 1
    [nothing_missing] = _native.run_quality_episodes(
        workshop.model, params, True, 1, [4], 200, 0, everything, omniscient=True
    )
    assert nothing_missing["deliveries"] == 0
    assert nothing_missing["waiting_seconds"] == 0.0
