"""The decision node: plans off the tick thread, charges planning time, keeps its belief,
and is the watchdog of the planner plugin."""

from __future__ import annotations

import threading
import time
from typing import Any, ClassVar

import py_trees
import pytest
from py_trees.common import Status

from agr import _native
from agr.app import events
from agr.app.nodes import decision as decision_module
from agr.app.nodes.decision import AgrDecision, DecisionState
from agr.app.tasks import Task, TaskOutcome
from agr.plugins.api import (
    Action,
    BeliefSummary,
    Budget,
    Decision,
    Observation,
    Planner,
    PluginError,
)
from agr.plugins.planners.bayes_rage import BayesRagePlanner
from agr.plugins.planners.native import RagePlanner
from agr.plugins.pomdp import Problem, TrueState


def node_with(
    planner: Any,
    small: Problem,
    clock: Any,
    budget: Budget | None = None,
    **options: Any,
) -> tuple[AgrDecision, events.EventBus]:
    bus = events.EventBus()
    state = DecisionState(
        small,
        planner,
        budget or Budget(simulations=2048),
        seed=3,
        particles=2048,
        bus=bus,
        **options,
    )
    node = AgrDecision("decide", state, clock)
    node.setup_with_descendants()
    return node, bus


def tick(node: AgrDecision) -> Status:
    for _ in node.tick():
        pass
    return node.status


def run_until_decided(node: AgrDecision, clock: Any, step: float = 0.001) -> int:
    """Tick as the runner does: the clock stands still while the node holds it."""
    ticks = 0
    while tick(node) == Status.RUNNING:
        if node.state.holds_clock(clock.t):
            node.state.wait(0.01)
        else:
            clock.t += step
        ticks += 1
        assert ticks < 100_000
    return ticks


def current_task() -> Task:
    task = py_trees.blackboard.Blackboard.get("task")
    assert isinstance(task, Task)
    return task


def report(task: Task) -> None:
    """The task succeeded with a plausible observation."""
    observation = 1 if task.action.is_bring else 0
    py_trees.blackboard.Blackboard.set("task_outcome", TaskOutcome.succeeded(task, observation))


def warnings_of(bus: events.EventBus) -> list[str]:
    return [
        str(e.data["message"])
        for e in bus.history
        if e.kind == events.LOG and e.data["level"] == "warning"
    ]


def test_plans_then_writes_a_task_and_waits_for_its_outcome(small: Problem, clock: Any) -> None:
    node, bus = node_with(RagePlanner(), small, clock)
    assert tick(node) == Status.RUNNING  # planning started on the worker thread
    run_until_decided(node, clock)
    state = node.state
    assert state.plan_seconds and clock.t >= state.plan_seconds[0]  # time was charged
    task = current_task()
    assert task.id == 1 and 0 <= task.action.id < small.num_actions
    kinds = [e.kind for e in bus.history]
    assert kinds[-2:] == [events.DECISION, events.TASK_STARTED]
    decision = next(e for e in bus.history if e.kind == events.DECISION)
    assert decision.data["seconds"] == pytest.approx(state.plan_seconds[0])  # measured here
    assert tick(node) == Status.SUCCESS  # the task runs; nothing to do
    report(task)
    assert tick(node) == Status.RUNNING  # outcome taken: update and next plan under way
    run_until_decided(node, clock)
    assert current_task().id == 2 and state.updates == 1
    assert [e.kind for e in bus.history][-3:] == [
        events.BELIEF,
        events.DECISION,
        events.TASK_STARTED,
    ]


class Slow(RagePlanner):
    def _plan(self, budget: Budget) -> Decision:
        time.sleep(0.3)
        return super()._plan(budget)


def test_the_simulation_does_not_run_ahead_of_planning(small: Problem, clock: Any) -> None:
    # Each tick would advance the simulation by 0.1 s and outrun a 0.3 s plan by far;
    # the node holds the clock instead, so the charge is the planning time.
    node, _ = node_with(Slow(), small, clock)
    run_until_decided(node, clock, step=0.1)
    spent = node.state.plan_seconds[0]
    assert spent >= 0.3
    assert spent <= clock.t <= spent + 0.25


def test_no_tick_blocks_while_a_slow_plan_runs(small: Problem, clock: Any) -> None:
    node, _ = node_with(Slow(), small, clock)
    run_until_decided(node, clock, step=0.1)
    state = node.state
    assert state.max_update_cpu_seconds < 0.05  # the tick's own work
    # Wall time includes being preempted on a busy machine, but never the 0.3 s plan.
    assert state.max_update_seconds < 0.15


