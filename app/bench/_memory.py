"""Peak memory of one planner, measured in a fresh interpreter.

Run as ``python -m agr.app.bench._memory WORLD PLANNER SIMS THREADS SEED``: it loads
the world's model and the planner plugin, records the resident set before planning,
plays a few decisions at SIMS simulations each on THREADS threads and prints
``{"baseline_mb", "peak_mb"}``.
"""

from __future__ import annotations

import json
import sys


def _status_mb(field: str) -> float:
    """A memory figure of this process from /proc (VmRSS now, VmHWM the peak).

    getrusage's ru_maxrss is no use here: Linux carries the parent's peak across exec.
    """
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    raise RuntimeError(f"{field} not found in /proc/self/status")


def main(argv: list[str]) -> None:
    world, planner, sims, threads, seed = argv[0], argv[1], int(argv[2]), int(argv[3]), int(argv[4])
    from agr.app.bench.speed import measure, measure_rocksample
    from agr.plugins.pomdp import deployed_problem

    if world == "rocksample":
        baseline = _status_mb("VmRSS")
        measure_rocksample(sims, threads, 3, seed)
    else:
        problem = deployed_problem(world)
        baseline = _status_mb("VmRSS")
        measure(problem, planner, sims, threads, 3, seed)
    peak = _status_mb("VmHWM")
    print(json.dumps({"baseline_mb": baseline, "peak_mb": peak}))


if __name__ == "__main__":
    main(sys.argv[1:])
