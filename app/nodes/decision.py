"""``agr_decision``: the node that owns the belief and asks the planner for the next task.

Each tick it does one of three things, and never waits:

- a task is in flight and has no outcome yet → SUCCESS (the task subtree runs on);
- the task in flight reported its :class:`~agr.app.tasks.TaskOutcome` → hand the
  planner thread the next job (update the belief with the action and the observation,
  then plan) → RUNNING;
- planning is under way → RUNNING until the plan is due, then publish the belief and
  write the next :class:`~agr.app.tasks.Task` → SUCCESS.

Belief updates and plans run on the node's daemon thread (the native search releases
the GIL), so a tick only hands work over and looks at the result: the tree keeps
ticking. Planning costs simulated time, as on the robot: a plan is due once as
much simulated time has passed as planning took (or, with a fixed ``charge``, that
many simulated seconds). While a plan is due but not finished the runner holds the
simulation clock (:meth:`DecisionState.holds_clock`, :meth:`DecisionState.wait`), so a
slow machine stretches wall time, never the simulated run: with a budget in
simulations only and a fixed charge, the same seed gives the same run.

The node is the planner's watchdog: it times every plan itself, warns when a plan
overran ``time_limit``, and abandons one that is later than twice its limit (or than
``watchdog`` seconds when there is none) for the fallback. An abandoned plan is asked
to stop (:meth:`~agr.plugins.api.PlannerBase.stop`; the native search ends after its
current simulation), and the belief is only touched once it has; a plugin that does
not stop is left behind on its thread and replaced by a fresh instance of itself that
replays the run's actions and observations.

A fallback keeps the belief: the node takes the safe action (a look at the workspace,
which changes nothing) and updates the belief with what it observes. Every fallback —
a plugin that raised, returned no :class:`~agr.plugins.api.Decision`, chose an action
that does not exist or whose box is gone, overran its limit, or whose ``belief()`` or
``update()`` failed — is logged (with the plugin's traceback) and printed.

The planner and belief live in a :class:`DecisionState` kept by the run, not in the
behaviour, so a hot-reloaded tree carries on with the same belief.
"""

from __future__ import annotations

import contextlib
import dataclasses
import queue
import threading
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import py_trees
from py_trees.common import Access, Status

from agr import _native
from agr.app import events
from agr.app.tasks import TASK_KINDS, Task, TaskOutcome
from agr.app.tree.context import BuildContext
from agr.app.tree.registry import NodeSpec, NodeType
from agr.app.workclock import WorkTimer
from agr.plugins.api import (
    PLANNER_GROUP,
    BeliefSummary,
    Budget,
    Decision,
    Planner,
    PlannerError,
    PluginError,
    check_belief_summary,
    check_decision,
    is_reference,
    load_planner,
    planner_name,
)
from agr.plugins.pomdp import Action, Observation, Problem, TrueState, rules_of
from agr.worlds import limits
from agr.worlds.schema import spec
from agr.worlds.yamlio import Location

TASK_FIELDS: dict[str, tuple[str, ...]] = {
    kind: tuple(f.name for f in dataclasses.fields(Task)) for kind in TASK_KINDS
}
"""The task kinds this node writes to ``task`` and their fields (from :class:`Task`):
what a tree's ``task_switch`` branches and ``{task.x}`` placeholders are checked against."""
SAFE_ACTION = _native.PERCEIVE
"""Looking at the workspace changes nothing in the world: the fallback decision."""

STOP_GRACE = 1.0
"""Wall seconds an abandoned plan has to stop before its planner is replaced."""

MAX_LEFT_BEHIND = 3
"""Plugin threads that never returned; after this many the plugin is not used again."""

Say = Callable[[str], None]
TruthSource = Callable[[], TrueState]


