"""``agr_decision``: the node that owns the belief and asks the planner for the next task.

Each tick it does one of three things:

- a task is in flight and has no outcome yet → SUCCESS (the task subtree runs on);
- the task in flight reported its outcome → update the planner with the action and
  the observation, start planning the next decision → RUNNING;
- planning is under way → RUNNING until it is done, then write the task → SUCCESS.

Planning runs on a worker thread (the native search releases the GIL), so the tree
keeps ticking. Its wall-clock time is charged to the simulation clock: the node holds
the decision back until as much simulation time has passed as planning took, so slow
planning shows up as worker waiting time, as on the real robot. A fixed ``charge``
instead makes a run independent of the machine (with a budget in simulations only,
the same seed then gives the same run).

The planner and belief live in a :class:`DecisionState` kept by the run, not in the
behaviour, so a hot-reloaded tree carries on with the same belief.
"""

from __future__ import annotations

import concurrent.futures
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import py_trees
from py_trees.common import Access, Status

from agr import _native
from agr.app import events
from agr.app.tasks import Task, TaskOutcome
from agr.app.tree.context import BuildContext
from agr.app.tree.registry import NodeSpec, NodeType
from agr.plugins.api import BeliefSummary, Budget, Decision, Planner, load_planner
from agr.plugins.pomdp import Problem
from agr.worlds.schema import spec
from agr.worlds.yamlio import Location

SAFE_ACTION = _native.PERCEIVE
"""Looking at the workspace changes nothing in the world: the fallback decision."""


@dataclass(frozen=True)
class DecisionParams:
    """Parameters of agr_decision (a scenario file may override them)."""

    planner: str = spec("planner plugin (agr.planners entry point)", default="rage")
    simulations: int = spec("simulations per decision", default=4096, ge=1)
    time_limit: float = spec("seconds per decision (0: no limit)", default=0.0, ge=0.0)
    particles: int = spec("particles of the initial belief (0: = simulations)", default=0, ge=0)
    charge: float = spec(
        "simulated seconds each decision takes instead of the measured planning time "
        "(0: measured); with no time_limit this makes runs reproducible",
        default=0.0,
        ge=0.0,
    )


class DecisionState:
    """The planner, its belief and the task in flight of one decision node."""

    def __init__(
        self,
        problem: Problem,
        planner: Planner,
        budget: Budget,
        seed: int,
        particles: int,
        bus: events.EventBus | None = None,
        charge: float = 0.0,
    ) -> None:
        self.problem = problem
        self.charge = charge
        self.planner = planner
        self.budget = budget
        self.seed = seed
        self.particles = particles
        self.bus = bus
        self.planner.reset(problem, seed, particles)
        self.next_id = 1
        self.current: Task | None = None
        self.future: concurrent.futures.Future[Decision] | None = None
        self.sim_started = 0.0
        self.wall_started = 0.0
        self.wall_spent: float | None = None
        self.decisions: list[Decision] = []
        self.fallbacks: list[str] = []
        self.updates = 0
        self._pool = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="planner")

    def publish(self, kind: str, t: float, **data: Any) -> None:
        if self.bus is not None:
            self.bus.publish(kind, t, **data)

    def start_planning(self, now: float) -> None:
        self.sim_started = now
        self.wall_started = time.perf_counter()
        self.wall_spent = None
        self.future = self._pool.submit(self.planner.plan, self.budget)

    def close(self) -> None:
        """Stop planning; a plan still running is not waited for (it may never return)."""
        self._pool.shutdown(wait=False, cancel_futures=True)


def belief_data(belief: BeliefSummary) -> dict[str, Any]:
    return {
        "p_type": belief.p_type,
        "p_assembled": belief.p_assembled,
        "p_empty": belief.p_empty,
        "entropy": belief.entropy,
        "type_assumed": belief.type_assumed,
        "particles": belief.particles,
    }


def decision_data(d: Decision) -> dict[str, Any]:
    return {
        "action": d.action,
        "name": d.name,
        "simulations": d.simulations,
        "seconds": d.seconds,
        "simulations_per_second": d.simulations_per_second,
        "particles": d.particles,
        "tree_nodes": d.tree_nodes,
        "max_depth": d.max_depth,
        "fallback": d.fallback,
        "actions": [vars(a) for a in d.actions],
    }


StateFactory = Callable[[DecisionParams, str, Location | None], DecisionState]


