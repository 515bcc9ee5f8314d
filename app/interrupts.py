"""Ending a run cleanly on SIGINT and SIGTERM, and at once on a second signal.

The first signal asks the run to stop at its next simulation step (it then logs
"interrupted at t = … s" and writes a partial summary marked interrupted). If the run
has not ended ``grace`` seconds later (a plugin that never returns), or when a second
signal comes, the run folder is closed from here and the process leaves with
``os._exit``: no interpreter shutdown, so no native thread is torn down mid-flight
("terminate called without an active exception") and nothing waits on a stuck thread.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager, suppress
from dataclasses import dataclass, field
from types import FrameType
from typing import Any, Protocol

GRACE_SECONDS = 10.0
HANDLED = (signal.SIGINT, signal.SIGTERM)


def exit_code(signum: int) -> int:
    """The shell's status for a process ended by ``signum``: 130 for SIGINT, 143 for SIGTERM."""
    return 128 + signum


class Interruptible(Protocol):
    """What the guard needs of a run (:class:`agr.app.runner.ScenarioRun` has it)."""

    def interrupt(self, why: str) -> None: ...

    def write_partial(self, why: str) -> None: ...


@dataclass
class InterruptGuard:
    """Turns SIGINT / SIGTERM into a clean end of ``run``; see the module docstring."""

    run: Interruptible
    grace: float = GRACE_SECONDS
    say: Callable[[str], None] = field(default=lambda line: print(line, file=sys.stderr))
    signum: int | None = None
    _timer: threading.Timer | None = None
    _lock: threading.Lock = field(default_factory=threading.Lock)

    @property
    def code(self) -> int | None:
        """The exit status the command should return (None: no signal came)."""
        return None if self.signum is None else exit_code(self.signum)

    def handle(self, signum: int, frame: FrameType | None = None) -> None:
        name = signal.Signals(signum).name
        if self.signum is None:
            self.signum = signum
            self.say(f"{name}: stopping the run (again to stop at once)")
            self.run.interrupt(name)
            self._timer = threading.Timer(self.grace, self.force, args=(f"{name}, run stuck",))
            self._timer.daemon = True
            self._timer.start()
        else:
            self.force(f"second {name}")

    def force(self, why: str) -> None:
        """Close the run folder and leave now (a second signal, or the grace ran out)."""
        with self._lock:  # the timer and a second signal may race; one of them exits
            try:
                self.run.write_partial(why)
                self.say(f"{why}: stopped at once; the run folder is closed")
            finally:
                for stream in (sys.stdout, sys.stderr):
                    with suppress(OSError, ValueError):
                        stream.flush()
                os._exit(exit_code(self.signum or signal.SIGINT))

    def cancel(self) -> None:
        if self._timer is not None:
            self._timer.cancel()


@contextmanager
def interrupt_guard(run: Interruptible, grace: float = GRACE_SECONDS) -> Iterator[InterruptGuard]:
    """Install the guard's handlers for SIGINT and SIGTERM while the block runs.

    Only the main thread may install handlers; elsewhere the guard is inert.
    """
    guard = InterruptGuard(run, grace)
    if threading.current_thread() is not threading.main_thread():
        yield guard
        return
    previous: dict[signal.Signals, Any] = {sig: signal.getsignal(sig) for sig in HANDLED}
    for sig in HANDLED:
        signal.signal(sig, guard.handle)
    try:
        yield guard
    finally:
        guard.cancel()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