@dataclass(frozen=True)
class DecisionParams:
    """Parameters of agr_decision (a scenario file may override them)."""

    planner: str = spec("planner plugin (agr.planners entry point)", default="rage")
    simulations: int = spec("simulations per decision", default=4096, limit="planner.simulations")
    time_limit: float = spec(
        "seconds per decision (0: no limit)", default=0.0, limit="planner.time_limit"
    )
    particles: int = spec(
        "particles of the initial belief (0: = simulations)", default=0, limit="planner.particles"
    )
    threads: int = spec(
        "cores one decision's search may use (0: all cores); the search is deterministic "
        "for a seed and a thread count",
        default=0,
        limit="planner.threads",
    )
    charge: float = spec(
        "simulated seconds each decision takes instead of the measured planning time "
        "(0: measured); with no time_limit this makes runs reproducible",
        default=0.0,
        ge=0.0,
        le=3600.0,
    )
    watchdog: float = spec(
        "wall seconds after which a plan is abandoned for the fallback when there is no "
        "time_limit (with one: twice the time_limit)",
        default=30.0,
        gt=0.0,
        le=3600.0,
    )


Observed = tuple[Action, Observation | None]
"""A finished task's action and what it observed: None for a look that observed nothing
(its frame was lost), whose time still passed (see ``Planner.elapse``)."""


def apply_observed(planner: Planner, observed: Observed) -> bool:
    """Move ``planner``'s belief on by one finished task; False when it was a look that
    observed nothing and the planner cannot age its belief without a reading."""
    action, observation = observed
    if observation is not None:
        planner.update(action, observation)
        return True
    elapse = getattr(planner, "elapse", None)  # optional: plugins without it keep the belief
    return bool(elapse(action)) if callable(elapse) else False


class PlanJob:
    """One decision's work for the planner, off the tick: update the belief with the
    last task's observation (if any; a look that observed nothing ages it by the look's
    time where the planner can), read its summary, plan. Timed by the node, not by the
    plugin; each step's failure is kept with its traceback."""

    def __init__(
        self,
        planner: Planner,
        budget: Budget,
        sim_started: float,
        observed: Observed | None = None,
    ) -> None:
        self.planner = planner
        self.budget = budget
        self.sim_started = sim_started
        self.observed = observed
        self.wall_started = time.perf_counter()
        self.wall_spent: float | None = None
        self.updated = False
        self.aged = True  # False: an unobserved look the planner could not age by
        self.update_error: tuple[BaseException, str] | None = None
        self.belief: object = None
        self.belief_error: tuple[BaseException, str] | None = None
        self.result: object = None
        self.error: BaseException | None = None
        self.traceback: str | None = None
        self.abandoned_at: float | None = None
        self.thread: threading.Thread | None = None
        self.done = threading.Event()

    def run(self) -> None:
        """Called on the planner's thread."""
        self.thread = threading.current_thread()
        try:
            if self.observed is not None:
                try:
                    self.aged = apply_observed(self.planner, self.observed)
                except Exception as exc:  # a third-party plugin may raise anything
                    self.update_error = (exc, traceback.format_exc())
                    return
                self.updated = True
                try:
                    self.belief = self.planner.belief()
                except Exception as exc:
                    self.belief_error = (exc, traceback.format_exc())
            try:
                self.result = self.planner.plan(self.budget)
            except BaseException as exc:
                self.error = exc
                self.traceback = traceback.format_exc()
        finally:
            self.wall_spent = time.perf_counter() - self.wall_started
            self.done.set()

    def elapsed(self) -> float:
        """Wall seconds the job took (so far)."""
        spent = self.wall_spent
        return spent if spent is not None else time.perf_counter() - self.wall_started


class PlannerThread:
    """The daemon thread that runs a decision node's jobs one after another.

    Started once (a thread start per plan would cost the tick a GIL hand-over); a job
    that never returns keeps its thread, which is then left behind for a new one.
    """

    def __init__(self, name: str) -> None:
        self._jobs: queue.SimpleQueue[PlanJob | None] = queue.SimpleQueue()
        self.thread = threading.Thread(target=self._loop, name=f"planner-{name}", daemon=True)
        self.thread.start()

    def _loop(self) -> None:
        while (job := self._jobs.get()) is not None:
            job.run()

    def submit(self, job: PlanJob) -> None:
        self._jobs.put(job)

    def close(self) -> None:
        self._jobs.put(None)


