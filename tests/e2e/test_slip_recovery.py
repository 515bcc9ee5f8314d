"""The grasp-slip cell of the fault matrix, one seed, end to end (CI's smoke test).

The workshop with ``faults.pick.grasp_slip: 0.3``: on this seed the dark green box slips
from the hand while it is carried, is found with the robot's own camera where it fell,
the robot drives to it and tries to pick it up from there, and the bring task ends
(delivered, or reported lost) instead of looping.

Not asserted, because it does not happen reliably (README, "Faults, recovery and crash
safety"): that the re-pick succeeds, and that the hotel is then completed. A box that
lands tilted or upright on the floor is often not taken by the grasp from above.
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
def test_a_dropped_box_is_found_and_a_pick_from_where_it_lies_is_tried(tmp_path: Path) -> None:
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
        f"seed: {SEED}\nfaults: true\nlimits: {{sim_seconds: 300}}\n"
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
    # found with the robot's camera where it fell, driven to, and a pick tried there
    assert after[0] == ("locate_box", "succeeded"), after
    assert ("navigate", "succeeded") in after, after
    assert any(skill == "pick_box" for skill, _ in after), after
    slip_t = next(
        e.t for e in history if e.kind == "skill_finished" and e.data["reason"] == "grasp_slipped"
    )
    ended = [
        e.data
        for e in history
        if e.kind == "task_finished" and e.data["task"] == "bring" and e.t > slip_t
    ]
    assert ended, "the bring task of the dropped box must end, delivered or lost"
    found = next(
        e.data
        for e in history
        if e.kind == "observation" and e.data.get("action") == "locate_box" and e.data.get("ok")
    )
    assert found["camera"] == "robot" and found["pixels"] > 0
