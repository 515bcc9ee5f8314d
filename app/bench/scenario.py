"""``agr bench scenario``: the assistance scenario over many seeds, planners and budgets.

Each work item is one run of the archetypal scenario (or ``--scenario``) with one seed
(``seed … seed+runs−1``) and one planner (``--planners``, any installed planner
plugin); ``--sims 1024,4096,…`` adds one run per budget and makes it the
compute-resilience curve: budgets in simulations only (``time_limit: 0``) and a fixed
``--charge`` per decision, so the curve does not depend on the machine's load, with the
``omniscient`` planner's line when that plugin is installed. Runs go through the sweep
backend (``--backend local|ray``); a run that crashes or passes ``--timeout`` is
reported failed with its seed and the others go on; ``--resume`` continues an
interrupted sweep from ``--out``/``chunks.jsonl``.

Reports per planner and budget how many runs completed, the mean completion time,
worker waiting and robot bringing time (simulated seconds), and the deliveries of a
part the true type does not use (wrong) and of a part already at hand (redundant).
"""

from __future__ import annotations

import argparse
import dataclasses
from collections import defaultdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

from agr.app.bench import _scenario_runs as runs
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
from agr.app.commands import args as arg

if TYPE_CHECKING:
    from agr.app.scenario import Scenario

NAME = "scenario"
HELP = "the assistance scenario over seeds, planners and budgets: completion, waiting, deliveries"
OMNISCIENT = "omniscient"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", default="archetypal", help="scenario file or built-in name")
    parser.add_argument(
        "--runs", type=arg.positive_int, default=20, help="seeds per planner and budget"
    )
    parser.add_argument("--seed", type=arg.seed, default=1, help="seed of the first run")
    parser.add_argument(
        "--planners",
        "--planner",
        help="comma-separated planner plugins (default: the scenario's)",
    )
    parser.add_argument(
        "--sims",
        help="comma-separated budgets in simulations per decision: the compute-resilience "
        "curve (time_limit 0, fixed --charge), plotted as scenario-curve.png",
    )
    parser.add_argument(
        "--charge",
        type=float,
        help="simulated seconds charged per decision (default with --sims: 1.0; else the "
        "scenario's)",
    )
    parser.add_argument("--perception", help="override the perception plugin")
    parser.add_argument(
        "--model",
        choices=("world", "published"),
        default="world",
        help="the robot's model: the world file's, or the published one (profile ecmr2025, "
        "untimed, published rewards) at the world's accuracy and expertise",
    )
    parser.add_argument(
        "--no-omniscient",
        action="store_true",
        help="with --sims: leave out the omniscient reference's line (e.g. measured apart)",
    )
    parser.add_argument(
        "--keep-runs",
        action="store_true",
        help="keep every run folder under --out/runs (on this machine's backends)",
    )
    add_sweep_arguments(parser, out="bench-out/scenario", timeout=1800.0)


def with_model(scenario: Scenario, model: str) -> Scenario:
    """``scenario`` with the robot's model the world file gives, or the published one.

    "published" keeps the world's sensor accuracy and worker expertise and takes every
    other model parameter at its published value (profile ecmr2025, untimed).
    """
    if model == "world":
        return scenario
    if model != "published":
        raise ValueError(f"model: expected 'world' or 'published', got {model!r}")
    from agr.worlds.hotel import ModelSpec

    world = scenario.world
    own = world.hotel.model
    hotel = dataclasses.replace(
        world.hotel, model=ModelSpec(accuracy=own.accuracy, expertise=own.expertise)
    )
    return dataclasses.replace(scenario, world=dataclasses.replace(world, hotel=hotel))


def installed_planners() -> list[str]:
    from agr.plugins.api import PLANNER_GROUP, available

    return available(PLANNER_GROUP)


def check_planners(names: list[str]) -> None:
    """Each name is an installed planner plugin: one lookup, one clear error."""
    from agr.plugins.api import PLANNER_GROUP, load_plugin

    for name in names:
        load_plugin(PLANNER_GROUP, name)


