"""``report_outcome``: tells the decision node how the current task ended.

``result: observation`` reports the perception observation on the blackboard;
``delivered``, ``not_delivered`` and ``lost`` report a delivery (the POMDP's BRING
observations 1, 0 and 2). ``lost`` means the box left storage and could not be found
or picked up again: the model then takes the part as unavailable for good.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from agr import _native
from agr.app.tasks import Task, TaskOutcome
from agr.app.tree.context import BuildContext
from agr.app.tree.registry import NodeSpec, NodeType
from agr.worlds.schema import spec

from .base import AgrLeaf


@dataclass(frozen=True)
class ReportParams:
    """Parameters of report_outcome."""

    result: Literal["observation", "delivered", "not_delivered", "lost"] = spec(
        "what to report: the perception observation, or a delivery's outcome (lost: the "
        "box cannot be found or reached, the part is unavailable from now on)"
    )


BRING_OBSERVATION = {
    "not_delivered": int(_native.BRING_FAILED),
    "delivered": int(_native.BRING_DELIVERED),
    "lost": int(_native.BRING_LOST),
}
"""The BRING observation of each delivery result (the native model's encoding)."""


class ReportOutcome(AgrLeaf):
    """Writes ``task_outcome`` for the current task; fails on a failed observation."""

    def update(self) -> Status:
        task: Task | None = self.read("task")
        if task is None:
            self.feedback_message = "no task to report on"
            return Status.FAILURE
        result = self.spec.params.result
        if result == "observation":
            observation = self.read("observation")
            ok = observation is not None and bool(getattr(observation, "ok", False))
            value = int(observation.value) if ok else None
            reason = None if ok else getattr(observation, "reason", None) or "no observation"
        else:
            ok = result == "delivered"
            value = BRING_OBSERVATION[result]
            reason = None if ok else self.read("failure") or "delivery failed"
            if result == "lost":
                reason = f"box lost ({reason})"
        outcome = (
            TaskOutcome.succeeded(task, value)
            if ok and value is not None
            else TaskOutcome.failed(task, reason or "failed", value)
        )
        self.write("task_outcome", outcome)
        self.feedback_message = f"reported {result}" + ("" if ok else f" ({reason})")
        return Status.SUCCESS if ok or result != "observation" else Status.FAILURE


def _build(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return ReportOutcome(ctx, node)


NODE = NodeType(
    "report_outcome",
    "leaf",
    "report the current task's outcome to the decision node",
    _build,
    ReportParams,
    reads=("task",),
    optional_reads=("observation", "failure"),
    writes=("task_outcome",),
)
