"""Work a tree leaf must not do inside a tick: camera renders and the perception behind them.

py_trees asks a behaviour's ``update()`` to be non-blocking, and no tick of the tree may
take more than 50 ms; a pybullet camera render takes 30-300 ms. A leaf therefore hands
such work to the run's :class:`OffTick` queue (:func:`off_tick`) and returns RUNNING
until its :class:`Job` is done.

The runner does the queued work right after the tick that asked for it, on its own
thread: pybullet is not thread-safe, so every pybullet call stays on the thread that
steps the physics. Meanwhile it holds the simulation clock and then ticks the tree again
at the same simulated time, so the leaf sees its result at the instant it asked for it.
How long the work took in wall time never moves simulated time: a run under a fixed
planning ``charge`` stays bit-reproducible.

Without a runner (a leaf built by a unit test) :func:`off_tick` gives an inline queue
that does the work at once, inside the caller.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Generic, TypeVar

from agr.app.tree.context import BuildContext

T = TypeVar("T")

SERVICE = "off_tick"
"""The build-context service under which the runner installs its :class:`OffTick`."""


class Job(Generic[T]):
    """One piece of work handed to the runner: done once it ran (or was cancelled)."""

    def __init__(self, what: str, work: Callable[[], T]) -> None:
        self.what = what
        """What the work is, for error messages (``find_box: classify the box``)."""
        self._work: Callable[[], T] | None = work
        self._result: T | None = None
        self._error: BaseException | None = None
        self.done = False
        self.cancelled = False

    def run(self) -> None:
        """Do the work (the runner calls this between ticks); a cancelled job does nothing."""
        work, self._work = self._work, None
        if work is None:
            return
        try:
            self._result = work()
        except BaseException as exc:  # handed to the leaf, which raises it in its tick
            self._error = exc
        finally:
            self.done = True

    def cancel(self) -> None:
        """Drop work that has not run yet (the leaf was stopped from above)."""
        if not self.done:
            self._work = None
            self.cancelled = self.done = True

    def result(self) -> T:
        """The work's result; its exception is raised here, in the leaf's tick, as if the
        leaf had done the work itself (the run then fails with it, as before)."""
        if not self.done or self.cancelled:
            raise RuntimeError(f"{self.what}: the result was read before the work ran")
        if self._error is not None:
            raise self._error
        return self._result  # type: ignore[return-value]


class OffTick:
    """The run's queue of work for between ticks (one per run, on the runner thread).

    ``inline``: do each job at once when it is submitted (no runner to do it later).
    """

    def __init__(self, *, inline: bool = False) -> None:
        self.inline = inline
        self._jobs: list[Job[Any]] = []
        self.jobs_run = 0
        """Jobs done so far (the run's count of renders and inferences moved off the tick)."""

    def submit(self, what: str, work: Callable[[], T]) -> Job[T]:
        """Queue ``work``; the leaf keeps the job and returns RUNNING until it is done."""
        job = Job(what, work)
        if self.inline:
            self._run(job)
        else:
            self._jobs.append(job)
        return job

    @property
    def pending(self) -> bool:
        """Whether work is waiting (the runner then does it before the clock steps on);
        cancelled jobs are dropped here."""
        self._jobs = [job for job in self._jobs if not job.done]
        return bool(self._jobs)

    def run_pending(self) -> None:
        """Do every queued job, in the order they were submitted (the runner, between
        ticks). A job that queues another has it done in the same call."""
        while self._jobs:
            self._run(self._jobs.pop(0))

    def _run(self, job: Job[Any]) -> None:
        if not job.done:
            job.run()
            self.jobs_run += 1


def off_tick(ctx: BuildContext) -> OffTick:
    """The run's off-tick queue; an inline one when no runner installed a queue."""
    queue = ctx.services.get(SERVICE)
    if isinstance(queue, OffTick):
        return queue
    inline = OffTick(inline=True)
    ctx.services[SERVICE] = inline
    return inline
