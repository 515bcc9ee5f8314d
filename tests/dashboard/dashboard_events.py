"""A scripted event stream for the dashboard tests (a short, hand-written run)."""

from __future__ import annotations

from typing import Any

from agr.app.events import Event


def ev(kind: str, t: float, **data: Any) -> Event:
    return Event(kind, t, data)


NODES = [
    {"id": "root", "name": "assist", "type": "Sequence", "parent": None, "params": {}},
    {
        "id": "decide",
        "name": "AGR decision",
        "type": "AGRDecision",
        "parent": "root",
        "params": {"planner": "rage"},
    },
    {"id": "bring", "name": "bring", "type": "Sequence", "parent": "root", "params": {}},
    {
        "id": "nav",
        "name": "navigate",
        "type": "Action",
        "parent": "bring",
        "params": {"to": "storage"},
    },
    {"id": "pick", "name": "pick box", "type": "Action", "parent": "bring", "params": {}},
]


def scripted() -> list[Event]:
    """A short run: tree, two decisions, a bring task, beliefs, worker events, a camera."""
    parts = [
        {"name": "red", "colour": [0.9, 0.1, 0.1]},
        {"name": "yellow", "colour": [0.95, 0.9, 0.1]},
    ]
    return [
        ev(
            "run_started",
            0.0,
            scenario="s",
            world="workshop",
            seed=7,
            planner="rage",
            perception="oracle",
            parts=parts,
            types=["A", "B"],
        ),
        ev("tree", 0.0, nodes=NODES),
        ev("worker", 1.0, event="step_started", action="assemble", part="red"),
        ev(
            "decision",
            1.0,
            action=3,
            name="bring yellow",
            simulations=2000,
            seconds=0.5,
            particles=1000,
            actions=[
                {"action": 0, "name": "perceive", "visits": 300, "value": 1.5},
                {"action": 3, "name": "bring yellow", "visits": 1500, "value": 4.25},
            ],
            fallback=False,
        ),
        ev(
            "node_status",
            1.0,
            changes={"root": "RUNNING", "decide": "SUCCESS", "bring": "RUNNING", "nav": "RUNNING"},
            running=["nav"],
            tick=4,
        ),
        ev("task_started", 1.0, task="bring", params={"part": "yellow"}),
        ev(
            "belief",
            1.0,
            p_type={"A": 0.6, "B": 0.4},
            p_assembled={"red": 0.2, "yellow": 0.0},
            p_empty={"red": 0.1, "yellow": 0.9},
            entropy=0.97,
            type_assumed=None,
            particles=1000,
        ),
        ev(
            "poses",
            1.5,
            bodies={"robot": [1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0]},
            joints={"panda_joint1": 0.3},
        ),
        ev("worker", 3.0, event="assembled", part="red"),
        ev("worker", 3.5, event="step_started", action="assemble", part="yellow"),
        ev("worker", 4.0, event="failed", part="yellow", reason="missing"),
        ev("worker", 4.0, event="waiting_started", part="yellow"),
        ev("plan_path", 4.0, points=[[0, 0], [1, 1], [2, 1]], arm_goal=[2.0, 1.0, 0.5]),
        ev(
            "node_status",
            5.0,
            changes={"nav": "SUCCESS", "pick": "RUNNING"},
            running=["pick"],
            tick=9,
        ),
        ev(
            "camera",
            5.0,
            name="workspace",
            path="cameras/ws.png",
            detections=[
                {
                    "region": "left_wall",
                    "part": "red",
                    "confidence": 0.9,
                    "box": [1, 2, 10, 12],
                    "camera": "workspace",
                }
            ],
        ),
        ev("task_finished", 8.0, task="bring", outcome="succeeded", reason=None, duration=7.0),
        ev("worker", 8.0, event="waiting_ended", part="yellow", reason="appeared"),
        ev(
            "decision",
            8.5,
            action=0,
            name="perceive",
            simulations=1000,
            seconds=0.25,
            particles=900,
            actions=[],
            fallback=True,
        ),
        ev(
            "belief",
            8.5,
            p_type={"A": 0.95, "B": 0.05},
            p_assembled={"red": 1.0, "yellow": 0.1},
            p_empty={"red": 0.1, "yellow": 0.0},
            entropy=0.29,
            type_assumed="A",
            particles=900,
        ),
        ev("log", 9.0, level="warning", message="hello"),
    ]
