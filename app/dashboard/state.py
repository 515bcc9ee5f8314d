"""What the dashboard should show, folded from the run's event stream (no viser here).

:class:`DashboardState` is fed every event in order (live from a bus subscription, or
from a finished run's log) and keeps exactly what the page draws: the behaviour tree
and each node's status, the belief's series over time, the last decision, the
timeline, the latest camera frames, body poses, the planned path. Each section has a
version number that goes up when it changes, so the renderer redraws only what did.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final

from agr.app import events as ev
from agr.app.events import Event

from .timeline import ROBOT_LANE, Timeline

SECTIONS: Final = (
    "run",
    "tree",
    "belief",
    "planner",
    "timeline",
    "cameras",
    "poses",
    "plan",
    "log",
)
Colour = tuple[float, float, float]
DEFAULT_COLOUR: Final[Colour] = (0.6, 0.6, 0.6)
MAX_LOG_LINES: Final = 50


@dataclass(frozen=True)
class TreeNode:
    """One behaviour-tree node as the ``tree`` event lists it."""

    id: str
    name: str
    type: str
    parent: str | None
    params: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class CandidateAction:
    """One root action the planner considered: its visits and value estimate."""

    action: int
    name: str
    visits: int
    value: float


@dataclass(frozen=True)
class Decision:
    """The planner's last decision (a ``decision`` event)."""

    t: float
    action: int
    name: str
    simulations: int
    seconds: float
    particles: int
    actions: tuple[CandidateAction, ...]
    fallback: bool

    @property
    def sims_per_second(self) -> float:
        return self.simulations / self.seconds if self.seconds > 0 else 0.0


@dataclass(frozen=True)
class CameraFrame:
    """The latest image of one camera: the PNG's path and what was detected in it."""

    name: str
    t: float
    path: Path
    detections: tuple[dict[str, Any], ...]


@dataclass
class BeliefSeries:
    """The belief over time: one sample per ``belief`` event."""

    t: list[float] = field(default_factory=list)
    step: list[int] = field(default_factory=list)
    p_type: dict[str, list[float]] = field(default_factory=dict)
    entropy: list[float] = field(default_factory=list)
    p_assembled: dict[str, float] = field(default_factory=dict)
    p_empty: dict[str, float] = field(default_factory=dict)
    particles: int = 0
    assumed_type: str | None = None
    assumed_step: int | None = None
    assumed_t: float | None = None


@dataclass(frozen=True)
class Task:
    """The task the robot is doing (or did last) and its parameters."""

    name: str
    params: dict[str, Any]
    started: float
    outcome: str | None = None
    reason: str | None = None


