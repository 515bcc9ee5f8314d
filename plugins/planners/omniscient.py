"""``omniscient``: the reference planner, told the true world before every decision.

No robot can beat it: it knows the worker's hotel type, what is in the inventory, on
the hotel and in storage, and which part the worker is waiting for, so it never needs
to look and never guesses. Its completion time and worker waiting are the line a real
robot is measured against (``agr bench scenario --planner omniscient``, ``agr bench
suite``). Two policies (option ``policy``):

- ``rule`` (the default): the native core's ``omniscient_action``, the same robot as
  the reference of the native episodes (``agr bench suite --native``): bring the true
  type's parts that are neither mounted nor at hand (and still in storage), the one the
  worker waits for first; else watch. Why this is the best a robot that knows the world
  can do: the worker draws its next part uniformly among its type's unmounted parts,
  so no delivery order beats another in expectation, and a look tells such a robot
  nothing, so the first trip starts at once. No search: a decision costs microseconds,
  so the reference runs of a sweep cost their physics only.
- ``search``: RAGE on the fully observed model, the earlier reference: the world's
  model with sensors of accuracy :data:`OBSERVED` (a look's answer is the truth, so a
  look has one observation in the search, not 2^N noisy ones), and before each plan
  its belief becomes copies of one particle that holds the true world and estimates
  that are certain of it (as after many agreeing observations), so the model's rewards
  judge its deliveries informed; it searches over the deliveries that can help only.
  The worker's next moves stay random in its search. It is the weaker reference: its
  rewards ask for reliable estimates, so it looks before its first delivery, and on
  the quick suite the worker waited longer with it than with the rule (README, "The
  scenario suite with real runs").

When the truth says the worker cannot finish (a part of the true type is nowhere: not
mounted, not at hand, no box in storage, e.g. a part that fell out of its box), no
action of the robot can change that (and under ``search`` every simulation would run
to the depth limit): it then takes a look and says why in ``Decision.extra["dead_end"]``.

The decision node shows it the truth (``set_truth``) because it declares
``reference = True``; elsewhere (the conformance kit, a plain episode), never shown
one, it acts on its own particle belief as RAGE would keep it.
"""

from __future__ import annotations

from dataclasses import replace
from typing import ClassVar, Literal

from agr import _native
from agr.plugins.api import Budget, Decision
from agr.plugins.pomdp import Problem, TrueState, make_problem, rules_of

from .native import RagePlanner

ReferencePolicy = Literal["rule", "search"]

CERTAIN = 24
"""Agreeing observations of each kind that make the particle's estimates certain."""

OBSERVED = 1.0 - 1e-6
"""The sensors' accuracy of the fully observed model. Not exactly 1: the model's
published entropy test calls a probability of exactly 0 or 1 unreliable (rule
``certain_unreliable``), which would make every delivery a guess."""


def observed_problem(problem: Problem) -> Problem:
    """``problem``'s model with sensors that see the truth (accuracy :data:`OBSERVED`)
    and the same boxes in storage."""
    storage: list[str] = []
    if rules_of(problem.hotel.model).finite_storage:
        start = problem.model.sample_initial(_native.Rng(0))
        names = problem.hotel.part_names
        storage = [name for i, name in enumerate(names) if start.stocked >> i & 1]
    hotel = replace(problem.hotel, model=replace(problem.hotel.model, accuracy=OBSERVED))
    return make_problem(hotel, storage=storage)


def useful_parts(problem: Problem, truth: TrueState) -> frozenset[str]:
    """The parts a delivery can help with: of the true type, neither mounted nor at hand.

    Any other delivery is redundant or of the wrong type (``agr.app.summary``), which the
    reference knows; it searches over deliveries of these parts only (IRE's relevant
    action groups, told instead of estimated). Why: late in a run, with the last part at
    hand, its tree still valued a delivery of a mounted part above every look (README,
    "The assistance scenario").
    """
    have = truth.assembled | truth.inventory
    return frozenset(p for p in problem.hotel.types[truth.hotel_type] if p not in have)


def missing_for_good(problem: Problem, truth: TrueState) -> list[str]:
    """Parts of the true type that are nowhere: not mounted, not at hand, not in storage."""
    present = truth.assembled | truth.inventory | truth.in_storage
    return [p for p in problem.hotel.types[truth.hotel_type] if p not in present]


