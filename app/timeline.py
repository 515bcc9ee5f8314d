"""The run's timeline picture, in the style of the paper's scenario figure.

Two lanes over simulated time: the worker (assembling, in each part's colour; waiting
for a missing part, hatched grey) and the robot (recognising intentions — the
perception tasks — in grey-blue; searching for and fetching a box, hatched in the
part's colour; bringing it to the inventory table, solid in the part's colour).
A delivery that was wasted is marked by its verdict (``agr.app.summary``): a redundant
one (the part was already on the table or the hotel) with a thick orange outline and
"R", a wrong one (the true type does not use the part) with a thick red outline, cross
hatching and "W"; needed deliveries stay plain. The title names the scenario, seed,
planner and outcome.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from agr.app import events
from agr.app.summary import Delivery, classify_deliveries

if TYPE_CHECKING:
    from matplotlib.figure import Figure

PERCEPTION_COLOUR = (0.55, 0.62, 0.75)
WAITING_COLOUR = (0.6, 0.6, 0.6)
VERDICT_STYLE: dict[str, dict[str, Any]] = {
    "redundant": {"edgecolor": (1.0, 0.55, 0.0), "linewidth": 2.5, "mark": "R"},
    "wrong": {"edgecolor": (0.85, 0.0, 0.0), "linewidth": 2.5, "hatch": "xx", "mark": "W"},
}
"""How a wasted delivery's segments are drawn (needed ones keep the plain style)."""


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
        if isinstance(e, events.WorkerActivity):
            part = e.part or ""
            if e.event == "step_started" and e.action == "assemble":
                started[part] = e.t
            elif e.event == "assembled" and part in started:
                worker.append((started.pop(part), e.t, "assemble", part))
            elif e.event == "waiting_started":
                waiting = (e.t, part)
            elif e.event == "waiting_ended" and waiting is not None:
                worker.append((waiting[0], e.t, "wait", waiting[1]))
                waiting = None
        elif isinstance(e, events.TaskStarted):
            task_start = (e.t, e.task, e.params.part or "")
            picked_at = None
        elif isinstance(e, events.SkillFinished) and e.skill == "pick_box":
            if e.outcome == "succeeded":
                picked_at = e.t
        elif isinstance(e, events.TaskFinished) and task_start is not None:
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


def deliveries(history: Sequence[events.Event]) -> list[Delivery]:
    """The run's successful deliveries with their verdicts (empty without a run start)."""
    start = next((e for e in history if isinstance(e, events.RunStarted)), None)
    if start is None or start.hotel_type not in start.types:
        return []
    return classify_deliveries(history, start.types[start.hotel_type], start.inventory)


def verdict_at(found: Sequence[Delivery], part: str, end: float) -> str:
    """The verdict of the delivery of ``part`` that ended at ``end`` ("needed" if none)."""
    for d in found:
        if d.part == part and abs(d.t - end) < 1e-6:
            return d.verdict
    return "needed"


def title(history: Sequence[events.Event], found: Sequence[Delivery]) -> str:
    """Scenario, seed, planner and outcome of a run, for the picture's title."""
    start = next((e for e in history if isinstance(e, events.RunStarted)), None)
    if start is None:
        return "run"
    planner = start.planner or "tree's planner"
    if start.simulations:
        planner += f" ({start.simulations} sims)"
    done = next(
        (
            e.t
            for e in history
            if isinstance(e, events.WorkerActivity) and e.event == "hotel_complete"
        ),
        None,
    )
    outcome = f"completed in {done:.0f} s" if done is not None else "not completed"
    counts = {v: sum(1 for d in found if d.verdict == v) for v in ("needed", "redundant", "wrong")}
    brought = ", ".join(f"{n} {v}" for v, n in counts.items())
    return (
        f"{start.scenario} · seed {start.seed} · type {start.hotel_type} · {planner} · "
        f"{outcome} · deliveries: {brought}"
    )


def draw_timeline(history: Sequence[events.Event], path: Path) -> Path:
    """Draw the two-lane timeline of a run's events to a PNG."""
    import matplotlib.pyplot as plt

    fig = timeline_figure(history)
    fig.savefig(path)
    plt.close(fig)
    return path


def timeline_figure(history: Sequence[events.Event]) -> Figure:
    """The timeline as a matplotlib figure (the caller saves and closes it)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    colours: dict[str, tuple[float, ...]] = {}
    for e in history:
        if isinstance(e, events.RunStarted):
            colours = {p.name: p.colour for p in e.parts}
    lanes = segments(history)
    found = deliveries(history)
    # a delivery's search segment ends where its bring segment starts
    bring_end = {(s[0], s[3]): s[1] for s in lanes["robot"] if s[2] == "bring"}
    fig, ax = plt.subplots(figsize=(11, 3.0), dpi=110)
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
            mark = None
            if kind in ("search", "bring"):
                finished = bring_end.get((end, part), end) if kind == "search" else end
                extra = dict(VERDICT_STYLE.get(verdict_at(found, part, finished), {}))
                mark = extra.pop("mark", None)
                style.update(extra)
            ax.barh(row, max(end - start, 0.05), left=start, height=0.6, **style)
            if mark is not None and kind == "bring":
                ax.text(
                    (start + end) / 2,
                    row + 0.42,
                    mark,
                    ha="center",
                    va="bottom",
                    fontsize=9,
                    fontweight="bold",
                    color=style["edgecolor"],
                )
    ax.set_yticks([0, 1], ["robot", "worker"])
    ax.set_xlabel("simulated time (s)")
    ax.set_ylim(-0.6, 1.6)
    legend = [
        Patch(facecolor=WAITING_COLOUR, hatch="///", label="worker waiting"),
        Patch(facecolor=PERCEPTION_COLOUR, label="recognise intentions"),
        Patch(facecolor=(0.8, 0.8, 0.8), hatch="..", label="search box"),
        Patch(facecolor=(0.3, 0.3, 0.3), label="bring (part colour)"),
        Patch(
            facecolor="white",
            edgecolor=VERDICT_STYLE["redundant"]["edgecolor"],
            linewidth=2.5,
            label="R: redundant (already there)",
        ),
        Patch(
            facecolor="white",
            edgecolor=VERDICT_STYLE["wrong"]["edgecolor"],
            linewidth=2.5,
            hatch="xx",
            label="W: wrong type",
        ),
    ]
    ax.set_title(title(history, found), fontsize=9)
    ax.legend(handles=legend, loc="upper center", bbox_to_anchor=(0.5, -0.35), ncol=3, fontsize=8)
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig
