"""The run's event stream: what the scenario runner publishes, the log and dashboard read.

Every observable thing in a run — a tree tick's status changes, a decision, a task or
skill starting and ending, an observation, the belief, a worker event, body poses —
is one :class:`Event`: a frozen dataclass per kind, declared once below, with the
simulation time ``t`` and typed fields. From these declarations come the JSONL log's
lines (:meth:`Event.to_json`), the checked reading of a log (:func:`decode`,
:func:`read_log`: a line that does not fit is reported with file and line, never a
traceback), and the log's JSON Schema (:func:`events_schema`, ``agr validate --schema
events``). The summary, the timeline and the dashboard's live state and replay all
read these types.

Publishers build the declared dataclass and put it on an :class:`EventBus`
(``bus.publish(TaskFinished(t, task=..., ...))``): a field that is not declared fails
where the event is built, and the bus checks every value against the declaration
(:func:`check`: a goal of two numbers where three are declared, a status that is not
one of the four) before anyone sees it, so the stream cannot drift from its
declaration. Subscribers (the JSONL log, the live dashboard) each get every event.
Publishing never blocks on a subscriber: a slow dashboard does not slow the
simulation (its queue drops the oldest pose updates first; everything else is kept).

A finished run's ``events.jsonl`` is the same stream, so it can be replayed.
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import os
import queue
import sys
import threading
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Final, Literal, TypeVar, cast

from agr.worlds.schema import build, json_schema
from agr.worlds.worker_events import WorkerEvent
from agr.worlds.yamlio import ConfigError, Document, Location, did_you_mean

NodeStatusName = Literal["RUNNING", "SUCCESS", "FAILURE", "INVALID"]
Outcome = Literal["succeeded", "failed"]
LogLevel = Literal["debug", "info", "warning", "error"]
WorkerEventName = Literal[
    "step_started",
    "assembled",
    "failed",
    "removed",
    "waiting_started",
    "waiting_ended",
    "hotel_complete",
]

E = TypeVar("E", bound="Event")


class EventError(ValueError):
    """An event that does not fit its declaration (a publisher's bug, or a damaged log line)."""


@dataclass(frozen=True)
class Event:
    """One thing that happened at simulation time ``t`` (seconds); subclassed per kind."""

    t: float
    kind: ClassVar[str] = "event"

    @functools.cached_property
    def data(self) -> dict[str, Any]:
        """The fields but ``t`` as plain JSON data (what the log line holds besides kind, t)."""
        return {
            f.name: _plain(getattr(self, f.name)) for f in dataclasses.fields(self) if f.name != "t"
        }

    def to_json(self) -> str:
        """The event's log line (non-finite numbers written as null)."""
        return json.dumps({"kind": self.kind, "t": round(self.t, 6), **self.data})

    @staticmethod
    def from_json(line: str) -> Event:
        """Parse one log line (raises :class:`EventError` when it does not fit)."""
        return decode(line)


EVENT_TYPES: dict[str, type[Event]] = {}
"""Every event kind the product can publish, by kind (filled by :func:`_declare`)."""


def _declare(cls: type[E]) -> type[E]:
    if cls.kind in EVENT_TYPES:
        raise TypeError(f"event kind {cls.kind!r} declared twice")
    EVENT_TYPES[cls.kind] = cls
    return cls


# -- what the events carry ------------------------------------------------------------


@dataclass(frozen=True)
class PartInfo:
    """A part of the world's hotel and its RGB colour in [0, 1]."""

    name: str
    colour: tuple[float, float, float]


@dataclass(frozen=True)
class TreeNodeInfo:
    """One node of the behaviour tree, pre-order (``label``: the task_switch branch)."""

    id: int
    name: str
    type: str
    parent: int | None = None
    label: str | None = None
    params: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class CandidateAction:
    """A root action the planner considered: its visits and value estimate (Q)."""

    action: int
    name: str
    visits: int
    value: float | None = None


@dataclass(frozen=True)
class TaskRef:
    """The task a decision chose, as the blackboard and the subtrees know it."""

    id: int
    name: str
    action: int
    label: str
    part: str | None = None
    kind: str | None = None
    """The task's kind (:data:`agr.app.tasks.TaskKind`); ``name`` is the same."""


# -- the kinds ------------------------------------------------------------------------


@_declare
@dataclass(frozen=True)
class RunStarted(Event):
    """A run began: its scenario, world, tree, seed, planner, perception, parts and types."""

    kind: ClassVar[str] = "run_started"
    scenario: str
    world: str
    tree: str = ""
    seed: int = 0
    hotel_type: str = ""
    planner: str | None = None
    """The scenario's planner; None: the tree's ``agr_decision`` says."""
    simulations: int | None = None
    charge: float | None = None
    faults: bool = False
    perception: str = ""
    accuracy: float | None = None
    inventory: list[str] = field(default_factory=list)
    parts: list[PartInfo] = field(default_factory=list)
    types: dict[str, list[str]] = field(default_factory=dict)
    run_dir: str | None = None


@_declare
@dataclass(frozen=True)
class TreeLoaded(Event):
    """The behaviour tree (on start and after an accepted reload)."""

    kind: ClassVar[str] = "tree"
    nodes: list[TreeNodeInfo]
    files: list[str] = field(default_factory=list)


@_declare
@dataclass(frozen=True)
class NodeStatus(Event):
    """A tick changed node statuses (``changes`` by node id as text); ``running`` ids."""

    kind: ClassVar[str] = "node_status"
    changes: dict[str, NodeStatusName]
    running: list[int] = field(default_factory=list)
    tick: int = 0


@_declare
@dataclass(frozen=True)
class DecisionMade(Event):
    """The planner chose an action: the search's figures and every candidate's statistics."""

    kind: ClassVar[str] = "decision"
    action: int
    name: str
    simulations: int = 0
    seconds: float = 0.0
    simulations_per_second: float = 0.0
    particles: int = 0
    tree_nodes: int = 0
    max_depth: int = 0
    fallback: str | None = None
    actions: list[CandidateAction] = field(default_factory=list)
    task: TaskRef | None = None
    planner_seconds: float | None = None
    """What the planner said its search took (``seconds`` is measured by the node)."""


@_declare
@dataclass(frozen=True)
class TaskStarted(Event):
    """A task's subtree starts (``params``: the task the decision chose)."""

    kind: ClassVar[str] = "task_started"
    task: str
    params: TaskRef


@_declare
@dataclass(frozen=True)
class TaskFinished(Event):
    """A task ended: its outcome, why it failed, the observation it reported."""

    kind: ClassVar[str] = "task_finished"
    task: str
    id: int
    label: str | None = None
    outcome: Outcome = "failed"
    reason: str | None = None
    observation: int | None = None
    duration: float = 0.0


@_declare
@dataclass(frozen=True)
class SkillStarted(Event):
    """A robot skill starts, with its parameters filled in."""

    kind: ClassVar[str] = "skill_started"
    skill: str
    node: str = ""
    params: dict[str, Any] = field(default_factory=dict)


@_declare
@dataclass(frozen=True)
class SkillFinished(Event):
    """A robot skill ended (``reason``: the failure's kind; ``canceled`` by the tree)."""

    kind: ClassVar[str] = "skill_finished"
    skill: str
    node: str = ""
    outcome: Outcome = "failed"
    reason: str | None = None
    detail: str = ""
    duration: float = 0.0
    params: dict[str, Any] = field(default_factory=dict)


@_declare
@dataclass(frozen=True)
class ObservationMade(Event):
    """A perception result: a POMDP observation (``value``, ``bits``) or a box check.

    ``action`` is what was observed: ``workspace``, ``inventory``, ``type`` (the POMDP's
    looks), ``find_box`` (the wrist camera checking a box: ``part`` wanted, ``seen``,
    ``confidence``) or ``locate_box`` (the mast camera looking for a dropped box:
    ``position``, ``pixels``).
    """

    kind: ClassVar[str] = "observation"
    action: str
    ok: bool = True
    value: int | None = None
    bits: list[bool] = field(default_factory=list)
    reason: str | None = None
    detections: list[dict[str, Any]] = field(default_factory=list)
    camera: str | None = None
    part: str | None = None
    seen: str | None = None
    confidence: float | None = None
    position: list[float] | None = None
    """``locate_box`` (a dropped box looked for with the robot's camera): where it was seen."""
    pixels: int | None = None
    """``locate_box``: how many pixels of the box the frame showed (0: not seen)."""


@_declare
@dataclass(frozen=True)
class BeliefUpdated(Event):
    """The belief after an update: P(type), P(part assembled), P(container empty)."""

    kind: ClassVar[str] = "belief"
    p_type: dict[str, float]
    p_assembled: dict[str, float] = field(default_factory=dict)
    p_empty: dict[str, float] = field(default_factory=dict)
    entropy: float | None = None
    type_assumed: bool = False
    particles: int = 0


@_declare
@dataclass(frozen=True)
class WorkerActivity(Event):
    """What the simulated worker did (see :mod:`agr.worlds.worker_events`)."""

    kind: ClassVar[str] = "worker"
    event: WorkerEventName
    part: str | None = None
    action: str | None = None
    reason: str | None = None


@_declare
@dataclass(frozen=True)
class Poses(Event):
    """Body poses ``[x, y, z, qx, qy, qz, qw]`` by name, and the robot's joint angles."""

    kind: ClassVar[str] = "poses"
    bodies: dict[str, list[float]]
    joints: dict[str, float] = field(default_factory=dict)


@_declare
@dataclass(frozen=True)
class PlanPath(Event):
    """A planned base path ``[[x, y], ...]`` with its goal ``[x, y, yaw]``, or an arm goal."""

    kind: ClassVar[str] = "plan_path"
    points: list[tuple[float, float]] = field(default_factory=list)
    goal: tuple[float, float, float] | None = None
    arm_goal: tuple[float, float, float] | None = None


@_declare
@dataclass(frozen=True)
class CameraImage(Event):
    """A camera image saved in the run folder (``path`` relative to it) and its detections."""

    kind: ClassVar[str] = "camera"
    name: str
    path: str
    detections: list[dict[str, Any]] = field(default_factory=list)


@_declare
@dataclass(frozen=True)
class TreeReloaded(Event):
    """An edited tree file was swapped in (``accepted``) or rejected (``error``)."""

    kind: ClassVar[str] = "reload"
    file: str
    accepted: bool
    error: str | None = None
    warning: str | None = None
    """An accepted tree that drops a decision node's belief says so here."""


@_declare
@dataclass(frozen=True)
class RunFinished(Event):
    """The run ended; ``summary`` is its ``summary.json``."""

    kind: ClassVar[str] = "run_finished"
    summary: dict[str, Any]


@_declare
@dataclass(frozen=True)
class LogMessage(Event):
    """A line for the run's log; ``error`` lines are failures the page shows in red."""

    kind: ClassVar[str] = "log"
    level: LogLevel
    message: str
    source: str | None = None
    traceback: str | None = None
    """The failing plugin's traceback (a planner fallback), for the log only."""


RUN_STARTED: Final = RunStarted.kind
TREE: Final = TreeLoaded.kind
NODE_STATUS: Final = NodeStatus.kind
DECISION: Final = DecisionMade.kind
TASK_STARTED: Final = TaskStarted.kind
TASK_FINISHED: Final = TaskFinished.kind
SKILL_STARTED: Final = SkillStarted.kind
SKILL_FINISHED: Final = SkillFinished.kind
OBSERVATION: Final = ObservationMade.kind
BELIEF: Final = BeliefUpdated.kind
WORKER: Final = WorkerActivity.kind
POSES: Final = Poses.kind
PLAN_PATH: Final = PlanPath.kind
CAMERA: Final = CameraImage.kind
RELOAD: Final = TreeReloaded.kind
RUN_FINISHED: Final = RunFinished.kind
LOG: Final = LogMessage.kind

HIGH_RATE: Final = frozenset({POSES})
"""Kinds a lagging subscriber may drop (the next one supersedes them)."""


# -- building, encoding and decoding --------------------------------------------------


def _plain(value: Any) -> Any:
    """JSON data of a field value: dataclasses as mappings, tuples as lists, NaN as null."""
    if isinstance(value, bool) or value is None or isinstance(value, str | int):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    item = getattr(value, "item", None)  # a numpy scalar
    if callable(item):
        return _plain(item())
    if isinstance(value, Path):
        return str(value)
    raise EventError(f"a value of type {type(value).__name__} cannot go into an event")


def _build(kind: str, doc: Document) -> Event:
    cls = EVENT_TYPES.get(kind)
    if cls is None:
        raise doc.error((), f"unknown event kind {kind!r}", did_you_mean(kind, EVENT_TYPES))
    return build(cls, doc)


def check(event: E) -> E:
    """``event`` itself, once its values fit its declaration (:class:`EventError` if not).

    The bus checks every event it publishes: a dataclass does not check the values it
    is given (a goal of two numbers, a status string that is not declared, a numpy
    array). Pose updates (:data:`HIGH_RATE`, dozens a second, built by the runner alone
    from pybullet's tuples) are checked when a log is read instead.
    """
    if event.kind in HIGH_RATE:
        return event
    if EVENT_TYPES.get(event.kind) is not type(event):
        raise EventError(f"{type(event).__name__}: not a declared event type")
    data = {"t": _plain(event.t), **event.data}
    try:
        _build(event.kind, Document(data, f"event '{event.kind}'"))
    except ConfigError as exc:
        raise EventError(
            f"event '{event.kind}': {exc} (the event types are declared in agr/app/events.py)"
        ) from None
    return event


def worker_activity(event: WorkerEvent) -> WorkerActivity:
    """The ``worker`` event of something the simulated worker reported."""
    record = event.as_dict()

    def text(name: str) -> str | None:
        value = record.get(name)
        return None if value is None else str(value)

    return WorkerActivity(
        event.time,
        event=cast(WorkerEventName, event.kind),
        part=text("part"),
        action=text("action"),
        reason=text("reason"),
    )


def decode(line: str, file: str = "events.jsonl", line_number: int = 1) -> Event:
    """One log line as its event; :class:`EventError` names file and line when it does not fit."""
    where = Location(file, line_number, 1)
    try:
        raw = json.loads(line)
    except (json.JSONDecodeError, RecursionError) as exc:
        raise EventError(f"{where}: not a JSON object ({exc})") from None
    if not isinstance(raw, dict):
        raise EventError(f"{where}: not a JSON object")
    kind = raw.pop("kind", None)
    if not isinstance(kind, str):
        raise EventError(f"{where}: no event kind")
    try:
        return _build(kind, Document(raw, file, {(): where}))
    except ConfigError as exc:
        raise EventError(str(exc)) from None


def events_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of one line of ``events.jsonl``, from the types."""
    defs: dict[str, Any] = {}
    kinds = []
    for kind, cls in EVENT_TYPES.items():
        schema = json_schema(cls, kind)
        defs.update(schema.pop("$defs"))
        for key in ("$schema", "title"):
            schema.pop(key)
        schema["properties"] = {"kind": {"const": kind}, **schema["properties"]}
        schema["required"] = ["kind", *schema.get("required", [])]
        defs[cls.__name__] = schema
        kinds.append({"$ref": f"#/$defs/{cls.__name__}"})
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "agr-assist run log: one event per line of events.jsonl",
        "oneOf": kinds,
        "$defs": defs,
    }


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

    def unlisten(self, callback: Callable[[Event], None]) -> None:
        """Stop calling ``callback`` (a finished run's log); unknown callbacks are ignored."""
        with self._lock:
            if callback in self._listeners:
                self._listeners.remove(callback)

    def unsubscribe(self, sub: Subscription) -> None:
        with self._lock:
            if sub in self._subscriptions:
                self._subscriptions.remove(sub)
        sub.close()

    def publish(self, event: E) -> E:
        """Check ``event`` against its declaration (:func:`check`) and hand it to every
        listener and subscriber; :class:`EventError` at the publisher if it does not fit."""
        check(event)
        with self._lock:
            if event.kind in HIGH_RATE:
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


MAX_LOG_BYTES: Final = 1 << 30
"""The largest event log read (a long run's log is a few MB)."""
MAX_LINE_BYTES: Final = 16 << 20


@dataclass
class EventLog:
    """The usable events of a log file and, one per skipped line, why it was skipped."""

    path: Path
    events: list[Event]
    problems: list[str]
    lines: int


def read_log(path: Path) -> EventLog:
    """Read a run's ``events.jsonl`` line by line; lines that do not fit are skipped.

    A torn last line (a run killed mid-write), bytes that are not UTF-8, a field of the
    wrong type or a line that is not JSON each give one entry in ``problems``, naming
    the file and line. Raises :class:`EventError` only when the file cannot be read.
    """
    try:
        size = path.stat().st_size
        if size > MAX_LOG_BYTES:
            raise EventError(f"{path}: {size} bytes, more than an event log can be")
        handle = path.open("rb")
    except OSError as exc:
        raise EventError(f"{path}: cannot read the event log ({exc.strerror or exc})") from None
    out = EventLog(path, [], [], 0)
    with handle:
        for number, raw in enumerate(handle, 1):
            out.lines = number
            where = Location(str(path), number, 1)
            if len(raw) > MAX_LINE_BYTES:
                out.problems.append(f"{where}: a line of {len(raw)} bytes, too long for an event")
                continue
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                out.problems.append(f"{where}: not UTF-8 text (byte {exc.start + 1})")
                continue
            if not text.strip():
                continue
            try:
                out.events.append(decode(text, str(path), number))
            except EventError as exc:
                torn = not text.endswith("\n")
                out.problems.append(
                    f"{exc}" + (" (its torn last line: the line is cut short)" if torn else "")
                )
    return out


def read_events(path: Path, warn: Warn | None = None) -> list[Event]:
    """Every usable event of a run's ``events.jsonl``.

    A line that does not fit (the torn last line of a killed run, or a damaged one) is
    skipped and reported through ``warn`` (default: a ``warning:`` line on stderr), so a
    replay or summary of a crashed run still works.
    """
    log = read_log(path)
    report = warn or _warn_stderr
    for problem in log.problems:
        report(problem)
    return log.events
