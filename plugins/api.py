"""The plugin API of agr-assist: planners, perception and behaviour-tree nodes.

Plugins are found through entry points, so a third-party package adds one by
declaring, in its ``pyproject.toml``::

    [project.entry-points."agr.planners"]
    my-planner = "my_package.planner:MyPlanner"

The built-in plugins register the same way and are the worked examples.

A planner keeps three concerns apart (as POMDPs.jl does): *solving* (``plan`` searches
under a :class:`Budget`), the *policy* it returns (a :class:`Decision`), and *belief
updating* (``update`` with the action taken and the observation received). Subclass
:class:`PlannerBase` and implement ``_reset``, ``_plan``, ``_update`` and ``_belief``;
the base class enforces the lifecycle (reset before planning, no update after the
episode ended, actions of the problem) so every plugin behaves the same to its callers.
A planner speaks in typed values: ``plan`` returns ``Decision.of(action, ...)`` with an
:class:`Action` of ``problem.actions``, and ``_update`` receives the :class:`Action`
taken and the decoded :class:`Observation` (both are ints too, so plugins written for
bare ids keep working).
The problem a planner plans on, its typed actions and observations and the belief
summary live one layer down, in :mod:`agr.plugins.pomdp` (re-exported here).
"""

from __future__ import annotations

import math
import threading
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from importlib import metadata
from typing import Any, ClassVar, Protocol, runtime_checkable

from agr.plugins.pomdp import Action, BeliefSummary, Observation, Problem, Step, TrueState
from agr.worlds.yamlio import ConfigError, Location, did_you_mean

__all__ = [
    "Action",
    "ActionValue",
    "BeliefSummary",
    "Budget",
    "Decision",
    "Observation",
    "Planner",
    "PlannerBase",
    "PlannerError",
    "PluginError",
    "Problem",
    "Step",
    "TrueState",
    "available",
    "check_belief_summary",
    "check_decision",
    "is_reference",
    "load_planner",
    "load_plugin",
    "planner_name",
]

PLANNER_GROUP = "agr.planners"
PERCEPTION_GROUP = "agr.perception"
NODE_GROUP = "agr.nodes"
KINDS = {PLANNER_GROUP: "planner", PERCEPTION_GROUP: "perception plugin", NODE_GROUP: "node plugin"}
"""What a plugin of each group is called in messages."""


class PlannerError(RuntimeError):
    """A planner was used out of order (plan before reset, update after the end, ...)."""


class PluginError(ConfigError):
    """A plugin could not be found or loaded; names the plugin, package and YAML place."""


@dataclass(frozen=True)
class Budget:
    """How much search one decision may spend: simulations, wall-clock seconds, or both.

    When both are given the search stops at whichever comes first. ``threads`` is how
    many cores the search may use (None: every core); a planner that searches on one
    thread ignores it.
    """

    simulations: int | None = None
    time_limit: float | None = None
    threads: int | None = None

    def __post_init__(self) -> None:
        if self.simulations is None and self.time_limit is None:
            raise ValueError("budget: give simulations, time_limit or both")
        if self.simulations is not None and (
            isinstance(self.simulations, bool) or self.simulations <= 0
        ):
            raise ValueError(f"budget.simulations: must be > 0, got {self.simulations}")
        if self.time_limit is not None and not (
            math.isfinite(self.time_limit) and self.time_limit > 0
        ):
            raise ValueError(f"budget.time_limit: must be > 0 seconds, got {self.time_limit}")
        if self.threads is not None and (isinstance(self.threads, bool) or self.threads < 1):
            raise ValueError(f"budget.threads: must be >= 1 (None: all cores), got {self.threads}")


@dataclass(frozen=True)
class ActionValue:
    """Search statistics of one candidate action at the root (``action``: an
    :class:`Action`, or its bare id)."""

    action: int
    name: str
    visits: int
    value: float

    @classmethod
    def of(cls, action: Action, visits: int, value: float) -> ActionValue:
        """The statistics of ``action``, named by it."""
        return cls(action, action.name, visits, value)


