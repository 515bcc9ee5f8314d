"""The py_trees composites, decorators and simple leaves, declared for tree files.

Each declaration maps a YAML key to a py_trees class with its parameters. Time-based
nodes (``timeout``, ``wait``) use the *simulation* clock of the run, not wall time, so
a tree behaves the same at any real-time factor.
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import OneShotPolicy, ParallelPolicy, Status

from agr.worlds.schema import spec

from .context import BuildContext
from .registry import NodeSpec, NodeType

OPERATORS: dict[str, Callable[[Any, Any], bool]] = {
    "eq": operator.eq,
    "ne": operator.ne,
    "lt": operator.lt,
    "le": operator.le,
    "gt": operator.gt,
    "ge": operator.ge,
}
Operator = Literal["eq", "ne", "lt", "le", "gt", "ge", "exists"]


@dataclass(frozen=True)
class MemoryParams:
    """Parameters of sequence and selector."""

    memory: bool = spec(
        "true: resume at the running child next tick; false: start over every tick",
        default=True,
    )


@dataclass(frozen=True)
class ParallelParams:
    """Parameters of parallel."""

    policy: Literal["success_on_all", "success_on_one"] = spec(
        "succeed when all children succeed, or when one does", default="success_on_all"
    )
    synchronise: bool = spec(
        "success_on_all: do not re-tick children that already succeeded", default=True
    )


@dataclass(frozen=True)
class RetryParams:
    """Parameters of retry."""

    attempts: int = spec(
        "how many failures to tolerate before failing", default=3, ge=1, le=1_000_000
    )


@dataclass(frozen=True)
class RepeatParams:
    """Parameters of repeat."""

    times: int = spec(
        "how many successes before succeeding (-1: forever)", default=-1, ge=-1, le=1_000_000
    )


@dataclass(frozen=True)
class TimeoutParams:
    """Parameters of timeout."""

    seconds: float = spec("simulation seconds before the child is cancelled", gt=0, le=1e6)


@dataclass(frozen=True)
class OneShotParams:
    """Parameters of one_shot."""

    policy: Literal["on_success", "on_completion"] = spec(
        "latch after the child's first success, or its first completion", default="on_success"
    )


@dataclass(frozen=True)
class ConditionParams:
    """A test of one blackboard value."""

    key: str = spec("blackboard key, dotted for attributes (e.g. task.name)")
    op: Operator = spec("comparison", default="exists")
    value: Any = spec("the value to compare with (not for 'exists')", default=None)


@dataclass(frozen=True)
class WaitParams:
    """Parameters of wait."""

    seconds: float = spec("simulation seconds to wait", gt=0, le=1e6)


@dataclass(frozen=True)
class SetParams:
    """Parameters of set."""

    key: str = spec("blackboard key to write")
    value: Any = spec("the value to write")


def _sequence(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return py_trees.composites.Sequence(node.name, node.params.memory, children)


def _selector(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return py_trees.composites.Selector(node.name, node.params.memory, children)


def _parallel(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    p = node.params
    policy: ParallelPolicy.Base
    if p.policy == "success_on_all":
        policy = ParallelPolicy.SuccessOnAll(synchronise=p.synchronise)
    else:
        policy = ParallelPolicy.SuccessOnOne()
    return py_trees.composites.Parallel(node.name, policy, children)


def _retry(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return py_trees.decorators.Retry(node.name, children[0], node.params.attempts)


def _repeat(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return py_trees.decorators.Repeat(node.name, children[0], node.params.times)


def _inverter(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return py_trees.decorators.Inverter(node.name, children[0])


def _one_shot(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    policy = (
        OneShotPolicy.ON_SUCCESSFUL_COMPLETION
        if node.params.policy == "on_success"
        else OneShotPolicy.ON_COMPLETION
    )
    return py_trees.decorators.OneShot(node.name, children[0], policy)


def _check(key: str, op: str, value: Any) -> Callable[[Any], bool]:
    """A predicate over a blackboard client reading ``key`` (dotted)."""
    root, _, attributes = key.partition(".")

    def test(blackboard: Any) -> bool:
        try:
            current = blackboard.get(root)
            for attribute in attributes.split(".") if attributes else ():
                current = (
                    current[attribute] if isinstance(current, dict) else getattr(current, attribute)
                )
        except (KeyError, AttributeError):
            return False
        if op == "exists":
            return current is not None
        try:
            return bool(OPERATORS[op](current, value))
        except TypeError:
            return False

    return test


class BlackboardCondition(Behaviour):
    """SUCCESS when a blackboard value passes a test, else FAILURE."""

    def __init__(self, name: str, key: str, op: str, value: Any) -> None:
        super().__init__(name)
        self.key = key
        self.test = _check(key, op, value)
        self.blackboard = self.attach_blackboard_client(name)
        self.blackboard.register_key(key.partition(".")[0], access=py_trees.common.Access.READ)

    def update(self) -> Status:
        return Status.SUCCESS if self.test(self.blackboard) else Status.FAILURE


class GuardedChild(py_trees.decorators.EternalGuard):
    """EternalGuard whose condition is a blackboard test (re-checked every tick)."""

    def __init__(self, name: str, child: Behaviour, key: str, op: str, value: Any) -> None:
        test = _check(key, op, value)
        root = key.partition(".")[0]
        super().__init__(name, child, condition=test, blackboard_keys={root})


def _condition(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    p = node.params
    return BlackboardCondition(node.name, node.key(p.key), p.op, p.value)


def _guard(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    p = node.params
    return GuardedChild(node.name, children[0], node.key(p.key), p.op, p.value)


class SimTimeout(py_trees.decorators.Decorator):
    """Fails (and cancels the child) once it has run ``seconds`` of simulation time."""

    def __init__(self, name: str, child: Behaviour, seconds: float, now: Callable[[], float]):
        super().__init__(name, child)
        self.seconds = seconds
        self.now = now
        self.started = 0.0

    def initialise(self) -> None:
        self.started = self.now()

    def update(self) -> Status:
        if self.decorated.status in (Status.SUCCESS, Status.FAILURE):
            return self.decorated.status
        if self.now() - self.started >= self.seconds:
            self.feedback_message = f"timed out after {self.seconds} s"
            self.decorated.stop(Status.INVALID)
            return Status.FAILURE
        return self.decorated.status


class SimWait(Behaviour):
    """RUNNING for ``seconds`` of simulation time, then SUCCESS."""

    def __init__(self, name: str, seconds: float, now: Callable[[], float]) -> None:
        super().__init__(name)
        self.seconds = seconds
        self.now = now
        self.started = 0.0

    def initialise(self) -> None:
        self.started = self.now()

    def update(self) -> Status:
        return Status.SUCCESS if self.now() - self.started >= self.seconds else Status.RUNNING


def _timeout(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return SimTimeout(node.name, children[0], node.params.seconds, ctx.now)


def _wait(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return SimWait(node.name, node.params.seconds, ctx.now)


def _set(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    p = node.params
    return py_trees.behaviours.SetBlackboardVariable(
        node.name, variable_name=node.key(p.key), variable_value=p.value, overwrite=True
    )


def _leaf(status: Status) -> Callable[[BuildContext, NodeSpec, list[Behaviour]], Behaviour]:
    classes = {
        Status.SUCCESS: py_trees.behaviours.Success,
        Status.FAILURE: py_trees.behaviours.Failure,
        Status.RUNNING: py_trees.behaviours.Running,
    }

    def build(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
        return classes[status](node.name)

    return build


def node_types() -> list[NodeType]:
    """The built-in composites, decorators and leaves (the ``agr.nodes`` entry 'core')."""
    return [
        NodeType(
            "sequence",
            "composite",
            "tick children in order; fail at the first failure",
            _sequence,
            MemoryParams,
        ),
        NodeType(
            "selector",
            "composite",
            "tick children in order; succeed at the first success",
            _selector,
            MemoryParams,
        ),
        NodeType("parallel", "composite", "tick every child each tick", _parallel, ParallelParams),
        NodeType("retry", "decorator", "re-run the child after a failure", _retry, RetryParams),
        NodeType(
            "repeat", "decorator", "re-run the child after each success", _repeat, RepeatParams
        ),
        NodeType(
            "timeout",
            "decorator",
            "fail the child after simulation seconds",
            _timeout,
            TimeoutParams,
        ),
        NodeType("inverter", "decorator", "swap the child's success and failure", _inverter),
        NodeType(
            "one_shot",
            "decorator",
            "run the child once, then repeat its result",
            _one_shot,
            OneShotParams,
        ),
        NodeType(
            "eternal_guard",
            "decorator",
            "run the child while a blackboard test holds (checked every tick)",
            _guard,
            ConditionParams,
            key_params=("key",),
        ),
        NodeType(
            "condition",
            "leaf",
            "test a blackboard value",
            _condition,
            ConditionParams,
            key_params=("key",),
        ),
        NodeType("wait", "leaf", "wait simulation seconds", _wait, WaitParams),
        NodeType("set", "leaf", "write a blackboard value", _set, SetParams, key_writes=("key",)),
        NodeType("success", "leaf", "always succeed", _leaf(Status.SUCCESS)),
        NodeType("failure", "leaf", "always fail", _leaf(Status.FAILURE)),
        NodeType("running", "leaf", "always run", _leaf(Status.RUNNING)),
    ]
