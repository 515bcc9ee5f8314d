"""The conformance kit every planner plugin must pass.

A plugin's own test suite runs it with one line::

    from agr.plugins.conformance import check_planner
    def test_conforms(): check_planner(MyPlanner)

Each check raises ``AssertionError`` with a sentence that names the planner, what it
did and what to fix. The kit trusts nothing the planner reports about itself: it
times every call with its own clock, checks the type and shape of every return, and
plays real episodes on two models:

- the small hotel of the published experiment (profile ``ecmr2025``, untimed);
- the workshop (profile ``assist``: timed steps, one box per part in storage, so a
  delivery is illegal once its box is gone — the legal-action mask).
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, partial
from typing import Any

from agr import _native
from agr.plugins.api import (
    Budget,
    Decision,
    Planner,
    PlannerError,
    check_belief_summary,
    check_decision,
    planner_name,
)
from agr.plugins.pomdp import Problem, load_problem

PlannerFactory = Callable[[], Planner]

CALL_SLACK = 0.25
"""Wall seconds a plan may take beyond twice its time budget (measured by the kit): room
for a busy machine's scheduling, none for a search that ignores its budget."""
TIME_TRIES = 3
"""Calls a time budget gets to be kept in (the fastest counts)."""
STOP_WITHIN = 1.0
"""Wall seconds a plan has to end after ``stop()``."""


@cache
def small_hotel() -> Problem:
    """The published experiment's instance at α = 0.85."""
    return load_problem("small_hotel", accuracy=0.85)


@cache
def workshop() -> Problem:
    """The workshop model with one box per part in storage (finite storage)."""
    parts = load_problem("workshop").hotel.part_names
    return load_problem("workshop", storage=parts)


def problems() -> tuple[Problem, ...]:
    return small_hotel(), workshop()


def _label(problem: Problem) -> str:
    return "the workshop" if problem is workshop() else "the small hotel"


@dataclass
class _Calls:
    """The planner under test, with every call timed and its failures explained."""

    planner: Planner
    name: str

    def call(self, what: str, fn: Callable[[], Any]) -> tuple[Any, float]:
        started = time.perf_counter()
        try:
            result = fn()
        except AssertionError:
            raise
        except Exception as exc:
            raise AssertionError(
                f"planner '{self.name}': {what} raised {type(exc).__name__}: {exc}; "
                "a planner must not raise in normal use"
            ) from exc
        return result, time.perf_counter() - started

    def reset(self, problem: Problem, seed: int, particles: int) -> None:
        self.call("reset()", lambda: self.planner.reset(problem, seed, particles))

    def plan(self, problem: Problem, budget: Budget) -> tuple[Decision, float]:
        raw, seconds = self.call("plan()", lambda: self.planner.plan(budget))
        try:
            return check_decision(problem, raw, self.name), seconds
        except PlannerError as exc:
            raise AssertionError(str(exc)) from exc

    def update(
        self, problem: Problem, action: int, observation: int, terminal: bool = False
    ) -> None:
        """``update`` with the typed values the decision node passes (an :class:`Action`
        and the decoded :class:`Observation`)."""
        seen = problem.observation(action, observation)
        what = f"update({seen.action.name}, {seen.describe()!r})"
        self.call(what, lambda: self.planner.update(seen.action, seen, terminal))

    def belief(self, problem: Problem) -> None:
        raw, _ = self.call("belief()", self.planner.belief)
        try:
            check_belief_summary(problem, raw, self.name)
        except PlannerError as exc:
            raise AssertionError(str(exc)) from exc


def _calls(factory: PlannerFactory) -> _Calls:
    try:
        planner = factory()
    except Exception as exc:
        raise AssertionError(
            f"the planner factory raised {type(exc).__name__}: {exc}; "
            "a planner class must be constructible without arguments"
        ) from exc
    return _Calls(planner, planner_name(planner))


def play(
    factory: PlannerFactory,
    seed: int,
    steps: int,
    budget: Budget,
    problem: Problem | None = None,
    env_seed: int | None = None,
) -> list[int]:
    """Play up to ``steps`` real steps against the model; returns the actions taken.

    Every decision is checked: a :class:`Decision` of an action that is legal in the
    true state, and the belief after each update is a well-formed summary.
    """
    problem = problem or small_hotel()
    calls = _calls(factory)
    calls.reset(problem, seed, budget.simulations or 256)
    env_rng = _native.Rng((seed if env_seed is None else env_seed) + 1000)
    world = problem.model.sample_initial(env_rng)
    actions = []
    for _ in range(steps):
        decision, _ = calls.plan(problem, budget)
        legal = problem.legal_actions(world)
        if all(a.id != decision.action for a in legal):
            raise AssertionError(
                f"planner '{calls.name}' chose {decision.name} on {_label(problem)}, which "
                f"the model does not allow there (legal: {', '.join(map(str, legal))}); "
                "choose among problem.legal_actions(state) of a particle"
            )
        actions.append(decision.action)
        observation, _, terminal = problem.model.step(world, decision.action, env_rng)
        calls.update(problem, decision.action, observation, terminal)
        if terminal:
            break
        calls.belief(problem)
    return actions


