"""The dashboard's state follows a scripted event stream, section by section."""

from __future__ import annotations

import math
from pathlib import Path

from dashboard_events import NODES, ev, scripted

from agr.app.dashboard.panels import task_html
from agr.app.dashboard.state import DashboardState
from agr.app.dashboard.timeline import ROBOT_LANE, WORKER_LANE, Timeline, task_kind, task_label


def test_tree_nodes_statuses_and_active_branch() -> None:
    state = DashboardState.from_events(scripted()[:5])
    assert [n.id for n in state.nodes] == ["root", "decide", "bring", "nav", "pick"]
    assert state.nodes[1].params == {"planner": "rage"}
    assert state.status("nav") == "RUNNING"
    assert state.status("pick") == "INVALID"
    assert state.tick == 4
    assert state.active_branch() == {"nav", "bring", "root"}


def test_statuses_change_and_task_is_followed() -> None:
    state = DashboardState.from_events(scripted()[:14])
    assert state.status("nav") == "SUCCESS"
    assert state.status("pick") == "RUNNING"
    assert state.active_branch() == {"pick", "bring", "root"}
    assert state.task is not None
    assert (state.task.name, state.task.params, state.task.outcome) == (
        "bring",
        {"part": "yellow"},
        None,
    )
    done = DashboardState.from_events(scripted()[:16])
    assert done.task is not None and done.task.outcome == "succeeded"
    assert done.task.params == {"part": "yellow"}


def test_a_new_tree_event_replaces_the_tree() -> None:
    events = scripted()[:5]
    reloaded = [{"id": "root", "name": "assist v2", "type": "Selector", "parent": None}]
    state = DashboardState.from_events([*events, ev("tree", 2.0, nodes=reloaded)])
    assert [n.name for n in state.nodes] == ["assist v2"]
    assert set(state.statuses) <= {"root"}
    assert state.running == []
    assert state.tree_generation == 2


def test_belief_series_and_the_step_the_type_was_assumed() -> None:
    state = DashboardState.from_events(scripted())
    b = state.belief
    assert b.t == [1.0, 8.5]
    assert b.p_type == {"A": [0.6, 0.95], "B": [0.4, 0.05]}
    assert b.entropy == [0.97, 0.29]
    assert b.step == [1, 2]  # the decision count when the belief came
    assert b.p_assembled == {"red": 1.0, "yellow": 0.1}
    assert b.p_empty["yellow"] == 0.0
    assert (b.assumed_type, b.assumed_step, b.assumed_t) == ("A", 2, 8.5)
    assert b.particles == 900
    assert any(m.kind == "assumed" and m.t == 8.5 for m in state.timeline.marks)


def test_planner_table_is_the_last_decision() -> None:
    first = DashboardState.from_events(scripted()[:4]).decision
    assert first is not None
    assert first.name == "bring yellow"
    assert [(a.name, a.visits, a.value) for a in first.actions] == [
        ("perceive", 300, 1.5),
        ("bring yellow", 1500, 4.25),
    ]
    assert first.sims_per_second == 4000.0
    last = DashboardState.from_events(scripted()).decision
    assert last is not None and last.fallback and last.particles == 900


def test_timeline_segments_of_both_lanes() -> None:
    state = DashboardState.from_events(scripted())
    worker = [
        (s.kind, s.part, s.start, s.end, s.outcome)
        for s in state.timeline.segments
        if s.lane == WORKER_LANE
    ]
    assert worker == [
        ("assemble", "red", 1.0, 3.0, "assembled"),
        ("assemble", "yellow", 3.5, 4.0, "failed"),
        ("waiting", "yellow", 4.0, 8.0, "appeared"),
    ]
    robot = [
        (s.kind, s.label, s.start, s.end) for s in state.timeline.segments if s.lane == ROBOT_LANE
    ]
    assert robot == [("bring", "bring yellow", 1.0, 8.0)]
    assert [m.kind for m in state.timeline.marks] == ["failed", "assumed"]


