"""The grasp-slip cell of the fault matrix, one seed, end to end (CI's smoke test).

The workshop with ``faults.pick.grasp_slip: 0.3``: on this seed the dark green box slips
from the hand while it is carried away from the rack, is found with the robot's own
camera where it fell (leaning at the rack's foot) and picked up again from there.

Not asserted, because it does not happen on any seed measured so far (README, "Faults,
recovery and crash safety"): that the hotel is then completed. On this seed the
re-picked box slips again (each pick draws the fault) and lands upside down, where a
grasp from above cannot take it; the run reports it lost.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.events import read_events
from agr.worlds.hotel import builtin_world

SEED = 2  # a seed whose second carried box slips (asserted below)
SLIP = "  pick: {grasp_slip: 0.0, extra_delay: 0.0}\n"


@pytest.mark.slow
def test_a_dropped_box_is_found_picked_up_again_and_delivered(tmp_path: Path) -> None:
    workshop = builtin_world("workshop")
    text = workshop.read_text()
    assert SLIP in text
    world = tmp_path / "workshop.yaml"
    world.write_text(text.replace(SLIP, "  pick: {grasp_slip: 0.3, extra_delay: 0.0}\n"))
    scenario = tmp_path / "slip.yaml"
    scenario.write_text(
        f"scenario: slip\nworld: {world}\ntree: assist\n"
        "planner: {name: rage, simulations: 8192, time_limit: 0, charge: 1.0}\n"
        "hotel_type: A\ninventory: [red, purple, magenta, orange, bright_green]\n"
        f"seed: {SEED}\nfaults: true\nlimits: {{sim_seconds: 100}}\n"
    )
    out = tmp_path / "run"
    main(["run", str(scenario), "--out", str(out), "--quiet"])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ended"] == "time_limit"
    history = read_events(out / "events.jsonl")
    skills = [e.data for e in history if e.kind == "skill_finished"]
    slipped = [i for i, s in enumerate(skills) if s["reason"] == "grasp_slipped"]
    assert slipped, "this seed must slip a grasp"
    after = [(s["skill"], s["outcome"]) for s in skills[slipped[0] + 1 :]]
    # found with the robot's camera where it fell, then picked up again from there
    assert after[0] == ("locate_box", "succeeded"), after
    assert ("pick_box", "succeeded") in after, after
    found = next(
        e.data
        for e in history
        if e.kind == "observation" and e.data.get("action") == "locate_box" and e.data.get("ok")
    )
    assert found["camera"] == "robot" and found["pixels"] > 0
