"""The paper's archetypal scenario, end to end: real physics, skills, planner, oracle."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.events import read_events


def test_archetypal_scenario_completes_with_the_oracle(tmp_path: Path) -> None:
    out = tmp_path / "run"
    code = main(["run", "archetypal", "--out", str(out), "--quiet"])
    summary = json.loads((out / "summary.json").read_text())
    assert code == 0 and summary["completed"], summary
    assert summary["completion_time"] < 1500
    brought = [b["part"] for b in summary["parts_brought"]]
    assert {"yellow", "dark_green"} <= set(brought)  # the parts the worker misses
    assert len(brought) == len(set(brought))  # one box per part: none is brought twice
    history = read_events(out / "events.jsonl")
    kinds = {e.kind for e in history}
    paths = [e.data for e in history if e.kind == "plan_path"]
    assert any(len(p.get("points", [])) >= 2 for p in paths)  # planned base paths
    assert any(p.get("arm_goal") for p in paths)  # and arm goals, for the dashboard
    # camera images lie in the run folder, named relative to it
    assert any(e.kind == "camera" and (out / e.data["path"]).exists() for e in history)
    turns = {
        tuple(round(v, 3) for v in e.data["bodies"]["worker"][3:])
        for e in history
        if e.kind == "poses"
    }
    assert len(turns) > 1  # the worker turns toward the parts it carries
    assert {
        "run_started",
        "tree",
        "node_status",
        "decision",
        "belief",
        "task_started",
        "task_finished",
        "skill_started",
        "skill_finished",
        "observation",
        "worker",
        "poses",
        "run_finished",
    } <= kinds
    assert (out / "timeline.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_archetypal_scenario_completes_with_cnn_perception(tmp_path: Path) -> None:
    out = tmp_path / "run"
    code = main(["run", "archetypal", "--perception", "cnn", "--out", str(out), "--quiet"])
    summary = json.loads((out / "summary.json").read_text())
    assert code == 0 and summary["completed"], summary
