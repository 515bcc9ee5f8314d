"""``agr bench figure``: the published sensor-noise experiment (spec §9).

Planners × sensor accuracies × simulation budgets × episodes on the small hotel.
Episodes run natively in batches of ``--chunk`` seeds, spread over ``--jobs`` worker
processes; every finished batch is appended to ``chunks.jsonl`` in ``--out``, so an
interrupted run picks up where it stopped when started again with the same flags.
Writes ``figure.csv`` (one row per planner, accuracy and budget) and ``figure.png``
(semilog x, mean ± standard error, one line per planner and accuracy).

Every planner sees the same episode seeds, so the environments they face are the
same (common random numbers), which sharpens the comparison.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import multiprocessing
import sys
import time
from collections import defaultdict
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from agr import _native
from agr.app.bench._table import render_table
from agr.app.commands import args as arg
from agr.app.pomdp import load_problem

NAME = "figure"
HELP = "the published experiment: return vs. simulations per planner and accuracy"

PLANNER_PARAMS = {"pomcp": (False, False), "rage": (True, True)}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    planners = arg.csv(arg.one_of(sorted(PLANNER_PARAMS), "planner"))
    parser.add_argument("--planners", type=planners, default="pomcp,rage", help="comma-separated")
    parser.add_argument(
        "--accuracies",
        type=arg.csv(arg.accuracy),
        default="0.5,0.85",
        help="comma-separated α values",
    )
    parser.add_argument(
        "--sims",
        type=arg.csv(arg.positive_int),
        default="16,64,256,1024",
        help="simulations per decision",
    )
    parser.add_argument("--runs", type=arg.positive_int, default=20, help="episodes per point")
    parser.add_argument("--jobs", type=arg.positive_int, default=2, help="worker processes")
    parser.add_argument("--seed", type=arg.seed, default=1, help="base of the episode seeds")
    parser.add_argument("--chunk", type=arg.positive_int, default=10, help="episodes per work item")
    parser.add_argument("--world", default="small_hotel", help="world file or built-in name")
    parser.add_argument("--out", default="bench-out/figure", help="output folder")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


@dataclass(frozen=True)
class Chunk:
    """A batch of episodes of one experiment point."""

    planner: str
    accuracy: float
    simulations: int
    first: int
    count: int
    seed: int
    world: str

    @property
    def key(self) -> str:
        return f"{self.planner}|{self.accuracy}|{self.simulations}|{self.first}|{self.seed}"


def _run_chunk(chunk: Chunk) -> dict[str, Any]:
    problem = load_problem(chunk.world, accuracy=chunk.accuracy)
    params = _native.SearchParams()
    params.shaping, params.pgs_rollouts = PLANNER_PARAMS[chunk.planner]
    seeds = [chunk.seed * 1_000_003 + i for i in range(chunk.first, chunk.first + chunk.count)]
    episodes = _native.run_agr_episodes(
        problem.model, params, chunk.simulations, 0.0, seeds, problem.hotel.model.horizon
    )
    return {"chunk": asdict(chunk), "key": chunk.key, "episodes": episodes}


def _load_done(path: Path) -> dict[str, dict[str, Any]]:
    """Finished chunks of an earlier run; rewrites the journal without broken lines."""
    done: dict[str, dict[str, Any]] = {}
    if path.exists():
        for line in path.read_text().splitlines():
            try:
                row = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut short by an interruption: that chunk runs again
            done[row["key"]] = row
        path.write_text("".join(json.dumps(row) + "\n" for row in done.values()))
    return done


def _progress(done: int, total: int, started: float, quiet: bool) -> None:
    if quiet:
        return
    width = 30
    filled = int(width * done / max(total, 1))
    elapsed = time.monotonic() - started
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} {elapsed:6.1f}s")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def summarise(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per planner, accuracy and budget: mean ± s.e. and the rest of §9."""
    cells: dict[tuple[str, float, int], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        c = row["chunk"]
        cells[(c["planner"], c["accuracy"], c["simulations"])].extend(row["episodes"])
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


def run(args: argparse.Namespace) -> dict[str, Any]:
    # Checked by the argument layer (agr.app.commands.args): lists of valid values.
    planners: list[str] = args.planners
    accuracies: list[float] = args.accuracies
    budgets: list[int] = args.sims
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    chunks = [
        Chunk(p, a, s, first, min(args.chunk, args.runs - first), args.seed, args.world)
        for p in planners
        for a in accuracies
        for s in budgets
        for first in range(0, args.runs, args.chunk)
    ]
    journal = out / "chunks.jsonl"
    done = _load_done(journal)
    todo = [c for c in chunks if c.key not in done]
    # Longest first: large budgets dominate the wall time.
    todo.sort(key=lambda c: -c.simulations * (3 if c.planner == "rage" else 1))
    started = time.monotonic()
    finished = len(chunks) - len(todo)
    _progress(finished, len(chunks), started, args.quiet)
    with journal.open("a") as sink:
        if args.jobs == 1:
            results = map(_run_chunk, todo)
            for row in results:
                sink.write(json.dumps(row) + "\n")
                sink.flush()
                done[row["key"]] = row
                finished += 1
                _progress(finished, len(chunks), started, args.quiet)
        else:
            with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
                for row in pool.imap_unordered(_run_chunk, todo):
                    sink.write(json.dumps(row) + "\n")
                    sink.flush()
                    done[row["key"]] = row
                    finished += 1
                    _progress(finished, len(chunks), started, args.quiet)
    wanted = {c.key for c in chunks}
    summary = summarise([row for key, row in done.items() if key in wanted])
    csv_path = out / "figure.csv"
    with csv_path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(summary[0]))
        writer.writeheader()
        writer.writerows(summary)
    png_path = out / "figure.png"
    plot(summary, png_path)
    return {
        "rows": summary,
        "csv": str(csv_path),
        "png": str(png_path),
        "wall_seconds": time.monotonic() - started,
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
    return f"{table}\n\nwrote {result['csv']} and {result['png']}"