class DecisionState:
    """The planner, its belief, the task in flight and the watchdog of one decision node.

    ``factory`` makes a fresh planner of the same kind (to replace one that never
    returned); ``truth`` tells a reference planner the true world; ``say`` prints a
    line on the console (fallbacks and warnings).
    """

    def __init__(
        self,
        problem: Problem,
        planner: Planner,
        budget: Budget,
        seed: int,
        particles: int,
        bus: events.EventBus | None = None,
        charge: float = 0.0,
        *,
        watchdog: float = 30.0,
        say: Say | None = None,
        truth: TruthSource | None = None,
        factory: Callable[[], Planner] | None = None,
        node: str = "decide",
    ) -> None:
        self.problem = problem
        self.charge = charge
        self.planner = planner
        self.name = planner_name(planner)
        self.budget = budget
        self.seed = seed
        self.particles = particles
        self.bus = bus
        self.watchdog = watchdog
        self.say = say
        self.truth = truth
        self.factory = factory
        self.node = node
        self.reference = is_reference(planner)
        if self.reference and truth is None:
            raise PluginError(
                f"planner '{self.name}' is a reference planner: it needs the true world, "
                "which only a scenario run gives it",
                hint="use it in agr run / agr bench scenario, or pick another planner",
            )
        self._reset(planner)
        self._thread = PlannerThread(self.name)
        self.next_id = 1
        self.current: Task | None = None
        self.job: PlanJob | None = None
        self.stopping: PlanJob | None = None
        self._awaiting_stop = False
        self._held_finished: PlanJob | None = None  # see holds_clock
        self.left_behind: list[threading.Thread] = []
        self.disabled: str | None = None
        self.history: list[Observed] = []
        """Every (action, observation) the belief was updated with (for a replay)."""
        self.decisions: list[Decision] = []
        self.fallbacks: list[str] = []
        self.warnings: list[str] = []
        self.plan_seconds: list[float] = []
        self.last_seconds = 0.0
        """Wall seconds of the last plan, measured by the node (not the plugin)."""
        self.updates = 0
        self.resets = 0
        """Times the belief was thrown away (only when the planner lost every particle)."""
        self.max_update_seconds = 0.0
        """The longest update() of the node in wall seconds (includes being preempted)."""
        self.max_update_cpu_seconds = 0.0
        """The longest update() in CPU seconds of the tick thread (the work it did)."""
        self.max_update_work_seconds = 0.0
        """The same net of the VM's steal meanwhile (:mod:`agr.app.workclock`)."""

    # --- reporting ---------------------------------------------------------------
    def publish(self, event: events.Event) -> None:
        if self.bus is not None:
            self.bus.publish(event)

    def warn(self, now: float, message: str, detail: str | None = None) -> None:
        """A warning in the log (with the plugin's traceback) and on the console."""
        self.warnings.append(message)
        self.publish(
            events.LogMessage(now, "warning", message, source=self.node, traceback=detail or None)
        )
        if self.say is not None:
            self.say(f"[{now:7.1f} s] warning: {message}")

    # --- the planner's life ------------------------------------------------------
    def _reset(self, planner: Planner) -> None:
        try:
            planner.reset(self.problem, self.seed, self.particles)
        except Exception as exc:
            raise PluginError(
                f"planner '{self.name}' failed to start: reset() raised {exc!r}",
                hint="run the conformance kit on it: agr.plugins.conformance.check_planner",
            ) from exc

    @property
    def deadline(self) -> float:
        """Wall seconds after which a plan is abandoned."""
        limit = self.budget.time_limit
        return 2.0 * limit if limit else self.watchdog

    def planner_free(self) -> bool:
        """Whether the planner may be used (no abandoned plan still stopping).

        An abandoned plan that has not stopped within :data:`STOP_GRACE` is left behind
        and the planner replaced (:meth:`_replace`); this never blocks.
        """
        job = self.stopping
        self._awaiting_stop = False
        if job is None:
            return True
        if job.done.is_set():
            self.stopping = None
            return True
        assert job.abandoned_at is not None
        if time.perf_counter() - job.abandoned_at < STOP_GRACE:
            self._awaiting_stop = True
            return False
        self.stopping = None
        self._replace(job)
        return True

    def _replace(self, job: PlanJob) -> None:
        """Leave a plan that never returned behind; go on with a fresh planner that
        replays the run's actions and observations (its belief is rebuilt, not lost)."""
        self.left_behind.append(job.thread or self._thread.thread)
        self._thread = PlannerThread(self.name)  # the old one is busy for good
        now = job.sim_started
        if self.factory is None or len(self.left_behind) >= MAX_LEFT_BEHIND:
            self.disabled = (
                f"planner '{self.name}' left {len(self.left_behind)} plans unfinished; "
                "it is not used again in this run (every decision is the fallback)"
            )
            self.warn(now, self.disabled)
            return
        try:
            fresh = self.factory()
            fresh.reset(self.problem, self.seed, self.particles)
            for observed in self.history:
                apply_observed(fresh, observed)
        except Exception as exc:
            self.disabled = f"planner '{self.name}' could not be replaced: {exc!r}"
            self.warn(now, self.disabled, traceback.format_exc())
            return
        self.planner = fresh
        self.warn(
            now,
            f"planner '{self.name}' did not stop its abandoned plan; a fresh instance "
            f"replayed the {len(self.history)} observations so far",
        )

    # --- planning ----------------------------------------------------------------
    def start_planning(self, now: float, observed: Observed | None = None) -> None:
        """Hand the planner thread its next job: the update with ``observed`` (the last
        task's action and observation), then the plan."""
        if self.disabled is not None:
            self.job = None  # every decision is the fallback (see poll)
            return
        if self.reference:
            assert self.truth is not None
            set_truth = getattr(self.planner, "set_truth", None)
            if callable(set_truth):
                set_truth(self.truth())
        self.job = PlanJob(self.planner, self.budget, now, observed)
        self._thread.submit(self.job)

    def _due(self, job: PlanJob) -> float:
        """Simulated seconds after the start of ``job`` at which its plan is taken."""
        return self.charge if self.charge > 0 else job.elapsed()

    def holds_clock(self, now: float) -> bool:
        """Whether the simulation must wait (wall time) for planning before it steps on.

        True while a plan is due but not finished, and while an abandoned plan is being
        stopped; the runner then calls :meth:`wait` instead of stepping the clock. A due
        plan that finished after this tick's :meth:`poll` looked (the planner thread
        races the tick) holds the clock once more, so that the re-tick takes it at the
        same simulated time; without that the decision slipped a tick on a busy machine
        and a seed no longer fixed the run. Once only: a tree that does not tick the
        decision again must not stall the clock.
        """
        if self._awaiting_stop and self.stopping is not None:
            return not self.stopping.done.is_set()
        job = self.job
        if job is None or now - job.sim_started < self._due(job):
            return False
        if not job.done.is_set():
            return True
        if self._held_finished is job:
            return False
        self._held_finished = job
        return True

    def wait(self, timeout: float) -> None:
        """Block the caller (the runner, never a tick) until planning moved on or
        ``timeout`` wall seconds passed, whichever is first."""
        job = self.stopping if self.stopping is not None else self.job
        if job is None:
            return
        if job is self.job:
            timeout = min(timeout, max(self.deadline - job.elapsed(), 0.0) + 1e-3)
        job.done.wait(max(timeout, 0.0))

    def poll(self, now: float) -> Decision | None:
        """The decision once it is due (a fallback if planning failed), else None."""
        self.last_seconds = 0.0
        if self.job is None:
            return self.fallback("no planner", now, quiet=True)  # disabled: said once
        job = self.job
        if not job.done.is_set():
            if job.elapsed() <= self.deadline:
                return None
            return self._abandon(job, now)
        assert job.wall_spent is not None
        if now - job.sim_started < self._due(job):
            return None  # planning time is charged to the simulation clock
        self.job = None
        spent = job.wall_spent
        self.plan_seconds.append(spent)
        self.last_seconds = spent
        failed = self._updated(job, now)
        if failed is not None:
            why, detail = failed
            return self.fallback(why, now, detail)
        if job.error is not None:
            return self.fallback(f"planner '{self.name}' failed: {job.error!r}", now, job.traceback)
        try:
            decision = check_decision(self.problem, job.result, self.name)
        except PlannerError as exc:
            return self.fallback(str(exc), now)
        illegal = self._illegal(decision)
        if illegal is not None:
            return self.fallback(illegal, now)
        limit = self.budget.time_limit
        if limit and spent > 1.5 * limit + 0.05:
            self.warn(
                now, f"planner '{self.name}' took {spent:.2f} s of its {limit:g} s time_limit"
            )
        self.decisions.append(decision)
        if decision.fallback is not None:
            return self._planner_fallback(decision, now)
        return decision

    def _illegal(self, decision: Decision) -> str | None:
        """Why the chosen action is illegal in the true world (a box already taken)."""
        action = self.problem.action(decision.action)
        finite = rules_of(self.problem.hotel.model).finite_storage  # the model knows it
        if not action.is_bring or self.truth is None or not finite:
            return None
        if action.part in self.truth().in_storage:
            return None
        return (
            f"planner '{self.name}' chose {action.name}, but no box of {action.part} is "
            "left in storage (an illegal action: see problem.legal_actions)"
        )

    def _updated(self, job: PlanJob, now: float) -> tuple[str, str | None] | None:
        """Account for the job's belief update and publish the belief; a failed update
        or belief summary is returned as (why, traceback) for the fallback."""
        if job.observed is None:
            return None
        action, observation = job.observed
        if job.update_error is not None:
            exc, detail = job.update_error
            seen = f"an unobserved {action.name}" if observation is None else observation.describe()
            return f"planner '{self.name}' failed to update its belief with {seen}: {exc!r}", detail
        if not job.updated:
            return None  # abandoned inside update(): the observation is lost
        if not job.aged:
            self.publish(
                events.LogMessage(
                    now,
                    "info",
                    f"planner '{self.name}' cannot age its belief by an unobserved "
                    f"{action.name}; the belief is not updated",
                    source=self.node,
                )
            )
            return None
        self.updates += 1
        self.history.append(job.observed)
        if job.belief_error is not None:
            exc, detail = job.belief_error
            return f"planner '{self.name}': belief() raised {exc!r}", detail
        try:
            belief = check_belief_summary(self.problem, job.belief, self.name)
        except PlannerError as exc:
            return str(exc), None
        self.publish(belief_event(belief, now))
        return None

    def _abandon(self, job: PlanJob, now: float) -> Decision:
        if job.updated and job.aged:
            self.updates += 1
            self.history.append(job.observed)  # type: ignore[arg-type]
        job.abandoned_at = time.perf_counter()
        self.last_seconds = job.elapsed()
        self.plan_seconds.append(self.last_seconds)
        self.job = None
        self.stopping = job
        _request_stop(job.planner)
        return self.fallback(
            f"planner '{self.name}' was still planning after {job.elapsed():.2f} s "
            f"(limit {self.deadline:g} s); the plan is abandoned",
            now,
        )

    def _planner_fallback(self, decision: Decision, now: float) -> Decision:
        """The planner itself fell back (e.g. out of particles): its belief is lost."""
        why = f"planner '{self.name}': {decision.fallback}"
        belief = self._belief(now)
        if belief is not None and belief.particles == 0 and decision.particles == 0:
            self.warn(now, f"{why}; its belief is empty, so it starts again from the prior")
            self.resets += 1
            try:
                self.planner.reset(
                    self.problem, self.seed + len(self.fallbacks) + 1, self.particles
                )
            except Exception as exc:
                self.disabled = f"planner '{self.name}' failed to reset: {exc!r}"
                self.warn(now, self.disabled, traceback.format_exc())
            self.history.clear()
        return self.fallback(why, now)

    def fallback(
        self, why: str, now: float, detail: str | None = None, *, quiet: bool = False
    ) -> Decision:
        """The safe action instead of a plan; the belief is kept. Logged and printed."""
        self.fallbacks.append(why)
        safe = self.problem.action(SAFE_ACTION)
        if not quiet:
            self.warn(now, f"{self.node}: {why}; falling back to {safe} (belief kept)", detail)
        return Decision.of(safe, simulations=0, seconds=0.0, particles=0, fallback=why)

    # --- the belief --------------------------------------------------------------
    def consume(self, outcome: TaskOutcome, now: float) -> Observed | None:
        """The finished task's action and decoded observation for the belief: None as
        the observation when a look observed nothing (its time still passed), None
        altogether when a task gave something the model cannot have produced."""
        task = self.current
        assert task is not None
        self.current = None
        observation = outcome.observation
        if observation is None:
            self.publish(
                events.LogMessage(
                    now,
                    "info",
                    f"{task.label} gave no observation ({outcome.reason}); "
                    "the planner is asked to age its belief by the look's time",
                    source=self.node,
                )
            )
            action = self.problem.action(task.action)
            return None if action.is_bring else (action, None)
        try:
            decoded = self.problem.observation(task.action, observation)
        except (TypeError, ValueError) as exc:
            self.warn(now, f"{task.label}: {exc}; the belief is not updated")
            return None
        return decoded.action, decoded

    def _belief(self, now: float) -> BeliefSummary | None:
        """The planner's checked belief summary (None, with a warning, if it fails)."""
        try:
            return check_belief_summary(self.problem, self.planner.belief(), self.name)
        except Exception as exc:
            self.warn(now, f"{self.node}: {exc}", traceback.format_exc())
            return None

    def close(self) -> None:
        """End of the run: stop a plan in progress; threads that never return are
        daemons and are left behind without holding the run up."""
        for job in (self.job, self.stopping):
            if job is not None and not job.done.is_set():
                _request_stop(job.planner)
                job.done.wait(0.2)
        self._thread.close()