@dataclass(frozen=True)
class Decision:
    """The action a planner chose and what the search behind it looked like.

    ``action`` is one of ``problem.actions`` (an :class:`Action`; its bare int id is
    accepted too, from older plugins) and ``name`` its name: build one with
    :meth:`Decision.of`, which takes the name from the action. The decision node hands
    on the checked decision with ``action`` always an :class:`Action` of the problem.
    """

    action: int
    name: str
    simulations: int
    seconds: float
    particles: int
    tree_nodes: int = 0
    max_depth: int = 0
    fallback: str | None = None
    """Why the action is a fallback (e.g. out of particles), or None for a planned one."""
    actions: tuple[ActionValue, ...] = ()
    extra: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def of(
        cls,
        action: Action,
        *,
        simulations: int,
        seconds: float,
        particles: int,
        tree_nodes: int = 0,
        max_depth: int = 0,
        fallback: str | None = None,
        actions: tuple[ActionValue, ...] = (),
        extra: Mapping[str, Any] | None = None,
    ) -> Decision:
        """The decision for ``action`` (named by it) and the search behind it."""
        return cls(
            action,
            action.name,
            simulations,
            seconds,
            particles,
            tree_nodes,
            max_depth,
            fallback,
            actions,
            dict(extra or {}),
        )

    @property
    def simulations_per_second(self) -> float:
        return self.simulations / self.seconds if self.seconds > 0 else 0.0


@runtime_checkable
class Planner(Protocol):
    """What the decision node needs from a planner plugin.

    Optional capabilities, found by attribute: ``reference: ClassVar[bool]`` with
    ``set_truth(TrueState)`` (a reference planner that is shown the true world before
    every plan), ``stop()`` (asked from another thread to end a late ``plan``), and
    ``elapse(action) -> bool`` (a look that observed nothing: age the belief by its
    time, or say False). :class:`PlannerBase` provides all three.
    """

    name: ClassVar[str]

    def reset(self, problem: Problem, seed: int, particles: int = 4096) -> None: ...

    def plan(self, budget: Budget) -> Decision: ...

    def update(self, action: Action, observation: Observation, terminal: bool = False) -> None:
        """The action taken and what it gave, typed (an :class:`Action` and an
        :class:`Observation`, which are ints as well: a plugin written for bare ids
        keeps working)."""
        ...

    def belief(self) -> BeliefSummary: ...

    def diagnostics(self) -> Mapping[str, Any]: ...


def planner_name(planner: object) -> str:
    """The registered name of a planner (its class name if it has none)."""
    name = getattr(type(planner), "name", None)
    return name if isinstance(name, str) and name else type(planner).__name__


def is_reference(planner: object) -> bool:
    """Whether ``planner`` declares itself a reference planner (needs the true world)."""
    return getattr(type(planner), "reference", False) is True


def check_decision(problem: Problem, decision: object, planner: str) -> Decision:
    """``decision`` if it is a well-formed :class:`Decision` of ``problem``, with its
    ``action`` made the problem's :class:`Action` (a bare id is accepted).

    Raises :class:`PlannerError` with a sentence naming the planner and what to fix:
    a wrong return type, an action that is not one of ``problem.actions`` (no int, out
    of range, or an :class:`Action` of another problem), a name that is not the action's.
    """
    if not isinstance(decision, Decision):
        raise PlannerError(
            f"planner '{planner}': plan() returned {type(decision).__name__}, "
            "expected agr.plugins.api.Decision (Decision.of(action, ...))"
        )
    action = decision.action
    if isinstance(action, bool) or not isinstance(action, int):
        raise PlannerError(
            f"planner '{planner}': Decision.action is {type(action).__name__} {action!r}, "
            "expected one of problem.actions (an Action)"
        )
    if not 0 <= action < problem.num_actions:
        raise PlannerError(
            f"planner '{planner}': Decision.action {int(action)} is out of range "
            f"[0, {problem.num_actions}); choose one of problem.actions"
        )
    typed = problem.action(action)
    if isinstance(action, Action) and not typed.same(action):
        raise PlannerError(
            f"planner '{planner}': Decision.action {action!r} is not an action of this "
            f"problem (its action {int(action)} is {typed!r}); take actions from the "
            "problem given to reset()"
        )
    if decision.name != typed.name:
        raise PlannerError(
            f"planner '{planner}': Decision.name {decision.name!r} is not the name of action "
            f"{int(action)} ({typed.name!r}); build it with Decision.of(action, ...)"
        )
    return decision if action is typed else replace(decision, action=typed)


