"""``agr run SCENARIO``: one assistance run, headless, with a run folder of results."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

from agr.app.commands import args as arg
from agr.app.interrupts import interrupt_guard
from agr.app.runner import RunResult, ScenarioRun
from agr.app.scenario import Scenario, builtin_scenario, load_scenario


def register(sub: Any) -> None:
    parser = sub.add_parser("run", help="run a scenario headless and write a run folder")
    add_run_arguments(parser)
    parser.add_argument("scenario", help="scenario file, or a built-in name (archetypal)")
    parser.set_defaults(handler=run)


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", help="run folder (default: runs/NAME-DATE)")
    parser.add_argument("--seed", type=arg.seed, help="override the scenario's seed")
    parser.add_argument(
        "--perception", type=arg.plugin_name(arg.PERCEPTION), help="override the perception plugin"
    )
    parser.add_argument(
        "--planner",
        type=arg.plugin_name(arg.PLANNERS),
        help="override the planner plugin (any installed agr.planners entry point; "
        "wins over the scenario and the tree)",
    )
    arg.add_path_option(parser)
    parser.add_argument("--quiet", action="store_true", help="no progress lines")


def resolve(name: str) -> Path:
    """A scenario path from a path or a built-in scenario name."""
    path = Path(name)
    if path.exists() or path.suffix:
        return path
    return builtin_scenario(name)


def prepare(args: argparse.Namespace) -> Scenario:
    planner = getattr(args, "planner", None)
    if planner:
        from agr.plugins.api import PLANNER_GROUP, load_plugin

        load_plugin(PLANNER_GROUP, planner)  # an unknown name: a clear error, before the run
    scenario = load_scenario(resolve(args.scenario))
    if args.seed is not None:
        scenario = dataclasses.replace(
            scenario, spec=dataclasses.replace(scenario.spec, seed=args.seed)
        )
    return scenario


def execute(scenario: Scenario, args: argparse.Namespace) -> RunResult:
    import time

    out = (
        Path(args.out)
        if args.out
        else Path("runs") / time.strftime(f"{scenario.spec.scenario}-%Y%m%d-%H%M%S")
    )

    def progress(line: str) -> None:
        if not args.quiet:
            print(line, file=sys.stderr, flush=True)

    run = ScenarioRun(
        scenario,
        out,
        progress=progress,
        perception_override=args.perception,
        planner_override=getattr(args, "planner", None),
    )
    with interrupt_guard(run) as guard:
        result = run.run()
    if guard.code is not None:
        result.summary["exit_code"] = guard.code
    return result


def print_summary(result: RunResult) -> None:
    s = result.summary
    done = f"completed in {s['completion_time']:.0f} s" if s["completed"] else "NOT completed"
    if s.get("interrupted"):
        done += f" (interrupted by {s.get('interrupted_by', 'a signal')})"
    elif s.get("physics_faults"):
        lost = ", ".join(f"{f['body']} {f['where']}" for f in s["physics_faults"])
        done += f" (ended by the physics: {lost})"
    print(f"{s['scenario']} (seed {s['seed']}, type {s['hotel_type']}): {done}")
    print(f"  worker waiting       {s['worker_waiting_time']:7.1f} s")
    print(
        f"  robot busy           {s['robot_busy_time']:7.1f} s "
        f"(perception {s['robot_perception_time']:.1f} s, bringing {s['robot_bring_time']:.1f} s)"
    )
    brought = (
        ", ".join(
            f"{b['part']}{'' if b['verdict'] == 'needed' else ' (' + b['verdict'] + ')'}"
            for b in s["parts_brought"]
        )
        or "none"
    )
    print(f"  parts brought        {brought}")
    counts = s["deliveries"]
    print(
        f"  deliveries           {counts['needed']} needed, {counts['redundant']} redundant, "
        f"{counts['wrong']} wrong"
    )
    latency = s["mean_decision_latency"]
    fallbacks = s.get("fallbacks") or 0
    print(
        f"  decisions            {s['decisions']} (mean planning {1000 * (latency or 0):.0f} ms"
        f", {fallbacks} fallback{'' if fallbacks == 1 else 's'})"
    )
    if s.get("reference"):
        print(f"  reference run        planner {s.get('planner')} was shown the true world")
    print(f"  real-time factor     {s['real_time_factor']:.1f}x")
    print(f"  summary  {result.summary_path}")
    print(f"  events   {result.events_path}")
    print(f"  timeline {result.timeline_path}")


def run(args: argparse.Namespace) -> int:
    result = execute(prepare(args), args)
    print_summary(result)
    if getattr(args, "json", False):
        print(json.dumps(result.summary))
    return int(result.summary.get("exit_code", 0 if result.summary["completed"] else 1))
