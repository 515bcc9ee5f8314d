"""States met along episodes of the native model, for tests that ask a rule about them."""

from __future__ import annotations

from collections.abc import Callable

from agr import _native
from agr.plugins.pomdp import Problem

Choose = Callable[[_native.AgrModel, _native.AgrState, _native.Rng], int]


def states_along(
    problem: Problem, count: int, seed: int, choose: Choose, steps: int, every: int
) -> list[_native.AgrState]:
    """Copies of every ``every``-th state of episodes from the prior, each at most
    ``steps`` long, with actions from ``choose``, until ``count`` are collected."""
    model = problem.model
    rng = _native.Rng(seed)
    states: list[_native.AgrState] = []
    while len(states) < count:
        state = model.sample_initial(rng)
        for step in range(steps):
            _, _, terminal = model.step(state, choose(model, state, rng), rng)
            if terminal:
                break
            if step % every == every - 1:
                states.append(state.copy())
    return states


def random_look_or_delivery(model: _native.AgrModel, pick: _native.Rng) -> int:
    """Looks most of the time (as a robot does), a delivery of any part now and then."""
    r = pick.below(10)
    if r < 4:
        return _native.PERCEIVE
    if r < 6:
        return _native.INSPECT_INVENTORY
    if r < 8:
        return _native.INSPECT_TYPE
    return _native.FIRST_BRING + pick.below(model.num_parts)
