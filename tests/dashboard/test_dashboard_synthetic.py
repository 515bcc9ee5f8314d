"""The scripted demo producer: reproducible, paced by RunControl, restartable."""

from __future__ import annotations

import threading
import time
from pathlib import Path

from agr.app.control import RunControl
from agr.app.dashboard.synthetic import SyntheticRun, build_script
from agr.app.events import EventBus
from agr.worlds.world import World


def test_same_seed_same_script(world: World) -> None:
    a, b = build_script(world, 3), build_script(world, 3)
    assert a.events == b.events and a.moves == b.moves
    kinds = {kind for _, kind, _ in a.events}
    assert {"run_started", "tree", "decision", "belief", "worker", "task_started"} <= kinds
    assert [t for t, _, _ in a.events] == sorted(t for t, _, _ in a.events)
    assert build_script(world, 3, hotel_type="B").events[-1][2]["summary"]["type"] == "B"


def test_pause_stops_the_script_clock_and_restart_plays_it_again(
    world: World, tmp_path: Path
) -> None:
    bus, control = EventBus(), RunControl()
    producer = SyntheticRun(world, bus, control, seed=1, out_dir=tmp_path, then="wait")
    control.pause()
    thread = threading.Thread(target=producer.run, daemon=True)
    thread.start()
    try:
        time.sleep(0.2)
        assert producer.t == 0.0
        control.step(5)
        time.sleep(0.2)
        assert producer.steps == 5
        control.resume()
        deadline = time.monotonic() + 10
        while not any(e.kind == "run_finished" for e in list(bus.history)):
            assert time.monotonic() < deadline
            time.sleep(0.02)
        control.next_run.seed = 11
        control.request_restart()
        while (
            producer.runs < 2 or not [e for e in list(bus.history) if e.kind == "run_started"][1:]
        ):
            assert time.monotonic() < deadline
            time.sleep(0.02)
        seeds = [e.data["seed"] for e in list(bus.history) if e.kind == "run_started"]
        assert seeds == [1, 11]
        assert list((tmp_path / "cameras").glob("*.png"))
    finally:
        control.stop()
        thread.join(5)
    assert not thread.is_alive()
