"""``agr bench scenario``: the assistance scenario run many times (the paper ran it 20×).

Each run is the archetypal scenario (or ``--scenario``) with seeds ``seed … seed+runs−1``
in its own process (``--jobs``). Reports how many completed, the mean completion
time, worker waiting time and robot search-and-bring time (simulated seconds), and in
how many runs a part the worker's type does not use was brought.
"""

from __future__ import annotations

import argparse
import dataclasses
import multiprocessing
import statistics
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from agr.app.bench._table import render_table
from agr.app.commands import args as arg

if TYPE_CHECKING:
    from agr.app.scenario import Scenario

NAME = "scenario"
HELP = "the assistance scenario over many seeds: completion, waiting, wrong deliveries"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--scenario", default="archetypal", help="scenario file or built-in name")
    parser.add_argument("--runs", type=arg.positive_int, default=20)
    parser.add_argument("--seed", type=arg.seed, default=1, help="seed of the first run")
    parser.add_argument("--jobs", type=arg.positive_int, default=2, help="runs in parallel")
    parser.add_argument(
        "--perception", type=arg.plugin_name(arg.PERCEPTION), help="override the perception plugin"
    )
    parser.add_argument(
        "--model",
        choices=("world", "published"),
        default="world",
        help="the robot's model: the world file's, or the published one (profile ecmr2025, "
        "untimed, published rewards) at the world's accuracy and expertise",
    )
    parser.add_argument("--out", help="keep the run folders here (default: a temporary folder)")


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


def _one(job: tuple[str, int, str | None, str, str]) -> dict[str, Any]:
    from agr.app.commands.run import resolve
    from agr.app.runner import ScenarioRun
    from agr.app.scenario import load_scenario

    scenario_ref, seed, perception, out, model = job
    scenario = load_scenario(resolve(scenario_ref))
    scenario = dataclasses.replace(scenario, spec=dataclasses.replace(scenario.spec, seed=seed))
    scenario = with_model(scenario, model)
    result = ScenarioRun(scenario, Path(out) / f"seed-{seed}", perception_override=perception).run()
    return result.summary


def run(args: argparse.Namespace) -> dict[str, Any]:
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or tmp
        jobs = [
            (args.scenario, args.seed + i, args.perception, out, args.model)
            for i in range(args.runs)
        ]
        with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
            summaries = pool.map(_one, jobs, chunksize=1)
    done = [s for s in summaries if s["completed"]]

    def mean(key: str, rows: list[dict[str, Any]]) -> float | None:
        values = [float(r[key]) for r in rows if r[key] is not None]
        return statistics.fmean(values) if values else None

    return {
        "scenario": args.scenario,
        "model": args.model,
        "runs": len(summaries),
        "completed": len(done),
        "mean_completion_time": mean("completion_time", done),
        "mean_worker_waiting_time": mean("worker_waiting_time", summaries),
        "mean_robot_bring_time": mean("robot_bring_time", summaries),
        "mean_robot_busy_time": mean("robot_busy_time", summaries),
        "runs_with_wrong_part": sum(1 for s in summaries if s["wrong_parts_brought"]),
        "mean_real_time_factor": mean("real_time_factor", summaries),
        "per_run": summaries,
    }


def render(result: dict[str, Any]) -> str:
    def fmt(v: float | None) -> str:
        return "-" if v is None else f"{v:.1f}"

    rows = [
        [
            s["seed"],
            "yes" if s["completed"] else "no",
            fmt(s["completion_time"]),
            fmt(s["worker_waiting_time"]),
            fmt(s["robot_bring_time"]),
            ", ".join(b["part"] for b in s["parts_brought"]) or "-",
        ]
        for s in result["per_run"]
    ]
    table = render_table(
        ["seed", "done", "completion s", "waiting s", "bringing s", "brought"], rows
    )
    return (
        f"{table}\n\n{result['completed']}/{result['runs']} completed; mean completion "
        f"{fmt(result['mean_completion_time'])} s, worker waiting "
        f"{fmt(result['mean_worker_waiting_time'])} s, robot bringing "
        f"{fmt(result['mean_robot_bring_time'])} s; a part of the other type was brought in "
        f"{result['runs_with_wrong_part']} run(s)"
    )
