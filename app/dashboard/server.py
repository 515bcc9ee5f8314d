"""The dashboard: a viser server showing a run live (from an event bus) or replayed.

The simulation never waits for the browser: :meth:`Dashboard.attach` subscribes to the
bus and folds events into a :class:`DashboardState` on the dashboard's own thread,
which redraws at most :data:`RENDER_HZ` times a second and only the panels whose
section changed. All scene nodes and widgets are server-wide, so every open tab shows
the same page and a tab opened (or reopened) late gets the current scene, tree, plots'
history and timeline from viser's own state; the state itself starts from the bus's
``history`` and ``last_poses``.

Failures are shown, not swallowed: if folding or drawing fails, the update thread
reports it (a red banner on the page, one line on the console, a ``log`` event of
level ``error`` in the run's log) and carries on with the next event.

One time cursor serves the whole page: in a replay the slider, the "Time cursor"
field and a click on the timeline or a belief plot all seek (:meth:`Dashboard.seek`,
from the nearest snapshot of the replay); in a live run they show that past moment
until ``live`` is typed into the cursor again.

On an address other than loopback anyone on the network can open the page, so the
controls then need the token printed at start-up (viewing stays open):
:meth:`Dashboard.request` refuses a control from a browser that has not entered it.
"""

from __future__ import annotations

import math
import secrets
import sys
import threading
import time
from collections import deque
from collections.abc import Callable
from importlib.metadata import entry_points
from pathlib import Path
from typing import Any, Final

import viser

from agr.app.commands.args import is_loopback
from agr.app.control import RunControl
from agr.app.events import Event, EventBus, LogMessage, Poses, RunStarted, Subscription
from agr.worlds.world import World

from . import panels, plots
from .controls import SPEEDS, Controls, Settings, pending_note, speed_label
from .replay import Replay, replay_of
from .scene import SceneView
from .state import DashboardState
from .tree_svg import legend_html, render_tree_svg
from .urdf import Robot, load_robot

RENDER_HZ: Final = 10.0
"""Redraws a second at most: enough to follow, and cheap for the simulation's process."""
SPEED_WINDOW_S: Final = 3.0
"""Wall seconds over which the achieved speed is measured."""
LATEST: Final = "latest decision"
VIEWS: Final = ("overview", "workspace", "inventory", "storage")
FOLLOW: Final = "follow the robot"
RECORD_POSE_S: Final = 0.5
"""Simulated seconds between the pose updates kept for looking back in a live run."""
TIMELINE_REDRAW_S: Final = 0.5
"""Wall seconds between redraws of growing timeline bars (when nothing else changed)."""
DEFAULT_URDF: Final = (
    Path(__file__).resolve().parents[2] / "worlds" / "assets" / "mobile_panda" / "mobile_panda.urdf"
)
STARTING: Final = (
    '<div class="agr-starting" style="font:14px sans-serif;color:#1e3799;padding:4px 0">'
    "starting… the page is being built</div>"
)
"""The page's first element until it shows the run (:meth:`Dashboard.wait_ready`)."""
NO_FRAMES: Final = '<div style="font:12px sans-serif;color:#888">no camera frames yet</div>'


def plugin_names(group: str) -> list[str]:
    """Names registered under an entry-point group (for the planner/perception menus)."""
    return sorted({e.name for e in entry_points(group=group)})


def load_default_robot(path: Path = DEFAULT_URDF, collision: bool = False) -> Robot | None:
    """The mobile manipulator's URDF with ``package://`` meshes from pybullet_data.

    ``collision`` draws the coarse collision meshes instead of the visual ones.
    """
    if not path.is_file():
        return None
    packages: dict[str, Path] = {}
    try:
        import pybullet_data

        data = Path(pybullet_data.getDataPath())
        packages = {d.name: d for d in data.iterdir() if d.is_dir()}
    except ImportError:
        pass
    return load_robot(path, packages, collision=collision)


def set_value(handle: Any, value: object) -> None:
    """Set a widget's value from Python, which runs its ``on_update`` callbacks.

    viser's setter also accepts arrays, which mypy reads as a read-only property.
    """
    handle.value = value


