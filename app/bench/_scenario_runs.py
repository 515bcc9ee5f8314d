"""One scenario run as a sweep work item, and the figures of many runs.

``agr bench scenario``, ``faults`` and ``suite`` are sweeps of scenario runs: each item
is one run of one scenario with one seed and one planner setting (and, for the
fault matrix, one fault setting). The item's parameters say everything the run
depends on; :func:`run_scenario` is the task a worker runs, and :func:`aggregate`
turns the runs' summaries into the rows the commands print.

Where the scenario file lives: a file shipped with agr-assist is named relative to
the package's scenarios folder (every worker has the package); a file of the user's
own is named relative to its folder, which the sweep uploads to a Ray cluster as the
job's working directory (see :func:`scenario_ref`).
"""

from __future__ import annotations

import dataclasses
import json
import statistics
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from agr.app.bench.sweep.worker import ItemContext

TASK = "agr.app.bench._scenario_runs:run_scenario"
BUILTIN = "builtin:"

TIMING_FIELDS = frozenset(
    {"wall_seconds", "real_time_factor", "mean_decision_latency", "max_tick_work_at"}
)
"""Summary fields that measure the machine (with the watchdog's ``max_…_seconds``, see
:func:`is_timing`; ``max_tick_work_at``, the simulated second of the slowest tick, too:
which tick is slowest depends on the machine); every other field is fixed by the item
when the planner is budgeted in simulations with a fixed charge."""


def is_timing(key: str) -> bool:
    """Whether a summary field is a wall-clock measurement of this machine."""
    return key in TIMING_FIELDS or (key.startswith("max_") and key.endswith("_seconds"))


def scenarios_root() -> Path:
    """The folder of the scenarios shipped with agr-assist."""
    from agr.app.scenario import builtin_scenario

    return builtin_scenario("archetypal").parent


def scenario_ref(path: Path) -> tuple[str, Path | None]:
    """How an item names the scenario file ``path``, and the folder to ship with it.

    A shipped scenario: ``builtin:<path in the scenarios folder>`` and no folder.
    A user's scenario: its file name, and its folder (the job's working directory).
    """
    path = path.resolve()
    root = scenarios_root().resolve()
    if path.is_relative_to(root):
        return BUILTIN + path.relative_to(root).as_posix(), None
    return path.name, path.parent


def locate(ref: str, files: Path) -> Path:
    """The scenario file an item's reference names, on this worker (``files``: the
    folder of the user's files shipped with the sweep)."""
    if ref.startswith(BUILTIN):
        return scenarios_root() / ref.removeprefix(BUILTIN)
    return files / ref


