"""The decision node: plans off the tick thread, charges planning time, updates the belief."""

from __future__ import annotations

import time
from typing import Any

import py_trees
from py_trees.common import Status

from agr import _native
from agr.app import events
from agr.app.nodes.decision import AgrDecision, DecisionState
from agr.app.tasks import TaskOutcome
from agr.plugins.api import Budget, Decision
from agr.plugins.planners.native import RagePlanner
from agr.plugins.pomdp import Problem


def node_with(planner: Any, small: Problem, clock: Any) -> tuple[AgrDecision, events.EventBus]:
    bus = events.EventBus()
    state = DecisionState(small, planner, Budget(simulations=2048), seed=3, particles=2048, bus=bus)
    node = AgrDecision("decide", state, clock)
    node.setup_with_descendants()
    return node, bus


def tick(node: AgrDecision) -> Status:
    for _ in node.tick():
        pass
    return node.status


def run_until_decided(node: AgrDecision, clock: Any, step: float = 0.001) -> int:
    ticks = 0
    while tick(node) == Status.RUNNING:
        clock.t += step
        ticks += 1
        assert ticks < 100_000
    return ticks


def test_plans_then_writes_a_task_and_waits_for_its_outcome(small: Problem, clock: Any) -> None:
    node, bus = node_with(RagePlanner(), small, clock)
    assert tick(node) == Status.RUNNING  # planning started on the worker thread
    run_until_decided(node, clock)
    state = node.state
    assert state.wall_spent is not None and clock.t >= state.wall_spent  # time was charged
    task = py_trees.blackboard.Blackboard.get("task")
    assert task.id == 1 and 0 <= task.action.id < small.num_actions
    kinds = [e.kind for e in bus.history]
    assert kinds[-2:] == [events.DECISION, events.TASK_STARTED]
    assert tick(node) == Status.SUCCESS  # the task runs; nothing to do
    observation = 1 if task.action.is_bring else 0
    py_trees.blackboard.Blackboard.set("task_outcome", TaskOutcome.succeeded(task, observation))
    assert tick(node) == Status.RUNNING  # outcome consumed, next plan under way
    assert state.updates == 1 and bus.history[-1].kind == events.BELIEF
    run_until_decided(node, clock)
    assert py_trees.blackboard.Blackboard.get("task").id == 2


class Slow(RagePlanner):
    def _plan(self, budget: Budget) -> Decision:
        time.sleep(0.3)
        return super()._plan(budget)


def test_the_simulation_does_not_run_ahead_of_planning(small: Problem, clock: Any) -> None:
    # Each tick advances the simulation by 0.1 s; left alone it would outrun a 0.3 s plan
    # by far. The charge must match the planning time, not the simulation's speed.
    node, _ = node_with(Slow(), small, clock)
    run_until_decided(node, clock, step=0.1)
    state = node.state
    assert state.wall_spent is not None and state.wall_spent >= 0.3
    assert state.wall_spent <= clock.t <= state.wall_spent + 0.25


def test_an_outcome_without_observation_does_not_update_the_belief(
    small: Problem, clock: Any
) -> None:
    node, bus = node_with(RagePlanner(), small, clock)
    run_until_decided(node, clock)
    task = py_trees.blackboard.Blackboard.get("task")
    py_trees.blackboard.Blackboard.set("task_outcome", TaskOutcome.failed(task, "black frame"))
    tick(node)
    assert node.state.updates == 0
    assert any("black frame" in str(e.data.get("message")) for e in bus.history)


class Failing(RagePlanner):
    def _plan(self, budget: Budget) -> Decision:
        raise RuntimeError("solver exploded")


def test_a_failing_planner_falls_back_to_the_safe_action(small: Problem, clock: Any) -> None:
    node, bus = node_with(Failing(), small, clock)
    run_until_decided(node, clock)
    task = py_trees.blackboard.Blackboard.get("task")
    assert task.action.id == _native.PERCEIVE and task.kind == "observe_workspace"
    warnings = [e for e in bus.history if e.kind == events.LOG and e.data["level"] == "warning"]
    assert warnings and "solver exploded" in warnings[0].data["message"]


def test_the_tree_keeps_ticking_while_planning(small: Problem, clock: Any) -> None:
    node, _ = node_with(RagePlanner(), small, clock)
    start = time.perf_counter()
    tick(node)
    assert time.perf_counter() - start < 0.05  # the first tick only starts planning
    assert tick(node) == Status.RUNNING
