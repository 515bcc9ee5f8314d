"""``agr bench suite``: every scenario of ``worlds/scenarios/suite/`` over seeds.

The suite spans hotel types, missing-part patterns (none, one, shared parts only,
type-specific only, most parts), worker paces, sensor accuracies and fault settings
(and worlds with more types, as their files are added: every ``*.yaml`` in the folder
is picked up). Each scenario file fixes a load-independent planner setting (budget in
simulations, ``time_limit: 0``, a fixed ``charge``), so the table does not depend on
the machine's load. ``--runs`` seeds per scenario (20, the benchmark), ``--quick`` 3
(for tuning). Each run is a sweep work item (``--backend local|ray``, ``--resume``).
``--native`` runs the same situations as model episodes in C++ instead (see
:mod:`agr.app.bench.suite_native`): minutes, not hours, for tuning.

Prints per scenario and in total: completion, worker waiting, the ``omniscient``
robot's completion and waiting for reference (when that planner is installed),
wrong-type deliveries (and those decided while the robot's belief gave the true type
≥ 0.9: "wrong sure", the issue's target is none), redundant deliveries and needs missed.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from agr.app.bench import _scenario_runs as runs
from agr.app.bench._table import render_failures, render_table
from agr.app.bench.scenario import (
    OMNISCIENT,
    check_planners,
    fmt,
    group_rows,
    installed_planners,
    scenario_items,
)
from agr.app.bench.sweep import (
    UsageError,
    WorkItem,
    add_sweep_arguments,
    parse_list,
    run_sweep,
    sweep_options,
)
from agr.app.commands import args as arg

NAME = "suite"
HELP = "the scenario suite over seeds: completion, waiting, wasted deliveries, vs. omniscient"
QUICK_RUNS = 3


def suite_folder() -> Path:
    return runs.scenarios_root() / "suite"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--runs", type=arg.positive_int, default=20, help="seeds per scenario")
    parser.add_argument("--quick", action="store_true", help=f"{QUICK_RUNS} seeds per scenario")
    parser.add_argument("--seed", type=arg.seed, default=1, help="seed of the first run")
    parser.add_argument(
        "--planners", "--planner", help="planner plugins to judge (default: each scenario's)"
    )
    parser.add_argument(
        "--no-omniscient", action="store_true", help="skip the omniscient reference runs"
    )
    parser.add_argument("--scenarios", help="comma-separated subset of the suite's scenario names")
    parser.add_argument(
        "--sims",
        type=arg.positive_int,
        help="override every scenario's simulations per decision (time_limit 0; for tuning)",
    )
    parser.add_argument("--folder", help="another folder of scenario files (default: the suite)")
    parser.add_argument(
        "--native",
        action="store_true",
        help="model episodes in C++ instead of real runs (no physics; for tuning; "
        "rage, bayes-rage, omniscient; --sims default 4096)",
    )
    add_sweep_arguments(parser, out="bench-out/suite", timeout=1800.0)


def suite_files(folder: Path, only: list[str] | None) -> list[Path]:
    """The suite's scenario files (all of ``*.yaml``, sorted), checked."""
    from agr.app.scenario import load_scenario

    if not folder.is_dir():
        raise UsageError(f"--folder: no folder '{folder}'")
    files = sorted(folder.glob("*.yaml"))
    if only is not None:
        names = {f.stem: f for f in files}
        missing = [n for n in only if n not in names]
        if missing:
            raise UsageError(
                f"--scenarios: no scenario '{missing[0]}'",
                f"in {folder}: " + ", ".join(sorted(names)),
            )
        files = [names[n] for n in only]
    if not files:
        raise UsageError(f"no scenario files (*.yaml) in {folder}")
    for f in files:
        load_scenario(f)  # a bad file: ConfigError with file and line, before any run
    return files