def check_determinism(factory: PlannerFactory, simulations: int = 64) -> None:
    """The same seed gives the same decisions, on both models."""
    budget = Budget(simulations=simulations)
    for problem in problems():
        first = play(factory, 7, 12, budget, problem)
        second = play(factory, 7, 12, budget, problem)
        if first != second:
            raise AssertionError(
                f"planner '{_name(factory)}': the same seed gave different actions on "
                f"{_label(problem)}: {first} vs {second}; draw every random choice from an "
                "RNG seeded in reset(problem, seed, ...)"
            )


def check_seeds_matter(factory: PlannerFactory, simulations: int = 64) -> None:
    """Another seed can give another run (the seed is not ignored)."""
    budget = Budget(simulations=simulations)
    runs = {tuple(play(factory, seed, 12, budget, small_hotel(), env_seed=0)) for seed in range(6)}
    if len(runs) == 1:
        raise AssertionError(
            f"planner '{_name(factory)}': seeds 0-5 gave the same 12 actions in the same "
            "world; seed the planner's RNG with the seed that reset() receives"
        )


def check_legal_actions(factory: PlannerFactory, simulations: int = 64) -> None:
    """Every decision names a legal action of the problem, on both models."""
    for problem in problems():
        for seed in range(3):
            play(factory, seed, 20, Budget(simulations=simulations), problem)
    # On the workshop a delivered box is gone: its delivery is illegal from then on.
    problem = workshop()
    calls = _calls(factory)
    calls.reset(problem, 4, simulations)
    for part in problem.hotel.part_names[:-1]:
        calls.update(problem, problem.bring(part), 1)
    last = problem.bring(problem.hotel.part_names[-1])
    legal = {a.id for a in problem.actions if not a.is_bring} | {last.id}
    for _ in range(3):
        decision, _ = calls.plan(problem, Budget(simulations=simulations))
        if decision.action not in legal:
            raise AssertionError(
                f"planner '{calls.name}' chose {decision.name} after that box was delivered "
                "(its box is gone under finite storage); respect problem.legal_actions(state)"
            )
        calls.update(problem, decision.action, 1 if decision.action == last else 0)


def check_budget(factory: PlannerFactory) -> None:
    """A simulation budget is never exceeded; a time budget is kept (timed by the kit)."""
    problem = small_hotel()
    calls = _calls(factory)
    calls.reset(problem, 5, 128)
    decision, _ = calls.plan(problem, Budget(simulations=40))
    if decision.simulations > 40:
        raise AssertionError(
            f"planner '{calls.name}' ran {decision.simulations} simulations of a budget of 40"
        )
    for limit in (0.05, 0.2):
        # The fastest of a few tries: a busy machine stretches one call, a planner that
        # ignores its time limit is late every time.
        fastest = math.inf
        for _ in range(TIME_TRIES):
            _, seconds = calls.plan(problem, Budget(time_limit=limit))
            fastest = min(fastest, seconds)
            if fastest <= 2 * limit + CALL_SLACK:
                break
        else:
            raise AssertionError(
                f"planner '{calls.name}': plan() took {fastest:.3f} s (timed by the kit, the "
                f"fastest of {TIME_TRIES} calls) of a {limit} s time budget; check "
                "budget.time_limit in the search loop"
            )


def check_stop(factory: PlannerFactory) -> None:
    """A plan asked to ``stop()`` from another thread ends soon (if the planner can stop).

    The first of a few tries (each with a fresh planner) that ends in time counts: a
    busy machine can keep one plan's thread off the cores past the limit, a planner
    that ignores ``stop()`` overruns every time.
    """
    if not callable(getattr(_calls(factory).planner, "stop", None)):
        return  # the decision node leaves such a plan behind instead
    for _ in range(TIME_TRIES):
        stopped = _stop_once(factory)
        if stopped is not None:
            stopped.update(small_hotel(), _native.PERCEIVE, 0)  # the belief is still usable
            return
    raise AssertionError(
        f"planner '{_name(factory)}': plan() went on for more than {STOP_WITHIN} s after "
        f"stop() ({TIME_TRIES} tries); end the search loop when self.stop_requested is true"
    )


