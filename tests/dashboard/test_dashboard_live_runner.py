"""Live runs with restarts, on the real runner: mid-run and after the end, each into its own
folder, every log intact, and no run's log listener left on the bus."""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

from agr.app import events as ev
from agr.app.control import AS_FAST_AS_POSSIBLE, RunControl
from agr.app.dashboard.live import LiveRuns

SHORT = """\
# The quick scenario cut to 30 simulated seconds: a run that ends on its own, fast.
scenario: short
world: workshop
tree: assist
planner: {name: rage, simulations: 256, time_limit: 0, charge: 0.5}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 1
limits: {sim_seconds: 30}
"""


def _until(check: Callable[[], bool], timeout: float = 120.0, what: str = "") -> None:
    deadline = time.monotonic() + timeout
    while not check():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.05)


def _decisions(bus: ev.EventBus) -> int:
    return sum(1 for e in list(bus.history) if isinstance(e, ev.DecisionMade))


def test_restarts_mid_run_and_after_the_end_each_get_their_own_folder(tmp_path: Path) -> None:
    scenario = tmp_path / "short.yaml"
    scenario.write_text(SHORT)
    bus, control = ev.EventBus(), RunControl(AS_FAST_AS_POSSIBLE)
    lines: list[str] = []
    runs = LiveRuns(scenario, "short", bus, control, out=tmp_path / "run", say=lines.append)
    runs.start()
    try:
        _until(lambda: _decisions(bus) >= 1, what="the first decision")
        control.request_restart()  # mid-run
        _until(lambda: runs.finished >= 2, what="the restarted run to end on its own")
        assert runs.alive  # waiting for a restart, not gone
        control.request_restart()  # after the run ended
        _until(lambda: len(runs.folders) == 3 and _decisions(bus) >= 1, what="a third run")
    finally:
        runs.stop()
    assert not runs.alive and runs.failures == []
    assert [f.name for f in runs.folders] == ["run", "run-2", "run-3"]
    for folder in runs.folders:
        log = ev.read_log(folder / "events.jsonl")
        assert log.problems == [], (folder, log.problems[:2])
        assert isinstance(log.events[0], ev.RunStarted)
        assert log.events[0].run_dir == str(folder)
        assert isinstance(log.events[-1], ev.RunFinished), folder
        assert (folder / "summary.json").is_file()
        errors = [e for e in log.events if isinstance(e, ev.LogMessage) and e.level == "error"]
        assert errors == [], errors
    first = ev.read_log(runs.folders[0] / "events.jsonl").events
    assert any(isinstance(e, ev.LogMessage) and e.message == "run stopped" for e in first)
    second = ev.read_log(runs.folders[1] / "events.jsonl").events
    assert second[-1].t >= 30.0 - 0.01  # ran to its limit
    assert bus._listeners == []  # every run removed its log listener
