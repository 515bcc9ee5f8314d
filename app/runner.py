"""The scenario runner: one assistance run in the simulated workshop, end to end.

It builds the pybullet scene of the scenario's world, the simulated worker, the robot,
the perception plugin and the planning problem, loads the behaviour tree, and then
steps one simulation clock: physics, worker and running skills every physics step,
the tree at ``tick_hz``. Everything observable goes out as events (:mod:`agr.app.events`)
to the run folder's ``events.jsonl`` and to any live subscriber (the dashboard). When
the hotel is complete (or the time limit passes) it writes ``summary.json`` and
``timeline.png``.

Tree files are watched while the run goes on: a valid edit is swapped in at the next
safe point (no skill in flight, no task half done), an invalid one is reported and
the old tree keeps running.
"""

from __future__ import annotations

import dataclasses
import gc
import json
import math
import os
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import py_trees
from py_trees.common import Status

from agr.app import events
from agr.app.control import RunControl
from agr.app.nodes import offtick
from agr.app.nodes.decision import DecisionState, make_state_factory, with_overrides
from agr.app.scenario import Scenario, load_scenario
from agr.app.summary import summarise
from agr.app.timeline import draw_timeline
from agr.app.tree.context import BuildContext
from agr.app.tree.loader import LoadedTree, build_tree, load_tree
from agr.app.tree.render import describe_nodes
from agr.app.workclock import WorkTimer
from agr.plugins.pomdp import TrueState, make_problem, world_storage
from agr.worlds.yamlio import ConfigError

if TYPE_CHECKING:
    from agr.worlds.scene import Scene
    from agr.worlds.worker import SimWorker

Progress = Callable[[str], None]

FREEZE = "before the first tick, then once a simulated second"
"""When the loop moves every live object out of the collector's reach (``gc.freeze``).
A run keeps its whole event history alive, so without it each full collection walks
all of it: pauses of 0.2-0.6 s that land in a tick. Frozen objects are never
collected; those of a run live until its end anyway. The first freeze comes after one
full collection, before the first tick: a process that ran other runs before (a sweep's
worker, a test session) holds their objects again once each ended (``gc.unfreeze``),
and the first full collection of the new run walks them all, wherever it comes (three
million objects take 0.16 s here).
"""

COLLECTOR = "off during a tick"
"""The collector never runs inside a tick of the tree: a collection runs in whichever
thread's allocation triggers it and walks every young object, the planner thread's
too (a decision's diagnostics), so one triggered by a leaf's allocation charges all
of it to that tick. Between ticks it runs as usual; a tick lasts
milliseconds, so nothing piles up meanwhile. (Runs stay reproducible: the collector
frees only unreachable objects, whenever it runs.)
"""

HOLD_WAIT = 0.005
"""Wall seconds the loop waits for a due plan before it ticks the tree again."""

MAX_RETICKS = 64
"""Ticks at one simulated instant for off-tick work (a sequence of leaves each waiting
for a render); past it the clock steps on, so no tree can hold simulated time forever."""


def true_world(scene: Scene, worker: SimWorker, hotel_type: str) -> TrueState:
    """The true world of a scene (a reference planner is shown it before each plan).

    A part in the worker's hands counts where it is going, as in the model, whose
    assembly and removal are instantaneous: left out (a held part is neither on the
    table nor mounted), the reference saw a part being mounted as missing and brought
    a second one.
    """
    inventory = set(scene.available_parts())
    assembled = set(scene.assembled_parts())
    carrying = worker.carrying
    if carrying is not None:
        part, action = carrying
        (assembled if action == "assemble" else inventory).add(part)
    return TrueState(
        hotel_type=hotel_type,
        inventory=frozenset(inventory),
        assembled=frozenset(assembled),
        in_storage=frozenset(p for p in scene.box_parts() if scene.box_in_storage(p)),
        needed=frozenset({worker.waiting_for}) if worker.waiting_for is not None else frozenset(),
    )


@dataclass
class RunResult:
    """Where a run wrote its outputs, and its summary."""

    out_dir: Path
    summary: dict[str, Any]
    events_path: Path
    timeline_path: Path
    summary_path: Path


@dataclass
class _Tree:
    loaded: LoadedTree
    root: py_trees.behaviour.Behaviour
    mtimes: dict[Path, int] = field(default_factory=dict)