def _with_faults(scenario: Any, faults: Mapping[str, Mapping[str, float]]) -> Any:
    """``scenario`` with exactly these injected faults (section → field → value), on.

    Sections are those of the world's ``faults`` (``navigate``, ``pick``, ``place``,
    ``look``, ``perception``); what an item does not name is off.
    """
    from agr.worlds.world import FaultsSpec

    off = FaultsSpec()
    sections = [f.name for f in dataclasses.fields(FaultsSpec)]
    changes = {}
    for name, values in faults.items():
        if name not in sections:
            raise ValueError(
                f"fault section '{name}' is not in this build's world schema "
                f"(sections: {', '.join(sections)})"
            )
        default = getattr(off, name)
        known = {f.name for f in dataclasses.fields(default)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(
                f"fault field(s) {', '.join(unknown)} of '{name}' are not in this build's "
                f"world schema (fields: {', '.join(sorted(known))})"
            )
        changes[name] = dataclasses.replace(default, **values)
    world = dataclasses.replace(scenario.world, faults=FaultsSpec(**changes))
    spec = dataclasses.replace(scenario.spec, faults=True)
    return dataclasses.replace(scenario, world=world, spec=spec)


def prepared(params: Mapping[str, Any], files: Path) -> Any:
    """The scenario of an item with its seed, planner, model and faults applied."""
    from agr.app.bench.scenario import with_model
    from agr.app.scenario import load_scenario

    scenario = load_scenario(locate(params["scenario"], files))
    planner = scenario.spec.planner
    changes = {
        k: params[k]
        for k in ("simulations", "time_limit", "charge", "threads")
        if params.get(k) is not None
    }
    if params.get("planner") is not None:
        changes["name"] = params["planner"]
    planner = dataclasses.replace(planner, **changes)
    spec = dataclasses.replace(scenario.spec, seed=int(params["seed"]), planner=planner)
    scenario = dataclasses.replace(scenario, spec=spec)
    scenario = with_model(scenario, params.get("model") or "world")
    if params.get("faults") is not None:
        scenario = _with_faults(scenario, params["faults"])
    return scenario


def folder_check(folder: Path) -> dict[str, Any]:
    """Is a run folder intact: every line of ``events.jsonl`` parses and ``summary.json``
    is there and says how the run ended?"""
    problems = []
    events = folder / "events.jsonl"
    if not events.is_file():
        problems.append("events.jsonl missing")
    else:
        with events.open() as f:
            for number, line in enumerate(f, 1):
                try:
                    json.loads(line)
                except json.JSONDecodeError:
                    problems.append(f"events.jsonl line {number} does not parse")
                    break
    summary = folder / "summary.json"
    try:
        data = json.loads(summary.read_text())
        if "ended" not in data or "completed" not in data:
            problems.append("summary.json does not say how the run ended")
    except (OSError, json.JSONDecodeError):
        problems.append("summary.json missing or unreadable")
    return {"intact": not problems, "problems": problems}


def run_scenario(params: Mapping[str, Any], context: ItemContext) -> dict[str, Any]:
    """Work item: one scenario run; its summary and whether its run folder is intact."""
    from agr.app.runner import ScenarioRun

    scenario = prepared(params, context.files)
    run_dir = context.folder / "run"
    result = ScenarioRun(scenario, run_dir, perception_override=params.get("perception")).run()
    return {"summary": result.summary, "folder": folder_check(run_dir)}


def deliveries(summary: Mapping[str, Any]) -> dict[str, int]:
    """Counts of the run's successful deliveries by verdict, and the needs missed.

    The verdicts (wrong / redundant / needed) are the summary's own, defined once in
    :mod:`agr.app.summary`; ``missed``: parts the type needed that were never brought.
    """
    from agr.app.summary import VERDICTS

    brought = summary.get("parts_brought") or []
    counts: dict[str, int] = {v: sum(1 for b in brought if b.get("verdict") == v) for v in VERDICTS}
    got = {b["part"] for b in brought if b.get("verdict") == "needed"}
    counts["missed"] = len(set(summary.get("needed_parts") or []) - got)
    return counts


def _mean(values: Iterable[float | None]) -> float | None:
    kept = [float(v) for v in values if v is not None]
    return statistics.fmean(kept) if kept else None


def aggregate(summaries: Sequence[Mapping[str, Any]], failed: int = 0) -> dict[str, Any]:
    """The figures of a group of runs (one scenario, planner and budget)."""
    done = [s for s in summaries if s["completed"]]
    counts = [deliveries(s) for s in summaries]
    return {
        "runs": len(summaries) + failed,
        "failed": failed,
        "completed": len(done),
        "mean_completion_time": _mean(s["completion_time"] for s in done),
        "mean_worker_waiting_time": _mean(s["worker_waiting_time"] for s in summaries),
        "mean_robot_bring_time": _mean(s["robot_bring_time"] for s in summaries),
        "wrong_deliveries": sum(c["wrong"] for c in counts),
        "runs_with_wrong": sum(1 for c in counts if c["wrong"]),
        # wrong deliveries decided while P(true type) >= 0.9 (older summaries: not counted)
        "wrong_when_sure": sum(int(s.get("wrong_when_sure") or 0) for s in summaries),
        "redundant_deliveries": sum(c["redundant"] for c in counts),
        "runs_with_redundant": sum(1 for c in counts if c["redundant"]),
        "needs_missed": sum(c["missed"] for c in counts),
        "mean_real_time_factor": _mean(s.get("real_time_factor") for s in summaries),
    }


def without_timings(summary: Mapping[str, Any]) -> dict[str, Any]:
    """A summary without the fields that measure the machine (for comparisons)."""
    return {k: v for k, v in summary.items() if not is_timing(k)}