class SpeedMeter:
    """The achieved speed: simulated seconds per wall second over the last few seconds."""

    def __init__(self, window: float = SPEED_WINDOW_S) -> None:
        self.window = window
        self._samples: deque[tuple[float, float]] = deque()

    def sample(self, wall: float, sim: float) -> None:
        if self._samples and sim < self._samples[-1][1]:
            self._samples.clear()  # a new run
        self._samples.append((wall, sim))
        while len(self._samples) > 2 and wall - self._samples[1][0] >= self.window:
            self._samples.popleft()

    def speed(self) -> float | None:
        """None until a second of wall time has been seen."""
        if len(self._samples) < 2:
            return None
        (w0, s0), (w1, s1) = self._samples[0], self._samples[-1]
        return (s1 - s0) / (w1 - w0) if w1 - w0 >= 1.0 else None


class Dashboard:
    """One viser server for one world; feed it with :meth:`attach` or a :class:`Replay`."""

    def __init__(
        self,
        world: World,
        *,
        host: str = "127.0.0.1",
        port: int = 8080,
        control: RunControl | None = None,
        replay: Replay | None = None,
        base_dir: Path | None = None,
        robot: Robot | None = None,
        light: bool = False,
        token: str | None = None,
    ) -> None:
        """``light`` trades looks for speed in software-rendered browsers (headless
        Chromium, remote desktops): coarse robot meshes and no shadows. ``token`` guards
        the controls; on a non-loopback ``host`` one is made when none is given."""
        self.world = world
        self.replay = replay
        self.token = token if token is not None or is_loopback(host) else secrets.token_urlsafe(9)
        self._allowed: set[int] = set()
        self.speed = SpeedMeter()
        self.failures = 0
        self.ready = threading.Event()
        """Set once the page is built and shows the run (see :meth:`wait_ready`)."""
        if robot is None:  # the slow part of the set-up, before the page can be opened
            robot = load_default_robot(collision=light)
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.server.gui.configure_theme(show_share_button=False, control_width="large")
        self._starting = self.server.gui.add_html(STARTING)  # what a browser sees first
        self.server.initial_camera.position = (-1.0, -8.0, 6.5)
        self.server.initial_camera.look_at = (-0.6, -0.6, 0.4)
        self.state = DashboardState(base_dir or (replay.run_dir if replay else None))
        self._live = self.state
        """The state folded from the bus; ``state`` is what the page shows (a past moment)."""
        self._past: Replay | None = None
        self._record: list[Event] = []
        """What the live run has shown so far (poses thinned), for looking back."""
        self._record_pose_t = -math.inf
        self._followed: object = None
        self._lock = threading.RLock()
        self._rendered: dict[str, int] = {}
        self._timeline_t = -math.inf
        self._timeline_wall = -math.inf
        self._stop = threading.Event()
        self._threads: list[threading.Thread] = []
        self._subscription: Subscription | None = None
        self._bus: EventBus | None = None
        self._staged: Any = None
        self._next_widgets: dict[str, Any] = {}
        self._selected: str = LATEST
        self.controls = Controls(control) if control is not None else None
        self._build_gui()
        if light:
            self.server.scene.configure_default_lights(cast_shadow=False)
        self.scene = SceneView(self.server, world, robot)
        if self.token is not None:
            self.server.on_client_connect(self._ask_token)
        if self.replay is not None:
            self.seek(self.replay.end_time)  # a replay opens at the end of the run
            self._mark_ready()
        else:
            self.render()  # ready once attached to a run and caught up with it

    # -- addresses and life cycle ---------------------------------------------------------

    @property
    def url(self) -> str:
        return f"http://{self.server.get_host()}:{self.server.get_port()}/"

    def attach(self, bus: EventBus) -> None:
        """Follow ``bus`` on a thread of our own, starting from what already happened."""
        self._bus = bus
        self._subscription = bus.subscribe()
        thread = threading.Thread(target=self._follow, name="agr-dashboard", daemon=True)
        self._threads.append(thread)
        thread.start()

    def wait_ready(self, timeout: float | None = None) -> bool:
        """Wait until the page shows the run: a replay once built, a live run once
        :meth:`attach` has caught up with what already happened. Until then the page
        says "starting…". False when ``timeout`` passed first."""
        return self.ready.wait(timeout)

    def _mark_ready(self) -> None:
        if not self.ready.is_set():
            self._starting.remove()
            self.ready.set()

    def close(self) -> None:
        """Stop the threads and the server (idempotent)."""
        self._stop.set()
        if self._bus is not None and self._subscription is not None:
            self._bus.unsubscribe(self._subscription)
        for thread in self._threads:
            thread.join(timeout=2.0)
        self.server.stop()

    def __enter__(self) -> Dashboard:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    # -- following the bus ----------------------------------------------------------------

    def _follow(self) -> None:
        """Catch up with the bus's history, then fold new events until closed.

        A failure while folding or drawing is reported (:meth:`report`) and the loop
        starts again with the next event: the update thread never stays dead.
        """
        already = self._guarded(self._catch_up) or set()
        self._mark_ready()  # a failed catch-up is on the page's banner, not hidden
        while not self._stop.is_set():
            self._guarded(lambda: self._consume(already))

    def _guarded(self, step: Callable[[], Any]) -> Any:
        """Run ``step``; a failure is reported (never a traceback) and gives None."""
        try:
            return step()
        except Exception as exc:  # shown to the user; the loop goes on
            self.report(f"the dashboard's update failed ({type(exc).__name__}: {exc}); it goes on")
            time.sleep(0.1)
            return None

    def report(self, message: str) -> None:
        """A failure of the dashboard: the console, the page's banner and the run's log."""
        self.failures += 1
        print(f"error: {message}", file=sys.stderr, flush=True)
        with self._lock:
            t = self._live.t
        if self._bus is not None:
            # Through the bus: the run's log records it and the state shows it.
            self._bus.publish(LogMessage(t, "error", message, source="dashboard"))
        else:
            with self._lock:
                self.state.add_error(message)  # a replay: the state on the page

    def _catch_up(self) -> set[int]:
        bus = self._bus
        assert bus is not None
        snapshot = list(bus.history)
        last_poses = bus.last_poses
        already = {id(e) for e in snapshot}
        with self._lock:
            for old in snapshot:
                self._live.apply(old)
                self._remember(old)
            if last_poses is not None:
                self._live.apply(last_poses)
                self._remember(last_poses)
                already.add(id(last_poses))
        self.render()
        return already

    def _remember(self, event: Event) -> None:
        if isinstance(event, RunStarted):
            self._record = []
            self._record_pose_t = -math.inf
        if isinstance(event, Poses):
            if event.t - self._record_pose_t < RECORD_POSE_S:
                return
            self._record_pose_t = event.t
        self._record.append(event)

    def _consume(self, already: set[int]) -> None:
        """Fold every new event; redraw at most RENDER_HZ (returns when closed)."""
        sub = self._subscription
        assert sub is not None
        period = 1.0 / RENDER_HZ
        while not self._stop.is_set():
            deadline = time.monotonic() + period
            batch: list[Event] = []
            while (left := deadline - time.monotonic()) > 0:
                event = sub.get(timeout=left)
                if event is None:
                    continue
                if already and id(event) in already:
                    already.discard(id(event))  # both in the snapshot and the queue
                    continue
                batch.append(event)
            failed: list[str] = []
            with self._lock:
                for new in batch:
                    self._remember(new)
                    try:
                        self._live.apply(new)
                    except Exception as exc:  # skip that event, keep the others
                        failed.append(f"{new.kind} at {new.t:.1f} s: {type(exc).__name__}: {exc}")
                self.speed.sample(time.monotonic(), self._live.t)
            for what in failed:
                self.report(f"the dashboard could not show an event ({what})")
            self.render()

    # -- the page -------------------------------------------------------------------------

    def _build_gui(self) -> None:
        gui = self.server.gui
        gui.main_panel.dock_left()
        self._banner = gui.add_html("")
        self._run = gui.add_html(panels.run_html(self.state))
        self._clock: viser.GuiHtmlHandle | None = None
        if self.replay is not None:
            self._build_replay(self.replay)
        elif self.controls is not None:
            self._build_controls(self.controls)
        self._cursor = gui.add_text(
            "Time cursor",
            panels.cursor_text(None),
            hint="a simulated time in seconds (or click the timeline); 'live' to follow the run",
        )
        self._cursor.on_update(lambda _e: self._guarded(self._cursor_moved))
        self._summary = gui.add_html("")
        self._view = gui.add_dropdown("View", (*VIEWS, FOLLOW), initial_value=VIEWS[0])
        self._view.on_update(lambda _e: self._guarded(self._set_view))
        with gui.add_folder("Behaviour tree"):
            self._task = gui.add_html(panels.task_html(self.state))
            gui.add_html(legend_html())
            self._tree = gui.add_html(render_tree_svg([], {}))
        side = gui.add_panel()
        with side.add_tab("Belief", viser.Icon.CHART_LINE):
            types = self.world.hotel.type_names
            self._belief_plot = gui.add_html(plots.belief_plot_svg(self.state.belief, types, 0.0))
            self._entropy_plot = gui.add_html(plots.entropy_plot_svg(self.state.belief, 0.0))
            self._belief = gui.add_html(panels.belief_html(self.state.belief, {}))
        with side.add_tab("Inspector", viser.Icon.BRAIN):
            self._choice = gui.add_dropdown("Decision", (LATEST,), initial_value=LATEST)
            self._choice.on_update(
                lambda _e: self._guarded(lambda: self._choose(str(self._choice.value)))
            )
            self._planner = gui.add_html(panels.planner_html(None))
        with side.add_tab("Timeline", viser.Icon.TIMELINE):
            self._timeline = gui.add_html(panels.timeline_svg(self.state.timeline, 0.0, {}))
        self._camera_tab = side.add_tab("Cameras", viser.Icon.CAMERA)
        with self._camera_tab:
            self._camera_note = gui.add_html(NO_FRAMES)
        self._cameras: dict[str, viser.GuiHtmlHandle] = {}
        with side.add_tab("Log", viser.Icon.LIST):
            self._log = gui.add_html(panels.log_html([]))
        side.dock_right()
        side.set_width(440)

    # -- who may steer ----------------------------------------------------------------------

    def _ask_token(self, client: viser.ClientHandle) -> None:
        """Each browser gets its own token field (a shared one would show the token)."""
        field = client.gui.add_text("Control token", "", hint="printed where the dashboard runs")

        @field.on_update
        def _(_: Any) -> None:
            self.authorise(client.client_id, str(field.value))

    def authorise(self, client_id: int, token: str) -> bool:
        """Let browser ``client_id`` use the controls if ``token`` is right."""
        ok = self.token is None or secrets.compare_digest(token.strip(), self.token)
        if ok:
            self._allowed.add(client_id)
        return ok

    def request(self, client_id: int | None, action: Callable[[], object], what: str) -> bool:
        """Run a control ``action`` for a browser, if it may steer; False when refused."""
        if self.token is not None and (client_id is None or client_id not in self._allowed):
            print(f"warning: refused '{what}' from a browser without the token", file=sys.stderr)
            client = self.server.get_clients().get(client_id) if client_id is not None else None
            if client is not None:
                client.add_notification(
                    "Control refused", "enter the control token first", color="red"
                )
            return False
        action()
        return True

    def _build_controls(self, controls: Controls) -> None:
        gui = self.server.gui
        control = controls.control
        with gui.add_folder("Simulation"):
            buttons = gui.add_button_group("Run", ("Pause", "Resume", "Next decision"))
            speed = gui.add_dropdown(
                "Speed", tuple(SPEEDS), initial_value=speed_label(control.real_time_factor)
            )
            self._clock = gui.add_html("")

            @buttons.on_click
            def _(event: viser.GuiEvent[viser.GuiButtonGroupHandle]) -> None:
                actions = {"Pause": controls.pause, "Resume": controls.resume}
                name = str(event.target.value)
                self.request(event.client_id, actions.get(name, controls.step), name)
                with self._lock:
                    self._render_run()

            @speed.on_update
            def _(event: viser.GuiEvent[Any]) -> None:
                self.request(event.client_id, lambda: controls.set_speed(speed.value), "speed")

        with gui.add_folder("Next run", expand_by_default=False):
            types = list(self.world.hotel.type_names)
            seed = gui.add_number("Seed", self.world.simulation.seed, min=0, step=1)
            new_seed = gui.add_button("New random seed")
            hotel_type = gui.add_dropdown(
                "Hotel type", ["(random)", *types], initial_value="(random)"
            )
            inventory: dict[str, viser.GuiCheckboxHandle] = {}
            with gui.add_folder("Inventory", expand_by_default=False):
                for part in self.world.hotel.part_names:
                    inventory[part] = gui.add_checkbox(part, part in self.world.inventory.parts)
            planners = plugin_names("agr.planners") or ["pomcp"]
            planner = gui.add_dropdown(
                "Planner", planners, initial_value="rage" if "rage" in planners else planners[0]
            )
            budget = gui.add_number("Simulations", 4096, min=16, max=1_000_000, step=16)
            perceptions = plugin_names("agr.perception") or ["oracle"]
            perception = gui.add_dropdown("Perception", perceptions, initial_value=perceptions[0])
            accuracy = gui.add_slider(
                "Accuracy α", 0.5, 1.0, 0.01, float(self.world.hotel.model.accuracy)
            )
            faults = gui.add_checkbox("Inject faults", False)
            note = gui.add_markdown(pending_note([]))
            restart = gui.add_button("Restart with these settings", color="red")

        def staged() -> None:
            pending = controls.stage(
                seed=int(seed.value),
                hotel_type=None if hotel_type.value == "(random)" else hotel_type.value,
                inventory=tuple(sorted(p for p, box in inventory.items() if box.value)),
                planner=planner.value,
                simulations=int(budget.value),
                perception=perception.value,
                accuracy=float(accuracy.value),
                faults=bool(faults.value),
            )
            note.content = pending_note(pending)

        widgets: list[Any] = [seed, hotel_type, planner, budget, perception, accuracy, faults]
        for widget in [*widgets, *inventory.values()]:
            widget.on_update(lambda _e: staged())

        @new_seed.on_click
        def _(_: Any) -> None:
            set_value(seed, controls.new_seed())  # runs staged() through on_update

        @restart.on_click
        def _(event: viser.GuiEvent[Any]) -> None:
            def go() -> None:
                staged()
                controls.restart()
                note.content = "Restarting…"

            self.request(event.client_id, go, "restart")

        self._staged = staged
        self._inventory_boxes = inventory
        self._next_widgets = {
            "seed": seed,
            "hotel_type": hotel_type,
            "planner": planner,
            "simulations": budget,
            "perception": perception,
            "accuracy": accuracy,
            "faults": faults,
        }

    def _build_replay(self, replay: Replay) -> None:
        gui = self.server.gui
        with gui.add_folder("Replay"):
            slider = gui.add_slider(
                "Time (s)",
                replay.start_time,
                max(replay.end_time, replay.start_time + 1e-3),
                0.1,
                replay.end_time,
            )
            play = gui.add_checkbox("Play", False)
            speed = gui.add_dropdown("Speed", ("1×", "5×", "20×"), initial_value="5×")
        self.slider = slider

        @slider.on_update
        def _(_: Any) -> None:
            self._guarded(lambda: self.seek(float(slider.value)))

        def playing() -> None:
            while not self._stop.wait(0.1):
                if play.value:
                    factor = float(speed.value.rstrip("×"))
                    nxt = min(replay.end_time, float(slider.value) + 0.1 * factor)
                    set_value(slider, nxt)  # on_update seeks
                    if nxt >= replay.end_time:
                        set_value(play, False)

        thread = threading.Thread(target=playing, name="agr-dashboard-replay", daemon=True)
        self._threads.append(thread)
        thread.start()

    def seek(self, t: float) -> None:
        """Show the run as it was at simulation time ``t``: the replay's moment, or in a
        live run a past moment (until :meth:`back_to_live`)."""
        with self._lock:
            replay = self.replay
            if replay is None:
                replay = self._past = replay_of(list(self._record), self._live.base_dir)
            state = replay.state_at(t)
            state.t = max(state.t, min(t, replay.end_time))
            self.state = state
            self._redraw_all()
            if self.replay is not None and abs(float(self.slider.value) - t) > 0.05:
                set_value(self.slider, min(max(t, self.slider.min), self.slider.max))
            cursor = panels.cursor_text(state.t)
            if self._cursor.value != cursor:
                set_value(self._cursor, cursor)
        self.render()

    def back_to_live(self) -> None:
        """Leave a past moment of a live run and follow the run again."""
        with self._lock:
            self._past = None
            self.state = self._live
            self._redraw_all()
            set_value(self._cursor, panels.cursor_text(None))
        self.render()

    def _cursor_moved(self) -> None:
        text = str(self._cursor.value)
        t = panels.parse_cursor(text)
        if t is None:
            if self.replay is None and self._past is not None:
                self.back_to_live()
            return
        if text != panels.cursor_text(self.state.t):
            self.seek(t)

    def _redraw_all(self) -> None:
        self._rendered = {}
        self._timeline_t = self._timeline_wall = -math.inf
        self.scene.reset_poses()

    def _set_view(self) -> None:
        """Move every browser's camera to the chosen preset (the follow-cam moves on)."""
        name = str(self._view.value)
        with self._lock:
            robot = self.state.bodies.get("robot")
        if name == FOLLOW:
            if robot is None:
                return
            eye, at = self.scene.follow_view(robot)
        else:
            eye, at = self.scene.views()[name]
        for client in self.server.get_clients().values():
            client.camera.position = eye
            client.camera.look_at = at

    def _choose(self, label: str) -> None:
        if label == self._selected:
            return  # the page showing what it already shows
        with self._lock:
            self._selected = label
            self._rendered.pop("planner", None)
        self.render()

    # -- drawing --------------------------------------------------------------------------

    def _changed(self, section: str) -> bool:
        version = self.state.versions[section]
        if self._rendered.get(section) == version:
            return False
        self._rendered[section] = version
        return True

    def render(self) -> None:
        """Redraw every panel whose section changed since the last call."""
        with self._lock:
            s = self.state
            colours = s.part_colours
            with self.server.atomic():
                self._render_run()
                if self._changed("errors"):
                    self._banner.content = panels.banner_html(s.errors)
                if self._changed("poses"):
                    self.scene.update_poses(s.bodies, s.joints)
                    if self._view.value == FOLLOW:
                        self._set_view()
                if self._changed("plan"):
                    self.scene.update_plan(s.path, s.arm_goal, s.base_goal)
                    self.scene.highlight(carried=s.carried, target=s.target, in_hand=s.in_hand)
                if self._changed("tree"):
                    self._tree.content = render_tree_svg(
                        s.shown_nodes(), s.statuses, s.active_branch()
                    )
                    self._task.content = panels.task_html(s)
                belief = self._changed("belief")
                if belief:
                    self._belief.content = panels.belief_html(s.belief, colours)
                if self._changed("planner"):
                    self._render_inspector()
                now = time.monotonic()
                grown = s.t > self._timeline_t and now - self._timeline_wall >= TIMELINE_REDRAW_S
                timeline = self._changed("timeline")
                end = self._horizon()
                if timeline or belief or grown:
                    # The time axes of the timeline and the plots grow with the run.
                    self._timeline_t, self._timeline_wall = s.t, now
                if timeline or grown:
                    self._timeline.content = panels.timeline_svg(s.timeline, s.t, colours, end)
                if belief or grown:
                    types = self.world.hotel.type_names
                    self._belief_plot.content = plots.belief_plot_svg(s.belief, types, s.t, end)
                    self._entropy_plot.content = plots.entropy_plot_svg(s.belief, s.t, end)
                if self._changed("cameras"):
                    self._render_cameras()
                if self._changed("log"):
                    self._log.content = panels.log_html(s.log)
                summary = panels.summary_html(s.finished)
                if self._summary.content != summary:
                    self._summary.content = summary

    def _render_inspector(self) -> None:
        """The decision list and the chosen decision (the latest, or the one at the cursor
        when looking at a past moment)."""
        s = self.state
        labels = {panels.decision_label(d): d for d in s.decisions}
        options = (LATEST, *labels)
        if tuple(self._choice.options) != options:
            self._choice.options = options
        chosen = labels.get(self._selected) if self._selected != LATEST else None
        if chosen is None and self._selected != LATEST:
            self._selected = LATEST  # not in this run (or not yet, at this moment)
        if self._choice.value != self._selected:
            set_value(self._choice, self._selected)
        self._planner.content = panels.planner_html(chosen or s.decision, s.part_colours)

    def _render_run(self) -> None:
        s = self.state
        control = self.controls.control if self.controls is not None else None
        live = self.replay is None and s is self._live
        paused = bool(control is not None and control.paused and live)
        if live:
            speed = None if s.finished is not None else self.speed.speed()
        else:
            factor = (s.finished or {}).get("real_time_factor")
            speed = float(factor) if isinstance(factor, int | float) else None
        text = panels.run_html(s, paused=paused, speed=speed)
        if not live and self.replay is None:
            text += panels.past_note(s.t)
        if self._run.content != text:
            self._run.content = text
        if self.controls is None or self._clock is None or control is None:
            return
        if live and s.run is not self._followed and self._staged is not None:
            self._followed = s.run
            if s.run is not None:
                self._follow_run(self.controls, Settings.from_run(s.run))
        status = "<b style='color:#c53030'>paused</b>" if control.paused else "running"
        if s.finished is not None:
            status = "finished (restart for another run)"
        clock = (
            f'<div class="agr-clock" style="font:12px sans-serif">{status} · '
            f"{speed_label(control.real_time_factor)}</div>"
        )
        if self._clock.content != clock:
            self._clock.content = clock

    def _follow_run(self, controls: Controls, reported: Settings) -> None:
        """A run started: show its settings in the next-run widgets, so that only what
        the user changes afterwards is flagged as needing a restart."""
        for name, widget in self._next_widgets.items():
            value = getattr(reported, name)
            options = getattr(widget, "options", None)
            if value is not None and (options is None or value in options):
                set_value(widget, value)
        if reported.inventory is not None:
            for part, box in self._inventory_boxes.items():
                if box.value != (part in reported.inventory):
                    set_value(box, part in reported.inventory)
        self._staged()  # the widgets' values, now including the run's
        staged = controls.staged
        controls.running(
            Settings(
                **{
                    f: getattr(reported, f)
                    if getattr(reported, f) is not None
                    else getattr(staged, f)
                    for f in Settings.__dataclass_fields__
                }
            )
        )
        self._staged()

    def _render_cameras(self) -> None:
        """One panel per camera: its last image, or its last detections without one."""
        s = self.state
        sizes = {c.name: (c.width, c.height) for c in self.world.cameras}
        for name in sorted(set(s.cameras) | set(s.seen)):
            frame = s.cameras.get(name) or s.seen[name]
            html = panels.camera_html(frame, size=sizes.get(name, (320, 240)))
            handle = self._cameras.get(name)
            if handle is None:
                with self._camera_tab:
                    self._cameras[name] = self.server.gui.add_html(html)
                self._camera_note.visible = False
            else:
                handle.content = html

    def _horizon(self) -> float:
        """Where the time axes end: a replay's last moment, or the live run's now (also
        while the page shows a past moment of it)."""
        return self.replay.end_time if self.replay is not None else self._live.t
