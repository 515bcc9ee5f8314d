"""What a sweep backend does, and the settings every backend honours."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

from .items import Outcome, WorkItem

OnOutcome = Callable[[Outcome], None]
OnNote = Callable[[str], None]


@dataclass(frozen=True)
class Limits:
    """How hard a backend tries.

    ``jobs``: items run at once (local processes; on Ray, the local instance's CPUs);
    ``timeout``: wall seconds an item may run before its worker is killed and the
    item reported failed (``None``: no limit); ``max_retries``: how many times an item
    whose worker died (a crash, a killed process, a lost node) runs again.
    """

    jobs: int = 2
    timeout: float | None = None
    max_retries: int = 2


class Backend(Protocol):
    """Runs work items and reports each outcome as it arrives (in any order)."""

    name: str

    def run(
        self,
        items: Sequence[WorkItem],
        keep_dir: str | None,
        on_outcome: OnOutcome,
        on_note: OnNote,
        working_dir: str | None = None,
    ) -> None:
        """Run ``items``; ``working_dir``: a folder of the user's files the items read."""
        ...

    def describe(self) -> dict[str, Any]:
        """Where the items ran (for the sweep's report)."""
        ...


def outcome_from(item: WorkItem, reply: dict[str, Any]) -> Outcome:
    """The outcome of an item from :func:`~.worker.execute`'s reply."""
    return Outcome(
        key=item.key,
        params=item.params,
        ok=bool(reply["ok"]),
        result=reply["result"],
        error=reply["error"],
        seconds=float(reply["seconds"]),
        worker=dict(reply["worker"]),
    )
