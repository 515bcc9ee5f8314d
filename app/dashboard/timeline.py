"""The run's timeline in the style of the paper's scenario figure: a worker and a robot lane.

The worker lane shows what the worker does (assemble a part, pause, remove a wrong
part, wait for a missing one); the robot lane shows the tasks the planner chose
(recognise intentions, search the inventory, bring a part). :class:`Timeline` folds
the typed ``worker``, ``task_started`` and ``task_finished`` events into
:class:`Segment`\\ s; a segment still going on has ``end`` None and is drawn up to the
current time.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Final

from agr.app.events import Event, TaskFinished, TaskStarted, WorkerActivity

WORKER_LANE: Final = "worker"
ROBOT_LANE: Final = "robot"
ASSEMBLE_FALLBACK_S: Final = 2.0
"""Length drawn for an ``assembled`` event that arrives without its ``step_started``."""


@dataclass(frozen=True)
class Segment:
    """One bar of a lane: ``kind`` picks its style, ``part`` (if any) its colour."""

    lane: str
    kind: str
    label: str
    start: float
    end: float | None = None
    part: str | None = None
    outcome: str | None = None


@dataclass(frozen=True)
class Mark:
    """An instant on a lane: a failed fetch, the hotel completed, the type assumed."""

    lane: str
    kind: str
    label: str
    t: float


def task_kind(task: str) -> str:
    """The figure's category of a robot task name: perceive, search, bring or task."""
    name = task.lower()
    if any(w in name for w in ("bring", "fetch", "deliver")):
        return "bring"
    if any(w in name for w in ("inventory", "search")):
        return "search"
    if any(w in name for w in ("perceive", "inspect", "recogn", "look", "observe", "type")):
        return "perceive"
    return "task"


def task_label(task: str, part: str | None = None) -> str:
    """How the figure names a task: 'recognise intentions', 'search', 'bring red'."""
    kind = task_kind(task)
    if kind == "bring":
        return f"bring {part}" if part else task
    if kind == "search":
        return "search"
    if kind == "perceive":
        return "inspect type" if "type" in task.lower() else "recognise intentions"
    return task


class Timeline:
    """Worker and robot lanes built from the event stream, in order of arrival."""

    def __init__(self) -> None:
        self.segments: list[Segment] = []
        self.marks: list[Mark] = []
        self._open: dict[str, int] = {}  # lane -> index of its open segment

    def apply(self, event: Event) -> bool:
        """Fold one event in; True when the lanes changed."""
        if isinstance(event, WorkerActivity):
            return self._worker(event)
        if isinstance(event, TaskStarted):
            self._open_segment(
                Segment(
                    ROBOT_LANE,
                    task_kind(event.task),
                    task_label(event.task, event.params.part),
                    event.t,
                    part=event.params.part,
                )
            )
            return True
        if isinstance(event, TaskFinished):
            return self._close(ROBOT_LANE, event.t, event.outcome)
        return False

    def mark(self, lane: str, kind: str, label: str, t: float) -> None:
        """Add an instant (the state marks the step the type became assumed)."""
        self.marks.append(Mark(lane, kind, label, t))

    def end_time(self) -> float:
        """The latest time on the lanes (0 when empty)."""
        times = [s.end if s.end is not None else s.start for s in self.segments]
        times += [m.t for m in self.marks]
        return max(times, default=0.0)

    # -- the worker lane ----------------------------------------------------------------

    def _worker(self, event: WorkerActivity) -> bool:
        what, part, t = event.event, event.part, event.t
        if what == "step_started":
            action = event.action
            self._close(WORKER_LANE, t, None)
            if action == "assemble":
                self._open_segment(
                    Segment(WORKER_LANE, "assemble", f"assemble {part}", t, None, part)
                )
            elif action == "pause":
                self._open_segment(Segment(WORKER_LANE, "pause", "pause", t))
            elif action == "remove":
                self._open_segment(Segment(WORKER_LANE, "remove", f"remove {part}", t, None, part))
            return True
        if what == "assembled":
            if not self._is_open(WORKER_LANE, "assemble"):
                self._close(WORKER_LANE, t, None)
                start = max(self._lane_end(WORKER_LANE), t - ASSEMBLE_FALLBACK_S)
                self._open_segment(
                    Segment(WORKER_LANE, "assemble", f"assemble {part}", start, None, part)
                )
            return self._close(WORKER_LANE, t, "assembled")
        if what == "failed":
            self._close(WORKER_LANE, t, "failed")
            self.mark(WORKER_LANE, "failed", f"{part} missing", t)
            return True
        if what == "removed":
            return self._close(WORKER_LANE, t, "removed")
        if what == "waiting_started":
            self._close(WORKER_LANE, t, None)
            self._open_segment(
                Segment(WORKER_LANE, "waiting", f"waiting for {part}", t, None, part)
            )
            return True
        if what == "waiting_ended":
            return self._close(WORKER_LANE, t, event.reason)
        if what == "hotel_complete":
            self._close(WORKER_LANE, t, None)
            self.mark(WORKER_LANE, "complete", "hotel complete", t)
            return True
        return False

    # -- helpers ------------------------------------------------------------------------

    def _open_segment(self, segment: Segment) -> None:
        self._close(segment.lane, segment.start, None)
        self._open[segment.lane] = len(self.segments)
        self.segments.append(segment)

    def _is_open(self, lane: str, kind: str) -> bool:
        index = self._open.get(lane)
        return index is not None and self.segments[index].kind == kind

    def _close(self, lane: str, t: float, outcome: str | None) -> bool:
        index = self._open.pop(lane, None)
        if index is None:
            return False
        segment = self.segments[index]
        self.segments[index] = replace(segment, end=max(t, segment.start), outcome=outcome)
        return True

    def _lane_end(self, lane: str) -> float:
        ends = [s.end for s in self.segments if s.lane == lane and s.end is not None]
        return max(ends, default=0.0)