def test_a_fixed_charge_is_due_in_simulated_time_only(small: Problem, clock: Any) -> None:
    node, _ = node_with(Slow(), small, clock, charge=2.0)
    run_until_decided(node, clock, step=0.1)
    assert clock.t == pytest.approx(2.0, abs=0.11)  # however long the plan took in wall time


class Gated(RagePlanner):
    """Plans once its gate opens: the test decides when the planner thread finishes."""

    def __init__(self) -> None:
        super().__init__()
        self.gate = threading.Event()

    def _plan(self, budget: Budget) -> Decision:
        assert self.gate.wait(10)
        return super()._plan(budget)


def test_a_plan_finishing_after_the_ticks_look_is_taken_at_the_same_time(
    small: Problem, clock: Any
) -> None:
    """The planner thread races the tick: a due plan that finished just after the tick
    looked must still be taken at that simulated time (it once slipped a tick, and a
    seed no longer fixed the run: tests/app/test_reproducible_runs.py on a busy CI)."""
    planner = Gated()
    node, _ = node_with(planner, small, clock, Budget(simulations=64), charge=0.5)
    assert tick(node) == Status.RUNNING  # the job is handed over
    state, job = node.state, node.state.job
    assert job is not None
    clock.t += 0.5  # the plan is due now ...
    assert tick(node) == Status.RUNNING  # ... but not finished when the tick looks
    planner.gate.set()
    assert job.done.wait(10)  # it finishes before the runner asks whether to hold
    assert state.holds_clock(clock.t)  # so the clock stays for a re-tick
    assert tick(node) == Status.SUCCESS  # which takes the decision at the same time
    assert not state.holds_clock(clock.t)
    # A tree that never ticks the decision again is held once, not forever.
    other, _ = node_with(Gated(), small, clock, Budget(simulations=64), charge=0.5)
    tick(other)
    other_job = other.state.job
    assert other_job is not None
    clock.t += 0.5
    other.state.planner.gate.set()
    assert other_job.done.wait(10)
    assert other.state.holds_clock(clock.t) and not other.state.holds_clock(clock.t)


class AlwaysPerceives(RagePlanner):
    """RAGE's particle belief; every decision is PERCEIVE."""

    def _plan(self, budget: Budget) -> Decision:
        return Decision.of(self.problem.action(_native.PERCEIVE), simulations=1, seconds=0.0)


class BayesAlwaysPerceives(BayesRagePlanner):
    """bayes-rage's exact belief; every decision is PERCEIVE."""

    def _plan(self, budget: Budget) -> Decision:
        return Decision.of(self.problem.action(_native.PERCEIVE), simulations=1, seconds=0.0)


def lose_the_frame(node: AgrDecision, clock: Any) -> None:
    """The look's camera frame was lost: the task fails without an observation."""
    run_until_decided(node, clock)
    py_trees.blackboard.Blackboard.set(
        "task_outcome", TaskOutcome.failed(current_task(), "black frame")
    )
    tick(node)
    job = node.state.job
    assert job is not None and job.observed is not None
    action, observation = job.observed
    assert action == _native.PERCEIVE and observation is None
    run_until_decided(node, clock)


def test_a_look_without_observation_ages_the_exact_belief_by_its_time(
    workshop: Problem, clock: Any
) -> None:
    """The look's time passed and the worker may have moved: the exact belief is pushed
    through the look's transition with no reading (before, the update was skipped and the
    belief stayed a look younger than the world: a redundant delivery in
    archetypal-faults, seed 5)."""
    node, bus = node_with(BayesAlwaysPerceives(), workshop, clock)
    prior = node.state.planner.belief()
    lose_the_frame(node, clock)
    assert node.state.updates == 1
    assert node.state.history == [(workshop.action(_native.PERCEIVE), None)]  # replayable
    aged = node.state.planner.belief()
    # The worker may have mounted a part during the look; nothing observed says otherwise.
    assert sum(aged.p_assembled.values()) > sum(prior.p_assembled.values()) + 1e-3
    assert aged.p_type == pytest.approx(prior.p_type, abs=1e-12)
    assert any("black frame" in str(e.data.get("message")) for e in bus.history)