def _mtimes(files: list[Path]) -> dict[Path, int]:
    out = {}
    for f in files:
        try:
            out[f] = f.stat().st_mtime_ns
        except OSError:
            out[f] = -1
    return out


def _statuses(root: py_trees.behaviour.Behaviour) -> dict[int, events.NodeStatusName]:
    """Every node's status by id (py_trees' status values are the declared names)."""
    return {getattr(b, "agr_id", -1): b.status.value for b in root.iterate()}


class ScenarioRun:
    """One run; :meth:`run` steps it to the end (call from any thread)."""

    def __init__(
        self,
        scenario: Scenario,
        out_dir: Path,
        *,
        bus: events.EventBus | None = None,
        control: RunControl | None = None,
        progress: Progress | None = None,
        perception_override: str | None = None,
        planner_override: str | None = None,
    ) -> None:
        self.scenario = scenario
        self.planner_override = planner_override
        self.out_dir = out_dir
        self.bus = bus or events.EventBus()
        self.control = control or RunControl()
        self.progress = progress or (lambda line: None)
        self.plugin_name = perception_override or scenario.spec.perception.plugin
        self._log: events.JsonlLog | None = None
        self._frames = 0
        self._interrupted: str | None = None
        self._ended = "time_limit"
        self._wall_start = time.perf_counter()
        self._held_start = self.control.held_seconds
        self._finished = threading.Event()
        self._folder_lock = threading.Lock()
        self.max_tick_seconds = 0.0
        """The slowest tick of the tree in wall seconds (includes being preempted)."""
        self.max_tick_cpu_seconds = 0.0
        """The slowest tick in CPU seconds of the runner thread: the work the tick did."""
        self.max_tick_work_seconds = 0.0
        """The same net of the VM's steal meanwhile (:mod:`agr.app.workclock`)."""
        self.max_tick_work_at = 0.0
        """Simulated second of that tick, to find it among the run's events."""
        self.off_tick = offtick.OffTick()
        """Renders and inference the leaves hand over, done between ticks (see _loop)."""
        self._reload_warning: str | None = None
        self.physics_faults: list[dict[str, Any]] = []
        """Bodies the physics lost (see _lost_bodies); the run ended at the first."""

    # --- interruption ------------------------------------------------------------
    def interrupt(self, why: str) -> None:
        """End the run at the next simulation step, cleanly (a signal handler calls this).

        The run then logs "interrupted at t = … s", and writes a partial summary marked
        ``"interrupted": true``.
        """
        if self._interrupted is None:
            self._interrupted = why
        self.control.stop()

    @property
    def interrupted(self) -> str | None:
        """Why the run was interrupted (the signal's name), or None."""
        return self._interrupted

    def write_partial(self, why: str) -> None:
        """Close the run folder now, from any thread, whatever the loop is doing.

        For an exit that cannot wait for the loop (a second Ctrl-C, a loop stuck in a
        plugin): the log gets the interruption and a final event, and ``summary.json``
        a partial summary marked interrupted. Safe to call while the loop still writes
        (each log line is one system call); the caller then leaves with ``os._exit``.
        """
        got = self._folder_lock.acquire(timeout=1.0)  # the loop may be closing it right now
        try:
            if self._finished.is_set() or self._log is None or self._log.closed:
                return
            self._write_partial(why)
            self._finished.set()
        finally:
            if got:
                self._folder_lock.release()

    def _write_partial(self, why: str) -> None:
        assert self._log is not None
        self._interrupted = self._interrupted or why
        now = self._now()
        message = f"interrupted at t = {now:.1f} s ({why}); the run folder was closed at once"
        summary = self._summary(ended="interrupted")
        for event in (
            events.LogMessage(t=now, level="warning", message=message, source="runner"),
            events.RunFinished(t=now, summary=summary),
        ):
            self._log.write_now(event)
        self._log.close()
        _write_json(self.out_dir / "summary.json", summary)
        self.progress(f"[{now:7.1f} s] {message}")

    def _summary(self, ended: str) -> dict[str, Any]:
        history = list(self.bus.history)
        wall = time.perf_counter() - self._wall_start
        paused = self.control.held_seconds - self._held_start
        summary = summarise(history, self.scenario, wall, paused)
        summary["interrupted"] = self._interrupted is not None
        summary["ended"] = "interrupted" if self._interrupted is not None else ended
        if self._interrupted is not None:
            summary["interrupted_by"] = self._interrupted
        summary.update(self._decision_summary())
        summary["physics_faults"] = list(self.physics_faults)
        return summary

    # --- set-up ------------------------------------------------------------------
    def _setup(self) -> None:
        from agr.perception.cameras import CameraSpec, mounted_camera
        from agr.perception.scene_view import SceneView
        from agr.plugins.perception.registry import create
        from agr.robot.faults import FaultInjector
        from agr.robot.robot import Robot
        from agr.worlds.clock import SimClock
        from agr.worlds.scene import Scene
        from agr.worlds.worker import SimWorker, worker_rng

        s = self.scenario.spec
        world = self.scenario.world
        self.scene = Scene(world)
        self.clock = SimClock.for_scene(self.scene)
        self.worker = SimWorker(
            self.scene, s.hotel_type, rng=worker_rng(s.seed), on_event=self._worker_event
        )
        self.clock.add(self.worker)
        faults = FaultInjector.from_world(world, seed=s.seed) if s.faults else FaultInjector()
        self.robot = Robot(self.scene, faults=faults)
        self.view = SceneView(self.scene, hotel_type=lambda: s.hotel_type)
        self.perception = create(self.plugin_name)
        accuracy = self._accuracy()
        hotel = world.hotel
        if accuracy is not None:
            import dataclasses

            hotel = dataclasses.replace(
                hotel, model=dataclasses.replace(hotel.model, accuracy=accuracy)
            )
        self.perception.setup(hotel, s.seed)
        # Under 'assist' the model knows that a delivery takes the part's only box.
        self.problem = make_problem(hotel, storage=world_storage(world))
        self.accuracy = hotel.model.accuracy

        def robot_camera(part: str) -> tuple[Any, str | None]:
            """The wrist camera looking down into the box the robot stands at.

            Simplification: the camera is put 0.45 m above the box bottom, where the arm
            would hold it (the pose the box classifier is trained for), without moving
            the arm there; with no box, the mast camera's own view.
            """
            if part in self.scene.box_parts():
                box = self.scene.storage_box_pose(part)
                up = (math.cos(box.yaw), math.sin(box.yaw), 0.0)
                spec = CameraSpec(
                    "robot",
                    (box.x, box.y, box.z + 0.45),
                    (box.x, box.y, box.z),
                    up,
                    320,
                    240,
                    60.0,
                    0.02,
                    3.0,
                )
                self.view.set_camera(spec)
                return self.view.frame("robot"), part
            pos, orn = self.robot.model.camera_pose()
            self.view.set_camera(mounted_camera("robot", pos, orn))
            return self.view.frame("robot"), None

        self.planner_overrides: dict[str, Any] = {
            "planner": self.planner_override or s.planner.name,
            "simulations": s.planner.simulations,
            "time_limit": s.planner.time_limit,
            "threads": s.planner.threads,
            "charge": s.planner.charge,
        }
        self.ctx = BuildContext(
            now=lambda: self.clock.now,
            services={
                "robot": self.robot,
                "clock": self.clock,
                "scene": self.scene,
                "perception": self.perception,
                "perception_view": self.view,
                "robot_camera": robot_camera,
                "bus": self.bus,
                "decision_factory": make_state_factory(
                    self.problem,
                    s.seed,
                    self.bus,
                    self.planner_overrides,
                    say=self.progress,
                    truth=self._truth,
                ),
                "camera_sink": self._camera_image,
                offtick.SERVICE: self.off_tick,
            },
        )

    def _truth(self) -> TrueState:
        """The true world now: what a reference planner is shown before each plan."""
        return true_world(self.scene, self.worker, self.scenario.spec.hotel_type)

    def _decision_states(self) -> list[DecisionState]:
        ctx = getattr(self, "ctx", None)
        return list(ctx.services.get("decision_states", {}).values()) if ctx is not None else []

    def _camera_image(self, camera: str, detections: list[dict[str, Any]]) -> None:
        """Save the camera's current image next to the log and announce it (dashboard)."""
        from matplotlib import image

        frame = self.view.frame(camera)
        if frame is None:
            return
        self._frames += 1
        folder = self.out_dir / "cameras"
        folder.mkdir(exist_ok=True)
        path = folder / f"{camera}-{self._frames:04d}.png"
        image.imsave(path, frame.rgb)
        # Relative to the run folder: a replay reads images inside its folder only.
        relative = path.relative_to(self.out_dir).as_posix()
        self.bus.publish(events.CameraImage(self.clock.now, camera, relative, detections))

    def _accuracy(self) -> float | None:
        s = self.scenario.spec
        if s.perception.accuracy is not None:
            return s.perception.accuracy
        if self.plugin_name == "oracle":
            return None  # the world's α is the oracle's noise and the planner's model
        from agr.perception.evaluate import load_alpha

        return load_alpha(self.plugin_name, self.scenario.world_path.stem)

    def _worker_event(self, event: Any) -> None:
        activity = self.bus.publish(events.worker_activity(event))
        if activity.event in ("assembled", "failed", "removed", "hotel_complete"):
            part = activity.part or ""
            self.progress(f"[{event.time:7.1f} s] worker {activity.event} {part}")

    # --- the tree ----------------------------------------------------------------
    def _load(self) -> _Tree:
        loaded = load_tree(self.scenario.tree_path, folders=self.scenario.folders)
        root = build_tree(loaded, self.ctx)
        root.setup_with_descendants()
        return _Tree(loaded, root, _mtimes(loaded.files))

    def _publish_tree(self, tree: _Tree) -> None:
        self.bus.publish(
            events.TreeLoaded(
                self.clock.now,
                nodes=[self._node_info(node) for node in describe_nodes(tree.loaded.root)],
                files=[str(f) for f in tree.loaded.files],
            )
        )

    def _node_info(self, node: dict[str, Any]) -> events.TreeNodeInfo:
        """One node as published: a decision node shows the planner it really runs (the
        scenario's planner settings win over the tree file's)."""
        if node["type"] == "agr_decision":
            node = {**node, "params": with_overrides(node["params"], self.planner_overrides)}
        return events.TreeNodeInfo(**node)

    def _safe_point(self, tree: _Tree) -> bool:
        for b in tree.root.iterate():
            node = getattr(b, "agr_spec", None)
            if node is not None and node.type.skill and b.status == Status.RUNNING:
                return False
        states: dict[str, DecisionState] = self.ctx.services.get("decision_states", {})
        return all(state.current is None for state in states.values())

    def _watch(self, tree: _Tree, pending: list[_Tree]) -> None:
        now = _mtimes(tree.loaded.files)
        if now == tree.mtimes:
            return
        tree.mtimes = now
        before = {st: name for name, st in self.ctx.services.get("decision_states", {}).items()}
        try:
            fresh = self._load()
        except Exception as exc:  # whatever a new tree does, the run goes on
            # A located ConfigError is the expected case; anything else (a loader bug, a
            # RecursionError from a self-referencing anchor, a node that fails to build)
            # is reported the same way, with its type, and the old tree keeps running.
            error = str(exc) if isinstance(exc, ConfigError) else f"{type(exc).__name__}: {exc}"
            self.bus.publish(
                events.TreeReloaded(
                    self.clock.now, str(self.scenario.tree_path), accepted=False, error=error
                )
            )
            self.progress(f"[{self.clock.now:7.1f} s] tree edit rejected: {error}")
            return
        self._reload_warning = self._lost_beliefs(fresh, before)
        pending[:] = [fresh]

    def _lost_bodies(self) -> bool:
        """Whether the physics has lost a part or a box (under the floor, out of the room).

        Checked once a simulated second. Such a body can never be fetched again, so the
        worker may wait for it for ever and every figure of the run would measure the
        simulator's failure, not the robot: the run says which body went where (an
        error line in the log, on the console, ``physics_faults`` in the summary) and
        ends at once, not completed, instead of running on to its time limit.
        """
        escaped = self.scene.escaped_bodies()
        for lost in escaped:
            x, y, z = lost.position
            message = (
                f"{lost.name} is {lost.where} at ({x:.2f}, {y:.2f}, {z:.2f}) m: the physics "
                "lost it and nothing can fetch it, so the run ends here"
            )
            self.bus.publish(events.LogMessage(self.clock.now, "error", message, "physics"))
            self.progress(f"[{self.clock.now:7.1f} s] {message}")
            self.physics_faults.append(
                {
                    "t": self.clock.now,
                    "body": lost.name,
                    "where": lost.where,
                    "position": [x, y, z],
                }
            )
        return bool(escaped)

    def _lost_beliefs(self, fresh: _Tree, before: dict[DecisionState, str]) -> str | None:
        """A warning when the new tree's decision nodes do not carry on a belief of the
        old one (a renamed node starts a fresh planner); None when every belief is kept."""
        kept = {getattr(b, "state", None) for b in fresh.root.iterate()}
        lost = sorted(name for st, name in before.items() if st not in kept)
        if not lost:
            return None
        message = (
            f"the edited tree has no decision node named {', '.join(map(repr, lost))}: "
            "its belief is dropped and a fresh planner starts (keep the node's name to "
            "keep the belief)"
        )
        self.progress(f"[{self.clock.now:7.1f} s] warning: {message}")
        return message

    # --- the loop ----------------------------------------------------------------
    def run(self) -> RunResult:
        s = self.scenario.spec
        self.out_dir.mkdir(parents=True, exist_ok=True)
        self._log = events.JsonlLog(self.out_dir / "events.jsonl")
        self.bus.listen(self._log)
        self.bus.listen(self._on_event)
        py_trees.blackboard.Blackboard.clear()
        self._wall_start = time.perf_counter()
        self._held_start = self.control.held_seconds
        try:
            self._setup()
            hotel = self.scenario.world.hotel
            self.bus.publish(
                events.RunStarted(
                    0.0,
                    scenario=s.scenario,
                    world=str(self.scenario.world_path),
                    tree=str(self.scenario.tree_path),
                    seed=s.seed,
                    hotel_type=s.hotel_type,
                    planner=self.planner_override or s.planner.name,
                    simulations=s.planner.simulations,
                    charge=s.planner.charge,
                    faults=s.faults,
                    perception=self.plugin_name,
                    accuracy=self.accuracy,
                    inventory=list(self.scenario.world.inventory.parts),
                    parts=[events.PartInfo(p.name, p.colour) for p in hotel.parts],
                    types={k: list(v) for k, v in hotel.types.items()},
                    run_dir=str(self.out_dir),
                )
            )
            tree = self._load()
            self._publish_tree(tree)
            gc.collect()  # see FREEZE: what earlier runs left is collected here, off the tick
            gc.freeze()
            self._loop(tree)
        except Exception as exc:
            # The run log keeps the reason, whatever went wrong; the caller still sees it.
            self._ended = "error"
            self.bus.publish(
                events.LogMessage(self._now(), "error", f"the run failed: {exc}", source="runner")
            )
            raise
        finally:
            if self._interrupted is not None:
                message = f"interrupted at t = {self._now():.1f} s ({self._interrupted})"
                self.bus.publish(events.LogMessage(self._now(), "warning", message, "runner"))
                self.progress(f"[{self._now():7.1f} s] {message}")
            summary = self._summary(self._ended)
            self.bus.publish(events.RunFinished(self._now(), summary))
            # The folder is complete before anything is shut down: closing may meet a
            # plugin thread that never returns, and is never waited for.
            result = self._write(summary)
            self.bus.unlisten(self._log)  # a restarted run on the same bus logs elsewhere
            self.bus.unlisten(self._on_event)
            self._close()
        return result

    def _decision_summary(self) -> dict[str, Any]:
        """What the decision nodes add to the summary: a reference run is marked, and
        the watchdog's figures (wall seconds of the slowest tick and plan)."""
        states = self._decision_states()
        plans = [t for st in states for t in st.plan_seconds]
        return {
            "reference": any(st.reference for st in states),
            "planner": next((st.name for st in states), self.planner_override),
            "max_tick_seconds": self.max_tick_seconds,
            "max_tick_cpu_seconds": self.max_tick_cpu_seconds,
            "max_tick_work_seconds": self.max_tick_work_seconds,
            "max_tick_work_at": self.max_tick_work_at,
            "off_tick_jobs": self.off_tick.jobs_run,
            "max_decision_tick_seconds": max((st.max_update_seconds for st in states), default=0.0),
            "max_decision_tick_cpu_seconds": max(
                (st.max_update_cpu_seconds for st in states), default=0.0
            ),
            "max_decision_tick_work_seconds": max(
                (st.max_update_work_seconds for st in states), default=0.0
            ),
            "max_plan_seconds": max(plans) if plans else None,
            "planner_warnings": sum(len(st.warnings) for st in states),
            "belief_updates": sum(st.updates for st in states),
            "belief_resets": sum(st.resets for st in states),
            "plans_left_behind": sum(len(st.left_behind) for st in states),
        }

    def _on_event(self, event: events.Event) -> None:
        if isinstance(event, events.DecisionMade):
            self.control.decision_made()  # stepping by decision pauses here

    def _now(self) -> float:
        clock = getattr(self, "clock", None)
        return clock.now if clock is not None else 0.0

    def _loop(self, tree: _Tree) -> None:
        s = self.scenario.spec
        dt = self.clock.time_step
        tick_every = max(1, round(1.0 / (s.tick_hz * dt)))
        pose_every = max(1, round(1.0 / (s.pose_hz * dt)))
        watch_every = max(1, round(1.0 / dt))
        last_status: dict[int, events.NodeStatusName] = {}
        pending: list[_Tree] = []
        step = 0
        reticks = 0  # ticks at this step for off-tick work (see MAX_RETICKS)
        while self.clock.now < s.limits.sim_seconds:
            if not self.control.wait_turn(self.clock.now):
                if self._interrupted is None:
                    self._ended = "stopped"
                    self.bus.publish(
                        events.LogMessage(self.clock.now, "info", "run stopped", "runner")
                    )
                break
            if step % tick_every == 0:
                collector = gc.isenabled()
                gc.disable()  # see COLLECTOR
                started, timer = time.perf_counter(), WorkTimer()
                try:
                    for _ in tree.root.tick():
                        pass
                finally:
                    if collector:
                        gc.enable()
                self.max_tick_seconds = max(self.max_tick_seconds, time.perf_counter() - started)
                tick_cpu, tick_work = timer.stop()
                self.max_tick_cpu_seconds = max(self.max_tick_cpu_seconds, tick_cpu)
                if tick_work > self.max_tick_work_seconds:
                    self.max_tick_work_seconds, self.max_tick_work_at = tick_work, self.clock.now
                statuses = _statuses(tree.root)
                changes = {k: v for k, v in statuses.items() if last_status.get(k) != v}
                if changes:
                    running = [k for k, v in statuses.items() if v == Status.RUNNING.value]
                    self.bus.publish(
                        events.NodeStatus(
                            self.clock.now,
                            changes={str(k): v for k, v in changes.items()},
                            running=running,
                            tick=step // tick_every,
                        )
                    )
                last_status = statuses
                if self.worker.complete:
                    self._ended = "completed"
                    break
                if self.off_tick.pending:
                    # Renders and inference a leaf asked for: done now, between ticks,
                    # on this thread (the one pybullet runs on); the clock stands still
                    # and the tree is ticked again at the same simulated time.
                    self.off_tick.run_pending()
                    reticks += 1
                    if reticks < MAX_RETICKS:
                        continue
                held = [st for st in self._decision_states() if st.holds_clock(self.clock.now)]
                if held:  # a plan is due: the simulation waits for it (wall time only)
                    held[0].wait(HOLD_WAIT)
                    continue
            if step % pose_every == 0:
                self._publish_poses()
            if step % watch_every == 0:
                if self._lost_bodies():
                    self._ended = "physics_fault"
                    break
                self._watch(tree, pending)
                gc.freeze()  # see FREEZE
            if pending and self._safe_point(tree):
                tree.root.stop(Status.INVALID)
                tree = pending.pop()
                last_status = {}
                self.bus.publish(
                    events.TreeReloaded(
                        self.clock.now,
                        str(self.scenario.tree_path),
                        accepted=True,
                        warning=self._reload_warning,
                    )
                )
                self._publish_tree(tree)
                self.progress(f"[{self.clock.now:7.1f} s] tree reloaded")
            self.clock.step()
            step += 1
            reticks = 0
        tree.root.stop(Status.INVALID)

    def _publish_poses(self) -> None:
        import pybullet as p

        client = self.scene.client
        bodies: dict[str, list[float]] = {}
        for part in self.scene.world.hotel.part_names:
            for i, body in enumerate(self.scene.part_bodies(part)):
                pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
                bodies[f"part/{part}/{i}"] = [*pos, *orn]
        for part in self.scene.box_parts():
            pos, orn = p.getBasePositionAndOrientation(
                self.scene.box_body(part), physicsClientId=client
            )
            bodies[f"box/{part}"] = [*pos, *orn]
        pos, orn = p.getBasePositionAndOrientation(self.scene.worker_body, physicsClientId=client)
        bodies["worker"] = [pos[0], pos[1], 0.0, *orn]  # the dashboard's worker stands at z 0
        model = self.robot.model
        pos, orn = p.getBasePositionAndOrientation(model.body, physicsClientId=client)
        bodies["robot"] = [*pos, *orn]
        joints = {}
        for j in range(p.getNumJoints(model.body, physicsClientId=client)):
            info = p.getJointInfo(model.body, j, physicsClientId=client)
            if info[2] != p.JOINT_FIXED:
                joints[info[1].decode()] = p.getJointState(model.body, j, physicsClientId=client)[0]
        self.bus.publish(events.Poses(self.clock.now, bodies, joints))

    def _close(self) -> None:
        gc.unfreeze()  # the run's objects may be collected again (see FREEZE)
        for state in self._decision_states():
            state.close()
        if hasattr(self, "scene"):
            self.scene.close()

    def _write(self, summary: dict[str, Any]) -> RunResult:
        assert self._log is not None
        summary_path = self.out_dir / "summary.json"
        with self._folder_lock:
            if self._finished.is_set():  # write_partial closed the folder already
                return RunResult(
                    self.out_dir,
                    summary,
                    self._log.path,
                    self.out_dir / "timeline.png",
                    summary_path,
                )
            self._log.close()
            _write_json(summary_path, summary)
            self._finished.set()
        timeline_path = self.out_dir / "timeline.png"
        draw_timeline(events.read_events(self.out_dir / "events.jsonl"), timeline_path)
        return RunResult(
            self.out_dir, summary, self.out_dir / "events.jsonl", timeline_path, summary_path
        )


