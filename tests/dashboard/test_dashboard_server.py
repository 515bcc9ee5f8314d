"""The dashboard server without a browser: scene nodes, late joining, live panels, replay."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from dashboard_events import scripted

from agr.app.control import RunControl
from agr.app.dashboard.replay import load_replay
from agr.app.dashboard.server import Dashboard
from agr.app.dashboard.state import DashboardState
from agr.app.dashboard.synthetic import SyntheticRun
from agr.app.events import EventBus, JsonlLog
from agr.worlds.world import World


def _until(check: Callable[[], bool], timeout: float = 10.0) -> None:
    deadline = time.monotonic() + timeout
    while not check():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.02)


def test_scene_mirrors_the_world_and_poses_move_it(
    world: World, free_port: int, tmp_path: Path
) -> None:
    bus, control = EventBus(), RunControl()
    with Dashboard(world, port=free_port, control=control, base_dir=tmp_path) as dash:
        nodes = dash.server.scene._handle_from_node_name
        for name in (
            "/robot",
            "/worker",
            "/world/floor",
            "/world/table_workspace/top",
            "/cameras/workspace",
        ):
            assert name in nodes, name
        for part in world.hotel.part_names:
            assert f"/parts/{part}" in nodes and f"/boxes/{part}" in nodes
        assert {f"panda_joint{i}" for i in range(1, 8)} <= set(dash.scene.joints)
        assert any(n.startswith("/robot/") and "/v" in n for n in nodes)  # link visuals
        dash.attach(bus)
        producer = SyntheticRun(world, bus, control, seed=2, out_dir=tmp_path)
        producer.run()  # as fast as possible; the dashboard follows on its own thread
        _until(lambda: dash.state.finished is not None)
        time.sleep(0.2)
        last = bus.last_poses.data["bodies"]  # type: ignore[union-attr]
        assert np.allclose(dash.scene.bodies["robot"].position, last["robot"][:3])
        moved = [n for n in last if n.startswith("part/")]
        assert moved  # the runner's names: part/NAME/K and box/NAME
        for name in moved:
            part, copy = name.split("/")[1:]
            key = part if copy == "0" else f"{part}@{copy}"
            assert np.allclose(dash.scene.bodies[key].position, last[name][:3])
        for name in (n for n in last if n.startswith("box/")):
            assert np.allclose(dash.scene.bodies["box:" + name[4:]].position, last[name][:3])
        joint = dash.scene.joints["panda_joint2"]
        assert not np.allclose(joint.handle.wxyz, (1.0, 0.0, 0.0, 0.0))
        assert 'data-node="assist"' in dash._tree.content
        beliefs = [e for e in bus.history if e.kind == "belief"]
        assert len(dash._belief_plot.data[0]) == len(beliefs)
        assert 'data-kind="bring"' in dash._timeline.content
        assert "<table" in dash._planner.content
        assert set(dash._cameras) == {"workspace", "inventory"}
        assert "data:image/png;base64," in dash._cameras["workspace"].content


def test_a_late_dashboard_starts_from_the_bus_history(world: World, free_port: int) -> None:
    bus = EventBus()
    events = scripted()
    for e in events[:9]:
        bus.publish(e.kind, e.t, **e.data)
    with Dashboard(world, port=free_port, control=RunControl()) as dash:
        dash.attach(bus)
        for e in events[9:]:
            bus.publish(e.kind, e.t, **e.data)
        _until(lambda: dash.state.t >= events[-1].t and len(dash.state.log) > 0)
        expected = DashboardState.from_events(events)
        assert dash.state.statuses == expected.statuses
        assert dash.state.belief.t == expected.belief.t  # nothing twice, nothing lost
        assert len(dash.state.timeline.segments) == len(expected.timeline.segments)
        assert dash.state.bodies == expected.bodies


def test_controls_and_pending_restart_note(world: World, free_port: int) -> None:
    control = RunControl()
    with Dashboard(world, port=free_port, control=control) as dash:
        bus = EventBus()
        dash.attach(bus)
        bus.publish(
            "run_started",
            0.0,
            seed=0,
            planner="rage",
            perception="oracle",
            parts=[],
            types=["A", "B"],
        )
        _until(lambda: bool(dash.state.run))
        time.sleep(0.15)
        assert dash.controls is not None
        dash.controls.stage(seed=99)
        assert dash.controls.pending() == ["seed"]
        dash.controls.pause()
        dash.render()
        assert dash._clock is not None and "paused" in dash._clock.content


def test_replay_dashboard_seeks_with_the_slider(
    world: World, free_port: int, tmp_path: Path
) -> None:
    bus = EventBus()
    log = JsonlLog(tmp_path / "events.jsonl")
    bus.listen(log)
    SyntheticRun(world, bus, RunControl(), seed=4, out_dir=tmp_path, world_name="workshop").run()
    log.close()
    replay = load_replay(tmp_path)
    with Dashboard(world, port=free_port, replay=replay) as dash:
        assert dash.state.finished is not None  # opens at the end of the run
        dash.seek(10.0)
        assert dash.state.t == 10.0 and dash.state.finished is None
        assert dash.state.belief.t == replay.state_at(10.0).belief.t
        assert dash.slider.value == replay.end_time
        dash.seek(-1.0)  # before anything happened: the world file's poses
        start = world.robot.start
        assert np.allclose(dash.scene.bodies["robot"].position, (start.x, start.y, 0.0))
        assert dash.state.nodes == []
