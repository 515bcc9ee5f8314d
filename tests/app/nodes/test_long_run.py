"""A live run keeps one belief for hundreds of decisions: no horizon, no fallback, no
return to the prior (the model's 100-step horizon belongs to benchmark episodes only)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.events import read_events
from agr.worlds.hotel import builtin_world

SCENARIO = """scenario: long
world: {world}
planner: {{name: rage, simulations: 256, time_limit: 0, charge: 0.2}}
perception: {{plugin: oracle}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 3
limits: {{sim_seconds: 1150}}
"""


def slow_world(tmp_path: Path) -> Path:
    """The workshop with a slow worker: a decision every 200 s instead of 12.5 s (in the
    world and in the robot's model), so the hotel takes longer than the run's limit and
    the robot keeps deciding, mostly by looking, until then."""
    text = builtin_world("workshop").read_text()
    assert text.count("pace: 12.5") == 2
    world = tmp_path / "slow_workshop.yaml"
    world.write_text(text.replace("pace: 12.5", "pace: 200.0"))
    return world


@pytest.mark.slow
def test_four_hundred_decisions_keep_one_belief(tmp_path: Path) -> None:
    scenario = tmp_path / "long.yaml"
    scenario.write_text(SCENARIO.format(world=slow_world(tmp_path)))
    out = tmp_path / "run"
    assert main(["run", str(scenario), "--out", str(out), "--quiet"]) == 1  # never complete
    summary = json.loads((out / "summary.json").read_text())
    assert summary["decisions"] >= 400, summary["decisions"]
    assert summary["fallbacks"] == 0 and summary["belief_resets"] == 0
    assert summary["belief_updates"] >= 399
    # The decision node's own work in a tick stays under 50 ms over the whole run (CPU
    # time of the tick thread net of the VM's steal, see agr.app.workclock).
    assert summary["max_decision_tick_work_seconds"] < 0.05
    assert summary["max_tick_work_seconds"] <= 0.05  # the whole tree too (renders off the tick)
    events = list(read_events(out / "events.jsonl"))
    entropy = [float(e.data["entropy"]) for e in events if e.kind == "belief"]
    assert len(entropy) >= 399
    # Once the type is known (an A-only part is mounted), it stays known: the belief
    # never jumps back to the uniform prior (1 bit).
    known = next(i for i, h in enumerate(entropy) if h < 0.2)
    assert known < len(entropy) - 100 and max(entropy[known:]) < 0.9
    assert not any(e.kind == "log" and e.data.get("level") == "warning" for e in events)