def _mask(problem: Problem, parts: frozenset[str]) -> int:
    mask = 0
    for part in parts:
        mask |= 1 << problem.hotel.index(part)
    return mask


def true_particle(problem: Problem, truth: TrueState, base: _native.AgrState) -> _native.AgrState:
    """``base`` (a prior particle) holding the true world: type, inventory, hotel,
    storage and the worker's needs (its estimates are ``base``'s)."""
    state = base.copy()
    state.type = problem.hotel.type_names.index(truth.hotel_type)
    state.available = _mask(problem, truth.inventory)
    state.assembled = _mask(problem, truth.assembled)
    state.stocked = _mask(problem, truth.in_storage)
    state.needed = _mask(problem, truth.needed)
    return state


def informed_particle(
    problem: Problem, truth: TrueState, base: _native.AgrState
) -> _native.AgrState:
    """``base`` (a prior particle) with the true world and estimates certain of it."""
    model = problem.model
    state = true_particle(problem, replace(truth, needed=frozenset()), base)
    for _ in range(CERTAIN):
        model.observe(state, _native.PERCEIVE, model.encode(state.assembled))
        model.observe(state, _native.INSPECT_INVENTORY, model.encode(state.available))
        model.observe(state, _native.INSPECT_TYPE, 1 + state.type)
    return state


class OmniscientPlanner(RagePlanner):
    """The reference a robot cannot beat: the native rule, or RAGE, on the true world."""

    name: ClassVar[str] = "omniscient"
    reference: ClassVar[bool] = True

    def __init__(self, *, policy: ReferencePolicy = "rule", exploration: float = 30.0) -> None:
        super().__init__(exploration=exploration, reuse=False)
        if policy not in ("rule", "search"):
            raise ValueError(f"policy: expected 'rule' or 'search', got {policy!r}")
        self.policy: ReferencePolicy = policy
        self.params.ire = True  # its relevant parts are told, not estimated (see _plan)
        self._particles = 0
        self._prior: _native.AgrState | None = None
        self._observed: Problem | None = None

    def _reset(self, problem: Problem, seed: int, particles: int) -> None:
        self._observed = observed_problem(problem)
        # The search plans on the fully observed model; the rule's belief (used only
        # when no truth is shown) must follow the real sensors, whose noisy answers the
        # observed model would reject.
        searched = self._observed if self.policy == "search" else problem
        self._native = _native.AgrPlanner(searched.model, self.params, seed)
        self._native.reset(particles)
        self._particles = particles
        self._prior = self._observed.model.sample_initial(_native.Rng(seed))

    def _plan(self, budget: Budget) -> Decision:
        truth = self.truth
        if truth is not None:
            gone = missing_for_good(self.problem, truth)
            if gone:
                return self._told(
                    _native.PERCEIVE,
                    {"dead_end": f"the worker cannot finish: {', '.join(gone)} is nowhere"},
                )
        if self.policy == "rule":
            return self._rule(truth)
        if truth is not None and self._prior is not None and self._observed is not None:
            particle = informed_particle(self._observed, truth, self._prior)
            self.native.set_particles(particle, self._particles)
            self.native.set_active_parts(_mask(self.problem, useful_parts(self.problem, truth)))
        return super()._plan(budget)

    def _rule(self, truth: TrueState | None) -> Decision:
        """The native reference's action in the true world; never shown one, in a
        world of its particle belief, which its updates keep in step with its actions
        (a delivered box leaves storage there too)."""
        if self._prior is None:
            raise RuntimeError("reset() first")
        if truth is not None:
            world = true_particle(self.problem, truth, self._prior)
        else:
            belief = self.native.particles()
            if not belief:
                fallback = "out of particles and never shown the truth: watching"
                return self._told(_native.PERCEIVE, {"policy": "rule"}, fallback)
            world = belief[0]
        return self._told(self.problem.model.omniscient_action(world), {"policy": "rule"})

    def _told(self, action: int, extra: dict[str, str], fallback: str | None = None) -> Decision:
        """A decision taken without a search."""
        return Decision.of(
            self.problem.actions[action],
            simulations=0,
            seconds=0.0,
            particles=0,
            fallback=fallback,
            extra=extra,
        )

    def _update(self, action: int, observation: int) -> None:
        """Nothing to learn: the next plan starts from the truth again."""
        if self.truth is None:
            super()._update(action, observation)
