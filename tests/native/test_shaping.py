"""RAGE's potential and Δ (spec §8), and the assist profile's informed-only bonus."""

from __future__ import annotations

import dataclasses

from agr import _native
from agr.app.pomdp import Problem, make_problem

NEEDED_B_ONLY = 4


def guessing_delivery(problem: Problem) -> tuple[_native.AgrState, _native.AgrState, int]:
    """A needed B-only part delivered while the type is not assumed (a −10 delivery)."""
    model = problem.model
    before = model.sample_initial(_native.Rng(2))
    before.type, before.available, before.assembled = 1, 0, 0
    before.needed = 1 << NEEDED_B_ONLY
    after = before.copy()
    action = _native.FIRST_BRING + NEEDED_B_ONLY
    assert model.bring_reward(before, NEEDED_B_ONLY) == -10.0
    return before, after, action


def test_published_delta_rewards_a_needed_delivery_even_when_guessing(small: Problem) -> None:
    before, after, action = guessing_delivery(small)
    assert small.model.shaping_delta(before, after, action) == 1.0


def test_assist_profile_pays_the_bonus_only_for_informed_deliveries(small: Problem) -> None:
    hotel = small.hotel
    assist = make_problem(
        dataclasses.replace(hotel, model=dataclasses.replace(hotel.model, profile="assist"))
    )
    before, after, action = guessing_delivery(assist)
    assert assist.model.shaping_delta(before, after, action) == 0.0
    model = assist.model
    for _ in range(2):  # make the delivery informed: reliable estimates, type B assumed
        model.observe(before, _native.INSPECT_INVENTORY, model.encode(0))
        model.observe(before, _native.PERCEIVE, model.encode(0))
        model.observe(before, _native.INSPECT_TYPE, 2)
    assert model.bring_reward(before, NEEDED_B_ONLY) == 2.0
    assert model.shaping_delta(before, before.copy(), action) == 1.0


def test_potential_counts_needed_parts_and_uncertainty(small: Problem) -> None:
    model = small.model
    state = model.sample_initial(_native.Rng(1))
    # Not complete (−0.5), type unreliable (−0.5), five containers unreliable (−2.5).
    assert model.potential(state) == -3.5
    state.needed = 0b11
    assert model.potential(state) == -5.5


def test_assist_profile_keeps_only_particles_that_explain_the_observation() -> None:
    from agr.app.pomdp import load_problem

    published = load_problem("small_hotel", accuracy=1.0)
    hotel = published.hotel
    assist = make_problem(
        dataclasses.replace(hotel, model=dataclasses.replace(hotel.model, profile="assist"))
    )
    seen = published.model.encode(0b00011)  # the inventory showed parts 0 and 1
    accepted = {}
    for name, problem in (("ecmr2025", published), ("assist", assist)):
        rng = _native.Rng(4)
        count = 0
        for _ in range(300):
            particle = problem.model.sample_initial(rng)
            particle.available = 0b11000  # two bits away: no single move explains it
            count += problem.model.local_move(particle, _native.INSPECT_INVENTORY, seen, rng)
        accepted[name] = count
    assert accepted["assist"] == 0
    assert 150 < accepted["ecmr2025"] < 250  # moves on other facts go unchecked (2 of 3)
