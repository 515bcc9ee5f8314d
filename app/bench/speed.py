"""``agr bench speed``: simulations per second, decision latency and peak memory.

POMCP and RAGE on the small hotel, and POMCP on RockSample(7, 8), single thread, at
the budgets given by ``--sims`` (default 1024 and 4096 simulations per decision).
Decisions are taken along real episodes (plan, act, update), so the figures include
belief updates' effect on the tree and particle sets. Peak resident memory of one
planner at ``--memory-sims`` (default 65 536) simulations per decision is measured in
a fresh process per planner, so each figure is that planner's own.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
from typing import Any

from agr import _native
from agr.app.bench._table import render_table
from agr.app.commands import args as arg
from agr.plugins.pomdp import load_problem

NAME = "speed"
HELP = "planner simulations/s, decision latency and peak memory"

PLANNERS = ("pomcp", "rage", "rocksample-pomcp")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--sims",
        type=arg.csv(arg.positive_int),
        default="1024,4096",
        help="budgets, comma-separated",
    )
    parser.add_argument("--decisions", type=arg.positive_int, default=60, help="per budget")
    parser.add_argument(
        "--memory-sims", type=arg.positive_int, default=65536, help="budget of the memory run"
    )
    parser.add_argument("--accuracy", type=arg.accuracy, default=0.85, help="sensor accuracy α")
    parser.add_argument("--seed", type=arg.seed, default=1)
    parser.add_argument("--no-memory", action="store_true", help="skip the memory runs")


def _params(planner: str) -> _native.SearchParams:
    params = _native.SearchParams()
    if planner == "rage":
        params.shaping = True
        params.pgs_rollouts = True
    if planner == "rocksample-pomcp":
        params.exploration = 20.0
        params.max_depth = 90
    return params


def measure(
    planner: str, simulations: int, decisions: int, accuracy: float, seed: int
) -> dict[str, Any]:
    """Plan `decisions` times along episodes; returns throughput and latency figures."""
    rng = _native.Rng(seed)
    model: Any
    native: Any
    if planner == "rocksample-pomcp":
        model = _native.RockSample(7, 8)
        native = _native.RockSamplePlanner(model, _params(planner), seed)
    else:
        model = load_problem("small_hotel", accuracy=accuracy).model
        native = _native.AgrPlanner(model, _params(planner), seed)
    latencies: list[float] = []
    total_sims = 0
    while len(latencies) < decisions:
        native.reset(simulations)
        world = model.sample_initial(rng)
        for _step in range(100):
            d = native.plan(simulations)
            latencies.append(d["seconds"])
            total_sims += d["simulations"]
            if len(latencies) >= decisions:
                break
            observation, _, terminal = model.step(world, d["action"], rng)
            if terminal or not native.update(d["action"], observation):
                break
    seconds = sum(latencies)
    ordered = sorted(latencies)
    return {
        "planner": planner,
        "simulations": simulations,
        "decisions": len(latencies),
        "simulations_per_second": total_sims / seconds if seconds > 0 else 0.0,
        "latency_ms_mean": 1000 * statistics.fmean(latencies),
        "latency_ms_p95": 1000 * ordered[int(0.95 * (len(ordered) - 1))],
    }


def _peak_memory(planner: str, simulations: int, accuracy: float, seed: int) -> dict[str, float]:
    """Baseline and peak resident memory (MB) of a fresh process running one planner."""
    command = [sys.executable, "-m", "agr.app.bench._memory", planner, str(simulations)]
    done = subprocess.run(
        [*command, str(accuracy), str(seed)], capture_output=True, text=True, check=True
    )
    figures: dict[str, float] = json.loads(done.stdout.strip().splitlines()[-1])
    return figures


def run(args: argparse.Namespace) -> dict[str, Any]:
    budgets: list[int] = args.sims  # checked by the argument layer
    rows = [
        measure(planner, sims, args.decisions, args.accuracy, args.seed)
        for planner in PLANNERS
        for sims in budgets
    ]
    memory: dict[str, dict[str, float]] = {}
    if not args.no_memory:
        for planner in PLANNERS:
            memory[planner] = _peak_memory(planner, args.memory_sims, args.accuracy, args.seed)
    return {
        "accuracy": args.accuracy,
        "rows": rows,
        "peak_memory_mb": memory,
        "memory_simulations": args.memory_sims,
    }


def render(result: dict[str, Any]) -> str:
    table = render_table(
        ["planner", "sims/decision", "sims/s", "latency mean ms", "latency p95 ms"],
        [
            [
                r["planner"],
                r["simulations"],
                f"{r['simulations_per_second']:,.0f}",
                f"{r['latency_ms_mean']:.2f}",
                f"{r['latency_ms_p95']:.2f}",
            ]
            for r in result["rows"]
        ],
    )
    lines = [f"Single-thread planning speed (small hotel, α = {result['accuracy']})", table]
    if result["peak_memory_mb"]:
        lines.append(f"\nPeak resident memory at {result['memory_simulations']} sims/decision:")
        lines.extend(
            f"  {k:18s} {v['peak_mb']:7.1f} MB peak ({v['baseline_mb']:.1f} MB before planning)"
            for k, v in result["peak_memory_mb"].items()
        )
    return "\n".join(lines)
