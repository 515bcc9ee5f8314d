"""The tasks that the decision node hands to the tree, and how they end.

The decision node turns the planner's action into a :class:`Task` on the blackboard
key ``task``; the ``task_switch`` runs the subtree for its ``kind``; the subtree (or
the switch, when the subtree ends silently) writes a :class:`TaskOutcome` on
``task_outcome``, which the decision node feeds back to the belief.

A tree parameter may name a task field with a blackboard reference, e.g.
``{task.part}`` in ``trees/assist.yaml``. The fields that a reference may name are
declared once, in :data:`BLACKBOARD_TYPES` (the dataclass fields of each key's type;
see :func:`reference_fields`), so that tree validation can check them.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any, Literal, get_args

from agr.plugins.pomdp import Action, ActionKind

TaskKind = Literal["observe_workspace", "observe_inventory", "inspect_type", "bring"]
"""The subtrees a ``task_switch`` chooses between (its children's labels)."""

TASK_KINDS: tuple[TaskKind, ...] = get_args(TaskKind)

KIND_OF_ACTION: dict[ActionKind, TaskKind] = {
    "perceive": "observe_workspace",
    "inspect_inventory": "observe_inventory",
    "inspect_type": "inspect_type",
    "bring": "bring",
}
"""Which task carries out each kind of POMDP action."""


@dataclass(frozen=True)
class Task:
    """One task chosen by the decision node.

    ``id`` numbers the tasks of a run from 1; ``kind`` names the subtree that carries
    it out; ``part`` is the part a ``bring`` task delivers (None otherwise); ``label``
    is the action's readable name (``bring:yellow``); ``action`` is the POMDP action.
    """

    id: int
    kind: TaskKind
    label: str
    action: Action
    part: str | None = None

    @classmethod
    def of(cls, action: Action, task_id: int) -> Task:
        """The task that carries out ``action``."""
        return cls(task_id, KIND_OF_ACTION[action.kind], action.name, action, action.part)

    def as_dict(self) -> dict[str, Any]:
        """The JSON form of events (``task_started.params``): plain values only."""
        return {
            "id": self.id,
            "name": self.kind,
            "label": self.label,
            "action": self.action.id,
            "part": self.part,
        }


OutcomeStatus = Literal["succeeded", "failed"]


@dataclass(frozen=True)
class TaskOutcome:
    """How the task ``task_id`` ended.

    ``observation`` is the POMDP observation the task produced (a perception result, or
    1 / 0 / 2 for a delivery that arrived / did not / lost its box for good), or None
    when the task produced none (a failed look); then the belief ages by the look's
    time without a reading (``Planner.elapse``), where the planner can.
    ``reason`` says why a task failed.
    """

    task_id: int
    status: OutcomeStatus
    observation: int | None = None
    reason: str | None = None

    @property
    def ok(self) -> bool:
        return self.status == "succeeded"

    @classmethod
    def succeeded(cls, task: Task, observation: int) -> TaskOutcome:
        return cls(task.id, "succeeded", observation)

    @classmethod
    def failed(cls, task: Task, reason: str, observation: int | None = None) -> TaskOutcome:
        return cls(task.id, "failed", observation, reason)


BLACKBOARD_TYPES: dict[str, type] = {"task": Task, "task_outcome": TaskOutcome}
"""The typed blackboard keys of the decision loop and the type each holds."""


def reference_fields(key: str) -> tuple[str, ...] | None:
    """The fields a ``{key.field}`` reference may name (None: the key is not typed here)."""
    kind = BLACKBOARD_TYPES.get(key)
    if kind is None:
        return None
    return tuple(f.name for f in fields(kind))
