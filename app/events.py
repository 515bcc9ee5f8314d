"""The run's event stream: what the scenario runner publishes, the log and dashboard read.

Every observable thing in a run — a tree tick's status changes, a decision, a task or
skill starting and ending, an observation, the belief, a worker event, body poses —
is one :class:`Event`: a kind, the simulation time, and a JSON-able payload. The
runner publishes events on an :class:`EventBus`; subscribers (the JSONL log, the
live dashboard) each get every event. Publishing never blocks on a subscriber: a
slow dashboard does not slow the simulation (its queue drops the oldest pose
updates first; everything else is kept).

A finished run's ``events.jsonl`` is the same stream, so it can be replayed.
"""

from __future__ import annotations

import json
import os
import queue
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

# The kinds of event, with the payload fields each carries.
RUN_STARTED: Final = "run_started"  # scenario, world, seed, planner, perception, parts, types
TREE: Final = "tree"  # nodes: [{id, name, type, parent, params}] (on start and after a reload)
NODE_STATUS: Final = "node_status"  # changes: {id: status}, running: [ids], tick
DECISION: Final = "decision"  # action, name, simulations, seconds, particles, actions, fallback
TASK_STARTED: Final = "task_started"  # task, params
TASK_FINISHED: Final = "task_finished"  # task, outcome, reason, duration
SKILL_STARTED: Final = "skill_started"  # skill, params
SKILL_FINISHED: Final = "skill_finished"  # skill, outcome, reason, duration
OBSERVATION: Final = "observation"  # action, value, bits, ok, reason, confidences, camera
BELIEF: Final = "belief"  # p_type, p_assembled, p_empty, entropy, type_assumed, particles
WORKER: Final = "worker"  # event (assembled, failed, removed, ...), part
POSES: Final = "poses"  # bodies: {name: [x, y, z, qx, qy, qz, qw]}, joints: [...]
PLAN_PATH: Final = "plan_path"  # points: [[x, y], ...] (base), arm_goal: [x, y, z] | None
CAMERA: Final = "camera"  # name, path (PNG written next to the log), detections
RELOAD: Final = "reload"  # file, accepted, error
RUN_FINISHED: Final = "run_finished"  # summary
LOG: Final = "log"  # level, message

HIGH_RATE: Final = frozenset({POSES})
"""Kinds a lagging subscriber may drop (the next one supersedes them)."""


@dataclass(frozen=True)
class Event:
    """One thing that happened at simulation time ``t`` (seconds)."""

    kind: str
    t: float
    data: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> str:
        return json.dumps({"kind": self.kind, "t": round(self.t, 6), **self.data})

    @staticmethod
    def from_json(line: str) -> Event:
        raw = json.loads(line)
        kind = raw.pop("kind")
        t = float(raw.pop("t"))
        return Event(kind, t, raw)


class Subscription:
    """A subscriber's queue of events; iterate it, or ``get`` with a timeout."""

    def __init__(self, capacity: int) -> None:
        self._queue: queue.Queue[Event | None] = queue.Queue(capacity)
        self.dropped = 0

    def offer(self, event: Event) -> None:
        try:
            self._queue.put_nowait(event)
        except queue.Full:
            if event.kind in HIGH_RATE:
                self.dropped += 1
                return
            self._make_room()
            try:
                self._queue.put_nowait(event)
            except queue.Full:
                self.dropped += 1

    def _make_room(self) -> None:
        """Drop one queued event, a pose update if there is one near the front."""
        try:
            self._queue.get_nowait()
            self.dropped += 1
        except queue.Empty:
            pass

    def get(self, timeout: float | None = None) -> Event | None:
        """The next event, or None when the stream closed or the timeout passed."""
        try:
            return self._queue.get(timeout=timeout)
        except queue.Empty:
            return None

    def close(self) -> None:
        try:
            self._queue.put_nowait(None)
        except queue.Full:
            self._make_room()
            self._queue.put_nowait(None)

    def __iter__(self) -> Iterator[Event]:
        while True:
            event = self._queue.get()
            if event is None:
                return
            yield event


