"""Reinvigoration (spec §7) skips the particles that cannot explain the observation,
and splits its transforms among the search's threads.

An attempt draws a particle of the previous root, steps it with the real action and
applies a local move; under rule ``explain_last_observation`` it is kept only if a
regenerated reading equals the real one. A particle whose mask is further from the
reading than a step and a move can bring it is rejected whatever the draws
(``AgrModel.may_explain``), so the update counts such attempts as failed without
stepping them: RAGE's update after an inventory look from the workshop's prior, about
400 attempts a transform, 1.6 s → 0.8 s on one thread (``agr_bench --sims 262144``).
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import pytest

from agr import _native
from agr.plugins.pomdp import Problem, load_problem
from agr.worlds.hotel import builtin_world

LOOKS = (_native.PERCEIVE, _native.INSPECT_INVENTORY)


def untimed_workshop(tmp_path: Path) -> Problem:
    """The workshop's assist rules on the untimed chain (one worker step a model step)."""
    text = builtin_world("workshop").read_text()
    lines = [line for line in text.splitlines() if not line.strip().startswith("timing:")]
    assert len(lines) == len(text.splitlines()) - 1
    world = tmp_path / "untimed.yaml"
    world.write_text("\n".join(lines) + "\n")
    return load_problem(world)


def states_and_readings(problem: Problem, seed: int) -> list[tuple[_native.AgrState, int, int]]:
    """(state, look, reading) triples: states along random episodes, each with readings
    at every distance from its own mask, so both answers of may_explain occur."""
    model, rng = problem.model, _native.Rng(seed)
    parts = (1 << model.num_parts) - 1
    out = []
    for _ in range(40):
        state = model.sample_initial(rng)
        for _ in range(int(rng.below(12))):
            action = int(rng.below(model.num_actions))
            if model.step(state, action, rng)[2]:
                break
        for look in LOOKS:
            truth = state.assembled if look == _native.PERCEIVE else state.available
            for _ in range(6):
                flips = 0
                for _ in range(int(rng.below(9))):
                    flips |= 1 << int(rng.below(model.num_parts))
                out.append((state.copy(), look, model.encode((truth ^ flips) & parts)))
    return out


@pytest.mark.parametrize("timed", [True, False])
def test_a_particle_that_may_not_explain_a_reading_is_never_accepted(
    workshop: Problem, tmp_path: Path, timed: bool
) -> None:
    problem = workshop if timed else untimed_workshop(tmp_path)
    model, rng = problem.model, _native.Rng(3)
    assert model.rules.explain_last_observation
    answers = Counter()
    for state, look, reading in states_and_readings(problem, seed=11 if timed else 12):
        may = model.may_explain(state, look, reading)
        answers[may] += 1
        if may:
            continue
        for _ in range(150):
            s = state.copy()
            model.step(s, look, rng)
            assert not model.local_move(s, look, reading, rng)
    assert answers[False] > 100 and answers[True] > 100, answers


def test_every_particle_may_explain_under_the_published_moves(small: Problem) -> None:
    """The published moves check at most their own fact, so any particle can be kept."""
    model, rng = small.model, _native.Rng(5)
    assert not model.rules.explain_last_observation
    state = model.sample_initial(rng)
    far = model.encode(~state.available & ((1 << model.num_parts) - 1))
    assert model.may_explain(state, _native.INSPECT_INVENTORY, far)


def transform_only(threads: int, transforms: int) -> _native.SearchParams:
    params = _native.SearchParams()
    params.shaping = params.pgs_rollouts = True
    params.threads = threads
    params.transforms = transforms
    return params


def marginals(model: _native.AgrModel, states: list[_native.AgrState]) -> list[float]:
    return [
        sum(bool(s.available & (1 << p)) for s in states) / len(states)
        for p in range(model.num_parts)
    ]


def test_the_transforms_draw_what_a_plain_transform_loop_draws(workshop: Problem) -> None:
    """The native update (candidates only, geometric skips, two threads) against the
    spec's loop written out here over the same root particles: per part, the share of
    transformed particles holding it at hand agrees within 5 standard errors."""
    model = workshop.model
    reading = model.encode(0b10110010)
    planner = _native.AgrPlanner(model, transform_only(2, 3000), 7)
    planner.reset(4000)
    root = planner.particles()
    assert planner.update(_native.INSPECT_INVENTORY, reading)  # no search: transforms only
    native = planner.particles()
    assert 2000 < len(native) <= 3000

    rng, plain = _native.Rng(8), []
    while len(plain) < 1500:
        for _ in range(1000):
            s = root[int(rng.below(len(root)))].copy()
            model.step(s, _native.INSPECT_INVENTORY, rng)
            if model.local_move(s, _native.INSPECT_INVENTORY, reading, rng):
                plain.append(s)
                break
    for got, want in zip(marginals(model, native), marginals(model, plain), strict=True):
        se = (want * (1 - want) / len(plain) + got * (1 - got) / len(native)) ** 0.5
        assert abs(got - want) <= 5 * max(se, 0.01), (got, want)


def test_a_seed_and_a_thread_count_fix_the_transformed_belief(workshop: Problem) -> None:
    def belief(threads: int, seed: int) -> list[tuple[int, int, int]]:
        planner = _native.AgrPlanner(workshop.model, transform_only(threads, 500), seed)
        planner.reset(2000)
        planner.update(_native.INSPECT_INVENTORY, workshop.model.encode(0b01011010))
        return [(s.type, s.available, s.assembled) for s in planner.particles()]

    assert belief(2, 4) == belief(2, 4)
    assert belief(2, 4) != belief(2, 5)
    assert len(belief(1, 4)) > 300 and len(belief(2, 4)) > 300
