"""The CPU time a piece of the tick thread's work took, net of the VM's steal.

Why: the tick budget (50 ms of CPU a tick) is checked on the thread's CPU clock, so
that a tick waiting for a core on a busy machine is not blamed. But on a virtual
machine whose host takes the virtual CPU away (steal time), the guest kernel keeps
charging the thread that was running: a fixed 1.3 ms piece of Python work measured
61 and 96 ms of thread CPU time in 5 263 tries while this 2-core machine was fully
loaded, with 1.2 s of steal in those 38 s. Those spikes landed in ticks of every
kind (a decision's poll, its task start, a skill's start) and failed the tick tests
at random. The work figure subtracts the steal the kernel counted meanwhile (all
CPUs, in clock ticks of 10 ms): it never exceeds the CPU figure, and may undercount a
tick during which another CPU was stolen from, so both figures are reported.
"""

from __future__ import annotations

import os
import time

_TICKS_PER_SECOND = float(os.sysconf("SC_CLK_TCK")) if hasattr(os, "sysconf") else 100.0
_STAT = "/proc/stat"


def steal_seconds() -> float:
    """Seconds of steal time the kernel has counted since boot (0.0 where unknown)."""
    try:
        with open(_STAT, "rb") as f:
            fields = f.readline().split()  # cpu user nice system idle iowait irq softirq steal
        return int(fields[8]) / _TICKS_PER_SECOND
    except (OSError, IndexError, ValueError):
        return 0.0


class WorkTimer:
    """Started at construction; ``stop()`` gives (CPU seconds, work seconds) since."""

    __slots__ = ("_cpu", "_steal")

    def __init__(self) -> None:
        self._steal = steal_seconds()
        self._cpu = time.thread_time()

    def stop(self) -> tuple[float, float]:
        cpu = time.thread_time() - self._cpu
        return cpu, max(0.0, cpu - (steal_seconds() - self._steal))
