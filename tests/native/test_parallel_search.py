"""Root-parallel search and subtree reuse of the native planners.

Several search trees, each with its own random stream, search from the same root
particles and are merged at the root; a search budgeted in simulations is therefore
deterministic for a seed and a thread count. Between decisions the subtree of the
action taken and the observation received is kept.
"""

from __future__ import annotations

import threading
import time
from typing import Any

import pytest

from agr import _native
from agr.plugins.pomdp import Problem


def rage(threads: int, reuse: bool = True) -> _native.SearchParams:
    params = _native.SearchParams()
    params.shaping = params.pgs_rollouts = True
    params.threads = threads
    params.reuse = reuse
    return params


def episode(problem: Problem, params: _native.SearchParams, seed: int, sims: int) -> list[Any]:
    """Diagnostics of a few decisions along one episode against a seeded world."""
    model = problem.model
    planner = _native.AgrPlanner(model, params, seed)
    planner.reset(sims)
    world_rng = _native.Rng(seed + 100)
    world = model.sample_initial(world_rng)
    out: list[Any] = []
    for _ in range(4):
        d = planner.plan(sims)
        out.append((d["action"], [(a["visits"], a["value"]) for a in d["actions"]]))
        observation, _, terminal = model.step(world, d["action"], world_rng)
        if terminal or not planner.update(d["action"], observation):
            break
    return out


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_a_seed_and_a_thread_count_fix_the_search(small: Problem, threads: int) -> None:
    first = episode(small, rage(threads), seed=5, sims=2048)
    assert first == episode(small, rage(threads), seed=5, sims=2048)
    assert len(first) >= 2


def test_the_root_merges_every_tree(small: Problem) -> None:
    planner = _native.AgrPlanner(small.model, rage(3, reuse=False), 1)
    planner.reset(1000)
    d = planner.plan(1000)
    assert d["threads"] == 3
    assert d["simulations"] == 1000
    assert sum(a["visits"] for a in d["actions"]) == 1000
    best = max(d["actions"], key=lambda a: a["value"] if a["visits"] else 0.0)
    assert d["action"] == best["action"]


@pytest.mark.parametrize("threads", [1, 2])
def test_the_root_keeps_its_visits_after_an_update(workshop: Problem, threads: int) -> None:
    model = workshop.model
    planner = _native.AgrPlanner(model, rage(threads), 3)
    planner.reset(4096)
    d = planner.plan(4096)
    world_rng = _native.Rng(9)
    world = model.sample_initial(world_rng)
    observation, _, _ = model.step(world, d["action"], world_rng)
    assert planner.update(d["action"], observation)
    kept = planner.root_visits
    assert 0 < kept < 4096
    following = planner.plan(1024)
    assert following["reused_visits"] == kept
    assert sum(a["visits"] for a in following["actions"]) == kept + 1024


def test_without_reuse_the_tree_starts_afresh(workshop: Problem) -> None:
    model = workshop.model
    planner = _native.AgrPlanner(model, rage(2, reuse=False), 3)
    planner.reset(2048)
    d = planner.plan(2048)
    world = model.sample_initial(_native.Rng(9))
    observation, _, _ = model.step(world, d["action"], _native.Rng(9))
    planner.update(d["action"], observation)
    assert planner.root_visits == 0
    assert planner.plan(512)["reused_visits"] == 0


def test_a_stop_request_ends_every_thread(workshop: Problem) -> None:
    planner = _native.AgrPlanner(workshop.model, rage(2), 4)
    planner.reset(1000)
    result: dict[str, Any] = {}
    worker = threading.Thread(target=lambda: result.update(planner.plan(10**7, 600.0)))
    worker.start()
    time.sleep(0.3)
    planner.stop()
    worker.join(timeout=30)
    assert not worker.is_alive()
    assert result["stopped"] and 0 < result["simulations"] < 10**7


def test_the_thread_count_may_change_between_decisions(small: Problem) -> None:
    planner = _native.AgrPlanner(small.model, rage(1), 2)
    planner.reset(512)
    assert planner.plan(512)["threads"] == 1
    planner.set_threads(2)
    assert planner.threads == 2 and planner.plan(512)["threads"] == 2
    planner.set_threads(0)
    assert planner.threads == _native.resolve_threads(0) >= 1
    with pytest.raises(ValueError, match="threads"):
        planner.set_threads(-1)


def h7_options(threads: int) -> _native.SearchParams:
    """RAGE with h7's root halving, guided rollouts and max backup."""
    params = rage(threads)
    params.root_halving = params.guided_rollouts = True
    params.max_backup = 4
    return params


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_halving_guided_rollouts_and_max_backup_are_deterministic_per_thread_count(
    small: Problem, threads: int
) -> None:
    first = episode(small, h7_options(threads), seed=7, sims=1500)
    assert first == episode(small, h7_options(threads), seed=7, sims=1500)
    assert len(first) >= 2


@pytest.mark.parametrize("threads", [1, 3])
def test_halving_spends_the_budget_on_the_merged_survivor(small: Problem, threads: int) -> None:
    params = h7_options(threads)
    params.reuse = False
    planner = _native.AgrPlanner(small.model, params, 2)
    planner.reset(1000)
    d = planner.plan(1000)
    assert d["simulations"] == 1000
    assert sum(a["visits"] for a in d["actions"]) == 1000
    # The last round's survivor took the most visits among the legal actions.
    visits = {a["action"]: a["visits"] for a in d["actions"]}
    assert visits[d["action"]] == max(visits.values())
