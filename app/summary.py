"""The summary of a run, computed from its event stream (so a replay gives the same)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from agr.app import events
from agr.app.scenario import Scenario


def summarise(
    history: Sequence[events.Event], scenario: Scenario, wall_seconds: float
) -> dict[str, Any]:
    """Completion, waiting, robot busy time, deliveries and decisions of one run."""
    s = scenario.spec
    hotel = scenario.world.hotel
    wanted = set(hotel.types[s.hotel_type])
    initial = set(scenario.world.inventory.parts)
    end = max((e.t for e in history), default=0.0)
    completed_at = next(
        (
            e.t
            for e in history
            if e.kind == events.WORKER and e.data.get("event") == "hotel_complete"
        ),
        None,
    )
    waiting, since = 0.0, None
    for e in history:
        if e.kind != events.WORKER:
            continue
        if e.data.get("event") == "waiting_started" and since is None:
            since = e.t
        elif e.data.get("event") == "waiting_ended" and since is not None:
            waiting += e.t - since
            since = None
    if since is not None:
        waiting += end - since
    busy = {"perception": 0.0, "bring": 0.0}
    brought: list[dict[str, Any]] = []
    failed_deliveries = 0
    for e in history:
        if e.kind != events.TASK_FINISHED:
            continue
        kind = "bring" if e.data.get("task") == "bring" else "perception"
        busy[kind] += float(e.data.get("duration") or 0.0)
        if kind == "bring":
            part = str(e.data.get("label", "")).removeprefix("bring:")
            if e.data.get("outcome") == "succeeded":
                brought.append(
                    {
                        "part": part,
                        "t": e.t,
                        "in_type": part in wanted,
                        "needed": part in wanted and part not in initial,
                    }
                )
            else:
                failed_deliveries += 1
    decisions = [e for e in history if e.kind == events.DECISION]
    latencies = [float(e.data.get("seconds") or 0.0) for e in decisions]
    fallbacks = sum(
        1
        for e in history
        if e.kind == events.LOG and "falling back" in str(e.data.get("message", ""))
    )
    sim_seconds = completed_at if completed_at is not None else end
    return {
        "scenario": s.scenario,
        "seed": s.seed,
        "hotel_type": s.hotel_type,
        "completed": completed_at is not None,
        "completion_time": completed_at,
        "sim_seconds": sim_seconds,
        "wall_seconds": wall_seconds,
        "real_time_factor": sim_seconds / wall_seconds if wall_seconds > 0 else None,
        "worker_waiting_time": waiting,
        "robot_busy_time": busy["perception"] + busy["bring"],
        "robot_perception_time": busy["perception"],
        "robot_bring_time": busy["bring"],
        "parts_brought": brought,
        "failed_deliveries": failed_deliveries,
        "needed_parts": sorted(wanted - initial),
        "wrong_parts_brought": sorted({b["part"] for b in brought if not b["in_type"]}),
        "decisions": len(decisions),
        "mean_decision_latency": sum(latencies) / len(latencies) if latencies else None,
        "fallbacks": fallbacks,
    }
