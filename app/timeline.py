"""The run's timeline picture, in the style of the paper's scenario figure.

Two lanes over simulated time: the worker (assembling, in each part's colour; waiting
for a missing part, hatched grey) and the robot (recognising intentions — the
perception tasks — in grey-blue; searching for and fetching a box, hatched in the
part's colour; bringing it to the inventory table, solid in the part's colour).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from agr.app import events

PERCEPTION_COLOUR = (0.55, 0.62, 0.75)
WAITING_COLOUR = (0.6, 0.6, 0.6)


def segments(history: Sequence[events.Event]) -> dict[str, list[tuple[float, float, str, str]]]:
    """Lane → (start, end, kind, part) segments; kinds: assemble, wait, perceive, search, bring."""
    colours_end = max((e.t for e in history), default=0.0)
    worker: list[tuple[float, float, str, str]] = []
    robot: list[tuple[float, float, str, str]] = []
    started: dict[str, float] = {}
    waiting: tuple[float, str] | None = None
    task_start: tuple[float, str, str] | None = None
    picked_at: float | None = None
    for e in history:
        d = e.data
        if e.kind == events.WORKER:
            event, part = d.get("event"), str(d.get("part") or "")
            if event == "step_started" and d.get("action") == "assemble":
                started[part] = e.t
            elif event == "assembled" and part in started:
                worker.append((started.pop(part), e.t, "assemble", part))
            elif event == "waiting_started":
                waiting = (e.t, part)
            elif event == "waiting_ended" and waiting is not None:
                worker.append((waiting[0], e.t, "wait", waiting[1]))
                waiting = None
        elif e.kind == events.TASK_STARTED:
            params = d.get("params") or {}
            task_start = (e.t, str(d.get("task")), str(params.get("part") or ""))
            picked_at = None
        elif e.kind == events.SKILL_FINISHED and d.get("skill") == "pick_box":
            if d.get("outcome") == "succeeded":
                picked_at = e.t
        elif e.kind == events.TASK_FINISHED and task_start is not None:
            t0, task, part = task_start
            if task == "bring":
                split = picked_at if picked_at is not None else e.t
                robot.append((t0, split, "search", part))
                if picked_at is not None:
                    robot.append((split, e.t, "bring", part))
            else:
                robot.append((t0, e.t, "perceive", ""))
            task_start = None
    if waiting is not None:
        worker.append((waiting[0], colours_end, "wait", waiting[1]))
    return {"worker": worker, "robot": robot}


def draw_timeline(history: Sequence[events.Event], path: Path) -> Path:
    """Draw the two-lane timeline of a run's events to a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    colours: dict[str, tuple[float, ...]] = {}
    for e in history:
        if e.kind == events.RUN_STARTED:
            colours = {p["name"]: tuple(p["colour"]) for p in e.data.get("parts", [])}
    lanes = segments(history)
    fig, ax = plt.subplots(figsize=(11, 2.8), dpi=110)
    for row, lane in ((1, "worker"), (0, "robot")):
        for start, end, kind, part in lanes[lane]:
            colour = colours.get(part, (0.5, 0.5, 0.5))
            style: dict[str, Any] = {"edgecolor": "black", "linewidth": 0.4}
            if kind == "wait":
                style.update(facecolor=WAITING_COLOUR, hatch="///")
            elif kind == "perceive":
                style.update(facecolor=PERCEPTION_COLOUR)
            elif kind == "search":
                style.update(facecolor=(*colour[:3], 0.35), hatch="..")
            else:
                style.update(facecolor=colour)
            ax.barh(row, max(end - start, 0.05), left=start, height=0.6, **style)
    ax.set_yticks([0, 1], ["robot", "worker"])
    ax.set_xlabel("simulated time (s)")
    ax.set_ylim(-0.6, 1.6)
    legend = [
        Patch(facecolor=WAITING_COLOUR, hatch="///", label="worker waiting"),
        Patch(facecolor=PERCEPTION_COLOUR, label="recognise intentions"),
        Patch(facecolor=(0.8, 0.8, 0.8), hatch="..", label="search box"),
        Patch(facecolor=(0.3, 0.3, 0.3), label="bring (part colour)"),
    ]
    ax.legend(handles=legend, loc="upper center", bbox_to_anchor=(0.5, -0.35), ncol=4, fontsize=8)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path