def _write_json(path: Path, data: dict[str, Any]) -> None:
    """Write ``data`` so that ``path`` is always either absent or complete (rename)."""
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True))
    os.replace(tmp, path)


def apply_next_run(scenario: Scenario, control: RunControl) -> Scenario:
    """The scenario with the settings the dashboard chose for the next run."""
    n = control.next_run
    spec = scenario.spec
    changes: dict[str, Any] = {}
    if n.seed is not None:
        changes["seed"] = n.seed
    if n.hotel_type is not None:
        changes["hotel_type"] = n.hotel_type
    if n.faults is not None:
        changes["faults"] = n.faults
    if n.planner is not None or n.simulations is not None:
        changes["planner"] = dataclasses.replace(
            spec.planner,
            name=n.planner or spec.planner.name,
            simulations=n.simulations or spec.planner.simulations,
        )
    if n.perception is not None or n.accuracy is not None:
        changes["perception"] = dataclasses.replace(
            spec.perception,
            plugin=n.perception or spec.perception.plugin,
            accuracy=n.accuracy if n.accuracy is not None else spec.perception.accuracy,
        )
    world = scenario.world
    if n.inventory is not None:
        world = dataclasses.replace(
            world, inventory=dataclasses.replace(world.inventory, parts=list(n.inventory))
        )
    return dataclasses.replace(scenario, spec=dataclasses.replace(spec, **changes), world=world)


