"""RAGE's potential and Δ (spec §8), and the assist profile's exact potential difference."""

from __future__ import annotations

import dataclasses

from agr import _native
from agr.plugins.pomdp import Problem, make_problem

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


def assist_of(problem: Problem) -> Problem:
    hotel = problem.hotel
    return make_problem(
        dataclasses.replace(hotel, model=dataclasses.replace(hotel.model, profile="assist"))
    )


def test_assist_delta_is_the_exact_potential_difference(small: Problem) -> None:
    assist = assist_of(small)
    model = assist.model
    before, after, action = guessing_delivery(assist)
    after.needed = 0  # the delivery cleared the need
    assert model.shaping_delta(before, after, action) == 1.0
    assert model.shaping_delta(before, after, action) == model.potential(after) - model.potential(
        before
    )


def test_assist_delta_charges_the_failure_that_made_a_part_needed(small: Problem) -> None:
    before, _, _ = guessing_delivery(small)
    before.needed = 0
    failed = before.copy()
    failed.needed = 1 << NEEDED_B_ONLY  # the worker reached for a missing part
    assert small.model.shaping_delta(before, failed, _native.PERCEIVE) == 0.0  # published quirk
    assert assist_of(small).model.shaping_delta(before, failed, _native.PERCEIVE) == -1.0


def test_assist_delta_charges_the_reset_of_a_delivered_container(small: Problem) -> None:
    """Delivering and re-inspecting earns the inventory bonus only under the published Δ."""
    totals = {}
    for name, problem in (("ecmr2025", small), ("assist", assist_of(small))):
        model = problem.model
        state = model.sample_initial(_native.Rng(3))
        state.available, state.assembled, state.needed = 0, 0, 0
        for _ in range(2):  # all containers reliably empty
            model.observe(state, _native.INSPECT_INVENTORY, model.encode(0))
        bring = _native.FIRST_BRING + NEEDED_B_ONLY
        delivered = state.copy()
        model.step(delivered, bring, _native.Rng(5))  # resets that container's estimate
        delivered.available, delivered.assembled, delivered.needed = 1 << NEEDED_B_ONLY, 0, 0
        cycle = model.shaping_delta(state, delivered, bring)
        inspected = delivered
        for _ in range(2):  # until that container is reliable again
            before, inspected = inspected, inspected.copy()
            model.observe(inspected, _native.INSPECT_INVENTORY, model.encode(1 << NEEDED_B_ONLY))
            cycle += model.shaping_delta(before, inspected, _native.INSPECT_INVENTORY)
        totals[name] = cycle
    assert totals["ecmr2025"] == 0.5
    assert totals["assist"] == 0.0


def test_potential_counts_needed_parts_and_uncertainty(small: Problem) -> None:
    model = small.model
    state = model.sample_initial(_native.Rng(1))
    # Not complete (−0.5), type unreliable (−0.5), five containers unreliable (−2.5).
    assert model.potential(state) == -3.5
    state.needed = 0b11
    assert model.potential(state) == -5.5


def test_assist_profile_keeps_only_particles_that_explain_the_observation() -> None:
    from agr.plugins.pomdp import load_problem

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
