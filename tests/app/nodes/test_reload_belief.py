"""A hot reload that would drop a decision node's belief says so; one that keeps the
node's name keeps its belief."""

from __future__ import annotations

import threading
import time
from pathlib import Path

from agr.app import events
from agr.app.control import RunControl
from agr.app.runner import run_scenario
from agr.worlds.hotel import builtin_world

TREE = """tree: decide_only
root:
  sequence:
    memory: false
    children:
      - agr_decision: {{name: {name}, planner: rage, simulations: 64}}
      - task_switch:
          observe_workspace: {{include: tasks/observe_workspace.yaml}}
          observe_inventory: {{include: tasks/observe_inventory.yaml}}
          inspect_type: {{include: tasks/inspect_type.yaml}}
          bring: {{include: tasks/bring_part.yaml, with: {{part: "{{task.part}}"}}}}
"""


def wait_for(sub: events.Subscription, kind: str, timeout: float = 90.0) -> events.Event:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        event = sub.get(timeout=0.5)
        if event is not None and event.kind == kind:
            return event
    raise AssertionError(f"no {kind} event")


def test_renaming_the_decision_node_warns_that_its_belief_is_dropped(tmp_path: Path) -> None:
    tree = tmp_path / "decide.yaml"
    tree.write_text(TREE.format(name="decide"))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        f"scenario: reload\nworld: {builtin_world('workshop')}\ntree: {tree}\nhotel_type: A\n"
        "planner: {charge: 0.2}\nlimits: {sim_seconds: 120}\n"
    )
    bus = events.EventBus()
    sub = bus.subscribe()
    control = RunControl()
    printed: list[str] = []
    runner = threading.Thread(
        target=run_scenario,
        args=(scenario,),
        kwargs={
            "bus": bus,
            "control": control,
            "out_dir": tmp_path / "run",
            "progress": printed.append,
        },
        daemon=True,
    )
    runner.start()
    try:
        wait_for(sub, events.BELIEF)
        tree.write_text(TREE.format(name="decide").replace("memory: false", "memory: False"))
        kept = wait_for(sub, events.RELOAD)
        assert kept.data["accepted"] is True and kept.data["warning"] is None
        tree.write_text(TREE.format(name="chooser"))
        renamed = wait_for(sub, events.RELOAD)
        assert renamed.data["accepted"] is True
        assert "no decision node named 'decide'" in renamed.data["warning"]
        assert any("warning:" in line and "'decide'" in line for line in printed)
    finally:
        control.stop()
        runner.join(timeout=60)
    assert not runner.is_alive()
