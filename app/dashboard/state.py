"""What the dashboard should show, folded from the run's typed event stream (no viser here).

:class:`DashboardState` is fed every event in order (live from a bus subscription, or
from a finished run's log) and keeps exactly what the page draws: the behaviour tree
and each node's status, the belief's series over time, every decision with what the
robot believed then and what it observed after (the inspector), the timeline, the
latest camera frames, body poses, the planned path, the run's warnings, errors and
task outcomes, and the summary when it ends. Each section has a version number that
goes up when it changes, so the renderer redraws only what did.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Final

from agr.app import events as ev
from agr.app.events import Event
from agr.app.summary import Verdict, verdict_of

from .inspector import decision_warnings, describe_observation, describe_outcome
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
    "errors",
)
Colour = tuple[float, float, float]
DEFAULT_COLOUR: Final[Colour] = (0.6, 0.6, 0.6)
MAX_LOG_LINES: Final = 400
TASK_FIELD: Final = re.compile(r"\{task\.(\w+)\}")


@dataclass(frozen=True)
class TreeNode:
    """One behaviour-tree node as the ``tree`` event lists it (ids as text)."""

    id: str
    name: str
    type: str
    parent: str | None
    params: dict[str, Any] = field(default_factory=dict)


CandidateAction = ev.CandidateAction


@dataclass
class Decision:
    """One decision of the run, as the inspector shows it.

    ``belief`` is the belief the robot held when it decided (the last ``belief`` event
    before it); ``observation`` and ``outcome`` are filled in when its task ends;
    ``warnings`` say where it looks wasteful by that belief; ``verdict`` is the
    delivery's verdict by the truth (None for a look).
    """

    index: int
    t: float
    action: int
    name: str
    simulations: int
    seconds: float
    particles: int
    actions: tuple[CandidateAction, ...]
    fallback: str | None = None
    part: str | None = None
    belief: ev.BeliefUpdated | None = None
    warnings: tuple[str, ...] = ()
    verdict: Verdict | None = None
    task_id: int | None = None
    observation: str | None = None
    outcome: str | None = None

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


def fill_in(text: str, task: ev.TaskRef | None, *earlier: ev.TaskRef | None) -> str:
    """``text`` with ``{task.FIELD}`` replaced by the current task's field, or, where the
    current task has no such field (a look has no part), by the last ``earlier`` task's
    that had one: an idle ``bring`` branch shows the part it brought last. A field no
    task had yet is kept as written."""
    if "{" not in text:
        return text

    def field_of(match: re.Match[str]) -> str:
        for candidate in (task, *earlier):
            value = getattr(candidate, match.group(1), None) if candidate else None
            if value is not None:
                return str(value)
        return match.group(0)

    return TASK_FIELD.sub(field_of, text)


class DashboardState:
    """The page's content, updated event by event; call :meth:`apply` from one thread."""

    def __init__(self, base_dir: Path | None = None) -> None:
        self.base_dir = base_dir
        """The run's folder: camera PNG paths resolve inside it (and only inside it).
        None: the folder the ``run_started`` event names (a live run, restarts included)."""
        self.t = 0.0
        self.run: ev.RunStarted | None = None
        self.part_colours: dict[str, Colour] = {}
        self.part_names: list[str] = []
        self.types: dict[str, list[str]] = {}
        self.nodes: list[TreeNode] = []
        self.statuses: dict[str, str] = {}
        self.running: list[str] = []
        self.tick = 0
        self.tree_generation = 0
        self.current_task: ev.TaskRef | None = None
        self.last_part_task: ev.TaskRef | None = None
        """The last task that named a part (what an idle ``bring`` branch shows)."""
        self.task: Task | None = None
        self.skill: Task | None = None
        self.belief = BeliefSeries()
        self.last_belief: ev.BeliefUpdated | None = None
        self.decisions: list[Decision] = []
        self.observation: ev.ObservationMade | None = None
        self.observation_text: str | None = None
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
        self.carried: str | None = None
        """The part whose box the robot holds (between a picked and a placed box)."""
        self.target: str | None = None
        """The part of the box the current bring task is after."""
        self.in_hand: str | None = None
        """The part the worker is assembling right now."""
        self.reloads: list[ev.TreeReloaded] = []
        self.log: list[str] = []
        self.errors: list[str] = []
        """Failures of the run or of the dashboard itself: the page shows them in red."""
        self.finished: dict[str, Any] | None = None
        self._present: set[str] = set()
        self.versions: dict[str, int] = dict.fromkeys(SECTIONS, 0)

    @classmethod
    def from_events(cls, events: Iterable[Event], base_dir: Path | None = None) -> DashboardState:
        """The state after ``events`` (a reopened tab, a replay position)."""
        state = cls(base_dir)
        for event in events:
            state.apply(event)
        return state

    # -- queries --------------------------------------------------------------------------

    @property
    def decision(self) -> Decision | None:
        """The last decision."""
        return self.decisions[-1] if self.decisions else None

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

    def shown_nodes(self) -> list[TreeNode]:
        """The tree with ``{task.part}`` in names and parameters filled in from the current
        task (``bring dark_green``, not ``bring {task.part}``)."""
        task, last = self.current_task, self.last_part_task
        return [
            replace(
                n,
                name=fill_in(n.name, task, last),
                params={
                    k: fill_in(v, task, last) if isinstance(v, str) else v
                    for k, v in n.params.items()
                },
            )
            for n in self.nodes
        ]

    def decision_at(self, t: float) -> Decision | None:
        """The last decision made at or before ``t``."""
        found = None
        for d in self.decisions:
            if d.t > t:
                break
            found = d
        return found

    # -- folding events -------------------------------------------------------------------

    def apply(self, event: Event) -> set[str]:
        """Fold one event in; returns the sections that changed."""
        self.t = max(self.t, event.t)
        handler = _HANDLERS.get(type(event))
        changed = handler(self, event) if handler is not None else set()
        for section in changed:
            self.versions[section] += 1
        return changed

    def add_error(self, message: str) -> None:
        """A failure outside the event stream (the dashboard's own): shown like the run's."""
        self.errors.append(message)
        self._log_line(self.t, f"[error] {message}")
        self.versions["errors"] += 1
        self.versions["log"] += 1

    def _run_started(self, e: ev.RunStarted) -> set[str]:
        versions = self.versions
        self.__init__(self.base_dir)  # type: ignore[misc]  # a new run starts from scratch
        self.versions = versions  # keep counting, so renderers see every section change
        self.t = e.t
        self.run = e
        self.part_names = [p.name for p in e.parts]
        self.part_colours = {p.name: p.colour for p in e.parts}
        self.types = {k: list(v) for k, v in e.types.items()}
        self.belief.p_type = {t: [] for t in self.types}
        self._present = set(e.inventory)
        return set(SECTIONS)

    def _tree(self, e: ev.TreeLoaded) -> set[str]:
        self.nodes = [
            TreeNode(
                str(n.id),
                n.name,
                n.type,
                None if n.parent is None else str(n.parent),
                dict(n.params),
            )
            for n in e.nodes
        ]
        ids = {n.id for n in self.nodes}
        self.statuses = {k: v for k, v in self.statuses.items() if k in ids}
        self.running = [r for r in self.running if r in ids]
        self.tree_generation += 1
        return {"tree"}

    def _node_status(self, e: ev.NodeStatus) -> set[str]:
        for node_id, status in e.changes.items():
            self.statuses[str(node_id)] = status
        self.running = [str(r) for r in e.running]
        self.tick = e.tick
        return {"tree"}

    def _decision(self, e: ev.DecisionMade) -> set[str]:
        part = e.task.part if e.task is not None and e.task.name == "bring" else None
        verdict: Verdict | None = None
        if part is not None and self.run is not None:
            verdict = verdict_of(part, self.types.get(self.run.hotel_type, ()), self._present)
        self.decisions.append(
            Decision(
                index=len(self.decisions) + 1,
                t=e.t,
                action=e.action,
                name=e.name,
                simulations=e.simulations,
                seconds=e.seconds,
                particles=e.particles,
                actions=tuple(e.actions),
                fallback=e.fallback,
                part=part,
                belief=self.last_belief,
                warnings=tuple(decision_warnings(part, self.last_belief, self.types)),
                verdict=verdict,
                task_id=e.task.id if e.task is not None else None,
            )
        )
        return {"planner"}

    def _task_started(self, e: ev.TaskStarted) -> set[str]:
        self.current_task = e.params
        if e.params is not None and e.params.part is not None:
            self.last_part_task = e.params
        self.task = Task(e.task, _plain_task(e.params), e.t)
        self.target = e.params.part
        self.observation_text = None  # the next observation is this task's
        self.timeline.apply(e)
        return {"tree", "timeline", "plan"}

    def _task_finished(self, e: ev.TaskFinished) -> set[str]:
        params = self.task.params if self.task and self.task.name == e.task else {}
        started = self.task.started if self.task else e.t
        self.task = Task(e.task, params, started, e.outcome, e.reason)
        self.timeline.apply(e)
        for d in reversed(self.decisions):
            if d.task_id == e.id:
                d.outcome = e.outcome if e.reason is None else f"{e.outcome} ({e.reason})"
                if e.task == "bring":
                    d.observation = "delivered" if e.observation == 1 else "not delivered"
                elif e.observation is not None:
                    d.observation = self.observation_text
                break
        if e.task == "bring" and e.outcome == "succeeded" and e.label:
            self._present.add(e.label.removeprefix("bring:"))
        self.target = None
        self._log_line(e.t, describe_outcome(e))
        return {"tree", "timeline", "planner", "log", "plan"}

    def _skill_started(self, e: ev.SkillStarted) -> set[str]:
        self.skill = Task(e.skill, dict(e.params), e.t)
        return {"tree"}

    def _skill_finished(self, e: ev.SkillFinished) -> set[str]:
        started = self.skill.started if self.skill else e.t
        self.skill = Task(e.skill, dict(e.params), started, e.outcome, e.reason)
        changed = {"tree"}
        part = e.params.get("part")
        if e.outcome == "succeeded" and isinstance(part, str):
            if e.skill == "pick_box":
                self.carried = part
                changed.add("plan")
            elif e.skill == "place_box":
                self.carried = None
                changed.add("plan")
        if e.outcome == "failed" and e.reason != "canceled":
            self._log_line(e.t, f"[warning] {e.skill} failed: {e.reason} {e.detail}".rstrip())
            changed.add("log")
        return changed

    def _observation(self, e: ev.ObservationMade) -> set[str]:
        self.observation = e
        self.observation_text = describe_observation(e, self.part_names, list(self.types))
        if not e.detections or not e.camera:
            return {"planner"}
        self.seen[e.camera] = CameraFrame(
            e.camera, e.t, Path(), tuple(dict(x) for x in e.detections)
        )
        return {"planner", "cameras"}

    def _belief(self, e: ev.BeliefUpdated) -> set[str]:
        b = self.belief
        self.last_belief = e
        for name in e.p_type:
            if name not in b.p_type:
                b.p_type[name] = [math.nan] * len(b.t)
        step = len(self.decisions) if self.decisions else len(b.t) + 1
        b.t.append(e.t)
        b.step.append(step)
        for name, series in b.p_type.items():
            series.append(e.p_type.get(name, math.nan))
        b.entropy.append(math.nan if e.entropy is None else e.entropy)
        b.p_assembled = dict(e.p_assembled)
        b.p_empty = dict(e.p_empty)
        b.particles = e.particles
        assumed = max(e.p_type, key=lambda k: e.p_type[k]) if e.type_assumed and e.p_type else None
        changed = {"belief"}
        if assumed and b.assumed_type is None:
            b.assumed_type, b.assumed_step, b.assumed_t = assumed, step, e.t
            self.timeline.mark(ROBOT_LANE, "assumed", f"type {assumed} assumed", e.t)
            changed.add("timeline")
        elif not assumed and b.assumed_type is not None:
            b.assumed_type = b.assumed_step = b.assumed_t = None
        return changed

    def _worker(self, e: ev.WorkerActivity) -> set[str]:
        changed = {"timeline"} if self.timeline.apply(e) else set()
        if e.event == "step_started":
            self.in_hand = e.part if e.action in ("assemble", "remove") else None
            changed.add("plan")
        elif e.event in ("assembled", "removed", "failed", "hotel_complete"):
            self.in_hand = None
            changed.add("plan")
        return changed

    def _poses(self, e: ev.Poses) -> set[str]:
        for name, pose in e.bodies.items():
            self.bodies[name] = pose
        self.joints.update(e.joints)
        return {"poses"}

    def _plan_path(self, e: ev.PlanPath) -> set[str]:
        """A new base path (a lone goal point is drawn from where the robot is) and goals."""
        self.path = list(e.points)
        robot = self.bodies.get("robot")
        if len(self.path) == 1 and robot is not None:
            self.path.insert(0, (robot[0], robot[1]))
        self.arm_goal = e.arm_goal
        self.base_goal = e.goal
        return {"plan"}

    def _camera(self, e: ev.CameraImage) -> set[str]:
        folder = self.base_dir
        if folder is None and self.run is not None and self.run.run_dir:
            folder = Path(self.run.run_dir)
        path = inside(folder, e.path)
        if path is None:
            self._log_line(e.t, f"[warning] camera image {e.path} is outside the run folder")
            return {"log"}
        self.cameras[e.name] = CameraFrame(e.name, e.t, path, tuple(e.detections))
        return {"cameras"}

    def _reload(self, e: ev.TreeReloaded) -> set[str]:
        self.reloads.append(e)
        ok = "accepted" if e.accepted else "rejected"
        self._log_line(e.t, f"reload {e.file}: {ok}" + (f" ({e.error})" if e.error else ""))
        return {"log", "tree"}

    def _run_finished(self, e: ev.RunFinished) -> set[str]:
        self.finished = dict(e.summary)
        # The tree stops with the run: nothing is running any more.
        self.statuses = {k: ("INVALID" if v == "RUNNING" else v) for k, v in self.statuses.items()}
        self.running = []
        self.skill = None if self.skill is None or self.skill.outcome is None else self.skill
        self._log_line(e.t, "run finished")
        return {"run", "log", "tree"}

    def _log(self, e: ev.LogMessage) -> set[str]:
        self._log_line(e.t, f"[{e.level}] {e.message}")
        if e.level == "error":
            self.errors.append(e.message)
            return {"log", "errors"}
        return {"log"}

    def _log_line(self, t: float, text: str) -> None:
        self.log.append(f"{t:8.1f}s  {text}")
        del self.log[:-MAX_LOG_LINES]


