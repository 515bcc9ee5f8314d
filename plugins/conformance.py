"""The conformance kit every planner plugin must pass.

A plugin's own test suite runs it with one line::

    from agr.plugins.conformance import check_planner
    def test_conforms(): check_planner(MyPlanner)

Each check raises ``AssertionError`` with a message that says what the plugin did
wrong. The checks play short episodes on the small hotel against the native model,
so they need nothing but the planner.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from agr import _native
from agr.plugins.api import Budget, Planner, PlannerError
from agr.plugins.pomdp import Problem, load_problem

PlannerFactory = Callable[[], Planner]


def _problem() -> Problem:
    return load_problem("small_hotel", accuracy=0.85)


def play(
    factory: PlannerFactory, seed: int, steps: int, budget: Budget, problem: Problem | None = None
) -> list[int]:
    """Play up to ``steps`` real steps against the model; returns the actions taken."""
    problem = problem or _problem()
    planner = factory()
    planner.reset(problem, seed, particles=budget.simulations or 256)
    env_rng = _native.Rng(seed + 1000)
    world = problem.model.sample_initial(env_rng)
    actions = []
    for _ in range(steps):
        decision = planner.plan(budget)
        actions.append(decision.action)
        observation, _, terminal = problem.model.step(world, decision.action, env_rng)
        planner.update(decision.action, observation, terminal)
        if terminal:
            break
    return actions


def check_determinism(factory: PlannerFactory, simulations: int = 64) -> None:
    """The same seed gives the same decisions; another seed may differ."""
    budget = Budget(simulations=simulations)
    first = play(factory, 7, 12, budget)
    second = play(factory, 7, 12, budget)
    assert first == second, f"same seed, different actions: {first} vs {second}"


def check_legal_actions(factory: PlannerFactory, simulations: int = 64) -> None:
    """Every decision names an action of the problem, and its name matches."""
    problem = _problem()
    planner = factory()
    planner.reset(problem, 3, particles=simulations)
    decision = planner.plan(Budget(simulations=simulations))
    assert 0 <= decision.action < problem.num_actions, f"illegal action {decision.action}"
    assert decision.name == problem.action_name(decision.action)
    for seed in range(3):
        for action in play(factory, seed, 20, Budget(simulations=simulations)):
            assert 0 <= action < problem.num_actions, f"illegal action {action}"


def check_budget(factory: PlannerFactory) -> None:
    """A simulation budget is never exceeded; a time budget is kept to within 50 ms."""
    problem = _problem()
    planner = factory()
    planner.reset(problem, 5, particles=128)
    decision = planner.plan(Budget(simulations=40))
    assert decision.simulations <= 40, f"ran {decision.simulations} simulations of 40"
    decision = planner.plan(Budget(time_limit=0.05))
    assert decision.seconds <= 0.1, f"took {decision.seconds:.3f} s of a 0.05 s budget"


def check_lifecycle(factory: PlannerFactory) -> None:
    """Planning before reset, and updating after the episode ended, are clear errors."""
    problem = _problem()
    planner = factory()
    try:
        planner.plan(Budget(simulations=8))
    except PlannerError:
        pass
    else:
        raise AssertionError("plan() before reset() must raise PlannerError")
    planner.reset(problem, 1, particles=16)
    decision = planner.plan(Budget(simulations=8))
    planner.update(decision.action, 0, terminal=True)
    for call in (
        lambda: planner.update(decision.action, 0),
        lambda: planner.plan(Budget(simulations=8)),
    ):
        try:
            call()
        except PlannerError as exc:
            assert "ended" in str(exc), f"unclear error after the end: {exc}"
        else:
            raise AssertionError("update()/plan() after a terminal update must raise PlannerError")
    try:
        planner.reset(problem, 1, particles=16)
        planner.update(problem.num_actions, 0)
    except ValueError:
        pass
    else:
        raise AssertionError("update() with an out-of-range action must raise ValueError")


def check_belief(factory: PlannerFactory, simulations: int = 64) -> None:
    """The belief names every type and part, P(type) sums to 1, all values in [0, 1]."""
    problem = _problem()
    planner = factory()
    planner.reset(problem, 2, particles=simulations)
    for _ in range(3):
        belief = planner.belief()
        assert set(belief.p_type) == set(problem.hotel.type_names)
        assert set(belief.p_assembled) == set(problem.hotel.part_names)
        assert set(belief.p_empty) == set(problem.hotel.part_names)
        total = sum(belief.p_type.values())
        assert math.isclose(total, 1.0, abs_tol=1e-9), f"P(type) sums to {total}"
        for value in (
            *belief.p_type.values(),
            *belief.p_assembled.values(),
            *belief.p_empty.values(),
        ):
            assert 0.0 <= value <= 1.0, f"probability {value} outside [0, 1]"
        assert 0.0 <= belief.entropy <= math.log2(len(problem.hotel.types)) + 1e-9
        decision = planner.plan(Budget(simulations=simulations))
        planner.update(decision.action, 1 if decision.action >= 3 else 0)


CHECKS = (check_determinism, check_legal_actions, check_budget, check_lifecycle, check_belief)


def check_planner(factory: PlannerFactory) -> None:
    """Run every check of the kit."""
    for check in CHECKS:
        check(factory)