def run(args: argparse.Namespace) -> dict[str, Any]:
    runs_per = QUICK_RUNS if args.quick else args.runs
    if runs_per < 1:
        raise UsageError("--runs must be positive")
    folder = Path(args.folder) if args.folder else suite_folder()
    only = parse_list(args.scenarios, str, "--scenarios") if args.scenarios else None
    files = suite_files(folder, only)
    planners: list[str | None] = [None]
    if args.planners:
        planners = list(parse_list(args.planners, str, "--planners"))
        check_planners([p for p in planners if p is not None])
    reference = not args.no_omniscient and OMNISCIENT in installed_planners()
    if args.sims is not None and args.sims < 1:
        raise UsageError("--sims must be positive")
    seeds = [args.seed + i for i in range(runs_per)]
    if args.native:
        from agr.app.bench.suite_native import run_native

        native_planners = [p for p in planners if p is not None] or ["bayes-rage"]
        return run_native(files, native_planners, args.sims or 4096, seeds)
    options = sweep_options(args)
    budgets: list[int | None] = [args.sims]
    items: list[WorkItem] = []
    for f in files:
        extra = {"scenario_name": f.stem}
        items += scenario_items(f, seeds, planners, budgets, charge=None, extra=extra)
        if reference:
            items += scenario_items(f, seeds, [OMNISCIENT], budgets, charge=None, extra=extra)
    working_dir = runs.scenario_ref(files[0])[1]
    report = run_sweep(items, options, Path(args.out), label="suite", working_dir=working_dir)
    groups = group_rows(report, ("scenario_name", "planner"))
    judged = [g for g in groups if g["planner"] != OMNISCIENT]
    omniscient = {g["scenario_name"]: g for g in groups if g["planner"] == OMNISCIENT}
    rows = []
    for g in judged:
        ref = omniscient.get(g["scenario_name"])
        rows.append(
            {
                **g,
                "omniscient_completed": ref["completed"] if ref else None,
                "omniscient_runs": ref["runs"] if ref else None,
                "omniscient_mean_completion_time": ref["mean_completion_time"] if ref else None,
                "omniscient_mean_worker_waiting_time": (
                    ref["mean_worker_waiting_time"] if ref else None
                ),
            }
        )
    every = [o for o in report.outcomes if o.params.get("planner") != OMNISCIENT]
    total = runs.aggregate(
        [o.result["summary"] for o in every if o.ok and o.result is not None],
        sum(1 for o in every if not o.ok),
    )
    return {
        "simulations": args.sims,
        "runs_per_scenario": runs_per,
        "scenarios": len(files),
        "omniscient": reference,
        "rows": rows,
        "total": total,
        "sweep": report.to_json(),
    }


def render(result: dict[str, Any]) -> str:
    if result.get("native"):
        from agr.app.bench.suite_native import render_native

        return render_native(result)

    def omni(r: dict[str, Any]) -> list[str]:
        if r.get("omniscient_runs") is None:
            return ["-", "-"]
        return [
            f"{r['omniscient_completed']}/{r['omniscient_runs']}",
            fmt(r["omniscient_mean_worker_waiting_time"]),
        ]

    total: dict[str, Any] = {**result["total"], "scenario_name": "TOTAL", "planner": None}
    table = render_table(
        [
            "scenario",
            "planner",
            "done",
            "completion s",
            "waiting s",
            "omni done",
            "omni waiting s",
            "wrong",
            "wrong sure",
            "redundant",
            "missed",
        ],
        [
            [
                r["scenario_name"],
                r["planner"] or "-",
                f"{r['completed']}/{r['runs']}",
                fmt(r["mean_completion_time"]),
                fmt(r["mean_worker_waiting_time"]),
                *omni(r),
                f"{r['wrong_deliveries']} in {r['runs_with_wrong']}",
                r.get("wrong_when_sure", "-"),
                f"{r['redundant_deliveries']} in {r['runs_with_redundant']}",
                r["needs_missed"],
            ]
            for r in [*result["rows"], total]
        ],
    )
    head = f"{result['scenarios']} scenarios × {result['runs_per_scenario']} seeds"
    if not result["omniscient"]:
        head += " (omniscient reference not installed or skipped)"
    parts = [head, "", table]
    if result["sweep"]["failed"]:
        parts += ["", render_failures(result["sweep"])]
    return "\n".join(parts)
