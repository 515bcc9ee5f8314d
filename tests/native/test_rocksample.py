"""RockSample(7, 8) on the same planner code: the planners are domain-generic."""

from __future__ import annotations

import statistics

import pytest

from agr import _native


def test_pomcp_solves_rocksample_7_8() -> None:
    model = _native.RockSample(7, 8)
    params = _native.SearchParams()
    params.exploration = 20.0  # the reward range of RockSample's sample/exit rewards
    params.max_depth = 90  # log 0.01 / log 0.95
    results = _native.run_rocksample_episodes(model, params, 1024, 0.0, list(range(100)), 200)
    mean = statistics.fmean(r["discounted_return"] for r in results)
    assert mean >= 7.0, mean
    assert all(r["terminated"] for r in results)


def test_rocksample_rejects_goal_shaping() -> None:
    params = _native.SearchParams()
    params.shaping = True
    with pytest.raises(ValueError, match="no goal potential"):
        _native.RockSamplePlanner(_native.RockSample(7, 8), params, 1)


def test_rocksample_rules() -> None:
    model = _native.RockSample(7, 8)
    rng = _native.Rng(1)
    state = model.sample_initial(rng)
    assert (state.x, state.y) == (0, 3)
    _, reward, _ = model.step(state, 3, rng)  # west, off the grid
    assert reward == -100.0 and (state.x, state.y) == (0, 3)
    for _ in range(6):
        model.step(state, 1, rng)
    _, reward, terminal = model.step(state, 1, rng)  # east, out of the grid
    assert (reward, terminal) == (10.0, True)
