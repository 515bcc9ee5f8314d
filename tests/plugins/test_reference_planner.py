"""A reference planner is shown the true world before every plan, and the run says so."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from agr.app.cli import main
from agr.app.events import read_events
from agr.worlds.hotel import builtin_world

SCENARIO = """scenario: reference
world: {world}
planner: {{name: rage, simulations: 256, time_limit: 0, charge: 0.5}}
perception: {{plugin: oracle}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 6
limits: {{sim_seconds: 70}}
"""


def test_a_reference_run_shows_the_truth_and_is_marked(installed: Path, tmp_path: Path) -> None:
    scenario = tmp_path / "reference.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop")))
    out = tmp_path / "run"
    assert main(["run", str(scenario), "--planner", "peeking", "--out", str(out), "--quiet"]) in (
        0,
        1,
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["reference"] is True and summary["planner"] == "peeking"
    shown = sys.modules["faulty_planners"].Peeking.shown
    decisions = [e for e in read_events(out / "events.jsonl") if e.kind == "decision"]
    assert len(shown) >= len(decisions) >= 3  # before every plan
    first = shown[0]
    assert first.hotel_type == "A" and first.assembled == frozenset()
    assert first.inventory == {"red", "purple", "magenta", "orange", "bright_green"}
    assert {"yellow", "dark_green", "black"} <= first.in_storage
    # The worker's needs come with the truth: only a part of its type that is neither
    # mounted nor at hand (tests/worlds/test_world_worker.py sees one told).
    type_a = {"bright_green", "dark_green", "magenta", "purple", "red", "yellow"}
    for truth in shown:
        assert truth.needed <= type_a - truth.inventory - truth.assembled
    history = read_events(out / "events.jsonl")
    last_plan = decisions[-1].t
    delivered = {
        str(e.data["label"]).removeprefix("bring:")
        for e in history
        if e.kind == "task_finished"
        and e.data["task"] == "bring"
        and e.data["outcome"] == "succeeded"
        and e.t < last_plan
    }
    if delivered:  # a box delivered before the last plan had left storage by then
        assert not delivered & shown[-1].in_storage
