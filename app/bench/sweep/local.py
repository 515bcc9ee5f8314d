"""The local backend: a pool of worker processes on this machine (the default).

Unlike ``multiprocessing.Pool``, the pool watches each item: an item that runs past
the timeout has its worker killed and is reported failed, and an item whose worker
dies (a segfault, the OOM killer, ``kill -9``) runs again on a fresh worker, up to
``max_retries`` times, before it is reported failed. The other items go on.
"""

from __future__ import annotations

import multiprocessing
import time
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from typing import Any

from .backend import Limits, OnNote, OnOutcome, outcome_from
from .items import WorkItem, failed


def _serve(conn: Connection) -> None:
    """A worker process: run the items it is sent until told to stop.

    Ctrl-C reaches every process of the terminal's group; the driver handles it (it
    journals what finished and kills the workers), so a worker ignores it rather than
    print a traceback of its own.
    """
    import signal

    from .worker import execute

    signal.signal(signal.SIGINT, signal.SIG_IGN)

    while True:
        try:
            job = conn.recv()
        except (EOFError, KeyboardInterrupt):
            return
        if job is None:
            return
        task, params, key, keep_dir, files = job
        conn.send(execute(task, params, key, keep_dir, files))


@dataclass
class _Slot:
    process: BaseProcess
    conn: Connection
    item: WorkItem | None = None
    started: float = 0.0


class LocalBackend:
    """``--backend local``: ``jobs`` worker processes (spawned, so nothing leaks in)."""

    name = "local"

    def __init__(self, limits: Limits) -> None:
        self.limits = limits
        self._context = multiprocessing.get_context("spawn")
        self._slots = 0

    def describe(self) -> dict[str, Any]:
        return {"backend": self.name, "jobs": self.limits.jobs, "slots": self._slots}

    def _start(self) -> _Slot:
        parent, child = self._context.Pipe()
        process = self._context.Process(target=_serve, args=(child,), daemon=True)
        process.start()
        child.close()
        return _Slot(process, parent)

    @staticmethod
    def _stop(slot: _Slot, kill: bool) -> None:
        if kill:
            slot.process.kill()
        else:
            try:
                slot.conn.send(None)
            except (BrokenPipeError, OSError):
                slot.process.kill()
        slot.process.join(timeout=5)
        if slot.process.is_alive():
            slot.process.kill()
            slot.process.join()
        slot.conn.close()

    def run(
        self,
        items: Sequence[WorkItem],
        keep_dir: str | None,
        on_outcome: OnOutcome,
        on_note: OnNote,
        working_dir: str | None = None,
    ) -> None:
        queue: deque[WorkItem] = deque(items)
        attempts: dict[str, int] = {}
        slots = [self._start() for _ in range(min(self.limits.jobs, len(items)))]
        self._slots = len(slots)
        timeout = self.limits.timeout

        def assign(slot: _Slot) -> None:
            if not queue:
                return
            item = queue.popleft()
            attempts[item.key] = attempts.get(item.key, 0) + 1
            slot.item, slot.started = item, time.monotonic()
            slot.conn.send((item.task, dict(item.params), item.key, keep_dir, working_dir))

        try:
            for slot in slots:
                assign(slot)
            while any(slot.item is not None for slot in slots):
                busy = [slot for slot in slots if slot.item is not None]
                wait_for: float | None = None
                if timeout is not None:
                    now = time.monotonic()
                    wait_for = max(0.0, min(s.started + timeout - now for s in busy))
                ready = wait([s.conn for s in busy] + [s.process.sentinel for s in busy], wait_for)
                for index, slot in enumerate(slots):
                    item = slot.item
                    if item is None:
                        continue
                    if slot.conn in ready:
                        try:
                            reply = slot.conn.recv()
                        except (EOFError, OSError):
                            reply = None
                        if reply is not None:
                            slot.item = None
                            on_outcome(outcome_from(item, reply))
                            assign(slot)
                            continue
                    if slot.process.sentinel in ready or not slot.process.is_alive():
                        slot.process.join(timeout=5)  # the pipe closes before the exit code is set
                        code = slot.process.exitcode
                        self._stop(slot, kill=True)
                        slots[index] = slot = self._start()
                        if attempts[item.key] <= self.limits.max_retries:
                            on_note(f"worker died (exit code {code}) on {item.key}: retrying")
                            queue.appendleft(item)
                        else:
                            on_outcome(
                                failed(
                                    item,
                                    f"worker died (exit code {code}) on each of "
                                    f"{attempts[item.key]} attempts",
                                )
                            )
                        assign(slot)
                    elif timeout is not None and time.monotonic() - slot.started >= timeout:
                        self._stop(slot, kill=True)
                        slots[index] = slot = self._start()
                        on_outcome(failed(item, f"timed out after {timeout:g} s", timeout))
                        assign(slot)
        finally:
            for slot in slots:
                self._stop(slot, kill=slot.item is not None)
