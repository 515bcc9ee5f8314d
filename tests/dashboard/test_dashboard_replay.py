"""Replaying a real run's folder, seeking from snapshots, and damaged logs.

Each damaged log (cut short, binary, wrong types, empty, not JSON) gives one clear
message and, where lines are usable, a replay of what is usable — never a traceback.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from recorded_run import RecordedRun

from agr.app import events as ev
from agr.app.cli import main
from agr.app.dashboard.replay import SNAPSHOT_EVERY, ReplayError, load_replay
from agr.app.dashboard.state import DashboardState


def _copy(recorded: RecordedRun, tmp_path: Path) -> Path:
    folder = tmp_path / "run"
    shutil.copytree(recorded.run_dir, folder)
    return folder


def test_seeking_from_a_snapshot_equals_folding_from_the_start(recorded: RecordedRun) -> None:
    replay = load_replay(recorded.run_dir)
    assert replay.problems == []
    assert replay.end_time == recorded.events[-1].t
    assert replay.world == recorded.first(ev.RunStarted).world
    assert len(recorded.events) > 2 * SNAPSHOT_EVERY  # the seeks below use snapshots
    for t in (0.0, 37.3, replay.end_time / 2, replay.end_time - 1.0, 1e9):
        state = replay.state_at(t)
        expected = DashboardState.from_events(
            [e for e in recorded.events if e.t <= t], recorded.run_dir
        )
        assert state.t == expected.t
        assert state.statuses == expected.statuses
        assert state.bodies == expected.bodies
        assert [d.t for d in state.decisions] == [d.t for d in expected.decisions]
        assert state.belief.t == expected.belief.t
        assert state.timeline.segments == expected.timeline.segments
    assert replay.count_at(-1.0) == 0 and replay.count_at(1e9) == len(recorded.events)
    # A seek leaves the snapshots untouched: seeking back gives the same state again.
    early = replay.state_at(10.0)
    replay.state_at(replay.end_time)
    assert replay.state_at(10.0).bodies == early.bodies


def test_replay_at_the_end_shows_the_finished_run_and_its_camera_files(
    recorded: RecordedRun,
) -> None:
    state = load_replay(recorded.run_dir).state_at(1e9)
    assert state.finished == recorded.summary
    assert state.cameras and all(f.path.is_file() for f in state.cameras.values())
    assert all(f.path.is_relative_to(recorded.run_dir.resolve()) for f in state.cameras.values())


def test_a_log_cut_short_replays_what_is_usable(recorded: RecordedRun, tmp_path: Path) -> None:
    folder = _copy(recorded, tmp_path)
    log = folder / "events.jsonl"
    data = log.read_bytes()
    log.write_bytes(data[: len(data) // 2 + 17])  # mid-line
    replay = load_replay(folder)
    assert len(replay.problems) == 1 and "cut short" in replay.problems[0]
    assert f"{log}:" in replay.problems[0]
    assert 0 < len(replay.events) < len(recorded.events)
    assert replay.state_at(1e9).decisions


def test_binary_bytes_and_wrong_types_skip_their_lines_only(
    recorded: RecordedRun, tmp_path: Path
) -> None:
    folder = _copy(recorded, tmp_path)
    log = folder / "events.jsonl"
    lines = log.read_bytes().splitlines(keepends=True)
    lines[5] = b"\xff\xfe\x00binary\x9c\n"
    lines[9] = b'{"kind": "belief", "t": "abc", "p_type": {}}\n'
    log.write_bytes(b"".join(lines))
    replay = load_replay(folder)
    assert len(replay.problems) == 2
    assert f"{log}:6:1: not UTF-8" in replay.problems[0]
    assert f"{log}:10:1: t: expected a number" in replay.problems[1]
    assert len(replay.events) == len(recorded.events) - 2


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "the event log is empty"),
        (b"not json\nneither this\n", "no usable event in 2 line(s); the first: "),
        (b"\x89PNG\r\n\x1a\n\x00\x00\xff", "no usable event"),
        (b'{"kind": "log", "t": "abc", "level": "info", "message": "x"}\n', "t: expected"),
    ],
)
def test_logs_with_nothing_usable_give_one_clear_message(
    tmp_path: Path, content: bytes, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "events.jsonl").write_bytes(content)
    with pytest.raises(ReplayError, match=message.replace("(", r"\(").replace(")", r"\)")):
        load_replay(tmp_path)
    assert main(["dashboard", "--replay", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "Traceback" not in err and "hint:" in err


def test_a_missing_folder_is_one_error_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["dashboard", "--replay", str(tmp_path / "nope")]) == 2
    assert "no event log" in capsys.readouterr().err


def test_bad_ports_and_speeds_are_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["dashboard", "--port", "-1"]) == 2
    err = capsys.readouterr().err
    assert "--port" in err and "-1" in err
    assert main(["dashboard", "--speed", "-2"]) == 2
    assert "--speed" in capsys.readouterr().err