def _stop_once(factory: PlannerFactory) -> _Calls | None:
    """Start a plan of the core's largest budget and stop it: the planner when the plan
    ended within :data:`STOP_WITHIN`, None when it went on."""
    calls = _calls(factory)
    problem = small_hotel()
    calls.reset(problem, 6, 256)
    done = threading.Event()
    failure: list[BaseException] = []

    def run() -> None:
        try:
            calls.plan(problem, Budget(simulations=1 << 24))  # the core's largest budget
        except BaseException as exc:
            failure.append(exc)
        finally:
            done.set()

    threading.Thread(target=run, daemon=True).start()
    time.sleep(0.05)
    stop = getattr(calls.planner, "stop")  # noqa: B009 - an optional capability
    stop()
    if not done.wait(STOP_WITHIN):
        return None
    if failure:
        raise AssertionError(
            f"planner '{calls.name}': a stopped plan() must still return a Decision"
        ) from failure[0]
    return calls


def check_lifecycle(factory: PlannerFactory) -> None:
    """Planning before reset, and updating after the episode ended, are clear errors."""
    problem = small_hotel()
    calls = _calls(factory)
    planner, name = calls.planner, calls.name
    try:
        planner.plan(Budget(simulations=8))
    except PlannerError:
        pass
    except Exception as exc:
        raise AssertionError(
            f"planner '{name}': plan() before reset() raised {type(exc).__name__}: {exc}; "
            "raise agr.plugins.api.PlannerError (PlannerBase does)"
        ) from exc
    else:
        raise AssertionError(f"planner '{name}': plan() before reset() must raise PlannerError")
    calls.reset(problem, 1, 16)
    decision, _ = calls.plan(problem, Budget(simulations=8))
    seen = problem.observation(decision.action, 0)
    calls.update(problem, seen.action, seen, terminal=True)
    for what, call in (
        ("update()", lambda: planner.update(seen.action, seen)),
        ("plan()", lambda: planner.plan(Budget(simulations=8))),
    ):
        try:
            call()
        except PlannerError as exc:
            if "ended" not in str(exc):
                raise AssertionError(
                    f"planner '{name}': unclear error after the end: {exc}"
                ) from exc
        else:
            raise AssertionError(
                f"planner '{name}': {what} after a terminal update must raise PlannerError"
            )
    planner.reset(problem, 1, 16)
    beyond: Any = problem.num_actions  # no action of the problem, as a bare int
    try:
        planner.update(beyond, seen)
    except ValueError:
        pass
    else:
        raise AssertionError(
            f"planner '{name}': update() with an out-of-range action must raise ValueError"
        )


def check_belief(factory: PlannerFactory, simulations: int = 64) -> None:
    """The belief names every type and part, P(type) sums to 1, all values in [0, 1]."""
    for problem in problems():
        calls = _calls(factory)
        calls.reset(problem, 2, simulations)
        for _ in range(3):
            calls.belief(problem)
            decision, _ = calls.plan(problem, Budget(simulations=simulations))
            calls.update(
                problem, decision.action, 1 if decision.action >= _native.FIRST_BRING else 0
            )
        calls.belief(problem)


def check_elapse(factory: PlannerFactory, simulations: int = 64) -> None:
    """A look that observed nothing (``elapse``, if the planner has it) answers a bool,
    and the planner goes on: a valid belief, a plan, an update."""
    if not callable(getattr(_calls(factory).planner, "elapse", None)):
        return
    for problem in problems():
        calls = _calls(factory)
        calls.reset(problem, 2, simulations)
        elapse = partial(
            getattr(calls.planner, "elapse"),  # noqa: B009 - an optional capability
            problem.action(_native.PERCEIVE),
        )
        aged, _ = calls.call("elapse(perceive)", elapse)
        if not isinstance(aged, bool):
            raise AssertionError(
                f"planner '{calls.name}': elapse() must return True (the belief aged by the "
                f"look's time) or False (it cannot), got {aged!r}"
            )
        calls.belief(problem)
        decision, _ = calls.plan(problem, Budget(simulations=simulations))
        calls.update(problem, decision.action, 1 if decision.action >= _native.FIRST_BRING else 0)
        calls.belief(problem)


def _name(factory: PlannerFactory) -> str:
    return planner_name(_calls(factory).planner)


CHECKS = (
    check_determinism,
    check_seeds_matter,
    check_legal_actions,
    check_budget,
    check_stop,
    check_lifecycle,
    check_belief,
    check_elapse,
)


def check_planner(factory: PlannerFactory) -> None:
    """Run every check of the kit."""
    for check in CHECKS:
        check(factory)