def _request_stop(planner: Planner) -> None:
    """Ask a planner to end its plan, if it can be asked (a broken stop() is ignored)."""
    stop = getattr(planner, "stop", None)
    if callable(stop):
        with contextlib.suppress(Exception):
            stop()


def belief_event(belief: BeliefSummary, now: float) -> events.BeliefUpdated:
    """The ``belief`` event of a belief summary."""
    return events.BeliefUpdated(
        now,
        p_type=dict(belief.p_type),
        p_assembled=dict(belief.p_assembled),
        p_empty=dict(belief.p_empty),
        entropy=belief.entropy,
        type_assumed=belief.type_assumed,
        particles=belief.particles,
    )


def decision_event(
    d: Decision, now: float, task: Task, seconds: float | None = None
) -> events.DecisionMade:
    """The ``decision`` event; ``seconds`` is the planning time the node measured."""
    return events.DecisionMade(
        now,
        action=int(d.action),
        name=d.name,
        simulations=d.simulations,
        seconds=d.seconds if seconds is None else seconds,
        planner_seconds=d.seconds,
        simulations_per_second=d.simulations_per_second,
        particles=d.particles,
        tree_nodes=d.tree_nodes,
        max_depth=d.max_depth,
        fallback=d.fallback,
        actions=[
            events.CandidateAction(int(a.action), a.name, a.visits, a.value) for a in d.actions
        ],
        task=task_ref(task),
    )


