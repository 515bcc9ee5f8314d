"""The pure-Python POMCP agrees statistically with the native POMCP."""

from __future__ import annotations

import math
import statistics

from agr import _native
from agr.plugins.api import Budget
from agr.plugins.planners.python_pomcp import PythonPomcpPlanner
from agr.plugins.pomdp import Problem, load_problem


def python_returns(problem: Problem, sims: int, episodes: int) -> list[float]:
    returns = []
    for seed in range(episodes):
        planner = PythonPomcpPlanner()
        planner.reset(problem, seed, particles=sims)
        rng = _native.Rng(seed + 99)
        world = problem.model.sample_initial(rng)
        total, discount = 0.0, 1.0
        for _ in range(100):
            d = planner.plan(Budget(simulations=sims))
            observation, reward, terminal = problem.model.step(world, d.action, rng)
            total += discount * reward
            discount *= problem.model.discount(d.action)
            planner.update(d.action, observation, terminal)
            if terminal:
                break
        returns.append(total)
    return returns


def test_agrees_with_native_pomcp_at_a_small_budget(small: Problem) -> None:
    sims, episodes = 32, 60
    ours = python_returns(small, sims, episodes)
    native = [
        r["discounted_return"]
        for r in _native.run_agr_episodes(
            small.model, _native.SearchParams(), sims, 0.0, list(range(1000, 1000 + episodes)), 100
        )
    ]
    se = math.hypot(
        statistics.stdev(ours) / math.sqrt(episodes), statistics.stdev(native) / math.sqrt(episodes)
    )
    assert abs(statistics.fmean(ours) - statistics.fmean(native)) < 3 * se
    # And both are clearly better than acting at random (−93.5 at α = 0.85).
    assert statistics.fmean(ours) > -80


def test_respects_the_legal_actions_of_the_workshop_model() -> None:
    parts = load_problem("workshop").hotel.part_names
    workshop = load_problem("workshop", storage=parts)  # one box of each part
    yellow = workshop.bring("yellow")
    for seed in range(4):
        planner = PythonPomcpPlanner()
        planner.reset(workshop, seed, particles=64)
        planner.update(yellow.id, 1)  # yellow was delivered: its box is gone
        for _ in range(3):
            decision = planner.plan(Budget(simulations=64))
            assert decision.action != yellow.id
            assert yellow.id not in {a.action for a in decision.actions}  # never searched
            chosen = workshop.action(decision.action)
            planner.update(chosen.id, 1 if chosen.is_bring else 0)
