"""The dashboard's state follows a real run's recorded events, section by section."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from recorded_run import RecordedRun

from agr.app import events as ev
from agr.app.dashboard.inspector import describe_observation
from agr.app.dashboard.state import DashboardState, fill_in
from agr.app.dashboard.timeline import ROBOT_LANE, WORKER_LANE


def _until(recorded: RecordedRun, predicate: object) -> DashboardState:
    """The state just after the first event for which ``predicate(event)`` holds."""
    state = DashboardState(recorded.run_dir)
    for event in recorded.events:
        state.apply(event)
        if predicate(event):  # type: ignore[operator]
            return state
    raise AssertionError("no such event in the recorded run")


def test_the_whole_run_folds_without_a_gap(recorded: RecordedRun) -> None:
    state = DashboardState.from_events(recorded.events, recorded.run_dir)
    assert state.run is not None and state.run.scenario == "quick"
    assert state.finished == recorded.summary
    assert len(state.decisions) == recorded.summary["decisions"]
    assert state.nodes and state.belief.t and state.bodies and state.joints
    assert state.cameras and all(c.path.is_file() for c in state.cameras.values())
    assert any(s.lane == WORKER_LANE for s in state.timeline.segments)
    assert any(s.lane == ROBOT_LANE and s.kind == "bring" for s in state.timeline.segments)
    assert state.errors == []


def test_no_status_stays_running_after_the_run(recorded: RecordedRun) -> None:
    before_end = DashboardState.from_events(recorded.events[:-1], recorded.run_dir)
    assert "RUNNING" in before_end.statuses.values()
    state = DashboardState.from_events(recorded.events, recorded.run_dir)
    assert "RUNNING" not in state.statuses.values() and state.running == []


def test_tree_names_and_parameters_are_filled_in_from_the_task(recorded: RecordedRun) -> None:
    state = _until(recorded, lambda e: isinstance(e, ev.TaskStarted) and e.task == "bring")
    part = state.current_task.part if state.current_task else None
    assert part
    raw = [n.name for n in state.nodes]
    shown = [n.name for n in state.shown_nodes()]
    assert "bring {task.part}" in raw and f"bring {part}" in shown
    assert not any("{task." in n for n in shown)
    navigate = [n for n in state.shown_nodes() if n.type == "navigate"]
    assert navigate and all(n.params["part"] == part for n in navigate)
    assert fill_in("no {placeholder}", state.current_task) == "no {placeholder}"


def test_every_decision_has_its_belief_candidates_and_what_followed(
    recorded: RecordedRun,
) -> None:
    state = DashboardState.from_events(recorded.events, recorded.run_dir)
    beliefs = recorded.all(ev.BeliefUpdated)
    first, later = state.decisions[0], state.decisions[1:]
    assert first.belief is None  # the prior: no update before the first decision
    for d in later:
        assert d.belief is not None and d.belief.t <= d.t
        assert d.belief == max((b for b in beliefs if b.t <= d.t), key=lambda b: b.t)
    for d in state.decisions:
        assert (d.actions and any(a.action == d.action for a in d.actions)) or d.fallback
        assert d.seconds > 0 and d.simulations > 0
    finished = [d for d in state.decisions if d.outcome is not None]
    assert len(finished) == len(recorded.all(ev.TaskFinished))
    looks = [d for d in finished if d.part is None and d.outcome == "succeeded"]
    assert looks and all(d.observation and ":" in d.observation for d in looks)
    brings = [d for d in finished if d.part is not None]
    assert brings and all(d.observation in ("delivered", "not delivered") for d in brings)


def test_verdicts_of_the_inspector_are_the_summarys(recorded: RecordedRun) -> None:
    state = DashboardState.from_events(recorded.events, recorded.run_dir)
    delivered = [d for d in state.decisions if d.part is not None and d.observation == "delivered"]
    assert [(d.part, d.verdict) for d in delivered] == [
        (b["part"], b["verdict"]) for b in recorded.summary["parts_brought"]
    ]


def test_observations_are_decoded_into_words(recorded: RecordedRun) -> None:
    run = recorded.first(ev.RunStarted)
    parts, types = [p.name for p in run.parts], list(run.types)
    texts = {
        o.action: describe_observation(o, parts, types) for o in recorded.all(ev.ObservationMade)
    }
    assert texts["inventory"].startswith("inventory: ")
    assert texts["workspace"].startswith("workspace: ")
    assert texts["type"].startswith("type: ")
    looks = recorded.all(ev.ObservationMade)
    first_inventory = next(o for o in looks if o.action == "inventory" and any(o.bits))
    named = describe_observation(first_inventory, parts, types).split(": ")[1].split(", ")
    assert named == [p for p, bit in zip(parts, first_inventory.bits, strict=True) if bit]
    nothing = dataclasses.replace(first_inventory, bits=[False] * len(parts))
    assert describe_observation(nothing, parts, types) == "inventory: none (parts on the table)"
    assert describe_observation(
        dataclasses.replace(first_inventory, action="type", value=1), parts, types
    ) == (f"type: {types[0]}")
    assert "failed (dark)" in describe_observation(
        dataclasses.replace(first_inventory, ok=False, reason="dark"), parts, types
    )


def test_the_log_has_every_tasks_outcome_and_warnings(recorded: RecordedRun) -> None:
    state = DashboardState.from_events(recorded.events, recorded.run_dir)
    finished = recorded.all(ev.TaskFinished)
    outcomes = [line for line in state.log if " succeeded in " in line or " failed in " in line]
    assert len(outcomes) == len(finished)
    assert state.log[-1].endswith("run finished")
    warned = DashboardState.from_events(
        [*recorded.events, ev.LogMessage(500.0, "warning", "planner slow")]
    )
    assert warned.log[-1].endswith("[warning] planner slow") and not warned.errors
    failed = DashboardState.from_events(
        [*recorded.events, ev.LogMessage(500.0, "error", "plugin broke")]
    )
    assert failed.errors == ["plugin broke"] and failed.versions["errors"] > 0


def test_carried_box_target_and_part_in_hand_follow_the_run(recorded: RecordedRun) -> None:
    picked = _until(
        recorded,
        lambda e: (
            isinstance(e, ev.SkillFinished) and e.skill == "pick_box" and e.outcome == "succeeded"
        ),
    )
    assert picked.carried == picked.target and picked.carried is not None
    placed = _until(
        recorded,
        lambda e: (
            isinstance(e, ev.SkillFinished) and e.skill == "place_box" and e.outcome == "succeeded"
        ),
    )
    assert placed.carried is None
    assembling = _until(
        recorded,
        lambda e: (
            isinstance(e, ev.WorkerActivity)
            and e.event == "step_started"
            and e.action == "assemble"
        ),
    )
    assert assembling.in_hand is not None


def test_a_camera_path_outside_the_run_folder_is_not_read(
    recorded: RecordedRun, tmp_path: Path
) -> None:
    state = DashboardState(recorded.run_dir)
    state.apply(recorded.first(ev.RunStarted))
    state.apply(ev.CameraImage(1.0, "workspace", "../../../../etc/passwd"))
    state.apply(ev.CameraImage(1.0, "other", str(tmp_path / "x.png")))
    assert state.cameras == {}
    assert sum("outside the run folder" in line for line in state.log) == 2


def test_a_new_run_starts_afresh_and_every_panel_redraws(recorded: RecordedRun) -> None:
    state = DashboardState.from_events(recorded.events, recorded.run_dir)
    before = dict(state.versions)
    state.apply(dataclasses.replace(recorded.first(ev.RunStarted), t=0.0, seed=2))
    assert state.nodes == [] and state.belief.t == [] and state.decisions == []
    assert state.finished is None and state.timeline.segments == []
    assert all(state.versions[k] > before[k] for k in before)
    assert state.run is not None and state.run.seed == 2
