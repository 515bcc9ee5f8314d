"""A finished run's ``events.jsonl``, for the dashboard's time cursor.

``agr dashboard --replay RUN_DIR`` reads the log once. Moving the cursor to time ``t``
gives the page's state then, folded by the same code as live (so a replay shows what
the live page showed). The replay keeps snapshots of the state every
:data:`SNAPSHOT_EVERY` events, so a seek copies the nearest one before ``t`` and folds
only the events since, instead of re-reading the whole log.

A damaged log is read as far as it is usable: each line that does not fit the event
types (cut short, not UTF-8, a field of the wrong type, not JSON) is skipped with one
warning naming file and line (:attr:`Replay.problems`); a log with no usable event is
a :class:`ReplayError` with one clear message.
"""

from __future__ import annotations

import bisect
import copy
from dataclasses import dataclass, field
from pathlib import Path
from typing import Final

from agr.app.events import Event, EventError, RunStarted, read_log

from .state import DashboardState

EVENTS_FILE: Final = "events.jsonl"
SNAPSHOT_EVERY: Final = 200
"""Events between two kept states (a seek folds at most this many)."""


class ReplayError(Exception):
    """The run folder has no usable event log (the message says why, in one line)."""


@dataclass
class Replay:
    """The events of one run, where they lie in time, and snapshots of the state."""

    run_dir: Path
    events: list[Event]
    problems: list[str] = field(default_factory=list)
    """One line per skipped log line (file:line: why)."""

    def __post_init__(self) -> None:
        # Running maximum, so bisect works even if a few events arrive out of order.
        self._times: list[float] = []
        latest = 0.0
        for event in self.events:
            latest = max(latest, event.t)
            self._times.append(latest)
        self._snapshots: list[DashboardState] = []
        state = DashboardState(self.run_dir)
        for i, event in enumerate(self.events):
            if i % SNAPSHOT_EVERY == 0:
                self._snapshots.append(copy.deepcopy(state))
            state.apply(event)

    @property
    def start_time(self) -> float:
        return self._times[0] if self._times else 0.0

    @property
    def end_time(self) -> float:
        return self._times[-1] if self._times else 0.0

    @property
    def world(self) -> str | None:
        """The world file the run used, as its ``run_started`` event names it."""
        for event in self.events:
            if isinstance(event, RunStarted) and event.world:
                return event.world
        return None

    def count_at(self, t: float) -> int:
        """How many events happened at or before ``t``."""
        return bisect.bisect_right(self._times, t)

    def state_at(self, t: float) -> DashboardState:
        """The page's state at simulation time ``t`` (clamped to the run)."""
        count = self.count_at(t)
        if not self._snapshots:
            return DashboardState(self.run_dir)
        k = min(count // SNAPSHOT_EVERY, len(self._snapshots) - 1)
        state = copy.deepcopy(self._snapshots[k])
        for event in self.events[k * SNAPSHOT_EVERY : count]:
            state.apply(event)
        return state


def replay_of(events: list[Event], run_dir: Path | None) -> Replay:
    """A replay of events already in memory (a live run's past, for looking back)."""
    return Replay(run_dir or Path("."), events)


def load_replay(run_dir: Path) -> Replay:
    """Load ``RUN_DIR/events.jsonl`` (or the given ``.jsonl`` file itself)."""
    path = run_dir if run_dir.suffix == ".jsonl" else run_dir / EVENTS_FILE
    if not path.is_file():
        raise ReplayError(f"{path}: no event log (expected {EVENTS_FILE} in the run folder)")
    try:
        log = read_log(path)
    except EventError as exc:
        raise ReplayError(str(exc)) from None
    if not log.events:
        if log.lines == 0 or not log.problems:
            raise ReplayError(f"{path}: the event log is empty (the run wrote no event)")
        raise ReplayError(
            f"{path}: no usable event in {log.lines} line(s); the first: {log.problems[0]}"
        )
    return Replay(path.parent, log.events, log.problems)