class DashboardState:
    """The page's content, updated event by event; call :meth:`apply` from one thread."""

    def __init__(self, base_dir: Path | None = None) -> None:
        self.base_dir = base_dir
        """Where relative camera PNG paths are resolved (the run's folder)."""
        self.t = 0.0
        self.run: dict[str, Any] = {}
        self.part_colours: dict[str, Colour] = {}
        self.types: list[str] = []
        self.nodes: list[TreeNode] = []
        self.statuses: dict[str, str] = {}
        self.running: list[str] = []
        self.tick = 0
        self.tree_generation = 0
        self.task: Task | None = None
        self.skill: Task | None = None
        self.belief = BeliefSeries()
        self.decision: Decision | None = None
        self.decisions = 0
        self.observation: dict[str, Any] | None = None
        self.timeline = Timeline()
        self.cameras: dict[str, CameraFrame] = {}
        self.seen: dict[str, CameraFrame] = {}
        """Per camera, the detections of its last observation (drawn when no image came)."""
        self.bodies: dict[str, list[float]] = {}
        self.joints: dict[str, float] = {}
        self.path: list[tuple[float, float]] = []
        self.arm_goal: tuple[float, float, float] | None = None
        self.base_goal: tuple[float, float, float] | None = None
        """Where the base is heading: x, y, yaw."""
        self.reloads: list[dict[str, Any]] = []
        self.log: list[str] = []
        self.finished: dict[str, Any] | None = None
        self.versions: dict[str, int] = dict.fromkeys(SECTIONS, 0)

    @classmethod
    def from_events(cls, events: Iterable[Event], base_dir: Path | None = None) -> DashboardState:
        """The state after ``events`` (a reopened tab, a replay position)."""
        state = cls(base_dir)
        for event in events:
            state.apply(event)
        return state

    # -- queries --------------------------------------------------------------------------

    def colour(self, part: str | None) -> Colour:
        """A part's RGB colour in [0, 1] (grey for an unknown part or none)."""
        return self.part_colours.get(part or "", DEFAULT_COLOUR)

    def active_branch(self) -> set[str]:
        """Ids of the running nodes and all their ancestors (the branch being ticked)."""
        parent = {n.id: n.parent for n in self.nodes}
        branch: set[str] = set()
        for node_id in self.running:
            current: str | None = node_id
            while current is not None and current not in branch:
                branch.add(current)
                current = parent.get(current)
        return branch

    def status(self, node_id: str) -> str:
        return self.statuses.get(node_id, "INVALID")

    # -- folding events -------------------------------------------------------------------

    def apply(self, event: Event) -> set[str]:
        """Fold one event in; returns the sections that changed."""
        self.t = max(self.t, event.t)
        handler = _HANDLERS.get(event.kind)
        changed = handler(self, event) if handler is not None else set()
        for section in changed:
            self.versions[section] += 1
        return changed

    def _run_started(self, event: Event) -> set[str]:
        d = event.data
        versions = self.versions
        self.__init__(self.base_dir)  # type: ignore[misc]  # a new run starts from scratch
        self.versions = versions  # keep counting, so renderers see every section change
        self.t = event.t
        self.run = dict(d)
        for part in d.get("parts") or []:
            colour = part.get("colour") or DEFAULT_COLOUR
            self.part_colours[str(part["name"])] = (
                float(colour[0]),
                float(colour[1]),
                float(colour[2]),
            )
        self.types = [str(t) for t in d.get("types") or []]
        self.belief.p_type = {t: [] for t in self.types}
        return set(SECTIONS)

    def _tree(self, event: Event) -> set[str]:
        self.nodes = [
            TreeNode(
                str(n["id"]),
                str(n.get("name", n["id"])),
                str(n.get("type", "")),
                None if n.get("parent") is None else str(n["parent"]),
                dict(n.get("params") or {}),
            )
            for n in event.data.get("nodes") or []
        ]
        ids = {n.id for n in self.nodes}
        self.statuses = {k: v for k, v in self.statuses.items() if k in ids}
        self.running = [r for r in self.running if r in ids]
        self.tree_generation += 1
        return {"tree"}

    def _node_status(self, event: Event) -> set[str]:
        d = event.data
        for node_id, status in (d.get("changes") or {}).items():
            self.statuses[str(node_id)] = str(status)
        if "running" in d:
            self.running = [str(r) for r in d["running"] or []]
        self.tick = int(d.get("tick", self.tick))
        return {"tree"}

    def _decision(self, event: Event) -> set[str]:
        d = event.data
        self.decisions += 1
        self.decision = Decision(
            t=event.t,
            action=int(d.get("action", -1)),
            name=str(d.get("name", "")),
            simulations=int(d.get("simulations", 0)),
            seconds=float(d.get("seconds", 0.0)),
            particles=int(d.get("particles", 0)),
            actions=tuple(
                CandidateAction(
                    int(a.get("action", -1)),
                    str(a.get("name", "")),
                    int(a.get("visits", 0)),
                    float(a.get("value", math.nan)),
                )
                for a in d.get("actions") or []
            ),
            fallback=bool(d.get("fallback", False)),
        )
        return {"planner"}

    def _task_started(self, event: Event) -> set[str]:
        self.task = Task(
            str(event.data.get("task", "")), dict(event.data.get("params") or {}), event.t
        )
        self.timeline.apply(event)
        return {"tree", "timeline"}

    def _task_finished(self, event: Event) -> set[str]:
        d = event.data
        name = str(d.get("task", self.task.name if self.task else ""))
        params = self.task.params if self.task and self.task.name == name else {}
        started = self.task.started if self.task else event.t
        self.task = Task(name, params, started, _opt(d.get("outcome")), _opt(d.get("reason")))
        self.timeline.apply(event)
        return {"tree", "timeline"}

    def _skill_started(self, event: Event) -> set[str]:
        d = event.data
        self.skill = Task(str(d.get("skill", "")), dict(d.get("params") or {}), event.t)
        return {"tree"}

    def _skill_finished(self, event: Event) -> set[str]:
        d = event.data
        name = str(d.get("skill", ""))
        started = self.skill.started if self.skill else event.t
        params = self.skill.params if self.skill else {}
        self.skill = Task(name, params, started, _opt(d.get("outcome")), _opt(d.get("reason")))
        return {"tree"}

    def _observation(self, event: Event) -> set[str]:
        self.observation = {"t": event.t, **event.data}
        detections = event.data.get("detections") or []
        camera = event.data.get("camera")
        if not detections or not camera:
            return {"planner"}
        self.seen[str(camera)] = CameraFrame(
            str(camera), event.t, Path(), tuple(dict(x) for x in detections)
        )
        return {"planner", "cameras"}

    def _belief(self, event: Event) -> set[str]:
        d = event.data
        b = self.belief
        p_type = {str(k): float(v) for k, v in (d.get("p_type") or {}).items()}
        for name in p_type:
            if name not in b.p_type:
                b.p_type[name] = [math.nan] * len(b.t)
                self.types.append(name)
        step = self.decisions if self.decisions else len(b.t) + 1
        b.t.append(event.t)
        b.step.append(step)
        for name, series in b.p_type.items():
            series.append(p_type.get(name, math.nan))
        b.entropy.append(float(d.get("entropy", math.nan)))
        b.p_assembled = {str(k): float(v) for k, v in (d.get("p_assembled") or {}).items()}
        b.p_empty = {str(k): float(v) for k, v in (d.get("p_empty") or {}).items()}
        b.particles = int(d.get("particles", b.particles))
        assumed = d.get("type_assumed")
        if assumed is True:  # "some type is assumed": the most likely one
            assumed = max(p_type, key=lambda k: p_type[k]) if p_type else "?"
        changed = {"belief"}
        if assumed and b.assumed_type is None:
            b.assumed_type, b.assumed_step, b.assumed_t = str(assumed), step, event.t
            self.timeline.mark(ROBOT_LANE, "assumed", f"type {assumed} assumed", event.t)
            changed.add("timeline")
        elif not assumed and b.assumed_type is not None:
            b.assumed_type = b.assumed_step = b.assumed_t = None
        return changed

    def _worker(self, event: Event) -> set[str]:
        return {"timeline"} if self.timeline.apply(event) else set()

    def _poses(self, event: Event) -> set[str]:
        bodies = event.data.get("bodies") or {}
        for name, pose in bodies.items():
            self.bodies[str(name)] = [float(v) for v in pose]
        joints = event.data.get("joints") or {}
        if isinstance(joints, dict):
            for name, angle in joints.items():
                self.joints[str(name)] = float(angle)
        return {"poses"}

    def _plan_path(self, event: Event) -> set[str]:
        """A new base path (a lone goal point is drawn from where the robot is) and goals."""
        d = event.data
        self.path = [(float(p[0]), float(p[1])) for p in d.get("points") or []]
        robot = self.bodies.get("robot")
        if len(self.path) == 1 and robot is not None:
            self.path.insert(0, (robot[0], robot[1]))
        goal = d.get("arm_goal")
        self.arm_goal = None if goal is None else (float(goal[0]), float(goal[1]), float(goal[2]))
        base = d.get("goal")
        self.base_goal = None if base is None else (float(base[0]), float(base[1]), float(base[2]))
        return {"plan"}

    def _camera(self, event: Event) -> set[str]:
        d = event.data
        name = str(d.get("name", "camera"))
        path = Path(str(d.get("path", "")))
        if not path.is_absolute() and self.base_dir is not None:
            path = self.base_dir / path
        detections = tuple(dict(x) for x in d.get("detections") or [])
        self.cameras[name] = CameraFrame(name, event.t, path, detections)
        return {"cameras"}

    def _reload(self, event: Event) -> set[str]:
        self.reloads.append({"t": event.t, **event.data})
        ok = "accepted" if event.data.get("accepted") else "rejected"
        error = event.data.get("error")
        self._log_line(
            event.t, f"reload {event.data.get('file', '')}: {ok}" + (f" ({error})" if error else "")
        )
        return {"log", "tree"}

    def _run_finished(self, event: Event) -> set[str]:
        self.finished = dict(event.data.get("summary") or {})
        self._log_line(event.t, "run finished")
        return {"run", "log"}

    def _log(self, event: Event) -> set[str]:
        level = str(event.data.get("level", "info"))
        self._log_line(event.t, f"[{level}] {event.data.get('message', '')}")
        return {"log"}

    def _log_line(self, t: float, text: str) -> None:
        self.log.append(f"{t:8.1f}s  {text}")
        del self.log[:-MAX_LOG_LINES]


def _opt(value: object) -> str | None:
    return None if value is None else str(value)


_HANDLERS: Final = {
    ev.RUN_STARTED: DashboardState._run_started,
    ev.TREE: DashboardState._tree,
    ev.NODE_STATUS: DashboardState._node_status,
    ev.DECISION: DashboardState._decision,
    ev.TASK_STARTED: DashboardState._task_started,
    ev.TASK_FINISHED: DashboardState._task_finished,
    ev.SKILL_STARTED: DashboardState._skill_started,
    ev.SKILL_FINISHED: DashboardState._skill_finished,
    ev.OBSERVATION: DashboardState._observation,
    ev.BELIEF: DashboardState._belief,
    ev.WORKER: DashboardState._worker,
    ev.POSES: DashboardState._poses,
    ev.PLAN_PATH: DashboardState._plan_path,
    ev.CAMERA: DashboardState._camera,
    ev.RELOAD: DashboardState._reload,
    ev.RUN_FINISHED: DashboardState._run_finished,
    ev.LOG: DashboardState._log,
}
