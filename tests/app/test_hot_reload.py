"""Hot reload: a valid tree edit is swapped in while a scenario runs; an invalid one is not."""

from __future__ import annotations

import threading
import time
from pathlib import Path

from agr.app import events
from agr.app.control import RunControl
from agr.app.runner import run_scenario
from agr.worlds.hotel import builtin_world

TREE = """tree: loop
root:
  sequence:
    memory: true
    children:
      - wait: {{seconds: 1}}
      - set: {{key: phase, value: {value}}}
"""


def wait_for(sub: events.Subscription, predicate, timeout: float = 60.0) -> events.Event:  # type: ignore[no-untyped-def]
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        event = sub.get(timeout=0.5)
        if event is not None and predicate(event):
            return event
    raise AssertionError("event did not arrive")


def test_valid_edits_are_swapped_in_and_invalid_ones_rejected(tmp_path: Path) -> None:
    tree = tmp_path / "loop.yaml"
    tree.write_text(TREE.format(value="one"))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        f"scenario: reload\nworld: {builtin_world('workshop')}\ntree: {tree}\nhotel_type: A\n"
        "limits: {sim_seconds: 60}\n"
    )
    bus = events.EventBus()
    sub = bus.subscribe()
    control = RunControl(real_time_factor=6.0)
    runner = threading.Thread(
        target=run_scenario,
        args=(scenario,),
        kwargs={"bus": bus, "control": control, "out_dir": tmp_path / "run"},
        daemon=True,
    )
    runner.start()
    try:
        wait_for(sub, lambda e: e.kind == events.NODE_STATUS)
        tree.write_text(TREE.format(value="two"))
        reload = wait_for(sub, lambda e: e.kind == events.RELOAD)
        assert reload.data["accepted"] is True
        tree_event = wait_for(sub, lambda e: e.kind == events.TREE)
        assert any(n["params"].get("value") == "two" for n in tree_event.data["nodes"])
        tree.write_text(TREE.format(value="three").replace("wait:", "wiat:"))
        rejected = wait_for(sub, lambda e: e.kind == events.RELOAD)
        assert (
            rejected.data["accepted"] is False and "unknown node 'wiat'" in rejected.data["error"]
        )
        after = wait_for(sub, lambda e: e.kind == events.NODE_STATUS)  # the old tree runs on
        assert after.t > rejected.t
    finally:
        control.stop()
        runner.join(timeout=60)
    assert not runner.is_alive()
    assert (tmp_path / "run" / "events.jsonl").exists()


BROKEN_EDITS = {
    # a self-referencing anchor: a RecursionError deep in the loader before its fix
    "recursive anchor": "tree: loop\nroot: &a\n  sequence:\n    children: [*a]\n",
    # parameters given as a list: a TypeError in the loader before its fix
    "params as a list": TREE.format(value="four") + "params: [{x: 1}]\n",
}


def test_no_edit_of_a_watched_tree_stops_the_run(tmp_path: Path) -> None:
    """Whatever fails while reading or building the new tree, the old one keeps running."""
    tree = tmp_path / "loop.yaml"
    tree.write_text(TREE.format(value="one"))
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        f"scenario: reload\nworld: {builtin_world('workshop')}\ntree: {tree}\nhotel_type: A\n"
        "limits: {sim_seconds: 60}\n"
    )
    bus = events.EventBus()
    sub = bus.subscribe()
    control = RunControl(real_time_factor=6.0)
    failures: list[BaseException] = []

    def run() -> None:
        try:
            run_scenario(scenario, bus=bus, control=control, out_dir=tmp_path / "run")
        except BaseException as exc:  # the test fails on it below
            failures.append(exc)

    runner = threading.Thread(target=run, daemon=True)
    runner.start()
    try:
        wait_for(sub, lambda e: e.kind == events.NODE_STATUS)
        for what, text in BROKEN_EDITS.items():
            tree.write_text(text)
            rejected = wait_for(sub, lambda e: e.kind == events.RELOAD)
            assert rejected.data["accepted"] is False, what
            assert rejected.data["error"], what
            after = wait_for(sub, lambda e: e.kind == events.NODE_STATUS)  # the old tree runs
            assert after.t > rejected.t, what
        tree.write_text(TREE.format(value="five"))  # and a good edit is still taken
        assert wait_for(sub, lambda e: e.kind == events.RELOAD).data["accepted"] is True
    finally:
        control.stop()
        runner.join(timeout=60)
    assert not runner.is_alive() and not failures, failures
    summary = (tmp_path / "run" / "summary.json").read_text()
    assert '"ended": "stopped"' in summary
