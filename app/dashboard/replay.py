"""A finished run's ``events.jsonl``, for the dashboard's time slider.

``agr dashboard --replay RUN_DIR`` loads the log once; moving the slider to time ``t``
rebuilds the page's state from every event up to ``t`` (the same folding as live, so
a replay shows what the live page showed then).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from pathlib import Path

from agr.app.events import RUN_STARTED, Event, read_events

from .state import DashboardState

EVENTS_FILE = "events.jsonl"


class ReplayError(Exception):
    """The run folder has no readable event log."""


@dataclass
class Replay:
    """The events of one run and where they lie in time."""

    run_dir: Path
    events: list[Event]

    def __post_init__(self) -> None:
        # Running maximum, so bisect works even if a few events arrive out of order.
        self._times: list[float] = []
        latest = 0.0
        for event in self.events:
            latest = max(latest, event.t)
            self._times.append(latest)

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
            if event.kind == RUN_STARTED and event.data.get("world"):
                return str(event.data["world"])
        return None

    def count_at(self, t: float) -> int:
        """How many events happened at or before ``t``."""
        return bisect.bisect_right(self._times, t)

    def state_at(self, t: float) -> DashboardState:
        """The page's state at simulation time ``t`` (clamped to the run)."""
        return DashboardState.from_events(self.events[: self.count_at(t)], base_dir=self.run_dir)


def load_replay(run_dir: Path) -> Replay:
    """Load ``RUN_DIR/events.jsonl`` (or the given ``.jsonl`` file itself)."""
    path = run_dir if run_dir.suffix == ".jsonl" else run_dir / EVENTS_FILE
    if not path.is_file():
        raise ReplayError(f"{path}: no event log (expected {EVENTS_FILE} in the run folder)")
    events = read_events(path)
    if not events:
        raise ReplayError(f"{path}: the event log is empty")
    return Replay(path.parent, events)
