"""Running a sweep: the journal, the backend, progress, and the report of failures.

Every sweep command builds its list of :class:`~.items.WorkItem` and calls
:func:`run_sweep`; the command then summarises the results. The items come back in
the order they were given whatever order they finished in, so the tables a command
prints do not depend on the backend.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .backend import Backend, Limits
from .items import JsonDict, Outcome, WorkItem, describe_params
from .journal import Journal
from .progress import Progress


@dataclass(frozen=True)
class SweepOptions:
    """How to run a sweep (the flags every sweep command shares)."""

    backend: str = "local"
    address: str | None = None
    limits: Limits = field(default_factory=Limits)
    resume: bool = False
    quiet: bool = False
    runtime_env: dict[str, Any] | None = None


@dataclass(frozen=True)
class SweepReport:
    """Every item's outcome (in the order of the items) and how the sweep ran."""

    outcomes: list[Outcome]
    reused: int
    wall_seconds: float
    backend: dict[str, Any]
    overhead: dict[str, float] = field(default_factory=dict)

    @property
    def failures(self) -> list[Outcome]:
        return [o for o in self.outcomes if not o.ok]

    def results(self) -> list[tuple[dict[str, Any], JsonDict]]:
        """(parameters, result) of every successful item."""
        return [(dict(o.params), o.result) for o in self.outcomes if o.ok and o.result is not None]

    def failure_rows(self) -> list[JsonDict]:
        """The failed items by key and parameters (seed included), for tables and JSON."""
        return [{"key": o.key, "params": dict(o.params), "error": o.error} for o in self.failures]

    def to_json(self) -> JsonDict:
        return {
            "items": len(self.outcomes),
            "reused": self.reused,
            "failed": self.failure_rows(),
            "wall_seconds": self.wall_seconds,
            **self.backend,
            **self.overhead,
        }


def make_backend(options: SweepOptions) -> Backend:
    """The backend the options name (Ray is imported only here, when asked for)."""
    if options.backend == "local":
        from .local import LocalBackend

        return LocalBackend(options.limits)
    if options.backend == "ray":
        from .cluster import RayBackend

        return RayBackend(options.limits, options.address, options.runtime_env)
    raise ValueError(f"unknown backend {options.backend!r} (local, ray)")


def run_sweep(
    items: Sequence[WorkItem],
    options: SweepOptions,
    out: Path,
    *,
    label: str = "sweep",
    keep_dir: Path | None = None,
    working_dir: Path | None = None,
) -> SweepReport:
    """Run every item not already done, journaling each outcome in ``out``.

    ``keep_dir``: where items keep their files (a run folder per item) when the
    backend runs on this machine. ``working_dir``: a folder of the user's files that
    the items read (uploaded to a cluster with the job).
    """
    keys = [item.key for item in items]
    if len(set(keys)) != len(keys):
        raise ValueError("work item keys must be unique")
    started = time.monotonic()
    out.mkdir(parents=True, exist_ok=True)
    journal = Journal(out)
    earlier = journal.load() if options.resume else {}
    if not options.resume:
        journal.clear()
    by_key: dict[str, Outcome] = {}
    for item in items:
        old = earlier.get(item.key)
        if old is not None and dict(old.params) == dict(item.params):
            by_key[item.key] = old
    todo = sorted((i for i in items if i.key not in by_key), key=lambda i: -i.cost)
    progress = Progress(len(items), len(by_key), label=label, quiet=options.quiet)
    progress.start()
    backend = make_backend(options) if todo else None

    def arrived(outcome: Outcome) -> None:
        ran.append(outcome)
        journal.append(outcome)
        by_key[outcome.key] = outcome
        progress.item(outcome)

    ran: list[Outcome] = []
    run_started = time.monotonic()
    try:
        if backend is not None:
            backend.run(
                todo,
                None if keep_dir is None else str(keep_dir.resolve()),
                arrived,
                progress.note,
                None if working_dir is None else str(working_dir.resolve()),
            )
    except KeyboardInterrupt:
        progress.note(
            f"interrupted: {len(by_key)} of {len(items)} items done, journaled in "
            f"{journal.path}; the same command with --resume runs the rest"
        )
        raise
    finally:
        journal.close()
    reused = len(items) - len(todo)
    described = backend.describe() if backend is not None else {"backend": options.backend}
    report = SweepReport(
        outcomes=[by_key[k] for k in keys],
        reused=reused,
        wall_seconds=time.monotonic() - started,
        backend=described,
        overhead=_overhead(ran, time.monotonic() - run_started, described),
    )
    for outcome in report.failures:
        where = describe_params(outcome.params)
        progress.note(f"failed: {outcome.key} ({where}): {outcome.error}")
    return report


def _overhead(ran: Sequence[Outcome], run_wall: float, backend: dict[str, Any]) -> dict[str, float]:
    """What the backend cost beyond the items' own work.

    ``startup_seconds``: starting the backend (Ray: ``ray.init``); ``overhead_per_item``:
    the slots' busy wall time after start-up, less the time the items ran inside their
    workers, per item (dispatch, transfer, worker start, idle slots at the end).
    """
    startup = float(backend.get("startup_seconds", 0.0))
    slots = int(backend.get("slots", 1))
    if not ran:
        return {}
    inside = sum(o.seconds for o in ran)
    per_item = ((run_wall - startup) * slots - inside) / len(ran)
    return {
        "startup_seconds": startup,
        "item_seconds": inside,
        "overhead_per_item": per_item,
    }
