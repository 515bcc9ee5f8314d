"""Replaying a run's events.jsonl: loading, the slider's state at a time, the command."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.control import RunControl
from agr.app.dashboard.replay import ReplayError, load_replay
from agr.app.dashboard.state import DashboardState
from agr.app.dashboard.synthetic import SyntheticRun
from agr.app.events import EventBus, JsonlLog, read_events
from agr.worlds.world import World


@pytest.fixture
def run_dir(tmp_path: Path, world: World) -> Path:
    """A finished synthetic run's folder: events.jsonl and camera PNGs."""
    bus = EventBus()
    log = JsonlLog(tmp_path / "events.jsonl")
    bus.listen(log)
    SyntheticRun(world, bus, RunControl(), seed=5, out_dir=tmp_path, world_name="workshop").run()
    log.close()
    return tmp_path


def test_replay_state_at_a_time_matches_the_events_up_to_it(run_dir: Path) -> None:
    replay = load_replay(run_dir)
    events = read_events(run_dir / "events.jsonl")
    assert replay.start_time == 0.0 and replay.end_time == events[-1].t
    assert replay.world == "workshop"
    t = 20.0
    state = replay.state_at(t)
    expected = DashboardState.from_events([e for e in events if e.t <= t])
    assert state.t <= t
    assert state.statuses == expected.statuses
    assert state.belief.t == expected.belief.t and state.belief.t
    assert [s.start for s in state.timeline.segments] == [
        s.start for s in expected.timeline.segments
    ]
    assert state.bodies["robot"] == expected.bodies["robot"]
    assert replay.count_at(-1.0) == 0 and replay.count_at(1e9) == len(events)


def test_replay_at_the_end_shows_the_finished_run_and_its_camera_files(run_dir: Path) -> None:
    state = load_replay(run_dir).state_at(1e9)
    assert state.finished is not None
    assert state.cameras and all(f.path.is_file() for f in state.cameras.values())
    assert state.belief.assumed_type in ("A", "B")


def test_missing_or_empty_logs_are_reported(tmp_path: Path) -> None:
    with pytest.raises(ReplayError, match="no event log"):
        load_replay(tmp_path)
    (tmp_path / "events.jsonl").write_text("not json\n")
    with pytest.raises(ReplayError, match="empty"):
        load_replay(tmp_path)


def test_command_replay_of_a_missing_folder_fails_cleanly(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["dashboard", "--replay", str(tmp_path / "nope")]) == 2
    assert "no event log" in capsys.readouterr().err


def test_live_mode_without_the_runner_says_so(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "agr.app.runner", None)  # import fails as if absent
    assert main(["dashboard", "scenario.yaml"]) == 2
    err = capsys.readouterr().err
    assert "scenario runner" in err and "--replay" in err and "Traceback" not in err


def test_command_needs_something_to_show(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dashboard"]) == 2
    assert "SCENARIO" in capsys.readouterr().err