def new_run_dir(name: str, root: Path = Path("runs")) -> Path:
    """A fresh, empty run folder ``root/NAME-DATE-TIME`` (``-2``, ``-3``… if taken).

    Created here, so two runs started in the same second (a restart) never share a
    folder and no run's log is ever overwritten.
    """
    return fresh_dir(root / time.strftime(f"{name}-%Y%m%d-%H%M%S"))


def fresh_dir(wanted: Path) -> Path:
    """``wanted``, or ``wanted-2``, ``wanted-3``… : the first that did not exist (created)."""
    wanted.parent.mkdir(parents=True, exist_ok=True)
    for n in range(1, 10_000):
        candidate = wanted if n == 1 else wanted.with_name(f"{wanted.name}-{n}")
        try:
            candidate.mkdir()
        except FileExistsError:
            continue
        return candidate
    raise OSError(f"{wanted}: no free run folder name")


def run_scenario(
    scenario_path: str | Path,
    *,
    bus: events.EventBus | None = None,
    control: RunControl | None = None,
    out_dir: str | Path | None = None,
    progress: Progress | None = None,
    perception: str | None = None,
    planner: str | None = None,
) -> RunResult:
    """Load a scenario file and run it; the dashboard calls this on a background thread.

    Settings in ``control.next_run`` (set by the dashboard for a restart) override the
    file's.
    """
    scenario = load_scenario(scenario_path)
    if control is not None:
        scenario = apply_next_run(scenario, control)
    out = Path(out_dir) if out_dir is not None else new_run_dir(scenario.spec.scenario)
    return ScenarioRun(
        scenario,
        out,
        bus=bus,
        control=control,
        progress=progress,
        perception_override=perception,
        planner_override=planner,
    ).run()
