"""The dashboard server without a browser, fed a real recorded run: scene, labels, late
joining, replay seeking, failures shown and the control token."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from recorded_run import RecordedRun

from agr.app import events as ev
from agr.app.control import RunControl
from agr.app.dashboard import plots
from agr.app.dashboard.replay import load_replay
from agr.app.dashboard.server import Dashboard, SpeedMeter
from agr.app.dashboard.state import DashboardState
from agr.worlds.world import World


def _until(check: Callable[[], bool], timeout: float = 20.0) -> None:
    deadline = time.monotonic() + timeout
    while not check():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.02)


def _publish_all(bus: ev.EventBus, events: list[ev.Event]) -> None:
    for e in events:
        bus.publish(e)


def test_scene_mirrors_the_world_with_one_label_per_part_box_and_slot(
    world: World, free_port: int
) -> None:
    with Dashboard(world, port=free_port, control=RunControl(), light=True) as dash:
        nodes = dash.server.scene._handle_from_node_name
        for name in ("/robot", "/worker", "/world/floor", "/world/table_workspace/top"):
            assert name in nodes, name
        for part in world.hotel.part_names:
            assert f"/parts/{part}" in nodes and f"/boxes/{part}" in nodes
        labels = dash.scene.labels
        part_labels = [n for n in labels if n.startswith("/parts/")]
        box_labels = [n for n in labels if n.startswith("/boxes/")]
        slot_labels = [n for n in labels if n.startswith("/world/slots/")]
        assert sorted(part_labels) == sorted(f"/parts/{p}/label" for p in world.hotel.part_names)
        assert sorted(box_labels) == sorted(f"/boxes/{b.part}/label" for b in world.storage.boxes)
        assert sorted(slot_labels) == sorted(f"/world/slots/{r}/label" for r in world.slots)
        assert {f"panda_joint{i}" for i in range(1, 8)} <= set(dash.scene.joints)
        assert set(dash.scene.views()) >= {"overview", "workspace", "storage"}


def test_the_page_follows_a_real_runs_events_from_a_late_start(
    world: World, free_port: int, recorded: RecordedRun
) -> None:
    bus = ev.EventBus()
    half = len(recorded.events) // 2
    _publish_all(bus, recorded.events[:half])  # before the page exists
    with Dashboard(world, port=free_port, control=RunControl(), light=True) as dash:
        dash.attach(bus)
        _publish_all(bus, recorded.events[half:])
        _until(lambda: dash.state.finished is not None)
        time.sleep(0.2)
        expected = DashboardState.from_events(recorded.events, recorded.run_dir)
        s = dash.state
        assert s.statuses == expected.statuses and len(s.decisions) == len(expected.decisions)
        assert s.belief.t == expected.belief.t  # nothing twice, nothing lost
        types = world.hotel.type_names
        _until(
            lambda: dash._belief_plot.content == plots.belief_plot_svg(s.belief, types, s.t, s.t)
        )
        assert s.bodies == expected.bodies
        last = recorded.all(ev.Poses)[-1].bodies
        assert np.allclose(dash.scene.bodies["robot"].position, last["robot"][:3])
        assert "{task.part}" not in dash._tree.content and "data-node" in dash._tree.content
        assert 'class="agr-summary"' in dash._summary.content
        assert "finished" in dash._run.content
        assert 'data-kind="bring"' in dash._timeline.content
        assert 'class="agr-inspector"' in dash._planner.content
        assert len(dash._choice.options) == 1 + len(s.decisions)
        assert "run finished" in dash._log.content
        assert dash.failures == 0 and dash._banner.content == ""
        # The next-run panel shows the run's own settings: nothing flagged as changed.
        assert dash.controls is not None and dash.controls.pending() == []
        run = recorded.first(ev.RunStarted)
        assert dash._next_widgets["hotel_type"].value == run.hotel_type
        checked = {p for p, box in dash._inventory_boxes.items() if box.value}
        assert checked == set(run.inventory)
        assert "the tree's" not in dash._run.content and "rage" in dash._run.content


def test_the_page_says_starting_until_it_shows_the_run(
    world: World, free_port: int, recorded: RecordedRun
) -> None:
    bus = ev.EventBus()
    half = recorded.events[: len(recorded.events) // 2]
    _publish_all(bus, half)
    with Dashboard(world, port=free_port, control=RunControl(), light=True) as dash:
        # Served, not yet following the run: the page's first element says so.
        assert not dash.wait_ready(0.3)
        assert "starting…" in dash._starting.content and not dash._starting._impl.removed
        dash.attach(bus)
        assert dash.wait_ready(20.0)
        # Ready means caught up: what happened before the page opened is on it.
        assert dash._starting._impl.removed
        decisions = sum(1 for e in half if isinstance(e, ev.DecisionMade))
        assert len(dash._live.decisions) == decisions > 0
        assert "starting" not in dash._run.content and "rage" in dash._run.content
    with Dashboard(
        world, port=free_port + 1, replay=load_replay(recorded.run_dir), light=True
    ) as replayed:
        assert replayed.ready.is_set() and replayed.state.finished is not None


def test_replay_seeks_the_scene_and_the_inspector(
    world: World, free_port: int, recorded: RecordedRun
) -> None:
    replay = load_replay(recorded.run_dir)
    with Dashboard(world, port=free_port, replay=replay, light=True) as dash:
        assert dash.state.finished is not None  # opens at the end of the run
        decisions = dash.state.decisions
        target = decisions[len(decisions) // 2]
        dash.seek(target.t)
        assert dash.state.finished is None and dash.state.t == target.t
        assert dash.state.decision is not None and dash.state.decision.index == target.index
        assert f"#{target.index}</b>" in dash._planner.content
        pose = replay.state_at(target.t).bodies["robot"]
        assert np.allclose(dash.scene.bodies["robot"].position, pose[:3])
        assert abs(float(dash.slider.value) - target.t) < 0.11  # the slider follows
        assert dash._cursor.value == f"t = {target.t:.1f} s"
        # Typing a time into the cursor (what a click on the timeline does) seeks too.
        dash._cursor.value = "20"
        assert dash.state.t == 20.0 and dash._cursor.value == "t = 20.0 s"
        dash.seek(-1.0)  # before anything happened: the world file's poses
        start = world.robot.start
        assert np.allclose(dash.scene.bodies["robot"].position, (start.x, start.y, 0.0))
        assert dash.state.decisions == [] and dash.state.belief.t == []


def test_a_live_run_can_be_looked_back_on(
    world: World, free_port: int, recorded: RecordedRun
) -> None:
    bus = ev.EventBus()
    with Dashboard(world, port=free_port, control=RunControl(), light=True) as dash:
        dash.attach(bus)
        _publish_all(bus, recorded.events)
        _until(lambda: dash.state.finished is not None)
        dash.seek(30.0)
        assert dash.state is not dash._live and dash.state.t == 30.0
        assert "showing the run at 30.0 s" in dash._run.content
        dash._cursor.value = "live"
        assert dash.state is dash._live


def test_a_failure_in_the_update_thread_is_shown_and_the_thread_goes_on(
    world: World, free_port: int, recorded: RecordedRun, monkeypatch: pytest.MonkeyPatch
) -> None:
    broken = recorded.all(ev.BeliefUpdated)[0]
    real_apply = DashboardState.apply

    def apply(self: DashboardState, event: ev.Event) -> set[str]:
        if event is broken:
            raise IndexError("list index out of range")
        return real_apply(self, event)

    monkeypatch.setattr(DashboardState, "apply", apply)  # a unit test: one event fails
    bus = ev.EventBus()
    with Dashboard(world, port=free_port, control=RunControl(), light=True) as dash:
        dash.attach(bus)
        _publish_all(bus, recorded.events)
        _until(lambda: dash.state.finished is not None)  # the thread went on
        _until(
            lambda: "(with errors)" in dash._run.content and "IndexError" in dash._banner.content
        )
        assert dash.failures == 1
        assert "IndexError" in dash._banner.content and 'class="agr-error"' in dash._banner.content
        logged = [e for e in bus.history if isinstance(e, ev.LogMessage) and e.level == "error"]
        assert len(logged) == 1 and logged[0].source == "dashboard"  # in the run's log
        assert "(with errors)" in dash._run.content


def test_off_loopback_the_controls_need_the_token(world: World, free_port: int) -> None:
    control = RunControl()
    with Dashboard(world, port=free_port, control=control, token="s3cret") as dash:
        assert dash.controls is not None
        refused = dash.request(7, dash.controls.pause, "Pause")
        assert refused is False and not control.paused  # a request without the token
        assert not dash.authorise(7, "guess")
        assert dash.request(7, dash.controls.pause, "Pause") is False
        assert dash.authorise(7, "s3cret")
        assert dash.request(7, dash.controls.pause, "Pause") and control.paused
        assert dash.request(8, dash.controls.resume, "Resume") is False  # another browser
    with Dashboard(world, port=free_port + 1, host="0.0.0.0", control=RunControl()) as open_:
        assert open_.token is not None and len(open_.token) >= 10  # made up at start-up
    with Dashboard(world, port=free_port + 2, control=RunControl()) as local:
        assert local.token is None and local.request(None, lambda: None, "x")


def test_the_achieved_speed_is_measured_over_wall_time() -> None:
    meter = SpeedMeter(window=3.0)
    assert meter.speed() is None
    for k in range(11):
        meter.sample(100.0 + 0.5 * k, 10.0 * k)  # 10 simulated s per 0.5 wall s
    assert meter.speed() == pytest.approx(20.0)
    meter.sample(106.0, 1.0)  # a new run starts again from 0
    assert meter.speed() is None


def test_off_loopback_a_warning_and_the_token_are_printed(
    world: World, free_port: int, capsys: pytest.CaptureFixture[str]
) -> None:
    from agr.app.commands.dashboard import _announce

    with Dashboard(world, port=free_port, host="0.0.0.0", control=RunControl()) as dash:
        _announce(dash, "0.0.0.0", "live run")
    out, err = capsys.readouterr()
    assert "warning: the dashboard listens on 0.0.0.0" in err
    assert f"control token: {dash.token}" in out
    with Dashboard(world, port=free_port + 1, control=RunControl()) as local:
        _announce(local, "127.0.0.1", "live run")
    out, err = capsys.readouterr()
    assert "warning" not in err and "control token" not in out


def test_with_no_scenario_the_default_one_runs() -> None:
    from agr.app.cli import build_parser
    from agr.app.commands.dashboard import scenario_of

    args = build_parser().parse_args(["dashboard"])
    default = scenario_of(args)
    assert default.name == "archetypal.yaml" and default.is_file()
    assert scenario_of(build_parser().parse_args(["dashboard", "x.yaml"])) == Path("x.yaml")
