"""The timed model (assist profile): one model step is one robot action of its duration."""

from __future__ import annotations

import dataclasses
import math

import pytest

from agr import _native
from agr.plugins.pomdp import Problem, make_problem
from agr.worlds.hotel import TimingSpec

PACE = 10.0


def timed(problem: Problem, *, bring: float, perceive: float = 0.0, **model: float) -> Problem:
    """``problem`` under the assist profile with timing (and other model overrides)."""
    hotel = problem.hotel
    timing = TimingSpec(
        pace=PACE, perceive=perceive, inspect_type=perceive, inspect_inventory=perceive, bring=bring
    )
    spec = dataclasses.replace(hotel.model, profile="assist", timing=timing, **model)
    return make_problem(dataclasses.replace(hotel, model=spec))


def fresh(problem: Problem, available: int, seed: int = 1) -> _native.AgrState:
    state = problem.model.sample_initial(_native.Rng(seed))
    state.type, state.available, state.assembled, state.needed = 0, available, 0, 0
    return state


def test_the_worker_does_not_move_during_an_instant_action(small: Problem) -> None:
    problem = timed(small, bring=0.0, perceive=0.0, pause=0.0, expertise=1.0)
    state = fresh(problem, available=0b11111)
    rng = _native.Rng(2)
    for _ in range(50):
        problem.model.step(state, _native.PERCEIVE, rng)
    assert state.assembled == 0


def test_a_long_action_lets_the_worker_decide_once_per_pace(small: Problem) -> None:
    # A tireless, faultless worker mounts one part per decision: a delivery of two paces
    # sees two parts mounted, one of three paces three.
    for paces in (2, 3):
        problem = timed(small, bring=paces * PACE, pause=0.0, expertise=1.0)
        state = fresh(problem, available=0b11111)
        problem.model.step(state, _native.FIRST_BRING + 4, _native.Rng(7))
        assert bin(state.assembled).count("1") == paces


def test_fractional_durations_give_the_mean_number_of_decisions(small: Problem) -> None:
    problem = timed(small, bring=0.0, perceive=0.3 * PACE, pause=0.0, expertise=1.0)
    rng = _native.Rng(11)
    mounted = 0
    trials = 4000
    for seed in range(trials):
        state = fresh(problem, available=0b11111, seed=seed)
        problem.model.step(state, _native.PERCEIVE, rng)
        mounted += bin(state.assembled).count("1")
    assert mounted / trials == pytest.approx(0.3, abs=0.03)


def test_a_delivery_arrives_after_the_worker_missed_the_part(small: Problem) -> None:
    # Type A needs parts 0–3; part 1 is missing. During a long delivery of part 1 the
    # worker reaches for it and waits; the box arrives at the end and clears the need,
    # and the waiting worker mounts it at its next decision.
    problem = timed(small, bring=20 * PACE, pause=0.0, expertise=1.0)
    model = problem.model
    state = fresh(problem, available=0b11101)
    model.step(state, _native.FIRST_BRING + 1, _native.Rng(3))
    assert state.needed == 0
    assert state.activity == "wait" and state.object == 1
    assert state.available & 0b10
    model.step(state, _native.FIRST_BRING + 4, _native.Rng(4))
    assert state.assembled & 0b10


def test_the_discount_follows_the_duration(small: Problem) -> None:
    problem = timed(small, bring=4 * PACE, perceive=0.5 * PACE)
    gamma = problem.hotel.model.discount
    assert problem.model.discount(_native.PERCEIVE) == pytest.approx(math.sqrt(gamma))
    assert problem.model.discount(_native.FIRST_BRING) == pytest.approx(gamma**4)
    assert small.model.discount(_native.FIRST_BRING) == gamma  # untimed: per action


def test_a_timed_episode_terminates_the_step_after_completion(small: Problem) -> None:
    problem = timed(small, bring=PACE, perceive=PACE, pause=0.0, expertise=1.0)
    state = fresh(problem, available=0b11111)
    rng = _native.Rng(5)
    rewards, terminal, steps = [], False, 0
    while not terminal and steps < 100:
        _, reward, terminal = problem.model.step(state, _native.PERCEIVE, rng)
        rewards.append(reward)
        steps += 1
    assert terminal and state.complete
    assert rewards[-1] == pytest.approx(-0.5 + 5.0)  # the quirk's second completion reward


def test_unused_part_penalty_reads_the_true_type(small: Problem) -> None:
    hotel = small.hotel
    rewards = dataclasses.replace(hotel.model.rewards, bring_unused=-7.0)
    problem = make_problem(
        dataclasses.replace(hotel, model=dataclasses.replace(hotel.model, rewards=rewards))
    )
    state = fresh(problem, available=0)
    b_only = 4
    state.type = 0
    with_a = problem.model.bring_reward(state, b_only)
    state.type = 1
    with_b = problem.model.bring_reward(state, b_only)
    assert with_a - with_b == -7.0


def test_timing_needs_the_assist_profile(small: Problem) -> None:
    hotel = small.hotel
    timing = TimingSpec(pace=PACE, perceive=1, inspect_type=1, inspect_inventory=1, bring=1)
    spec = dataclasses.replace(hotel.model, timing=timing)
    with pytest.raises(ValueError, match="assist"):
        make_problem(dataclasses.replace(hotel, model=spec))


def test_the_workshop_worker_needs_about_nine_decisions(workshop: Problem) -> None:
    # The figure the workshop's pace is calibrated with (worlds/workshop.yaml): a worker
    # with every part at hand, deciding once per step, has mounted type A after 9.4
    # decisions on average (pauses, mistakes and their removal included) and notices
    # it at the next one, at 9.4 paces since its first decision at time 0.
    problem = timed(workshop, bring=PACE, perceive=PACE)
    model = problem.model
    everything = model.type_mask(0) | model.type_mask(1)
    rng = _native.Rng(17)
    episodes, decisions = 3000, 0
    for seed in range(episodes):
        state = fresh(problem, available=everything, seed=seed)
        while not state.complete:
            model.step(state, _native.PERCEIVE, rng)
            decisions += 1
        decisions -= 1  # the decision that notices completion
    assert decisions / episodes == pytest.approx(9.44, abs=0.15)