def test_a_planner_that_cannot_age_its_belief_keeps_it(small: Problem, clock: Any) -> None:
    node, bus = node_with(AlwaysPerceives(), small, clock)
    lose_the_frame(node, clock)
    assert node.state.updates == 0 and node.state.history == []
    messages = [str(e.data.get("message")) for e in bus.history if e.kind == events.LOG]
    assert any("black frame" in m for m in messages)
    assert any("cannot age its belief" in m for m in messages)


class Failing(RagePlanner):
    def _plan(self, budget: Budget) -> Decision:
        raise RuntimeError("solver exploded")


def test_a_failing_planner_falls_back_and_keeps_its_belief(small: Problem, clock: Any) -> None:
    printed: list[str] = []
    planner = Failing()
    node, bus = node_with(planner, small, clock, say=printed.append)
    native = planner.native
    for _ in range(3):
        run_until_decided(node, clock)
        task = current_task()
        assert task.action.id == _native.PERCEIVE and task.kind == "observe_workspace"
        report(task)
    run_until_decided(node, clock)
    assert planner.native is native and planner.steps == 3  # never reset: the belief is kept
    assert node.state.updates == 3 and len(node.state.fallbacks) == 4
    warnings = warnings_of(bus)
    assert "solver exploded" in warnings[0] and "belief kept" in warnings[0]
    assert any("solver exploded" in line for line in printed)
    logged = next(e for e in bus.history if e.kind == events.LOG and "traceback" in e.data)
    assert "RuntimeError: solver exploded" in logged.data["traceback"]


class OutOfRange(RagePlanner):
    def _plan(self, budget: Budget) -> Decision:
        return Decision(action=99, name="bring:nothing", simulations=0, seconds=0.0, particles=0)


class WrongType(RagePlanner):
    def _plan(self, budget: Budget) -> Decision:
        return "perceive"  # type: ignore[return-value]


@pytest.mark.parametrize(
    ("planner", "message"),
    [(OutOfRange(), "out of range"), (WrongType(), "returned str")],
    ids=["out-of-range", "wrong-type"],
)
def test_a_malformed_decision_is_a_fallback(
    planner: Planner, message: str, small: Problem, clock: Any
) -> None:
    node, bus = node_with(planner, small, clock)
    run_until_decided(node, clock)
    assert current_task().action.id == _native.PERCEIVE
    assert message in warnings_of(bus)[0] and "'rage'" in warnings_of(bus)[0]


class Sleepy(RagePlanner):
    """Ignores its time limit but honours a stop request."""

    def _plan(self, budget: Budget) -> Decision:
        while not self.stop_requested:
            time.sleep(0.005)
        return super()._plan(Budget(simulations=8))


def test_a_late_plan_is_abandoned_and_stopped(small: Problem, clock: Any) -> None:
    node, bus = node_with(Sleepy(), small, clock, Budget(simulations=64, time_limit=0.1))
    started = time.perf_counter()
    run_until_decided(node, clock)
    assert 0.2 <= time.perf_counter() - started < 1.0  # abandoned at twice the limit
    assert current_task().action.id == _native.PERCEIVE
    assert "abandoned" in warnings_of(bus)[0]
    report(current_task())
    state = node.state
    for _ in range(200):  # the runner's loop: hold the clock until the old plan stopped
        tick(node)
        if state.job is not None:
            break
        assert state.holds_clock(clock.t)
        state.wait(0.01)
    assert state.job is not None and state.job.observed is not None  # the update goes on


def test_the_native_search_stops_on_request(small: Problem, clock: Any) -> None:
    planner = RagePlanner()
    node, bus = node_with(planner, small, clock, Budget(simulations=1 << 24), watchdog=0.2)
    run_until_decided(node, clock)
    job = node.state.stopping
    assert job is not None and job.done.wait(0.5)  # ended after its current simulation
    assert isinstance(job.result, Decision) and job.result.extra.get("stopped") is True
    assert "abandoned" in warnings_of(bus)[0]


class Stuck(RagePlanner):
    """Its second plan never returns and ignores stop requests."""

    release = threading.Event()
    plans = 0

    def _plan(self, budget: Budget) -> Decision:
        type(self).plans += 1
        if type(self).plans == 2:
            self.release.wait()
        return super()._plan(budget)


