"""``agr bench speed``: simulations per second, decision latency and peak memory.

Every planner given (``--planner``, any installed planner plugin; default ``pomcp``
and ``rage``) on the model each world file defines (``--world``; default the small
hotel and the workshop), the way a scenario run builds it (the workshop's timed model
with one box per part), at each budget (``--sims``) and thread count (``--threads``).
Decisions are taken along real episodes (plan, act on a world drawn from the model,
update), through the planner plugin's own interface, so the figures include what a
decision costs a robot: belief updates, subtree reuse and the plugin layer. Every
thread count of a (world, planner, budget) plans along the same episodes: the first
count's actions are replayed for the others, so the speed-up compares equal work.

Per row: simulations per wall second, per CPU second of the process (the per-core
rate) and the parallel speed-up over the same row at one thread; mean and p95
latency; the fraction of root visits kept from the previous decision (reuse). Peak
resident memory of one planner at ``--memory-sims`` is measured in a fresh process
per world and planner, so each figure is that planner's own. ``--world rocksample``
adds POMCP on RockSample(7, 8), the second domain.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from agr import _native
from agr.app.bench._table import render_table
from agr.app.commands import args as arg
from agr.plugins.api import PLANNER_GROUP, Budget, Planner, is_reference, load_planner
from agr.plugins.pomdp import Problem, deployed_problem
from agr.worlds.hotel import builtin_world

NAME = "speed"
HELP = "planner simulations/s, decision latency and peak memory on each world's model"

WORLDS = ("small_hotel", "workshop")
PLANNERS = ("pomcp", "rage")
ROCKSAMPLE = "rocksample"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--world",
        action="append",
        help="world file or built-in world (repeat; default: small_hotel and workshop; "
        "'rocksample' for RockSample(7, 8))",
    )
    parser.add_argument(
        "--planner",
        action="append",
        type=arg.plugin_name(PLANNER_GROUP),
        help="planner plugin (repeat; default: pomcp and rage)",
    )
    parser.add_argument(
        "--sims",
        type=arg.csv(arg.positive_int),
        default="1024,4096",
        help="budgets, comma-separated",
    )
    parser.add_argument(
        "--threads",
        type=arg.csv(arg.int_range(0, 256)),
        default="1,0",
        help="thread counts, comma-separated (0: all cores)",
    )
    parser.add_argument("--decisions", type=arg.positive_int, default=20, help="decisions per row")
    parser.add_argument(
        "--memory-sims", type=arg.positive_int, default=65536, help="budget of the memory run"
    )
    parser.add_argument(
        "--accuracy",
        type=arg.accuracy,
        default=None,
        help="sensor accuracy α (default: the world's)",
    )
    parser.add_argument("--seed", type=arg.seed, default=1)
    parser.add_argument("--no-memory", action="store_true", help="skip the memory runs")


@dataclass(frozen=True)
class Row:
    """What one (world, planner, budget, threads) measurement found."""

    world: str
    planner: str
    simulations: int
    threads: int
    decisions: int
    simulations_per_second: float
    simulations_per_cpu_second: float
    latency_ms_mean: float
    latency_ms_p95: float
    latency_ms_max: float
    update_ms_max: float  # the slowest belief update between two decisions
    reused_fraction: float


def _problem(world: str, accuracy: float | None) -> Problem:
    path = Path(world)
    if not path.exists() and not builtin_world(world).exists():
        raise arg.bad_argument(
            "--world", f"no world file '{world}'", "give a path, small_hotel or workshop"
        )
    return deployed_problem(world, accuracy)


def measure(
    problem: Problem,
    planner_name: str,
    simulations: int,
    threads: int,
    decisions: int,
    seed: int,
    script: list[int] | None = None,
) -> tuple[dict[str, Any], list[int]]:
    """Plan `decisions` times along episodes; throughput, latency and reuse figures.

    Returns the row's figures and the actions the episodes took. Given a ``script``
    (those of another row), the episodes take its actions instead of the planner's,
    so that every thread count plans from the same worlds: a decision's cost depends
    on its state (the first one, from the prior, costs about twice a later one), and
    rows along different episodes would compare different work.
    """
    model = problem.model
    planner: Planner = load_planner(planner_name)
    reference = is_reference(planner)
    budget = Budget(simulations=simulations, threads=threads or None)
    rng = _native.Rng(seed)
    latencies: list[float] = []
    updates: list[float] = []  # a robot waits for these too before its next decision
    taken: list[int] = []
    cpu = 0.0
    total_sims = 0
    reused: list[float] = []
    episode = 0
    while len(latencies) < decisions:
        planner.reset(problem, seed + episode, simulations)
        episode += 1
        world = model.sample_initial(rng)
        for _step in range(100):
            if reference:
                planner.set_truth(problem.true_state(world))  # type: ignore[attr-defined]
            wall, process = time.perf_counter(), time.process_time()
            decision = planner.plan(budget)
            latencies.append(time.perf_counter() - wall)
            cpu += time.process_time() - process
            total_sims += decision.simulations
            reused.append(float(decision.extra.get("reused_fraction", 0.0)))
            action = decision.action if script is None else script[len(taken)]
            taken.append(action)
            if len(latencies) >= decisions:
                break
            observation, _, terminal = model.step(world, action, rng)
            seen = problem.observation(action, observation)  # typed for the plugin
            wall = time.perf_counter()
            planner.update(seen.action, seen, terminal)
            updates.append(time.perf_counter() - wall)
            if terminal:
                break
    # the first decision has nothing to reuse
    reuse = statistics.fmean(reused[1:]) if len(reused) > 1 else 0.0
    return _row(simulations, latencies, total_sims, cpu, reuse, updates), taken


def _row(
    simulations: int,
    latencies: list[float],
    total_sims: int,
    cpu: float,
    reused: float,
    updates: list[float],
) -> dict[str, Any]:
    """One row of the table from the decisions' wall latencies, the CPU they took and
    the belief updates' wall times between them (a robot's decision cycle is both)."""
    seconds = sum(latencies)
    ordered = sorted(latencies)
    return {
        "simulations": simulations,
        "decisions": len(latencies),
        "simulations_per_second": total_sims / seconds if seconds > 0 else 0.0,
        "simulations_per_cpu_second": total_sims / cpu if cpu > 0 else 0.0,
        "latency_ms_mean": 1000 * statistics.fmean(latencies),
        "latency_ms_p95": 1000 * ordered[int(0.95 * (len(ordered) - 1))],
        "latency_ms_max": 1000 * ordered[-1],
        "update_ms_max": 1000 * max(updates, default=0.0),
        "reused_fraction": reused,
    }


def measure_rocksample(simulations: int, threads: int, decisions: int, seed: int) -> dict[str, Any]:
    """POMCP on RockSample(7, 8), natively (the second domain has no plugin)."""
    model = _native.RockSample(7, 8)
    params = _native.SearchParams()
    params.exploration, params.max_depth, params.threads = 20.0, 90, threads
    native = _native.RockSamplePlanner(model, params, seed)
    rng = _native.Rng(seed)
    latencies: list[float] = []
    updates: list[float] = []
    cpu = 0.0
    total_sims = 0
    while len(latencies) < decisions:
        native.reset(simulations)
        world = model.sample_initial(rng)
        for _step in range(100):
            process = time.process_time()
            d = native.plan(simulations)
            cpu += time.process_time() - process
            latencies.append(d["seconds"])
            total_sims += d["simulations"]
            if len(latencies) >= decisions:
                break
            observation, _, terminal = model.step(world, d["action"], rng)
            if terminal:
                break
            wall = time.perf_counter()
            kept = native.update(d["action"], observation)
            updates.append(time.perf_counter() - wall)
            if not kept:
                break
    return _row(simulations, latencies, total_sims, cpu, 0.0, updates)


def _peak_memory(world: str, planner: str, simulations: int, threads: int, seed: int) -> Any:
    """Baseline and peak resident memory (MB) of a fresh process running one planner."""
    command = [sys.executable, "-m", "agr.app.bench._memory", world, planner]
    done = subprocess.run(
        [*command, str(simulations), str(threads), str(seed)],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        return {"error": (done.stderr.strip().splitlines() or ["failed"])[-1]}
    return json.loads(done.stdout.strip().splitlines()[-1])


def run(args: argparse.Namespace) -> dict[str, Any]:
    budgets: list[int] = args.sims  # checked by the argument layer
    counts = list(dict.fromkeys(_native.resolve_threads(t) for t in args.threads))
    worlds = args.world or list(WORLDS)
    planners = args.planner or list(PLANNERS)
    rows: list[dict[str, Any]] = []
    memory: dict[str, Any] = {}
    for world in worlds:
        if world == ROCKSAMPLE:
            for sims in budgets:
                for threads in counts:
                    figures = measure_rocksample(sims, threads, args.decisions, args.seed)
                    rows.append({"world": world, "planner": "pomcp", "threads": threads, **figures})
            continue
        problem = _problem(world, args.accuracy)
        for planner in planners:
            for sims in budgets:
                script: list[int] | None = None  # the first count's actions, for the rest
                for threads in counts:
                    figures, taken = measure(
                        problem, planner, sims, threads, args.decisions, args.seed, script
                    )
                    script = script or taken
                    rows.append({"world": world, "planner": planner, "threads": threads, **figures})
            if not args.no_memory:
                key = f"{world}/{planner}"
                memory[key] = _peak_memory(world, planner, args.memory_sims, counts[-1], args.seed)
    for row in rows:
        single = next(
            (
                r
                for r in rows
                if (r["world"], r["planner"], r["simulations"], r["threads"])
                == (row["world"], row["planner"], row["simulations"], 1)
            ),
            None,
        )
        base = single["simulations_per_second"] if single else 0.0
        row["speedup"] = row["simulations_per_second"] / base if base > 0 else None
    return {
        "accuracy": args.accuracy,
        "cores": _native.resolve_threads(0),
        "rows": rows,
        "peak_memory_mb": memory,
        "memory_simulations": args.memory_sims,
        "memory_threads": counts[-1],
    }


def render(result: dict[str, Any]) -> str:
    table = render_table(
        [
            "world",
            "planner",
            "sims/decision",
            "threads",
            "sims/s",
            "sims/CPU s",
            "speed-up",
            "latency mean ms",
            "latency p95 ms",
            "latency max ms",
            "update max ms",
            "reused",
        ],
        [
            [
                r["world"],
                r["planner"],
                r["simulations"],
                r["threads"],
                f"{r['simulations_per_second']:,.0f}",
                f"{r['simulations_per_cpu_second']:,.0f}",
                "—" if r["speedup"] is None else f"{r['speedup']:.2f}×",
                f"{r['latency_ms_mean']:.2f}",
                f"{r['latency_ms_p95']:.2f}",
                f"{r['latency_ms_max']:.2f}",
                f"{r['update_ms_max']:.2f}",
                f"{r['reused_fraction']:.0%}",
            ]
            for r in result["rows"]
        ],
    )
    lines = [f"Planning speed ({result['cores']} cores on this machine)", table]
    if result["peak_memory_mb"]:
        lines.append(
            f"\nPeak resident memory at {result['memory_simulations']} sims/decision, "
            f"{result['memory_threads']} threads:"
        )
        for key, v in result["peak_memory_mb"].items():
            if "error" in v:
                lines.append(f"  {key:24s} failed: {v['error']}")
            else:
                lines.append(
                    f"  {key:24s} {v['peak_mb']:7.1f} MB peak "
                    f"({v['baseline_mb']:.1f} MB before planning)"
                )
    return "\n".join(lines)
