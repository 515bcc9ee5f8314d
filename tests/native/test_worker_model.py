"""The worker's task model (spec §5): assembling, missing parts, mistakes, completion."""

from __future__ import annotations

from agr import _native
from agr.plugins.pomdp import Problem

A = 0


def run_until_done(problem: Problem, state: _native.AgrState, seed: int) -> list[float]:
    rng = _native.Rng(seed)
    rewards = []
    for _ in range(200):
        _, reward, terminal = problem.model.step(state, _native.PERCEIVE, rng)
        rewards.append(reward)
        if terminal:
            return rewards
    raise AssertionError("the worker never finished")


def test_worker_completes_when_every_part_is_available(small: Problem) -> None:
    for seed in range(20):
        state = small.model.sample_initial(_native.Rng(seed))
        state.type, state.available, state.assembled = A, 0b11111, 0
        run_until_done(small, state, seed)
        assert state.complete
        assert state.assembled == small.model.type_mask(A)


def test_completion_reward_is_paid_twice(small: Problem) -> None:
    """Quirk: +5 on the completion step and again on the terminal step."""
    state = small.model.sample_initial(_native.Rng(0))
    state.type, state.available, state.assembled = A, 0b11111, 0
    rewards = run_until_done(small, state, 0)
    assert rewards[-1] == -0.5 + 5.0
    assert rewards[-2] == -0.5 + 5.0


def test_missing_part_is_needed_until_delivered(small: Problem) -> None:
    model = small.model
    missing = 1  # dark part of type A only
    state = model.sample_initial(_native.Rng(2))
    state.type, state.available, state.assembled = A, 0b11111 & ~(1 << missing), 0
    rng = _native.Rng(2)
    saw_failure = False
    for _ in range(100):
        _, reward, _ = model.step(state, _native.PERCEIVE, rng)
        if state.activity == "assemble" and state.result == "fail":
            assert state.object == missing or not (state.available >> state.object) & 1
            if state.object == missing:
                saw_failure = True
                assert reward == -0.5 - 2.0
                break
    assert saw_failure and (state.needed >> missing) & 1
    model.step(state, _native.FIRST_BRING + missing, rng)
    assert not (state.needed >> missing) & 1 and (state.available >> missing) & 1
    run_until_done(small, state, 3)
    assert state.complete


def test_worker_sometimes_mounts_a_wrong_part_and_removes_it(small: Problem) -> None:
    wrong = 4  # type B only
    mounted = removed = 0
    for seed in range(50):
        state = small.model.sample_initial(_native.Rng(seed))
        state.type, state.available, state.assembled = A, 0b11111, 0
        rng = _native.Rng(seed)
        was_on = False
        for _ in range(100):
            _, _, terminal = small.model.step(state, _native.PERCEIVE, rng)
            on = bool((state.assembled >> wrong) & 1)
            mounted += on and not was_on
            removed += was_on and not on
            was_on = on
            if terminal:
                break
        assert not (state.assembled >> wrong) & 1
    assert mounted > 0 and removed == mounted