def make_state_factory(
    problem: Problem, seed: int, bus: events.EventBus | None, overrides: dict[str, Any]
) -> StateFactory:
    """A factory the runner installs as the ``decision_factory`` service.

    ``overrides`` (from the scenario) win over the tree's parameters.
    """

    def factory(params: DecisionParams, node: str, where: Location | None) -> DecisionState:
        merged = {**vars(params), **{k: v for k, v in overrides.items() if v is not None}}
        planner = load_planner(str(merged["planner"]), where)
        time_limit = float(merged["time_limit"]) or None
        budget = Budget(simulations=int(merged["simulations"]), time_limit=time_limit)
        particles = int(merged["particles"]) or int(merged["simulations"])
        charge = float(merged["charge"])
        return DecisionState(problem, planner, budget, seed, particles, bus, charge)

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
        s = self.state
        now = self.now()
        if s.current is not None and s.future is None:
            outcome: TaskOutcome | None = (
                self.bb.task_outcome if self.bb.exists("task_outcome") else None
            )
            if outcome is None or outcome.task_id != s.current.id:
                return Status.SUCCESS  # the task is still running
            self._consume(outcome, now)
            s.start_planning(now)
            return Status.RUNNING
        if s.future is None:
            s.start_planning(now)
            return Status.RUNNING
        return self._await_plan(now)

    def _await_plan(self, now: float) -> Status:
        s = self.state
        assert s.future is not None
        if s.charge > 0:
            if now - s.sim_started < s.charge:
                return Status.RUNNING  # a fixed charge: the plan is due after it
            if s.wall_spent is None:
                concurrent.futures.wait([s.future])  # however long the plan takes
                s.wall_spent = time.perf_counter() - s.wall_started
        if s.wall_spent is None:
            waited = time.perf_counter() - s.wall_started
            ahead = (now - s.sim_started) - waited
            if ahead < 0 and not s.future.done():
                return Status.RUNNING  # the simulation has not caught up with planning
            try:
                # The simulation may not run ahead of the planner: block the tick until
                # wall time catches up with it (or the plan is ready).
                s.future.result(timeout=max(ahead, 0.0))
            except concurrent.futures.TimeoutError:
                return Status.RUNNING
            except Exception:  # a failing third-party planner must not stop the robot
                pass
            s.wall_spent = time.perf_counter() - s.wall_started
        if now - s.sim_started < (s.charge or s.wall_spent):
            return Status.RUNNING  # charge the planning time to the simulation clock
        future, s.future = s.future, None
        decision = self._decision(future, now)
        task = Task.of(s.problem.action(decision.action), s.next_id)
        s.next_id += 1
        s.current = task
        self.bb.task = task
        s.publish(events.DECISION, now, **decision_data(decision), task=task.as_dict())
        s.publish(events.TASK_STARTED, now, task=task.kind, params=task.as_dict())
        self.feedback_message = f"task {task.label}"
        return Status.SUCCESS

    def _decision(self, future: concurrent.futures.Future[Decision], now: float) -> Decision:
        s = self.state
        try:
            decision = future.result()
        except Exception as exc:
            return self._fallback(f"planner failed: {exc!r}", now)
        s.decisions.append(decision)
        if decision.fallback is not None:
            return self._fallback(decision.fallback, now)
        return decision

    def _fallback(self, why: str, now: float) -> Decision:
        """Take the safe action, start from a fresh belief, and say why."""
        s = self.state
        s.fallbacks.append(why)
        s.publish(
            events.LOG,
            now,
            level="warning",
            message=f"{self.name}: {why}; falling back to {s.problem.action_name(SAFE_ACTION)}"
            " and a fresh belief",
        )
        s.planner.reset(s.problem, s.seed + len(s.fallbacks), s.particles)
        return Decision(SAFE_ACTION, s.problem.action_name(SAFE_ACTION), 0, 0.0, 0, fallback=why)

    def _consume(self, outcome: TaskOutcome, now: float) -> None:
        """Feed the finished task's action and observation to the planner."""
        s = self.state
        task = s.current
        assert task is not None
        s.current = None
        observation = outcome.observation
        if observation is None:
            s.publish(
                events.LOG,
                now,
                level="info",
                message=f"{task.label} gave no observation ({outcome.reason}); "
                "the belief is not updated",
            )
            return
        try:
            s.planner.update(task.action.id, int(observation))
        except Exception as exc:
            s.publish(events.LOG, now, level="warning", message=f"belief update failed: {exc!r}")
            return
        s.updates += 1
        s.publish(events.BELIEF, now, **belief_data(s.planner.belief()))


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
)
