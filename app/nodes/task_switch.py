"""``task_switch``: runs the subtree of the task that the decision node chose.

Its children are labelled with task names (``observe_workspace``, ``bring``, ...). It
reads ``task`` from the blackboard, ticks the matching child and returns its status.
When a task's subtree ends without reporting an outcome, the switch reports one (a
failure without observation), so the decision node never waits for nothing.
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Access, Status

from agr.app import events
from agr.app.tasks import Task, TaskOutcome
from agr.app.tree.context import BuildContext
from agr.app.tree.registry import NodeSpec, NodeType


class TaskSwitch(py_trees.composites.Composite):
    """A composite that ticks only the child labelled with the current task's name."""

    def __init__(
        self, name: str, labels: list[str], children: list[Behaviour], ctx: BuildContext
    ) -> None:
        super().__init__(name, children)
        self.by_label = dict(zip(labels, children, strict=True))
        self.ctx = ctx
        self.bb = self.attach_blackboard_client(name)
        self.bb.register_key("task", access=Access.READ)
        self.bb.register_key("task_outcome", access=Access.WRITE)
        self.active_id: int | None = None
        self.started = 0.0

    def tick(self) -> Iterator[Behaviour]:
        task: Task | None = self.bb.task if self.bb.exists("task") else None
        if task is None:
            self.status = Status.FAILURE
            self.feedback_message = "no task"
            yield self
            return
        child = self.by_label.get(task.kind)
        if child is None:
            self._report(task, Status.FAILURE, f"no subtree for task '{task.kind}'")
            self.status = Status.FAILURE
            yield self
            return
        if self.active_id != task.id or self.current_child is not child:
            if self.current_child is not None and self.current_child is not child:
                self.current_child.stop(Status.INVALID)
            self.active_id = task.id
            self.current_child = child
            self.started = self.ctx.now()
            if self.status != Status.RUNNING:
                self.initialise()
        elif child.status in (Status.SUCCESS, Status.FAILURE):
            self.status = child.status  # finished; wait for the next task
            yield self
            return
        yield from child.tick()
        self.status = child.status
        if child.status in (Status.SUCCESS, Status.FAILURE):
            self._report(task, child.status, child.feedback_message)
        yield self

    def _report(self, task: Task, status: Status, message: str) -> None:
        outcome: TaskOutcome | None = (
            self.bb.task_outcome if self.bb.exists("task_outcome") else None
        )
        if outcome is None or outcome.task_id != task.id:
            outcome = TaskOutcome.failed(task, message or "the task's subtree failed")
            self.bb.task_outcome = outcome
        bus: events.EventBus | None = self.ctx.services.get("bus")
        if bus is not None:
            now = self.ctx.now()
            bus.publish(
                events.TaskFinished(
                    now,
                    task=task.kind,
                    id=task.id,
                    label=task.label,
                    outcome=outcome.status,
                    reason=outcome.reason,
                    observation=outcome.observation,
                    duration=now - self.started,
                )
            )


def _build(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return TaskSwitch(node.name, node.labels, children, ctx)


NODE = NodeType(
    "task_switch",
    "composite",
    "run the subtree labelled with the current task's name",
    _build,
    reads=("task",),
    writes=("task_outcome",),
)