def test_a_plan_that_never_returns_is_left_behind(
    small: Problem, clock: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(decision_module, "STOP_GRACE", 0.1)
    node, bus = node_with(
        Stuck(), small, clock, Budget(simulations=64, time_limit=0.05), factory=Stuck
    )
    try:
        for _ in range(3):
            run_until_decided(node, clock)
            report(current_task())
        run_until_decided(node, clock)
        state = node.state
        assert len(state.left_behind) == 1 and state.left_behind[0].daemon
        assert state.planner.steps == 3  # the fresh planner replayed every observation
        assert any("replayed" in w for w in warnings_of(bus))
    finally:
        Stuck.release.set()


class Reference(RagePlanner):
    reference = True
    seen: ClassVar[list[TrueState]] = []

    def set_truth(self, truth: TrueState) -> None:
        super().set_truth(truth)
        self.seen.append(truth)


def test_a_reference_planner_is_shown_the_truth_before_every_plan(
    small: Problem, clock: Any
) -> None:
    truth = TrueState("A", frozenset({"green"}), frozenset(), frozenset(small.hotel.part_names))
    node, _ = node_with(Reference(), small, clock, truth=lambda: truth)
    run_until_decided(node, clock)
    report(current_task())
    run_until_decided(node, clock)
    assert Reference.seen == [truth, truth] and node.state.reference
    with pytest.raises(PluginError, match="reference planner"):
        node_with(Reference(), small, clock)  # without a truth source


def test_a_delivery_of_a_box_that_is_gone_is_a_fallback(workshop: Problem, clock: Any) -> None:
    bring = workshop.bring("yellow")

    class BringsYellow(RagePlanner):
        def _plan(self, budget: Budget) -> Decision:
            return Decision(bring.id, bring.name, 0, 0.0, 0)

    others = frozenset(workshop.hotel.part_names) - {"yellow"}
    truth = TrueState("A", frozenset(), frozenset(), others)
    node, bus = node_with(
        BringsYellow(), workshop, clock, Budget(simulations=16), truth=lambda: truth
    )
    run_until_decided(node, clock)
    assert current_task().action.id == _native.PERCEIVE
    assert "no box of yellow" in warnings_of(bus)[0]


class NoBelief(RagePlanner):
    def _belief(self) -> BeliefSummary:
        return None  # type: ignore[return-value]


def test_a_planner_without_a_belief_falls_back_once_and_goes_on(small: Problem, clock: Any) -> None:
    node, bus = node_with(NoBelief(), small, clock)
    run_until_decided(node, clock)
    report(current_task())
    run_until_decided(node, clock)  # the next decision is the fallback, said once
    assert node.state.updates == 1
    assert current_task().id == 2 and current_task().action.id == _native.PERCEIVE
    assert len(warnings_of(bus)) == 1 and "belief() returned NoneType" in warnings_of(bus)[0]
    report(current_task())
    run_until_decided(node, clock)
    assert node.state.updates == 2 and len(node.state.fallbacks) == 2  # None again


class BadUpdate(RagePlanner):
    def _update(self, action: int, observation: int) -> None:
        raise KeyError("no such particle")


def test_a_failing_update_is_a_fallback_with_its_traceback(small: Problem, clock: Any) -> None:
    node, bus = node_with(BadUpdate(), small, clock)
    run_until_decided(node, clock)
    report(current_task())
    run_until_decided(node, clock)
    assert current_task().id == 2 and current_task().action.id == _native.PERCEIVE
    assert node.state.updates == 0 and "failed to update its belief" in warnings_of(bus)[0]
    logged = next(e for e in bus.history if e.kind == events.LOG and "traceback" in e.data)
    assert "KeyError" in logged.data["traceback"]


class Receives(RagePlanner):
    """RAGE behind a plugin's own ``update`` (no PlannerBase decoding): what it gets."""

    received: ClassVar[list[tuple[object, object]]] = []

    def update(self, action: int, observation: int, terminal: bool = False) -> None:
        self.received.append((action, observation))
        super().update(action, observation, terminal)


def test_the_planner_is_updated_with_the_typed_action_and_observation(
    small: Problem, clock: Any
) -> None:
    node, _ = node_with(Receives(), small, clock)
    run_until_decided(node, clock)
    task = current_task()
    report(task)
    run_until_decided(node, clock)
    ((action, observation),) = Receives.received
    assert isinstance(action, Action) and action.same(task.action)
    assert isinstance(observation, Observation) and observation.action is action
    assert observation.value == (1 if task.action.is_bring else 0)
    assert node.state.history == [(action, observation)]  # what a replacement replays
