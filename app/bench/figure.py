"""``agr bench figure``: the published sensor-noise experiment (spec §9).

Planners × sensor accuracies × simulation budgets × episodes on the small hotel. Each
work item is a batch of ``--chunk`` episode seeds of one point, run by the sweep
backend (``--backend local`` or ``ray``, see :mod:`agr.app.bench.sweep`); every
finished batch is journaled in ``--out``/``chunks.jsonl`` and ``--resume`` picks up
where an interrupted run stopped. Writes ``figure.csv`` (one row per planner,
accuracy and budget) and ``figure.png`` (semilog x, mean ± standard error).

``pomcp`` and ``rage`` run whole episodes natively; any other installed planner
plugin (``--planners NAME``) plays the same episodes through the plugin API. Every
planner sees the same episode seeds (common random numbers).
"""

from __future__ import annotations

import argparse
import csv
import math
import time
from collections import defaultdict
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from agr.app.bench._table import render_failures, render_table
from agr.app.bench.sweep import (
    SweepReport,
    UsageError,
    WorkItem,
    add_sweep_arguments,
    parse_list,
    run_sweep,
    sweep_options,
)
from agr.app.bench.sweep.worker import ItemContext
from agr.app.commands import args as arg

NAME = "figure"
HELP = "the published experiment: return vs. simulations per planner and accuracy"

NATIVE = {"pomcp": (False, False), "rage": (True, True)}
"""Planners run natively, whole episodes at once: (shaping, goal-driven rollouts)."""

TASK = "agr.app.bench.figure:run_chunk"
TIMING_FIELDS = ("seconds_per_episode",)
"""Columns of the CSV that measure the machine, not the planner."""


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--planners", default="pomcp,rage", help="comma-separated plugin names")
    parser.add_argument("--accuracies", default="0.5,0.85", help="comma-separated α values")
    parser.add_argument("--sims", default="16,64,256,1024", help="simulations per decision")
    parser.add_argument("--runs", type=arg.positive_int, default=20, help="episodes per point")
    parser.add_argument("--seed", type=arg.seed, default=1, help="base of the episode seeds")
    parser.add_argument("--chunk", type=arg.positive_int, default=10, help="episodes per work item")
    parser.add_argument("--world", default="small_hotel", help="world file or built-in name")
    parser.add_argument(
        "--threads", type=int, default=1, help="search threads per decision (root-parallel)"
    )
    add_sweep_arguments(parser, out="bench-out/figure")


def episode_seeds(seed: int, first: int, count: int) -> list[int]:
    return [seed * 1_000_003 + i for i in range(first, first + count)]


def _plugin_episodes(
    name: str, problem: Any, simulations: int, seeds: list[int], threads: int = 1
) -> list[dict[str, Any]]:
    """Episodes of an installed planner plugin against the model (spec §9's loop).

    A reference planner (``reference = True``, e.g. ``omniscient``) is shown the true
    world before every plan, as the decision node does.
    """
    from agr import _native
    from agr.plugins.api import Budget, is_reference, load_planner

    budget = Budget(simulations=simulations, threads=threads)
    out = []
    for seed in seeds:
        started = time.perf_counter()
        planner = load_planner(name)
        planner.reset(problem, seed, particles=simulations)
        rng = _native.Rng(seed * 7919 + 1)
        world = problem.model.sample_initial(rng)
        total = undiscounted = 0.0
        discount, steps, terminal = 1.0, 0, False
        for _ in range(problem.hotel.model.horizon):
            if is_reference(planner):
                planner.set_truth(problem.true_state(world))  # type: ignore[attr-defined]
            decision = planner.plan(budget)
            observation, reward, terminal = problem.model.step(world, decision.action, rng)
            total += discount * reward
            undiscounted += reward
            discount *= problem.model.discount(decision.action)
            steps += 1
            seen = problem.observation(decision.action, observation)  # typed for the plugin
            planner.update(seen.action, seen, terminal)
            if terminal:
                break
        out.append(
            {
                "discounted_return": total,
                "undiscounted_return": undiscounted,
                "terminated": terminal,
                "steps": steps,
                "seconds": time.perf_counter() - started,
            }
        )
    return out


def run_chunk(params: Mapping[str, Any], context: ItemContext) -> dict[str, Any]:
    """Work item: ``count`` episodes of one planner, accuracy and budget."""
    from agr import _native
    from agr.plugins.pomdp import load_problem

    problem = load_problem(params["world"], accuracy=params["accuracy"])
    seeds = episode_seeds(params["seed"], params["first"], params["count"])
    planner = params["planner"]
    if planner in NATIVE:
        search = _native.SearchParams()
        search.shaping, search.pgs_rollouts = NATIVE[planner]
        search.threads = int(params.get("threads", 1))
        episodes = _native.run_agr_episodes(
            problem.model, search, params["simulations"], 0.0, seeds, problem.hotel.model.horizon
        )
    else:
        threads = int(params.get("threads", 1))
        episodes = _plugin_episodes(planner, problem, params["simulations"], seeds, threads)
    return {"episodes": list(episodes)}


