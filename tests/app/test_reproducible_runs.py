"""With a fixed planning charge and a budget in simulations, a seed fixes the whole run."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from agr.app.cli import main
from agr.app.events import read_events
from agr.worlds.hotel import builtin_world

SCENARIO = """scenario: reproducible
world: {world}
planner: {{name: rage, simulations: 2048, time_limit: 0, charge: {charge}}}
perception: {{plugin: oracle}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 5
limits: {{sim_seconds: 400}}
"""


def run(tmp_path: Path, name: str, charge: float) -> tuple[dict[str, Any], list[Any]]:
    scenario = tmp_path / f"{name}.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop"), charge=charge))
    out = tmp_path / name
    assert main(["run", str(scenario), "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    decisions = [
        (round(e.t, 3), e.data["action"])
        for e in read_events(out / "events.jsonl")
        if e.kind == "decision"
    ]
    return summary, decisions


def test_a_seed_and_a_fixed_charge_give_the_same_run(tmp_path: Path) -> None:
    first, first_decisions = run(tmp_path, "first", charge=0.5)
    second, second_decisions = run(tmp_path, "second", charge=0.5)
    assert first_decisions == second_decisions and len(first_decisions) > 3
    same = ("completed", "completion_time", "worker_waiting_time", "parts_brought", "sim_seconds")
    assert {k: first[k] for k in same} == {k: second[k] for k in same}
    # Each decision is due exactly one charge after the last task ended.
    _, slower = run(tmp_path, "slower", charge=2.0)
    assert slower[0][0] >= 2.0 > first_decisions[0][0]
