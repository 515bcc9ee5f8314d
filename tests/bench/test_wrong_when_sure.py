"""A wrong delivery decided while the belief was sure of the true type is counted apart.

Issue 15's target is "no wrong-type delivery once the true type's posterior is ≥ 0.9":
a guess made at P = 0.6 may turn out wrong, a delivery made at P ≥ 0.9 must not.
"""

from __future__ import annotations

from agr.app import events
from agr.app.bench._scenario_runs import aggregate
from agr.app.summary import SURE, belief_when_decided, classify_deliveries

TYPE_A = ("red", "yellow", "dark_green")


def _bring(task_id: int, part: str, decided: float, done: float) -> list[events.Event]:
    task = events.TaskRef(task_id, "bring", 3, f"bring:{part}", part)
    return [
        events.DecisionMade(decided, 3, f"bring:{part}", task=task),
        events.TaskStarted(decided, "bring", task),
        events.TaskFinished(done, "bring", task_id, f"bring:{part}", "succeeded", duration=1.0),
    ]


def test_the_belief_in_effect_at_each_decision_is_read() -> None:
    history = [
        *_bring(1, "black", 5.0, 40.0),  # before any belief
        events.BeliefUpdated(6.0, {"A": 0.6, "B": 0.4}),
        *_bring(2, "orange", 10.0, 50.0),  # a guess at P(A) = 0.6
        events.BeliefUpdated(51.0, {"A": 0.95, "B": 0.05}),
        *_bring(3, "black", 60.0, 90.0),  # decided while sure of A
        events.BeliefUpdated(91.0, {"A": 0.2, "B": 0.8}),  # after it: not the decision's
    ]
    deliveries = classify_deliveries(history, TYPE_A, initial=set())
    assert [d.verdict for d in deliveries] == ["wrong", "wrong", "wrong"]
    sure = belief_when_decided(history, deliveries, "A")
    assert sure == [None, 0.6, 0.95]
    assert sum(1 for p in sure if p is not None and p >= SURE) == 1


def test_the_suite_total_adds_them_up() -> None:
    base = {"completed": True, "completion_time": 1.0, "worker_waiting_time": 0.0}
    base |= {"robot_bring_time": 0.0, "parts_brought": [{"part": "black", "verdict": "wrong"}]}
    total = aggregate([{**base, "wrong_when_sure": 1}, {**base, "wrong_when_sure": 0}, base])
    assert total["wrong_deliveries"] == 3
    assert total["wrong_when_sure"] == 1
