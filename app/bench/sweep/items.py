"""The unit of a sweep: a small, seeded work item, and what became of it.

A work item names a task function (``"module:function"``, so that a worker on any
machine can import it) and the JSON-able parameters it is called with. The
parameters hold everything the result depends on (seeds included), so a result never
depends on which worker ran the item or in which order: that is what makes the local
and the Ray backend write the same tables, and what lets ``--resume`` skip an item.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

JsonDict = dict[str, Any]


@dataclass(frozen=True)
class WorkItem:
    """One task of a sweep.

    ``key`` is unique within the sweep and stable across invocations (the journal and
    ``--resume`` go by it); ``cost`` only orders the work (the costliest first, so a
    long item does not start last and leave the other workers idle).
    """

    key: str
    task: str
    params: Mapping[str, Any]
    cost: float = 1.0

    def describe(self) -> str:
        """The item's parameters on one line, for failure reports."""
        return describe_params(self.params)


def describe_params(params: Mapping[str, Any]) -> str:
    """Parameters on one line (``seed=3, planner="rage"``), for failure reports."""
    return ", ".join(f"{k}={json.dumps(v)}" for k, v in sorted(params.items()))


@dataclass(frozen=True)
class Outcome:
    """What became of one item: its result, or why it failed.

    ``seconds`` and ``worker`` describe where and how long it ran; they are the only
    fields that may differ between two runs of the same sweep.
    """

    key: str
    params: Mapping[str, Any]
    ok: bool
    result: JsonDict | None = None
    error: str | None = None
    seconds: float = 0.0
    worker: JsonDict = field(default_factory=dict)

    def to_json(self) -> JsonDict:
        return {
            "key": self.key,
            "params": dict(self.params),
            "status": "ok" if self.ok else "failed",
            "result": self.result,
            "error": self.error,
            "seconds": self.seconds,
            "worker": self.worker,
        }

    @classmethod
    def from_json(cls, row: Mapping[str, Any]) -> Outcome:
        return cls(
            key=str(row["key"]),
            params=dict(row["params"]),
            ok=row["status"] == "ok",
            result=row.get("result"),
            error=row.get("error"),
            seconds=float(row.get("seconds") or 0.0),
            worker=dict(row.get("worker") or {}),
        )


def failed(item: WorkItem, error: str, seconds: float = 0.0) -> Outcome:
    """The outcome of an item that did not produce a result."""
    return Outcome(item.key, item.params, ok=False, error=error, seconds=seconds)