def check_belief_summary(problem: Problem, belief: object, planner: str) -> BeliefSummary:
    """``belief`` if it is a :class:`BeliefSummary` naming every type and part of ``problem``
    with probabilities in [0, 1] and P(type) summing to 1; else :class:`PlannerError`."""
    if not isinstance(belief, BeliefSummary):
        raise PlannerError(
            f"planner '{planner}': belief() returned {type(belief).__name__}, expected "
            "agr.plugins.api.BeliefSummary (problem.prior() when it knows nothing)"
        )
    hotel = problem.hotel
    for label, table, names in (
        ("p_type", belief.p_type, hotel.type_names),
        ("p_assembled", belief.p_assembled, hotel.part_names),
        ("p_empty", belief.p_empty, hotel.part_names),
    ):
        if not isinstance(table, Mapping) or set(table) != set(names):
            keys = sorted(table) if isinstance(table, Mapping) else table
            raise PlannerError(
                f"planner '{planner}': BeliefSummary.{label} has keys {keys}, "
                f"expected {sorted(names)}"
            )
        for key, value in table.items():
            if not (isinstance(value, int | float) and 0.0 <= value <= 1.0):
                raise PlannerError(
                    f"planner '{planner}': BeliefSummary.{label}[{key!r}] = {value!r} "
                    "is not a probability in [0, 1]"
                )
    total = sum(belief.p_type.values())
    if not math.isclose(total, 1.0, abs_tol=1e-6):
        raise PlannerError(f"planner '{planner}': BeliefSummary.p_type sums to {total}, expected 1")
    return belief


class PlannerBase(ABC):
    """Lifecycle checks shared by every planner; subclasses implement the ``_`` hooks.

    ``reset`` starts an episode; ``plan`` and ``update`` alternate for as long as the
    caller goes on (a live run has no horizon: episode caps belong to the benchmarks'
    loops); an ``update`` with ``terminal=True`` ends it, after which both raise
    :class:`PlannerError` until the next ``reset``. ``plan`` returns a checked
    :class:`Decision` (an action of the problem, named by it).

    A plan that runs late may be asked to end from another thread with :meth:`stop`;
    a ``_plan`` that searches in a loop should end early when :attr:`stop_requested`
    (the caller then discards the plan). A reference planner sets ``reference = True``
    and is shown the true world with :meth:`set_truth` before every plan.
    """

    name: ClassVar[str] = "planner"
    reference: ClassVar[bool] = False
    """True for a planner that needs the true world (an upper bound, not a robot)."""

    def __init__(self) -> None:
        self._problem: Problem | None = None
        self._ended = False
        self._steps = 0
        self._last: Decision | None = None
        self._stop = threading.Event()
        self._truth: TrueState | None = None

    @property
    def problem(self) -> Problem:
        if self._problem is None:
            raise PlannerError(f"{self.name}: call reset(problem, seed) first")
        return self._problem

    def reset(self, problem: Problem, seed: int, particles: int = 4096) -> None:
        if particles <= 0:
            raise ValueError(f"particles: must be > 0, got {particles}")
        self._problem = problem
        self._ended = False
        self._steps = 0
        self._last = None
        self._truth = None
        self._reset(problem, seed, particles)

    def plan(self, budget: Budget) -> Decision:
        self._check_running("plan")
        self._stop.clear()
        decision = check_decision(self.problem, self._plan(budget), self.name)
        self._last = decision
        return decision

    def stop(self) -> None:
        """Ask a ``plan`` running on another thread to end soon (thread-safe)."""
        self._stop.set()

    @property
    def stop_requested(self) -> bool:
        """Whether the caller asked the plan in progress to end (check it in loops)."""
        return self._stop.is_set()

    def set_truth(self, truth: TrueState) -> None:
        """The true world before a plan (called only for reference planners)."""
        self._truth = truth

    @property
    def truth(self) -> TrueState | None:
        """The last true world shown by :meth:`set_truth` (None for other planners)."""
        return self._truth

    def update(self, action: int, observation: int, terminal: bool = False) -> None:
        """The action taken and what it gave: typed (:class:`Action`,
        :class:`Observation`) or bare ints, which are decoded here, so ``_update``
        always receives the typed values. ValueError for an action or an observation
        the problem does not have."""
        self._check_running("update")
        typed_action, typed = self._typed(action, observation)
        self._steps += 1
        if terminal:
            self._ended = True
            return
        self._update(typed_action, typed)

    def elapse(self, action: int) -> bool:
        """A look that was taken and observed nothing (its camera frame was lost): its
        time passed, and the worker may have moved. Ages the belief by the look's time
        where the planner can (True); the default cannot (False), and the belief then
        stays as it was, a look younger than the world. ValueError for a delivery, which
        always has an outcome."""
        self._check_running("elapse")
        typed = self.problem.action(action)
        if typed.is_bring:
            raise ValueError(f"elapse: {typed.name} is a delivery; only a look goes unobserved")
        aged = self._elapse(typed)
        if aged:
            self._steps += 1
        return aged

    def _elapse(self, action: Action) -> bool:
        """Age the belief by ``action``'s time with no observation; False if it cannot."""
        return False

    def _typed(self, action: object, observation: object) -> tuple[Action, Observation]:
        problem = self.problem
        n = problem.num_actions
        if isinstance(action, bool) or not isinstance(action, int) or not 0 <= action < n:
            raise ValueError(f"action: {action!r} is out of range [0, {n})")
        if isinstance(observation, bool) or not isinstance(observation, int):
            raise ValueError(f"observation: must be an int >= 0, got {observation!r}")
        try:
            decoded = problem.observation(action, observation)
        except ValueError as exc:
            raise ValueError(f"observation: {exc}") from exc
        return decoded.action, decoded

    def belief(self) -> BeliefSummary:
        self.problem  # noqa: B018 - raises before reset
        return self._belief()

    def diagnostics(self) -> Mapping[str, Any]:
        """The last decision's statistics (empty before the first plan)."""
        d = self._last
        if d is None:
            return {}
        return {
            "action": d.name,
            "simulations": d.simulations,
            "seconds": d.seconds,
            "simulations_per_second": d.simulations_per_second,
            "tree_nodes": d.tree_nodes,
            "max_depth": d.max_depth,
            "particles": d.particles,
            "fallback": d.fallback,
            "actions": [vars(a) for a in d.actions],
            **d.extra,
        }

    @property
    def ended(self) -> bool:
        return self._ended

    @property
    def steps(self) -> int:
        """Updates since the last reset."""
        return self._steps

    def _check_running(self, what: str) -> None:
        self.problem  # noqa: B018 - raises before reset
        if self._ended:
            raise PlannerError(
                f"{self.name}: cannot {what}: the episode has ended; call reset() to start again"
            )

    @abstractmethod
    def _reset(self, problem: Problem, seed: int, particles: int) -> None: ...

    @abstractmethod
    def _plan(self, budget: Budget) -> Decision: ...

    @abstractmethod
    def _update(self, action: Action, observation: Observation) -> None:
        """Move the belief on: ``action`` was taken and gave ``observation`` (decoded)."""

    @abstractmethod
    def _belief(self) -> BeliefSummary: ...


