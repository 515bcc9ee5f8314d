"""Rule dead_end_rollouts: a rollout that can never see the hotel finished ends with the
return of looking on, computed with only the worker simulated.

The tail must have the distribution of what it replaces in value: stepping the real
model with PERCEIVE to the depth limit (shaped with RAGE's Δ or not). Both of its
paths are checked, the geometric gaps (a look holds at most one worker decision) and
the per-look loop (a fast worker decides during every look).
"""

from __future__ import annotations

import dataclasses
import statistics

import pytest

from agr import _native
from agr.plugins.pomdp import Problem, deployed_problem, make_problem
from agr.worlds.hotel import RulesSpec


def _variant(problem: Problem, pace: float | None = None, **rules: bool) -> Problem:
    model = problem.hotel.model
    if pace is not None:
        assert model.timing is not None
        model = dataclasses.replace(model, timing=dataclasses.replace(model.timing, pace=pace))
    if rules:
        model = dataclasses.replace(model, rules=RulesSpec(**rules))
    return make_problem(dataclasses.replace(problem.hotel, model=model))


@pytest.fixture(scope="module")
def deployed() -> Problem:
    return deployed_problem("workshop")


def dead_end_state(problem: Problem) -> _native.AgrState:
    """Type A with dark green nowhere (its box lost); red and yellow at hand, the rest
    mounted: the worker can still mount two parts, then fails on dark green forever."""
    hotel = problem.hotel
    mask = lambda *names: sum(1 << hotel.index(n) for n in names)  # noqa: E731
    state = problem.model.sample_initial(_native.Rng(5))
    state.type = hotel.type_names.index("A")
    state.assembled = mask("bright_green", "magenta", "purple")
    state.available = mask("red", "yellow", "black")
    state.stocked = mask("orange", "red")
    state.needed = 0
    return state


def stepped_return(
    problem: Problem, state: _native.AgrState, steps: int, shaped: bool, rng: _native.Rng
) -> float:
    """The same tail by stepping the model: PERCEIVE `steps` times, rewards discounted."""
    model = problem.model
    weight = problem.hotel.model.shaping.weight
    total, discount = 0.0, 1.0
    for _ in range(steps):
        before = state.copy()
        _, reward, terminal = model.step(state, _native.PERCEIVE, rng)
        assert not terminal
        if shaped:
            reward += weight * model.shaping_delta(before, state, _native.PERCEIVE)
        total += discount * reward
        discount *= model.discount(_native.PERCEIVE)
    return total


def test_a_dead_end_is_a_part_of_the_true_type_nowhere(deployed: Problem) -> None:
    model, hotel = deployed.model, deployed.hotel
    state = dead_end_state(deployed)
    assert model.dead_end(state)
    state.stocked |= 1 << hotel.index("dark_green")  # its box is back in storage
    assert not model.dead_end(state)
    state = dead_end_state(deployed)
    state.type = hotel.type_names.index("B")  # B does not use dark green; orange is stocked
    assert not model.dead_end(state)
    assert not _variant(deployed, dead_end_rollouts=False).model.dead_end(dead_end_state(deployed))


@pytest.mark.parametrize("pace", [12.5, 1.5], ids=["gaps", "per-look"])
@pytest.mark.parametrize("shaped", [True, False], ids=["shaped", "unshaped"])
def test_the_tail_is_the_return_of_looking_on(deployed: Problem, pace: float, shaped: bool) -> None:
    problem = _variant(deployed, pace=pace)
    model, steps, runs = problem.model, 80, 1500
    rng = _native.Rng(7)
    tails, stepped = [], []
    for _ in range(runs):
        state = dead_end_state(problem)
        tails.append(model.dead_end_return(state, steps, shaped, rng))
        assert model.dead_end(state)  # still: nothing finishes the hotel
        stepped.append(stepped_return(problem, dead_end_state(problem), steps, shaped, rng))
    se = (statistics.pvariance(tails) / runs + statistics.pvariance(stepped) / runs) ** 0.5
    assert abs(statistics.fmean(tails) - statistics.fmean(stepped)) < 4 * se + 1e-9
    # the tail is not a constant: the worker's failures and mounts vary it
    assert statistics.pstdev(tails) > 0.1
    assert statistics.fmean(tails) < steps * problem.hotel.model.rewards.perceive


def test_zero_steps_is_nothing(deployed: Problem) -> None:
    state = dead_end_state(deployed)
    assert deployed.model.dead_end_return(state, 0, True, _native.Rng(1)) == 0.0
    with pytest.raises(ValueError, match="steps"):
        deployed.model.dead_end_return(state, -1, True, _native.Rng(1))
