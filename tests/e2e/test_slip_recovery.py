"""The grasp-slip cell of the fault matrix, one seed, end to end (CI's smoke test).

The workshop with ``faults.pick.grasp_slip: 0.3``: on this seed a box slips from the
hand while it is carried (low over the deck, so it lands upright there), is found with
the robot's own camera where it fell, is picked up again from there and delivered: the
bring task of the dropped box ends delivered.

Robust on a loaded machine: the planner is charged a fixed simulated second per
decision (``charge``, no wall-clock limit), so the run does not depend on the load.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.events import read_events
from agr.worlds.hotel import builtin_world

SEED = 2  # a seed whose carried box slips (asserted below)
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
        f"seed: {SEED}\nfaults: true\nlimits: {{sim_seconds: 300}}\n"
    )
    out = tmp_path / "run"
    main(["run", str(scenario), "--out", str(out), "--quiet"])
    summary = json.loads((out / "summary.json").read_text())
    assert summary["ended"] in ("completed", "time_limit")
    history = read_events(out / "events.jsonl")
    skills = [(e.t, e.data) for e in history if e.kind == "skill_finished"]
    slips = [(t, s) for t, s in skills if s["reason"] == "grasp_slipped"]
    assert slips, "this seed must slip a grasp"
    slip_t, slip = slips[0]
    part = slip["params"].get("part")
    after = [(s["skill"], s["outcome"]) for t, s in skills if t >= slip_t and s is not slip]
    # found with the robot's camera where it fell, on the robot's deck ...
    assert after[0] == ("locate_box", "succeeded"), after
    found = next(
        e.data
        for e in history
        if e.kind == "observation" and e.data.get("action") == "locate_box" and e.data.get("ok")
    )
    assert found["camera"] == "robot" and found["pixels"] > 0
    # ... picked up again from there, driven to the inventory table and put down
    rest = after[1:]
    assert ("pick_box", "succeeded") in rest, after
    picked = rest.index(("pick_box", "succeeded"))
    assert ("place_box", "succeeded") in rest[picked:], after
    # the bring task of the dropped box ends delivered
    ended = [
        e.data
        for e in history
        if e.kind == "task_finished" and e.data["task"] == "bring" and e.t > slip_t
    ]
    assert ended, "the bring task of the dropped box must end"
    assert ended[0]["outcome"] == "succeeded" and ended[0]["observation"] == 1, ended[0]
    if part is not None:
        placed = [
            s
            for t, s in skills
            if t > slip_t and s["skill"] == "place_box" and s["outcome"] == "succeeded"
        ]
        assert placed[0]["params"].get("part") == part