class EventBus:
    """Fan-out of events to subscribers; thread-safe, never blocks the publisher."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._subscriptions: list[Subscription] = []
        self._listeners: list[Callable[[Event], None]] = []
        self.history: list[Event] = []
        """Every event but pose updates, for late subscribers (a reopened browser tab)."""
        self.last_poses: Event | None = None

    def subscribe(self, capacity: int = 10_000) -> Subscription:
        """A new queue that receives every event published from now on."""
        sub = Subscription(capacity)
        with self._lock:
            self._subscriptions.append(sub)
        return sub

    def listen(self, callback: Callable[[Event], None]) -> None:
        """Call ``callback`` synchronously for each event (for cheap sinks like the log)."""
        with self._lock:
            self._listeners.append(callback)

    def unsubscribe(self, sub: Subscription) -> None:
        with self._lock:
            if sub in self._subscriptions:
                self._subscriptions.remove(sub)
        sub.close()

    def publish(self, kind: str, t: float, **data: Any) -> Event:
        event = Event(kind, t, data)
        with self._lock:
            if kind in HIGH_RATE:
                self.last_poses = event
            else:
                self.history.append(event)
            listeners = list(self._listeners)
            subs = list(self._subscriptions)
        for callback in listeners:
            callback(event)
        for sub in subs:
            sub.offer(event)
        return event

    def close(self) -> None:
        with self._lock:
            subs, self._subscriptions = self._subscriptions, []
        for sub in subs:
            sub.close()


class JsonlLog:
    """Writes every event (poses thinned to ``pose_interval`` seconds) to a JSONL file.

    Crash-safe: each event is one ``os.write`` of one complete line on an unbuffered
    descriptor opened for appending, so nothing waits in a user-space buffer. After a
    SIGKILL or a crash the file holds every event written so far; at worst (a kill in
    the middle of the kernel's copy of one very long line) its last line is torn,
    which :func:`read_events` skips with a warning.
    """

    def __init__(self, path: Path, pose_interval: float = 0.5) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        flags = os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_APPEND | getattr(os, "O_CLOEXEC", 0)
        self._fd: int | None = os.open(path, flags, 0o644)
        self._pose_interval = pose_interval
        self._last_pose = -float("inf")
        self._lock = threading.Lock()

    def __call__(self, event: Event) -> None:
        if event.kind in HIGH_RATE:
            if event.t - self._last_pose < self._pose_interval:
                return
            self._last_pose = event.t
        line = (event.to_json() + "\n").encode("utf-8")
        with self._lock:
            self._write(line)

    def write_now(self, event: Event, wait: float = 0.5) -> None:
        """Write ``event`` even if another thread holds the log (for an emergency exit).

        Waits at most ``wait`` seconds for the lock: a line is one system call, so a
        writer that was interrupted holding it cannot have left half a line behind.
        """
        got = self._lock.acquire(timeout=wait)
        try:
            self._write((event.to_json() + "\n").encode("utf-8"))
        finally:
            if got:
                self._lock.release()

    def _write(self, line: bytes) -> None:
        fd = self._fd
        if fd is None:
            return  # closed: the run has ended, late events are not logged
        view = memoryview(line)
        while view:
            written = os.write(fd, view)
            view = view[written:]

    @property
    def closed(self) -> bool:
        return self._fd is None

    def close(self) -> None:
        with self._lock:
            fd, self._fd = self._fd, None
        if fd is not None:
            os.close(fd)


Warn = Callable[[str], None]


def _warn_stderr(message: str) -> None:
    print(f"warning: {message}", file=sys.stderr)


def read_events(path: Path, warn: Warn | None = None) -> list[Event]:
    """Every event of a run's ``events.jsonl``.

    A line that does not parse (the torn last line of a killed run, or a damaged
    one) is skipped and reported through ``warn`` (default: a ``warning:`` line on
    stderr), so a replay or summary of a crashed run still works.
    """
    report = warn or _warn_stderr
    events = []
    lines = path.read_bytes().split(b"\n")
    last = len(lines) - 1 if lines and lines[-1] == b"" else len(lines)
    for number, raw in enumerate(lines[:last], start=1):
        try:
            events.append(Event.from_json(raw.decode("utf-8")))
        except (json.JSONDecodeError, UnicodeDecodeError, KeyError, TypeError, ValueError):
            where = "its torn last line" if number == last else f"line {number}"
            report(f"{path}: skipped {where} (not a complete event)")
    return events