def scenario_path(name: str) -> Path:
    """The scenario file of ``--scenario`` (a path or a built-in name), checked."""
    from agr.app.commands.run import resolve
    from agr.app.scenario import load_scenario

    path = resolve(name)
    if not path.is_file():
        raise UsageError(f"--scenario: no scenario file '{name}'", "give a path or 'archetypal'")
    load_scenario(path)  # ConfigError with file and line if it is bad
    return path


SWEEP_THREADS = 1
"""Search threads per decision in a sweep's scenario runs (the sweep runs items in parallel)."""


def scenario_items(
    path: Path,
    seeds: list[int],
    planners: list[str | None],
    budgets: list[int | None],
    *,
    charge: float | None,
    extra: dict[str, Any] | None = None,
    key_prefix: str = "",
    threads: int = SWEEP_THREADS,
) -> list[WorkItem]:
    """One item per seed, planner and budget of the scenario file ``path``.

    Every run searches with ``threads`` trees whatever the scenario or the machine says
    (root-parallel search gives another result for another thread count), so a sweep
    gives the same table on any backend and any node.
    """
    ref, _ = runs.scenario_ref(path)
    items = []
    for planner in planners:
        for sims in budgets:
            for seed in seeds:
                params: dict[str, Any] = {
                    "scenario": ref,
                    "seed": seed,
                    "planner": planner,
                    "threads": threads,
                }
                if sims is not None:
                    params.update(simulations=sims, time_limit=0.0)
                if charge is not None:
                    params["charge"] = charge
                params.update(extra or {})
                key = f"{key_prefix}{ref}|{planner or '-'}|{sims or '-'}|{seed}"
                items.append(WorkItem(key, runs.TASK, params, cost=float(sims or 65536)))
    return items


def group_rows(report: SweepReport, keys: tuple[str, ...]) -> list[dict[str, Any]]:
    """Aggregate figures per distinct value of the parameters ``keys``."""
    summaries: dict[tuple[Any, ...], list[dict[str, Any]]] = defaultdict(list)
    failed: dict[tuple[Any, ...], int] = defaultdict(int)
    order: list[tuple[Any, ...]] = []
    for outcome in report.outcomes:
        group = tuple(outcome.params.get(k) for k in keys)
        if group not in order:
            order.append(group)
        if outcome.ok and outcome.result is not None:
            summaries[group].append(outcome.result["summary"])
        else:
            failed[group] += 1
    return [
        {**dict(zip(keys, group, strict=True)), **runs.aggregate(summaries[group], failed[group])}
        for group in order
    ]


def run(args: argparse.Namespace) -> dict[str, Any]:
    if args.runs < 1:
        raise UsageError("--runs must be positive")
    path = scenario_path(args.scenario)
    planners: list[str | None] = [None]
    if args.planners:
        planners = list(parse_list(args.planners, str, "--planners"))
        check_planners([p for p in planners if p is not None])
    budgets: list[int | None] = [None]
    charge = args.charge
    if args.sims:
        budgets = list(parse_list(args.sims, int, "--sims"))
        if min(b for b in budgets if b is not None) < 1:
            raise UsageError("--sims: budgets must be positive")
        charge = 1.0 if charge is None else charge
        reference = not args.no_omniscient and OMNISCIENT in installed_planners()
        if reference and OMNISCIENT not in planners:
            planners.append(OMNISCIENT)
    if charge is not None and charge < 0:
        raise UsageError("--charge must be 0 or more")
    options = sweep_options(args)
    seeds = [args.seed + i for i in range(args.runs)]
    extra: dict[str, Any] = {"model": args.model}
    if args.perception:
        extra["perception"] = args.perception
    items = scenario_items(path, seeds, planners, budgets, charge=charge, extra=extra)
    out = Path(args.out)
    _, working_dir = runs.scenario_ref(path)
    report = run_sweep(
        items,
        options,
        out,
        label="scenario",
        keep_dir=out / "runs" if args.keep_runs else None,
        working_dir=working_dir,
    )
    rows = group_rows(report, ("planner", "simulations"))
    per_run = [
        {**dict(o.params), **(o.result["summary"] if o.ok and o.result else {}), "error": o.error}
        for o in report.outcomes
    ]
    result: dict[str, Any] = {
        "scenario": args.scenario,
        "model": args.model,
        "charge": charge,
        "rows": rows,
        "per_run": per_run,
        "sweep": report.to_json(),
    }
    if args.sims:
        title = f"{Path(args.scenario).stem}, {args.runs} seeds"
        result["png"] = str(plot_curve(rows, out / "scenario-curve.png", title))
    if len(rows) == 1:  # the single-setting figures at the top level, as before
        result.update({k: v for k, v in rows[0].items() if k not in ("planner", "simulations")})
    return result


