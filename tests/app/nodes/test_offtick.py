"""The off-tick queue: work runs when the runner says, in order, once; a cancelled job
never runs; a failure reaches the leaf that asked for the work."""

from __future__ import annotations

import pytest

from agr.app.nodes.offtick import OffTick, off_tick
from agr.app.tree.context import BuildContext


def test_work_waits_for_the_runner_and_runs_in_order_once() -> None:
    queue, done = OffTick(), []
    first = queue.submit("first", lambda: done.append(1) or "one")
    second = queue.submit("second", lambda: done.append(2) or "two")
    assert queue.pending and not first.done and done == []
    queue.run_pending()
    assert (first.result(), second.result(), done) == ("one", "two", [1, 2])
    assert not queue.pending and queue.jobs_run == 2
    queue.run_pending()
    assert done == [1, 2]


def test_a_cancelled_job_never_runs() -> None:
    queue, done = OffTick(), []
    job = queue.submit("render", lambda: done.append("rendered"))
    job.cancel()
    assert not queue.pending  # nothing left to hold the clock for
    queue.run_pending()
    assert done == [] and job.cancelled and queue.jobs_run == 0
    with pytest.raises(RuntimeError, match="before the work ran"):
        job.result()


def test_a_failure_is_raised_where_the_result_is_read() -> None:
    queue = OffTick()

    def broken() -> None:
        raise OSError("camera unplugged")

    job = queue.submit("render", broken)
    queue.run_pending()  # the runner itself goes on
    assert job.done
    with pytest.raises(OSError, match="camera unplugged"):
        job.result()


def test_without_a_runner_the_work_is_done_at_once() -> None:
    ctx = BuildContext()
    job = off_tick(ctx).submit("render", lambda: 42)
    assert job.done and job.result() == 42 and off_tick(ctx) is off_tick(ctx)
