"""A part the physics loses (below the floor) ends the run at once, said so, not completed.

The suite run that lost the orange part 50 m below the floor ran on for 30 minutes of
wall time with a worker that could never finish. Here a real run of the quick scenario
has a part knocked through the floor a few seconds in.
"""

from __future__ import annotations

import json
from pathlib import Path

from agr.app.runner import ScenarioRun
from agr.app.scenario import load_scenario
from agr.worlds.geometry import Pose3D

QUICK = Path(__file__).resolve().parents[2] / "worlds" / "scenarios" / "quick.yaml"
LOST_AT = 4.0  # simulated seconds


class _ThroughTheFloor:
    """A clock component that puts one part 1 m under the floor at ``LOST_AT``."""

    def __init__(self, run: ScenarioRun) -> None:
        self.run = run
        self.done = False

    def step(self, now: float, dt: float) -> None:
        if not self.done and now >= LOST_AT:
            self.done = True
            scene = self.run.scene
            body = scene.part_bodies("red")[0]
            x, y, _ = scene.body_pose(body).position
            scene.set_body_pose(body, Pose3D((x, y, -1.0)))


class _FaultyRun(ScenarioRun):
    def _setup(self) -> None:
        super()._setup()
        self.clock.add(_ThroughTheFloor(self))


def test_a_part_below_the_floor_ends_the_run_with_a_physics_fault(tmp_path: Path) -> None:
    lines: list[str] = []
    run = _FaultyRun(load_scenario(QUICK), tmp_path / "run", progress=lines.append)
    result = run.run()
    summary = result.summary
    assert summary["ended"] == "physics_fault"
    assert not summary["completed"]
    (fault,) = summary["physics_faults"]
    assert fault["body"] == "part/red/0" and fault["where"] == "below the floor"
    assert LOST_AT <= fault["t"] <= LOST_AT + 1.0  # checked once a simulated second
    assert fault["position"][2] < -0.9
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["ended"] == "physics_fault"
    logged = [
        json.loads(line)
        for line in (tmp_path / "run" / "events.jsonl").read_text().splitlines()
        if '"kind": "log"' in line
    ]
    errors = [e for e in logged if e["level"] == "error" and e["source"] == "physics"]
    assert len(errors) == 1 and "part/red/0 is below the floor" in errors[0]["message"]
    assert any("part/red/0 is below the floor" in line for line in lines)