def test_open_segments_have_no_end_and_a_bare_assembled_gets_a_bar() -> None:
    line = Timeline()
    line.apply(ev("task_started", 2.0, task="perceive", params={}))
    assert line.segments[-1].end is None
    line.apply(ev("worker", 10.0, event="assembled", part="red"))
    seg = line.segments[-1]
    assert (seg.kind, seg.start, seg.end) == ("assemble", 8.0, 10.0)
    assert line.end_time() == 10.0


def test_task_names_map_to_the_figure_categories() -> None:
    assert task_kind("bring") == "bring" and task_label("bring", {"part": "red"}) == "bring red"
    assert (
        task_kind("inspect_inventory") == "search"
        and task_label("inspect_inventory", {}) == "search"
    )
    assert task_label("perceive", {}) == "recognise intentions"
    assert task_label("inspect_type", {}) == "inspect type"
    assert task_kind("wave") == "task"


def test_cameras_poses_plan_and_log(tmp_path: Path) -> None:
    state = DashboardState.from_events(scripted(), base_dir=tmp_path)
    assert list(state.cameras) == ["workspace"]
    frame = state.cameras["workspace"]
    assert frame.path == tmp_path / "cameras" / "ws.png"
    assert frame.detections[0]["part"] == "red"
    assert state.bodies["robot"][:3] == [1.0, 2.0, 0.0]
    assert state.joints == {"panda_joint1": 0.3}
    assert state.path == [(0.0, 0.0), (1.0, 1.0), (2.0, 1.0)]
    assert state.arm_goal == (2.0, 1.0, 0.5)
    assert state.log[-1].endswith("[warning] hello")
    assert state.colour("red") == (0.9, 0.1, 0.1)
    assert state.colour("unknown") == (0.6, 0.6, 0.6)


def test_versions_count_changes_and_a_new_run_starts_afresh() -> None:
    state = DashboardState()
    events = scripted()
    changed = state.apply(events[1])
    assert changed == {"tree"}
    tree_version = state.versions["tree"]
    state.apply(events[7])  # poses only
    assert state.versions["tree"] == tree_version
    for event in events[2:]:
        state.apply(event)
    before = dict(state.versions)
    state.apply(ev("run_started", 20.0, scenario="again", parts=[], types=["A"]))
    assert state.nodes == [] and state.belief.t == [] and state.timeline.segments == []
    assert all(state.versions[k] > before[k] for k in before)  # every panel redraws
    assert state.run["scenario"] == "again"


def test_unknown_kinds_and_missing_fields_do_not_break_the_state() -> None:
    state = DashboardState()
    assert state.apply(ev("something_new", 1.0, x=1)) == set()
    state.apply(ev("decision", 2.0))
    state.apply(ev("belief", 2.0, p_type={"C": 1.0}))
    assert state.decision is not None and state.decision.sims_per_second == 0.0
    assert state.belief.p_type == {"C": [1.0]}
    assert math.isnan(state.belief.entropy[0])
    assert NODES[0]["id"] == "root"


def test_the_runners_spellings_of_assumed_type_goal_and_task() -> None:
    """The runner sends type_assumed as a flag, a lone goal point, the task as params."""
    state = DashboardState.from_events(scripted()[:8])  # the robot's pose is known
    state.apply(ev("plan_path", 2.0, points=[[3.0, 4.0]], goal=[3.0, 4.0, 1.5]))
    assert state.path == [(1.0, 2.0), (3.0, 4.0)]  # drawn from where the robot is
    assert state.base_goal == (3.0, 4.0, 1.5) and state.arm_goal is None
    state.apply(ev("belief", 3.0, p_type={"A": 0.2, "B": 0.8}, type_assumed=True))
    assert state.belief.assumed_type == "B"
    task = {"id": 7, "name": "bring", "action": 5, "part": "red", "label": "bring:red"}
    state.apply(ev("task_started", 4.0, task="bring", params=task))
    html = task_html(state)
    assert "bring:red" in html and "part=red" in html and "id=7" not in html
