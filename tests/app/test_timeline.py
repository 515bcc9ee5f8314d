"""timeline.png says what was wasted: title and delivery marks, on a real run's events."""

from __future__ import annotations

import fcntl
import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pytest
from matplotlib.colors import to_rgb

from agr.app.events import Event, read_log
from agr.app.summary import Delivery
from agr.app.timeline import VERDICT_STYLE, deliveries, timeline_figure, title, verdict_at

QUICK = Path(__file__).resolve().parents[2] / "worlds" / "scenarios" / "quick.yaml"


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[Path, list[Event], Any]]:
    """One real run of the quick scenario (shared with the dashboard tests' run folder)."""
    from agr.app.runner import run_scenario

    base = tmp_path_factory.getbasetemp()
    shared = base.parent if base.name.startswith("popen-gw") else base
    run_dir = shared / "quick-run"
    with (shared / "quick-run.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (run_dir / "summary.json").is_file():
            run_scenario(QUICK, out_dir=run_dir)
        fcntl.flock(lock, fcntl.LOCK_UN)
    log = read_log(run_dir / "events.jsonl")
    yield run_dir, log.events, json.loads((run_dir / "summary.json").read_text())


def test_the_title_names_scenario_seed_planner_and_outcome(quick_run: Any) -> None:
    run_dir, history, summary = quick_run
    assert (run_dir / "timeline.png").stat().st_size > 0
    text = title(history, deliveries(history))
    assert text.startswith("quick · seed 1 · type A · rage (2048 sims) · ")
    if summary["completed"]:
        assert f"completed in {summary['completion_time']:.0f} s" in text
    else:
        assert "not completed" in text
    counts = summary["deliveries"]
    assert (
        f"{counts['needed']} needed, {counts['redundant']} redundant, {counts['wrong']} wrong"
        in text
    )


def test_the_verdicts_are_the_summary_s(quick_run: Any) -> None:
    _run_dir, history, summary = quick_run
    found = deliveries(history)
    assert [(d.part, d.verdict) for d in found] == [
        (d["part"], d["verdict"]) for d in summary["parts_brought"]
    ]


def test_wasted_deliveries_are_outlined_by_verdict(quick_run: Any) -> None:
    _run_dir, history, _summary = quick_run
    found = deliveries(history)
    fig = timeline_figure(history)
    try:
        ax = fig.axes[0]
        outlines = [tuple(round(c, 3) for c in p.get_edgecolor()[:3]) for p in ax.patches]
        marks = [t.get_text() for t in ax.texts]
    finally:
        plt.close(fig)
    for verdict, style in VERDICT_STYLE.items():
        colour = tuple(round(c, 3) for c in to_rgb(style["edgecolor"]))
        wasted = sum(1 for d in found if d.verdict == verdict)
        # each wasted delivery outlines its search and its bring segment
        assert outlines.count(colour) == 2 * wasted
        assert marks.count(style["mark"]) == wasted


def test_a_delivery_is_matched_by_part_and_end_time() -> None:
    found = [
        Delivery("red", 10.0, 1.0, "redundant", True, False),
        Delivery("red", 50.0, 20.0, "needed", True, True),
        Delivery("black", 80.0, 60.0, "wrong", False, False),
    ]
    assert verdict_at(found, "red", 10.0) == "redundant"
    assert verdict_at(found, "red", 50.0) == "needed"
    assert verdict_at(found, "black", 80.0) == "wrong"
    assert verdict_at(found, "yellow", 80.0) == "needed"
