"""Each warning rule of the decision inspector fires on a recorded decision built to trigger it.

A bring decision of the real run is replayed with the belief just before it replaced by
one that makes the delivery wasteful by the robot's own belief; the page shows the
warning. The recorded belief itself, where it makes no rule fire, gives no warning.
"""

from __future__ import annotations

import dataclasses

import pytest
from recorded_run import RecordedRun

from agr.app import events as ev
from agr.app.dashboard import panels
from agr.app.dashboard.inspector import decision_warnings
from agr.app.dashboard.state import DashboardState


def _bring_decision(recorded: RecordedRun, specific: bool = False) -> tuple[int, ev.DecisionMade]:
    """The index and event of the first recorded bring decision made on a belief
    (``specific``: of a part that some hotel type does not use)."""
    run = recorded.first(ev.RunStarted)
    seen_belief = False
    for i, e in enumerate(recorded.events):
        seen_belief = seen_belief or isinstance(e, ev.BeliefUpdated)
        bring = isinstance(e, ev.DecisionMade) and e.task and e.task.name == "bring"
        if bring and seen_belief and isinstance(e, ev.DecisionMade) and e.task:
            if specific and all(e.task.part in p for p in run.types.values()):
                continue
            return i, e
    raise AssertionError("the recorded run has no such bring decision after a belief update")


def _with_belief(
    recorded: RecordedRun, change: dict[str, object], specific: bool
) -> DashboardState:
    """The state after the bring decision, with the belief before it changed."""
    index, decision = _bring_decision(recorded, specific)
    before = recorded.events[:index]
    belief = next(e for e in reversed(before) if isinstance(e, ev.BeliefUpdated))
    built = dataclasses.replace(belief, t=decision.t, **change)  # type: ignore[arg-type]
    return DashboardState.from_events([*before, built, decision], recorded.run_dir)


def test_the_recorded_belief_of_a_needed_delivery_gives_no_warning(recorded: RecordedRun) -> None:
    needed = [
        (i, e)
        for i, e in enumerate(recorded.events)
        if isinstance(e, ev.DecisionMade) and e.task and e.task.name == "bring"
    ]
    for index, decision in needed:
        state = DashboardState.from_events(recorded.events[: index + 1], recorded.run_dir)
        d = state.decisions[-1]
        assert decision.task is not None and d.part == decision.task.part
        if d.verdict == "needed":
            assert d.warnings == ()
            return
    raise AssertionError("the recorded run has no needed delivery")


@pytest.mark.parametrize(
    ("rule", "expected"),
    [
        ("assembled", "assembled) = 0.97"),
        ("empty", "container empty) = 0.03"),
        ("type", "does not use, at P("),
    ],
)
def test_each_rule_fires_on_a_decision_built_to_trigger_it(
    recorded: RecordedRun, rule: str, expected: str
) -> None:
    index, decision = _bring_decision(recorded, specific=rule == "type")
    assert decision.task is not None and decision.task.part is not None
    part = decision.task.part
    run = recorded.first(ev.RunStarted)
    belief = next(e for e in reversed(recorded.events[:index]) if isinstance(e, ev.BeliefUpdated))
    if rule == "assembled":
        change: dict[str, object] = {"p_assembled": {**belief.p_assembled, part: 0.97}}
    elif rule == "empty":
        change = {"p_empty": {**belief.p_empty, part: 0.03}}
    else:
        other = next(k for k, parts in run.types.items() if part not in parts)
        change = {"p_type": {k: (0.93 if k == other else 0.07) for k in run.types}}
    state = _with_belief(recorded, change, specific=rule == "type")
    d = state.decisions[-1]
    assert len(d.warnings) == 1 and expected in d.warnings[0]
    html = panels.planner_html(d, state.part_colours)
    assert 'class="agr-warning"' in html and expected in html
    assert "⚠" in panels.decision_label(d)


def test_rules_need_a_delivery_and_a_belief() -> None:
    belief = ev.BeliefUpdated(0.0, {"A": 1.0}, {"red": 1.0}, {"red": 0.0})
    assert decision_warnings(None, belief, {"A": ["red"]}) == []
    assert decision_warnings("red", None, {"A": ["red"]}) == []
    assert len(decision_warnings("red", belief, {"A": ["red"]})) == 2