def summarise(rows: list[tuple[dict[str, Any], dict[str, Any]]]) -> list[dict[str, Any]]:
    """One row per planner, accuracy and budget: mean ± s.e. and the rest of §9."""
    cells: dict[tuple[str, float, int], list[dict[str, Any]]] = defaultdict(list)
    for params, result in rows:
        key = (params["planner"], params["accuracy"], params["simulations"])
        cells[key].extend(result["episodes"])
    out = []
    for (planner, accuracy, sims), episodes in sorted(cells.items()):
        returns = [e["discounted_return"] for e in episodes]
        n = len(returns)
        mean = sum(returns) / n
        var = sum((r - mean) ** 2 for r in returns) / (n - 1) if n > 1 else 0.0
        out.append(
            {
                "planner": planner,
                "accuracy": accuracy,
                "simulations": sims,
                "episodes": n,
                "mean": mean,
                "standard_error": math.sqrt(var / n),
                "undiscounted_mean": sum(e["undiscounted_return"] for e in episodes) / n,
                "seconds_per_episode": sum(e["seconds"] for e in episodes) / n,
                "terminated": sum(1 for e in episodes if e["terminated"]),
                "mean_steps": sum(e["steps"] for e in episodes) / n,
            }
        )
    return out


def plot(summary: list[dict[str, Any]], path: Path) -> None:
    """The paper's figure: return vs. simulations (log scale), one line per series."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    series: dict[tuple[str, float], list[dict[str, Any]]] = defaultdict(list)
    for row in summary:
        series[(row["planner"], row["accuracy"])].append(row)
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    for (planner, accuracy), rows in sorted(series.items()):
        rows.sort(key=lambda r: r["simulations"])
        xs = [r["simulations"] for r in rows]
        ys = [r["mean"] for r in rows]
        es = [r["standard_error"] for r in rows]
        style = "-" if planner == "rage" else "--"
        ax.errorbar(
            xs, ys, yerr=es, fmt=style + "o", ms=3, capsize=2, label=f"{planner} α={accuracy}"
        )
    ax.set_xscale("log", base=2)
    ax.set_xlabel("simulations per decision")
    ax.set_ylabel("discounted return (mean ± s.e.)")
    ax.set_title("Small hotel: return vs. planning budget")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def check_planners(names: list[str]) -> None:
    """Every name is an installed planner plugin (one clear error otherwise)."""
    from agr.plugins.api import PLANNER_GROUP, load_plugin

    for name in names:
        if name not in NATIVE:
            load_plugin(PLANNER_GROUP, name)  # PluginError: unknown, with the installed ones


def work_items(args: argparse.Namespace) -> list[WorkItem]:
    """The chunks of the experiment, from the parsed flags."""
    planners = parse_list(args.planners, str, "--planners")
    check_planners(planners)
    accuracies = parse_list(args.accuracies, float, "--accuracies")
    for a in accuracies:
        if not 0.5 <= a <= 1.0:
            raise UsageError(f"--accuracies: {a} is outside [0.5, 1]", "α is a probability ≥ 0.5")
    budgets = parse_list(args.sims, int, "--sims")
    if min(budgets) < 1 or args.runs < 1 or args.chunk < 1 or args.threads < 1:
        raise UsageError("--sims, --runs, --chunk and --threads must be positive")
    threads = "" if args.threads == 1 else f"|t{args.threads}"
    return [
        WorkItem(
            key=f"{p}|{a}|{s}|{first}|{args.seed}{threads}",
            task=TASK,
            params={
                "planner": p,
                "accuracy": a,
                "simulations": s,
                "first": first,
                "count": min(args.chunk, args.runs - first),
                "seed": args.seed,
                "world": args.world,
                "threads": args.threads,
            },
            cost=s * min(args.chunk, args.runs - first) * (3 if p == "rage" else 1),
        )
        for p in planners
        for a in accuracies
        for s in budgets
        for first in range(0, args.runs, args.chunk)
    ]


def run(args: argparse.Namespace) -> dict[str, Any]:
    items = work_items(args)
    options = sweep_options(args)
    out = Path(args.out)
    report: SweepReport = run_sweep(items, options, out, label="figure")
    summary = summarise(report.results())
    csv_path = out / "figure.csv"
    png_path = out / "figure.png"
    if summary:
        with csv_path.open("w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=list(summary[0]))
            writer.writeheader()
            writer.writerows(summary)
        plot(summary, png_path)
    return {
        "rows": summary,
        "csv": str(csv_path),
        "png": str(png_path),
        "sweep": report.to_json(),
        "wall_seconds": report.wall_seconds,
    }


def render(result: dict[str, Any]) -> str:
    table = render_table(
        ["planner", "α", "sims", "mean ± s.e.", "undiscounted", "s/episode", "terminated"],
        [
            [
                r["planner"],
                r["accuracy"],
                r["simulations"],
                f"{r['mean']:8.2f} ± {r['standard_error']:.2f}",
                f"{r['undiscounted_mean']:.2f}",
                f"{r['seconds_per_episode']:.3f}",
                f"{r['terminated']}/{r['episodes']}",
            ]
            for r in result["rows"]
        ],
    )
    lines = [table, ""]
    lines += [render_failures(result["sweep"])] if result["sweep"]["failed"] else []
    lines.append(f"wrote {result['csv']} and {result['png']}")
    return "\n".join(line for line in lines)
