"""The dashboard follows the real scenario runner's event stream (no browser)."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest

from agr.app.commands.dashboard import resolve_world
from agr.app.control import RunControl
from agr.app.dashboard.server import Dashboard
from agr.app.events import EventBus

runner = pytest.importorskip("agr.app.runner", reason="the scenario runner is not there yet")
SCENARIO = Path(__file__).resolve().parents[2] / "worlds" / "scenarios" / "archetypal.yaml"


def test_a_live_run_fills_every_panel(free_port: int, tmp_path: Path) -> None:
    if not SCENARIO.is_file():
        pytest.skip(f"{SCENARIO} is missing")
    bus, control = EventBus(), RunControl()
    thread = threading.Thread(
        target=runner.run_scenario,
        args=(SCENARIO,),
        kwargs={"bus": bus, "control": control, "out_dir": tmp_path},
        daemon=True,
    )
    thread.start()
    try:
        deadline = time.monotonic() + 60
        while not any(e.kind == "run_started" for e in list(bus.history)):
            assert thread.is_alive() and time.monotonic() < deadline
            time.sleep(0.05)
        world = next(e for e in bus.history if e.kind == "run_started").data["world"]
        with Dashboard(resolve_world(world), port=free_port, control=control, light=True) as dash:
            dash.attach(bus)
            s = dash.state
            while not (s.belief.t and s.decision and s.task and s.bodies and s.running):
                assert time.monotonic() < deadline, "no belief, decision and task within 60 s"
                time.sleep(0.1)
            control.pause()
            time.sleep(0.3)
            assert s.nodes and 'data-status="RUNNING"' in dash._tree.content
            assert s.decision.actions and "<table" in dash._planner.content
            assert s.belief.p_type and len(dash._belief_plot.data[0]) == len(s.belief.t)
            assert any(seg.lane == "robot" for seg in s.timeline.segments)
            names = [n for n in s.bodies if n.startswith("part/")]
            assert names and all(n.split("/")[1] in dash.world.hotel.part_names for n in names)
            pose = s.bodies["part/red/0"]
            assert np.allclose(dash.scene.bodies["red"].position, pose[:3], atol=1e-6)
            assert set(s.joints) & set(dash.scene.joints)
    finally:
        control.stop()
        thread.join(30)
