"""Rule stalled_rollouts: a RAGE rollout that can only look on ends with that tail.

The states are the ones RAGE's own rollout policy reaches from the workshop's prior
(a wrong type assumed, or no part on the hotel that could tell the type, while the
worker lacks only parts of its own type). From each, the policy itself is stepped on
the real model, shaped as the search shapes it, and compared with the tail: it must
never deliver, and the tail must have its mean return.
"""

from __future__ import annotations

import dataclasses
import statistics

import pytest

from agr import _native
from agr.plugins.pomdp import Problem, deployed_problem, make_problem
from agr.worlds.hotel import RulesSpec

STEPS = 400  # a stalled rollout runs to the 458-step depth limit


@pytest.fixture(scope="module")
def deployed() -> Problem:
    return deployed_problem("workshop")


def stalled_states(problem: Problem, count: int, seed: int) -> list[_native.AgrState]:
    """The first stalled state of each episode of RAGE's rollout policy from the prior."""
    model = problem.model
    rng = _native.Rng(seed)
    found: list[_native.AgrState] = []
    for _ in range(100 * count):
        state = model.sample_initial(rng)
        for _step in range(300):
            if model.stalled(state):
                found.append(state.copy())
                break
            _, _, terminal = model.step(state, model.rollout_action(state, rng), rng)
            if terminal:
                break
        if len(found) == count:
            return found
    raise AssertionError(f"only {len(found)} stalled states in {100 * count} episodes")


def policy_return(problem: Problem, state: _native.AgrState, rng: _native.Rng) -> tuple[float, int]:
    """The rollout policy's shaped, discounted return over STEPS steps, and how many of
    its actions were deliveries."""
    model = problem.model
    weight = problem.hotel.model.shaping.weight
    total, discount, deliveries = 0.0, 1.0, 0
    for _ in range(STEPS):
        action = model.rollout_action(state, rng)
        deliveries += action >= _native.FIRST_BRING
        before = state.copy()
        _, reward, terminal = model.step(state, action, rng)
        total += discount * (reward + weight * model.shaping_delta(before, state, action))
        discount *= model.discount(action)
        if terminal:
            break
    return total, deliveries


def _with(problem: Problem, **changes: object) -> Problem:
    model = problem.hotel.model
    rules = changes.pop("rules", None)
    if rules is not None:
        model = dataclasses.replace(model, rules=rules)
    if changes:
        model = dataclasses.replace(model, rewards=dataclasses.replace(model.rewards, **changes))
    return make_problem(dataclasses.replace(problem.hotel, model=model))


def test_what_the_type_lacks_is_a_guess_the_policy_never_makes(deployed: Problem) -> None:
    model = deployed.model
    states = stalled_states(deployed, 120, seed=3)
    kinds = {"wrong type assumed": 0, "nothing tells the type": 0}
    for state in states:
        lacking = model.type_mask(state.type) & ~(state.assembled | state.available)
        assert lacking and not lacking & ~model.specific_mask, "a common part is still lacking"
        assert not state.complete
        if state.type_assumed:
            kinds["wrong type assumed"] += 1
        else:
            assert not model.specific_mask & (state.assembled | state.available)
            kinds["nothing tells the type"] += 1
        _, deliveries = policy_return(deployed, state.copy(), _native.Rng(state.assembled + 7))
        assert deliveries == 0
    assert all(kinds.values()), kinds  # both kinds of stall are met


def test_the_tail_has_the_policys_mean_return(deployed: Problem) -> None:
    model = deployed.model
    rng = _native.Rng(11)
    tails, stepped = [], []
    states = stalled_states(deployed, 200, seed=5)
    for state in states:
        for _ in range(5):
            tails.append(model.stalled_return(state.copy(), STEPS, True, rng))
            stepped.append(policy_return(deployed, state.copy(), rng)[0])
    runs = len(tails)
    se = (statistics.pvariance(tails) / runs + statistics.pvariance(stepped) / runs) ** 0.5
    assert abs(statistics.fmean(tails) - statistics.fmean(stepped)) < 4 * se
    assert se < 1.0  # a test that could tell a bias of a few points
    # Without the potential of the inventory looks the tail is what a dead end's is,
    # and that misses what those looks earn (session 7: by 11 where it applied).
    looks_only = [model.dead_end_return(s.copy(), STEPS, True, rng) for s in states]
    assert statistics.fmean(looks_only) < statistics.fmean(stepped) - 4 * se


def test_unshaped_tail_is_the_look_on_tail(deployed: Problem) -> None:
    model = deployed.model
    state = stalled_states(deployed, 1, seed=3)[0]
    tail = model.stalled_return(state.copy(), STEPS, False, _native.Rng(2))
    assert tail == model.dead_end_return(state.copy(), STEPS, False, _native.Rng(2))
    assert model.stalled_return(state.copy(), 0, True, _native.Rng(2)) == 0.0
    with pytest.raises(ValueError, match="steps"):
        model.stalled_return(state.copy(), -1, True, _native.Rng(2))


def test_only_where_the_rule_and_its_bound_hold(deployed: Problem) -> None:
    states = stalled_states(deployed, 20, seed=3)
    off = _with(deployed, rules=RulesSpec(stalled_rollouts=False))
    # A guess that costs nothing may beat a look: then the policy is not stalled.
    cheap_guess = _with(deployed, bring_uninformed=0.0)
    for state in states:
        assert not off.model.stalled(state)
        assert not cheap_guess.model.stalled(state)
    # The prior lacks common parts, which the policy brings once its estimates allow.
    assert not deployed.model.stalled(deployed.model.sample_initial(_native.Rng(1)))
