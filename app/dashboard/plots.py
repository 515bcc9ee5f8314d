"""The belief plots, drawn as SVG over simulated time so that a click on them seeks.

viser's uPlot charts report no clicks to the server, so the plots are drawn here the way
the timeline is (:func:`agr.app.dashboard.panels.timeline_svg`): same left margin and
width, so the three line up, and the same ``onclick``
(:func:`agr.app.dashboard.panels.seek_script`) that writes the clicked time into the
time cursor. :func:`belief_plot_svg` draws P(type) of each of the world's types and
where the type became assumed; :func:`entropy_plot_svg` the belief's entropy. Both hold
each value until the next belief update (the belief only changes there) and draw the
shown moment as a vertical line. Pure functions of the state's :class:`BeliefSeries`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from html import escape
from typing import Final

from .panels import TIMELINE_LEFT, TIMELINE_WIDTH, seek_script, tick_step
from .state import BeliefSeries

TYPE_COLOURS: Final = ("#1e3799", "#e55039", "#38ada9", "#f6b93b", "#8e44ad", "#2d3436")
"""A line colour per hotel type, in the world's order."""
ENTROPY_COLOUR: Final = "#38ada9"
CURSOR_COLOUR: Final = "#c53030"
MAX_POINTS: Final = 600
"""Samples drawn at most per line (a long run's belief is thinned evenly)."""


@dataclass(frozen=True)
class Line:
    """One series of a plot: a label, values at the series' times, a colour."""

    label: str
    values: Sequence[float]
    colour: str


def belief_plot_svg(
    belief: BeliefSeries, types: Sequence[str], now: float, end: float | None = None
) -> str:
    """P(type) of every type over time, up to ``now`` (the axis runs to ``end``)."""
    lines = [
        Line(f"P({name})", belief.p_type.get(name, ()), TYPE_COLOURS[i % len(TYPE_COLOURS)])
        for i, name in enumerate(types)
    ]
    marks = []
    if belief.assumed_t is not None and belief.assumed_type is not None:
        marks.append((belief.assumed_t, f"type {belief.assumed_type} assumed"))
    return _plot("p_type", "P(type)", belief.t, lines, (0.0, 1.0), now, end, marks, height=120)


def entropy_plot_svg(belief: BeliefSeries, now: float, end: float | None = None) -> str:
    """The belief's entropy (bits) over time, up to ``now`` (the axis runs to ``end``)."""
    finite = [v for v in belief.entropy if math.isfinite(v)]
    top = max(max(finite, default=1.0), 1e-6) * 1.1
    lines = [Line("entropy (bits)", belief.entropy, ENTROPY_COLOUR)]
    return _plot("entropy", "belief entropy (bits)", belief.t, lines, (0.0, top), now, end, [])


def _plot(
    name: str,
    title: str,
    times: Sequence[float],
    lines: Sequence[Line],
    y_range: tuple[float, float],
    now: float,
    end: float | None,
    marks: Sequence[tuple[float, str]],
    height: int = 70,
) -> str:
    left, width = TIMELINE_LEFT, TIMELINE_WIDTH
    top = 20
    span = max(now, end or 0.0, times[-1] if times else 0.0, 1.0)
    scale = width / span
    lo, hi = y_range
    view_w, view_h = left + width + 10, top + height + 22

    def x(t: float) -> float:
        return left + t * scale

    def y(v: float) -> float:
        return top + height * (1.0 - (min(max(v, lo), hi) - lo) / (hi - lo))

    onclick = escape(seek_script(left, scale, view_w), quote=True)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="agr-plot" data-plot="{name}" '
        f'width="100%" viewBox="0 0 {view_w} {view_h}" '
        f'style="font:10px sans-serif;cursor:crosshair" onclick="{onclick}">',
        f'<text x="{left}" y="11" font-weight="bold">{escape(title)}</text>',
        f'<rect x="{left}" y="{top}" width="{width}" height="{height}" fill="#f7f7f7"/>',
    ]
    legend_x = left + 8 + 7 * len(title)
    for line in lines:
        out.append(
            f'<text x="{legend_x:.0f}" y="11" fill="{line.colour}">{escape(line.label)}</text>'
        )
        legend_x += 8 + 6 * len(line.label)
    for v in (lo, (lo + hi) / 2, hi):
        out.append(
            f'<line x1="{left}" y1="{y(v):.1f}" x2="{left + width}" y2="{y(v):.1f}" '
            f'stroke="#ddd"/><text x="{left - 4}" y="{y(v) + 3:.1f}" text-anchor="end" '
            f'fill="#444">{v:.2g}</text>'
        )
    keep = _thinned(len(times))
    for line in lines:
        for run in _held(times, line.values, keep, now):
            points = " ".join(f"{x(t):.1f},{y(v):.1f}" for t, v in run)
            out.append(
                f'<polyline data-series="{escape(line.label)}" points="{points}" fill="none" '
                f'stroke="{line.colour}" stroke-width="1.6"/>'
            )
    for t, label in marks:
        out.append(
            f'<line x1="{x(t):.1f}" y1="{top}" x2="{x(t):.1f}" y2="{top + height}" '
            f'stroke="#888" stroke-dasharray="4 3"><title>{escape(label)} at {t:.1f} s'
            "</title></line>"
        )
    axis_y = top + height
    step, tick = tick_step(span), 0.0
    while tick <= span + 1e-9:
        out.append(
            f'<line x1="{x(tick):.1f}" y1="{axis_y}" x2="{x(tick):.1f}" y2="{axis_y + 4}" '
            f'stroke="#666"/><text x="{x(tick):.1f}" y="{axis_y + 14}" text-anchor="middle" '
            f'fill="#444">{tick:.0f}</text>'
        )
        tick += step
    out.append(
        f'<line class="agr-plot-cursor" x1="{x(now):.1f}" y1="{top - 2}" x2="{x(now):.1f}" '
        f'y2="{axis_y}" stroke="{CURSOR_COLOUR}" stroke-width="1"/></svg>'
    )
    return "".join(out)


def _thinned(count: int) -> list[int]:
    """Indices of at most :data:`MAX_POINTS` samples, evenly spread, the last included."""
    if count <= MAX_POINTS:
        return list(range(count))
    stride = count / (MAX_POINTS - 1)
    return sorted({min(count - 1, round(k * stride)) for k in range(MAX_POINTS)})


def _held(
    times: Sequence[float], values: Sequence[float], keep: Sequence[int], now: float
) -> list[list[tuple[float, float]]]:
    """Step lines: each value held until the next sample (the last until ``now``); a
    missing value (NaN) breaks the line."""
    runs: list[list[tuple[float, float]]] = []
    current: list[tuple[float, float]] = []
    for k, i in enumerate(keep):
        if i >= len(values) or not math.isfinite(values[i]):
            if current:
                runs.append(current)
            current = []
            continue
        t, v = times[i], values[i]
        following = times[keep[k + 1]] if k + 1 < len(keep) else max(now, t)
        current += [(t, v), (following, v)]
    if current:
        runs.append(current)
    return runs
