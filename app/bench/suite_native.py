"""``agr bench suite --native``: the suite's situations as native model episodes.

Why: a real suite run (physics, the deployed budget) takes minutes per scenario and
seed on a shared machine, far too slow to tune on. Here each scenario of the suite
becomes its model (the world's hotel, the scenario's sensor accuracy, the storage the
planner knows) started from the scenario's hotel type and inventory, and whole
episodes run in C++ (``agr._native.run_quality_episodes``: no physics, no Python in
the loop). Waiting is model time with a part the worker found missing not yet
delivered; the ``omniscient`` reference sees the true world and brings the true
type's missing parts. Only the natively built planners run here: ``rage`` (its
particle belief), ``bayes-rage`` (its default options) and ``omniscient``.

Two choices keep the stand-in close to the real run. Waiting is what the run summary
counts: the real worker that finds a part missing waits one pace for it and then
decides afresh, so it is the worker's failed decisions times the pace (the first
version counted the time any once-needed part was undelivered, which also ran on for a
mistaken need of a part the type does not use; ``needed_seconds`` keeps it). And the
world follows the scenario's physics: without faults a delivery loses no box (the
planner's model still allows for ``bring_lost``); with faults the world draws the
model's loss rate.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from agr.app.bench.sweep import UsageError

NATIVE_PLANNERS = ("rage", "bayes-rage", "omniscient")
MAX_STEPS = 400
"""Model steps an episode may take: a cap, not a target (the slow worker alone needs
about 280 s, which a robot that mostly looks spends in ~130 steps of 2.1 s)."""


@dataclass(frozen=True)
class Situation:
    """One suite scenario as a model and a start."""

    name: str
    model: Any  # agr._native.AgrModel: what the planner plans with
    hotel_type: int
    inventory: int  # bit mask of the parts on the inventory table
    environment: Any = None  # agr._native.AgrModel the world follows (None: ``model``)


def situation(path: Path) -> Situation:
    """The model a scenario's planner uses, and the scenario's start."""
    from agr.app.scenario import load_scenario
    from agr.plugins.pomdp import make_problem, world_storage

    scenario = load_scenario(path)
    hotel = scenario.world.hotel
    accuracy = scenario.spec.perception.accuracy
    if accuracy is not None:
        hotel = replace(hotel, model=replace(hotel.model, accuracy=accuracy))
    storage = world_storage(scenario.world)
    problem = make_problem(hotel, storage=storage)
    environment = None
    if not scenario.spec.faults and hotel.model.bring_lost > 0:
        # No fault injection: the robot loses no box, whatever the planner allows for.
        quiet = replace(hotel, model=replace(hotel.model, bring_lost=0.0))
        environment = make_problem(quiet, storage=storage).model
    inventory = 0
    for part in scenario.world.inventory.parts:
        inventory |= 1 << hotel.index(part)
    return Situation(
        path.stem,
        problem.model,
        hotel.type_names.index(scenario.spec.hotel_type),
        inventory,
        environment,
    )


def _episodes(planner: str, s: Situation, simulations: int, seeds: list[int]) -> list[Any]:
    from agr import _native
    from agr.plugins.planners.bayes_rage import BayesRagePlanner
    from agr.plugins.planners.native import RagePlanner

    doubt = 0.0
    model = s.model
    if planner == "bayes-rage":
        bayes = BayesRagePlanner()
        params, exact, posterior = bayes.params, bayes.exact, bayes.informed != "answers"
        doubt = bayes.doubt
        model = bayes.planning_model(s.model)
    else:
        params, exact, posterior = RagePlanner().params, False, False
    params.threads = 1
    return list(
        _native.run_quality_episodes(
            model,
            params,
            exact,
            simulations,
            seeds,
            MAX_STEPS,
            s.hotel_type,
            s.inventory,
            omniscient=planner == "omniscient",
            posterior_type=posterior,
            environment=s.environment or s.model,
            doubt=doubt,
        )
    )


def _row(name: str, planner: str, episodes: Sequence[Any]) -> dict[str, Any]:
    n = len(episodes)
    return {
        "scenario_name": name,
        "planner": planner,
        "runs": n,
        "completed": sum(1 for e in episodes if e["terminated"]),
        "mean_waiting": sum(e["waiting_seconds"] for e in episodes) / n,
        "mean_needed": sum(e["needed_seconds"] for e in episodes) / n,
        "wrong_deliveries": sum(e["wrong_type"] for e in episodes),
        "wrong_when_sure": sum(e["wrong_when_sure"] for e in episodes),
        "redundant_deliveries": sum(e["redundant"] for e in episodes),
        "runs_with_redundant": sum(1 for e in episodes if e["redundant"]),
    }


def run_native(
    files: Sequence[Path], planners: Sequence[str], simulations: int, seeds: list[int]
) -> dict[str, Any]:
    """Every scenario × planner over the seeds, with the omniscient reference."""
    unknown = [p for p in planners if p not in NATIVE_PLANNERS]
    if unknown:
        raise UsageError(
            f"--native: no native loop for planner '{unknown[0]}'",
            "natively: " + ", ".join(NATIVE_PLANNERS),
        )
    rows = []
    for f in files:
        s = situation(f)
        reference = _row(s.name, "omniscient", _episodes("omniscient", s, 1, seeds))
        for p in planners:
            row = (
                reference
                if p == "omniscient"
                else _row(s.name, p, _episodes(p, s, simulations, seeds))
            )
            rows.append({**row, "omniscient_mean_waiting": reference["mean_waiting"]})
    return {"native": True, "simulations": simulations, "seeds": seeds, "rows": rows}


def render_native(result: dict[str, Any]) -> str:
    from agr.app.bench._table import render_table

    table = render_table(
        [
            "scenario",
            "planner",
            "done",
            "waiting s",
            "omni waiting s",
            "wrong",
            "wrong sure",
            "redundant",
        ],
        [
            [
                r["scenario_name"],
                r["planner"],
                f"{r['completed']}/{r['runs']}",
                f"{r['mean_waiting']:.1f}",
                f"{r['omniscient_mean_waiting']:.1f}",
                r["wrong_deliveries"],
                r["wrong_when_sure"],
                f"{r['redundant_deliveries']} in {r['runs_with_redundant']}",
            ]
            for r in result["rows"]
        ],
    )
    seeds = result["seeds"]
    head = (
        f"native model episodes, {result['simulations']} simulations, seeds "
        f"{seeds[0]}–{seeds[-1]} (model seconds; no physics)"
    )
    return "\n".join([head, "", table, "", *targets(result["rows"])])


def targets(rows: Sequence[dict[str, Any]]) -> list[str]:
    """Per planner: the issue's suite targets, judged on these rows."""
    out = []
    for planner in dict.fromkeys(r["planner"] for r in rows if r["planner"] != "omniscient"):
        mine = [r for r in rows if r["planner"] == planner]
        close = sum(1 for r in mine if r["mean_waiting"] - r["omniscient_mean_waiting"] <= 15.0)
        tidy = sum(1 for r in mine if r["runs_with_redundant"] <= max(1, r["runs"] // 20))
        sure = sum(r["wrong_when_sure"] for r in mine)
        out.append(
            f"{planner}: waiting within 15 s of omniscient in {close} of {len(mine)} scenarios; "
            f"redundant in at most 1 of 20 runs in {tidy} of {len(mine)}; "
            f"{sure} wrong-type deliveries at P(true type) >= 0.9"
        )
    return out
