"""The tick thread's work figure: CPU time less the steal the kernel counted."""

from __future__ import annotations

from pathlib import Path

import pytest

from agr.app import workclock


def stat_file(path: Path, steal_ticks: int) -> None:
    path.write_text(
        f"cpu  3170461 19421 155941 1230009 9730 0 3551 {steal_ticks} 0 0\n"
        "cpu0 1 2 3 4 5 6 7 8 0 0\n"
    )


def busy(seconds: float) -> None:
    import time

    end = time.thread_time() + seconds
    while time.thread_time() < end:
        pass


@pytest.fixture
def stat(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A stand-in for /proc/stat that the test writes the steal counter into."""
    path = tmp_path / "stat"
    monkeypatch.setattr(workclock, "_STAT", str(path))
    return path


def test_the_work_figure_subtracts_the_steal_counted_meanwhile(stat: Path) -> None:
    stat_file(stat, 1000)
    assert workclock.steal_seconds() == pytest.approx(1000 / workclock._TICKS_PER_SECOND)
    timer = workclock.WorkTimer()
    busy(0.05)
    stat_file(stat, 1000 + round(0.03 * workclock._TICKS_PER_SECOND))  # 30 ms stolen
    cpu, work = timer.stop()
    assert cpu >= 0.05
    assert work == pytest.approx(cpu - 0.03, abs=1e-6)


def test_more_steal_than_cpu_time_is_no_work_and_no_stat_file_is_no_steal(
    stat: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    stat_file(stat, 0)
    timer = workclock.WorkTimer()
    stat_file(stat, 10 * round(workclock._TICKS_PER_SECOND))  # another CPU's 10 s
    assert timer.stop()[1] == 0.0
    monkeypatch.setattr(workclock, "_STAT", str(stat.with_name("missing")))
    assert workclock.steal_seconds() == 0.0
    timer = workclock.WorkTimer()
    busy(0.01)
    cpu, work = timer.stop()
    assert work == cpu >= 0.01