def inside(folder: Path | None, name: str) -> Path | None:
    """``name`` resolved in the run folder, or None when it points outside it.

    A replay reads only files inside its run folder, whatever the log names.
    """
    if folder is None:
        return None
    root = folder.resolve()
    path = (root / name).resolve()
    return path if path.is_relative_to(root) else None


def _plain_task(task: ev.TaskRef) -> dict[str, Any]:
    return {k: v for k, v in vars(task).items() if v is not None}


_HANDLERS: Final[dict[type[Event], Any]] = {
    ev.RunStarted: DashboardState._run_started,
    ev.TreeLoaded: DashboardState._tree,
    ev.NodeStatus: DashboardState._node_status,
    ev.DecisionMade: DashboardState._decision,
    ev.TaskStarted: DashboardState._task_started,
    ev.TaskFinished: DashboardState._task_finished,
    ev.SkillStarted: DashboardState._skill_started,
    ev.SkillFinished: DashboardState._skill_finished,
    ev.ObservationMade: DashboardState._observation,
    ev.BeliefUpdated: DashboardState._belief,
    ev.WorkerActivity: DashboardState._worker,
    ev.Poses: DashboardState._poses,
    ev.PlanPath: DashboardState._plan_path,
    ev.CameraImage: DashboardState._camera,
    ev.TreeReloaded: DashboardState._reload,
    ev.RunFinished: DashboardState._run_finished,
    ev.LogMessage: DashboardState._log,
}
"""The handler of every event type (the contract test checks none is missing)."""