def _entry_points(group: str) -> dict[str, metadata.EntryPoint]:
    return {ep.name: ep for ep in metadata.entry_points(group=group)}


def available(group: str) -> list[str]:
    """Names registered in an entry-point group, sorted."""
    return sorted(_entry_points(group))


def load_plugin(group: str, name: str, where: Location | None = None) -> Any:
    """Load the object registered as ``name`` in ``group``.

    Errors name the plugin, the package that provides it and, when given, the YAML
    place that asked for it.
    """
    points = _entry_points(group)
    kind = KINDS.get(group, group)
    if name not in points:
        names = ", ".join(sorted(points)) or "none installed"
        raise PluginError(
            f"unknown {kind} '{name}'",
            location=where,
            field=kind.split()[0],
            hint=did_you_mean(name, points) or f"available: {names}",
        )
    ep = points[name]
    package = ep.dist.name if ep.dist is not None else "an unknown package"
    try:
        return ep.load()
    except Exception as exc:  # any import-time failure of third-party code
        raise PluginError(
            f"{kind} '{name}' ({ep.value}, from package {package}) failed to load: {exc}",
            location=where,
            field=kind.split()[0],
            hint=f"reinstall {package} or check its dependencies",
        ) from exc


def load_planner(name: str, where: Location | None = None) -> Planner:
    """A new instance of the planner registered as ``name``."""
    cls = load_plugin(PLANNER_GROUP, name, where)
    planner = cls()
    if not isinstance(planner, Planner):
        raise PluginError(
            f"planner '{name}' does not implement the Planner protocol",
            location=where,
            hint="subclass agr.plugins.api.PlannerBase",
        )
    return planner


def __getattr__(name: str) -> Any:
    """The perception protocol (``agr.plugins.perception.api``), imported on first use.

    Lazy so that planners and the command line do not load the renderer.
    """
    if name.startswith("__"):  # import machinery probing (__path__, ...): not ours
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from agr.plugins.perception import api

    if name in api.__all__:
        return getattr(api, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