def plot_curve(rows: list[dict[str, Any]], path: Path, title: str) -> Path:
    """Completion, waiting, wrong and redundant deliveries vs. budget, per planner."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [
        ("mean_completion_time", "completion time (s, completed runs)"),
        ("mean_worker_waiting_time", "worker waiting (s, mean)"),
        ("wrong_deliveries", "wrong-type deliveries (all runs)"),
        ("redundant_deliveries", "redundant deliveries (all runs)"),
    ]
    fig, axes = plt.subplots(2, 2, figsize=(9, 6.5), dpi=110)
    by_planner: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        by_planner[str(row["planner"] or "scenario's")].append(row)
    for ax, (key, label) in zip(axes.flat, panels, strict=True):
        for planner, series in sorted(by_planner.items()):
            series = sorted(series, key=lambda r: r["simulations"])
            xs = [r["simulations"] for r in series]
            ys = [r[key] if r[key] is not None else float("nan") for r in series]
            style = {"color": "black", "linestyle": "--"} if planner == OMNISCIENT else {}
            ax.plot(xs, ys, marker="o", label=planner, **style)
        ax.set_xscale("log", base=2)
        ax.set_xlabel("simulations per decision")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].legend(fontsize=8)
    fig.suptitle(f"{title}: decisions vs. compute (fixed charge per decision)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def fmt(v: float | None) -> str:
    return "-" if v is None else f"{v:.1f}"


def render_rows(rows: list[dict[str, Any]], first: list[str]) -> str:
    """The aggregate table: the ``first`` columns, then the shared figures."""
    return render_table(
        [*first, "done", "completion s", "waiting s", "bringing s", "wrong", "redundant", "missed"],
        [
            [
                *[("-" if r[k] is None else r[k]) for k in first],
                f"{r['completed']}/{r['runs']}"
                + (f" ({r['failed']} failed)" if r["failed"] else ""),
                fmt(r["mean_completion_time"]),
                fmt(r["mean_worker_waiting_time"]),
                fmt(r["mean_robot_bring_time"]),
                f"{r['wrong_deliveries']} in {r['runs_with_wrong']} runs",
                f"{r['redundant_deliveries']} in {r['runs_with_redundant']} runs",
                r["needs_missed"],
            ]
            for r in rows
        ],
    )


def render(result: dict[str, Any]) -> str:
    per_run = render_table(
        ["seed", "planner", "sims", "done", "completion s", "waiting s", "brought"],
        [
            [
                s["seed"],
                s["planner"] or "-",
                s.get("simulations") or "-",
                "FAILED" if s["error"] else ("yes" if s["completed"] else "no"),
                fmt(s.get("completion_time")),
                fmt(s.get("worker_waiting_time")),
                ", ".join(b["part"] for b in s.get("parts_brought", [])) or "-",
            ]
            for s in result["per_run"]
        ],
    )
    parts = [per_run, "", render_rows(result["rows"], ["planner", "simulations"])]
    if result["sweep"]["failed"]:
        parts += ["", render_failures(result["sweep"])]
    if "png" in result:
        parts += ["", f"wrote {result['png']}"]
    return "\n".join(parts)
