"""``agr bench faults``: the fault matrix of issue 12, as a sweep of scenario runs.

Seven cells — grasp slip 0, 0.15 and 0.30 alone; path blocked 0.5; an extra delay of
5 s per skill; camera dropout 0.3; and all combined (slip 0.3, blocked 0.5, dropout
0.3) — times ``--runs`` seeds (8) of the archetypal scenario, RAGE with 8 192
simulations per decision and ``charge: 1.0`` (so a run does not depend on the
machine's load). Prints per cell the completion rate and how many run folders are
intact (every line of ``events.jsonl`` parses, ``summary.json`` says how the run
ended); the target is ≥ 95 % completed and 100 % intact in every cell. A cell whose
fault this build's world schema does not know fails its runs with that message.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from agr.app.bench import _scenario_runs as runs
from agr.app.bench._table import render_table
from agr.app.bench.scenario import check_planners, scenario_items, scenario_path
from agr.app.bench.sweep import UsageError, add_sweep_arguments, run_sweep, sweep_options
from agr.app.commands import args as arg

NAME = "faults"
HELP = "the fault matrix: completion and intact run folders per injected fault"

CELLS: dict[str, dict[str, dict[str, float]]] = {
    "grasp slip 0": {"pick": {"grasp_slip": 0.0}},
    "grasp slip 0.15": {"pick": {"grasp_slip": 0.15}},
    "grasp slip 0.30": {"pick": {"grasp_slip": 0.30}},
    "path blocked 0.5": {"navigate": {"path_blocked": 0.5}},
    "extra delay 5 s": {
        "navigate": {"extra_delay": 5.0},
        "pick": {"extra_delay": 5.0},
        "place": {"extra_delay": 5.0},
        "look": {"extra_delay": 5.0},
    },
    "camera dropout 0.3": {"perception": {"dropout": 0.3}},
    "combined": {
        "pick": {"grasp_slip": 0.30},
        "navigate": {"path_blocked": 0.5},
        "perception": {"dropout": 0.3},
    },
}
"""Each cell: the world's fault injection (section of ``faults`` → field → value)."""

COMPLETION_TARGET = 0.95


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", default="archetypal", help="scenario file or built-in name")
    parser.add_argument("--runs", type=arg.positive_int, default=8, help="seeds per cell")
    parser.add_argument("--seed", type=arg.seed, default=1, help="seed of the first run")
    parser.add_argument("--planner", default="rage", help="planner plugin")
    parser.add_argument(
        "--sims", type=arg.positive_int, default=8192, help="simulations per decision"
    )
    parser.add_argument(
        "--charge", type=arg.non_negative_float, default=1.0, help="simulated s per decision"
    )
    parser.add_argument(
        "--cells", help=f"comma-separated subset of the cells (default all: {', '.join(CELLS)})"
    )
    add_sweep_arguments(parser, out="bench-out/faults", timeout=1800.0)


def run(args: argparse.Namespace) -> dict[str, Any]:
    if args.runs < 1 or args.sims < 1 or args.charge < 0:
        raise UsageError("--runs and --sims must be positive, --charge 0 or more")
    cells = list(CELLS)
    if args.cells:
        cells = [c.strip() for c in args.cells.split(",") if c.strip()]
        unknown = [c for c in cells if c not in CELLS]
        if unknown:
            raise UsageError(f"--cells: unknown cell '{unknown[0]}'", f"cells: {', '.join(CELLS)}")
    check_planners([args.planner])
    path = scenario_path(args.scenario)
    options = sweep_options(args)
    seeds = [args.seed + i for i in range(args.runs)]
    items = []
    for cell in cells:
        items += scenario_items(
            path,
            seeds,
            [args.planner],
            [args.sims],
            charge=args.charge,
            extra={"cell": cell, "faults": CELLS[cell]},
            key_prefix=f"{cell}|",
        )
    out = Path(args.out)
    _, working_dir = runs.scenario_ref(path)
    report = run_sweep(items, options, out, label="faults", working_dir=working_dir)
    rows = []
    for cell in cells:
        mine = [o for o in report.outcomes if o.params["cell"] == cell]
        ok = [o for o in mine if o.ok and o.result is not None]
        completed = sum(1 for o in ok if o.result and o.result["summary"]["completed"])
        intact = sum(1 for o in ok if o.result and o.result["folder"]["intact"])
        rows.append(
            {
                "cell": cell,
                "runs": len(mine),
                "completed": completed,
                "completion_rate": completed / len(mine),
                "intact_folders": intact,
                "failed_items": len(mine) - len(ok),
                "meets_target": completed >= COMPLETION_TARGET * len(mine) and intact == len(mine),
                "errors": sorted({str(o.error) for o in mine if not o.ok}),
            }
        )
    return {
        "planner": args.planner,
        "simulations": args.sims,
        "charge": args.charge,
        "cells": rows,
        "completed": sum(r["completed"] for r in rows),
        "runs": sum(r["runs"] for r in rows),
        "sweep": report.to_json(),
    }


def render(result: dict[str, Any]) -> str:
    table = render_table(
        ["cell", "completed", "rate", "intact folders", "failed items", "target met"],
        [
            [
                r["cell"],
                f"{r['completed']}/{r['runs']}",
                f"{100 * r['completion_rate']:.0f} %",
                f"{r['intact_folders']}/{r['runs']}",
                r["failed_items"],
                "yes" if r["meets_target"] else "NO",
            ]
            for r in result["cells"]
        ],
    )
    notes = [f"  {r['cell']}: {error}" for r in result["cells"] for error in r["errors"]]
    head = (
        f"{result['planner']}, {result['simulations']} simulations, charge "
        f"{result['charge']:g} s per decision; target ≥ 95 % completed, 100 % intact"
    )
    text = f"{head}\n\n{table}\n\n{result['completed']}/{result['runs']} runs completed"
    if notes:
        text += "\nfailed items:\n" + "\n".join(notes)
    return text