def task_ref(task: Task) -> events.TaskRef:
    """How events name a task (plain values: the action by its id)."""
    return events.TaskRef(task.id, task.kind, task.action.id, task.label, task.part, task.kind)


StateFactory = Callable[[DecisionParams, str, Location | None], DecisionState]


def with_overrides(params: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """A decision node's parameters as it plans: the scenario's ``overrides`` that are set
    (not None) win over the tree file's. The one rule for the planner and for what the
    dashboard's tree panel shows."""
    return {**params, **{k: v for k, v in overrides.items() if v is not None}}


def make_state_factory(
    problem: Problem,
    seed: int,
    bus: events.EventBus | None,
    overrides: dict[str, Any],
    *,
    say: Say | None = None,
    truth: TruthSource | None = None,
) -> StateFactory:
    """A factory the runner installs as the ``decision_factory`` service.

    ``overrides`` (from the scenario, or the command line's ``--planner``) win over the
    tree's parameters.
    """

    def factory(params: DecisionParams, node: str, where: Location | None) -> DecisionState:
        merged = with_overrides(vars(params), overrides)
        name = str(merged["planner"])
        planner = load_planner(name, where)
        time_limit = float(merged["time_limit"]) or None
        threads = int(merged["threads"]) or None
        budget = Budget(
            simulations=int(merged["simulations"]), time_limit=time_limit, threads=threads
        )
        most = limits.limit("planner.particles")  # the core's largest belief
        default = min(int(merged["simulations"]), int(most.hi) if most else 1 << 20)
        particles = int(merged["particles"]) or default
        charge = float(merged["charge"])
        return DecisionState(
            problem,
            planner,
            budget,
            seed,
            particles,
            bus,
            charge,
            watchdog=float(merged["watchdog"]),
            say=say,
            truth=truth,
            factory=lambda: load_planner(name, where),
            node=node,
        )

    return factory


class AgrDecision(py_trees.behaviour.Behaviour):
    """Chooses tasks with the planner; see the module docstring for the protocol."""

    def __init__(self, name: str, state: DecisionState, now: Callable[[], float]) -> None:
        super().__init__(name)
        self.state = state
        self.now = now
        self.bb = self.attach_blackboard_client(name)
        self.bb.register_key("task", access=Access.WRITE)
        self.bb.register_key("task_outcome", access=Access.READ)

    def update(self) -> Status:
        started, timer = time.perf_counter(), WorkTimer()
        try:
            return self._update(self.now())
        finally:
            s = self.state
            cpu, work = timer.stop()
            s.max_update_seconds = max(s.max_update_seconds, time.perf_counter() - started)
            s.max_update_cpu_seconds = max(s.max_update_cpu_seconds, cpu)
            s.max_update_work_seconds = max(s.max_update_work_seconds, work)

    def _update(self, now: float) -> Status:
        s = self.state
        if s.current is not None and s.job is None:
            outcome: TaskOutcome | None = (
                self.bb.task_outcome if self.bb.exists("task_outcome") else None
            )
            if outcome is None or outcome.task_id != s.current.id:
                return Status.SUCCESS  # the task is still running
            if not s.planner_free():
                return Status.RUNNING  # an abandoned plan is still stopping
            s.start_planning(now, s.consume(outcome, now))
            return Status.RUNNING
        if s.job is None and s.current is None:
            if not s.planner_free():
                return Status.RUNNING
            s.start_planning(now)
            if s.job is not None:
                return Status.RUNNING
        decision = s.poll(now)
        if decision is None:
            return Status.RUNNING
        return self._start_task(decision, now)

    def _start_task(self, decision: Decision, now: float) -> Status:
        s = self.state
        task = Task.of(s.problem.action(decision.action), s.next_id)
        s.next_id += 1
        s.current = task
        self.bb.task = task
        s.publish(decision_event(decision, now, task, s.last_seconds))
        s.publish(events.TaskStarted(now, task.kind, task_ref(task)))
        self.feedback_message = f"task {task.label}"
        return Status.SUCCESS


def _build(
    ctx: BuildContext, node: NodeSpec, children: list[py_trees.behaviour.Behaviour]
) -> AgrDecision:
    states: dict[str, DecisionState] = ctx.services.setdefault("decision_states", {})
    state = states.get(node.name)
    if state is None:  # a hot reload keeps the state of a node with the same name
        factory: StateFactory = ctx.service("decision_factory", node.name)
        state = factory(node.params, node.name, node.location)
        states[node.name] = state
    return AgrDecision(node.name, state, ctx.now)


NODE = NodeType(
    "agr_decision",
    "leaf",
    "owns the belief; plans the next task off the tick thread",
    _build,
    DecisionParams,
    optional_reads=("task_outcome",),
    writes=("task",),
    plugins=(("planner", PLANNER_GROUP),),
    tasks=TASK_FIELDS,
)
