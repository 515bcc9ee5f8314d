"""HTML and SVG for the dashboard's panels, as pure functions of the state.

Each function returns a string for a viser ``add_html`` element: the run header, the
current task, the planner's last decision, the belief's bars and summary, the
timeline lanes and a camera frame with its detections. Nothing here touches viser,
so the panels are tested by looking at the strings.
"""

from __future__ import annotations

import base64
import math
import struct
from collections.abc import Mapping
from html import escape
from pathlib import Path
from typing import Final

from .state import BeliefSeries, CameraFrame, Colour, DashboardState, Decision
from .timeline import ROBOT_LANE, WORKER_LANE, Timeline

FONT: Final = "font:12px sans-serif"
KIND_FILL: Final = {
    "perceive": "#5b8def",
    "search": "#8e9aaf",
    "pause": "#e0e0e0",
    "waiting": "#fafafa",
    "task": "#b0b0b0",
}
HIDDEN_PARAMS: Final = frozenset({"id", "name", "label", "action"})
"""Bookkeeping keys of a task's parameters that the task line leaves out."""
MARK_FILL: Final = {"failed": "#e55039", "complete": "#44bd63", "assumed": "#1e3799"}


def hex_colour(colour: Colour) -> str:
    """``#rrggbb`` of an RGB colour in [0, 1]."""
    r, g, b = (max(0, min(255, round(c * 255))) for c in colour)
    return f"#{r:02x}{g:02x}{b:02x}"


def _fmt(value: float, digits: int = 2) -> str:
    return "–" if math.isnan(value) else f"{value:.{digits}f}"


def run_html(state: DashboardState) -> str:
    """The header: scenario, planner, perception, seed, simulation time, tick."""
    r = state.run
    if not r:
        return f'<div style="{FONT};color:#888">waiting for a run…</div>'
    status = "finished" if state.finished is not None else "running"
    fields = [
        ("scenario", r.get("scenario", "")),
        ("planner", r.get("planner", "")),
        ("perception", r.get("perception", "")),
        ("seed", r.get("seed", "")),
    ]
    cells = " · ".join(f"{k} <b>{escape(str(v))}</b>" for k, v in fields)
    return (
        f'<div style="{FONT}">{cells}<br>'
        f'sim time <b class="agr-sim-time">{state.t:.1f}</b> s · tick {state.tick} · '
        f"<b>{status}</b></div>"
    )


def task_html(state: DashboardState) -> str:
    """The task being done (or the last one, with its outcome) and the current skill."""
    lines = []
    for title, task in (("task", state.task), ("skill", state.skill)):
        if task is None:
            continue
        shown = {k: v for k, v in task.params.items() if k not in HIDDEN_PARAMS}
        params = ", ".join(f"{escape(str(k))}={escape(str(v))}" for k, v in shown.items())
        label = str(task.params.get("label") or task.name)
        if task.outcome is None:
            what = f'<b style="color:#b7791f">running</b> since {task.started:.1f} s'
        else:
            colour = "#2f855a" if task.outcome in ("succeeded", "success", "SUCCESS") else "#c53030"
            why = f" ({escape(task.reason)})" if task.reason else ""
            what = f'<b style="color:{colour}">{escape(task.outcome)}</b>{why}'
        lines.append(
            f'{title} <b class="agr-{title}">{escape(label)}</b>'
            f"{' (' + params + ')' if params else ''} — {what}"
        )
    if not lines:
        lines.append('<span style="color:#888">no task yet</span>')
    if state.reloads:
        last = state.reloads[-1]
        if last.get("accepted"):
            lines.append(f'<span style="color:#2f855a">tree reloaded at {last["t"]:.1f} s</span>')
        else:
            error = escape(str(last.get("error") or ""))
            lines.append(
                f'<span style="color:#c53030">tree edit rejected at {last["t"]:.1f} s: '
                f"{error}</span> (the old tree keeps running)"
            )
    return f'<div style="{FONT}">{"<br>".join(lines)}</div>'


def planner_html(decision: Decision | None, observation: Mapping[str, object] | None) -> str:
    """The last decision: candidate actions with visits and Q, and the search's figures."""
    if decision is None:
        return f'<div style="{FONT};color:#888">no decision yet</div>'
    total = max(1, max((a.visits for a in decision.actions), default=1))
    rows = []
    for a in sorted(decision.actions, key=lambda a: -a.visits):
        chosen = a.action == decision.action
        width = round(100 * a.visits / total)
        rows.append(
            f'<tr style="{"font-weight:bold;background:#fff3cd" if chosen else ""}">'
            f"<td>{escape(a.name)}</td>"
            f'<td style="text-align:right">{a.visits}</td>'
            f'<td style="width:70px"><div style="background:#5b8def;height:8px;'
            f'width:{width}%"></div></td>'
            f'<td style="text-align:right">{_fmt(a.value)}</td></tr>'
        )
    fallback = ' · <b style="color:#c53030">fallback</b>' if decision.fallback else ""
    header = (
        f"chose <b>{escape(decision.name)}</b> at {decision.t:.1f} s{fallback}<br>"
        f"{decision.simulations} simulations in {decision.seconds * 1000:.0f} ms "
        f"({decision.sims_per_second:,.0f} sims/s) · {decision.particles} particles"
    )
    obs = ""
    if observation is not None:
        ok = observation.get("ok", True)
        reason = observation.get("reason")
        obs = (
            f"<br>last observation: <b>{escape(str(observation.get('value', '')))}</b>"
            f"{'' if ok else ' (failed: ' + escape(str(reason)) + ')'}"
        )
    return (
        f'<div style="{FONT}">{header}{obs}'
        f'<table class="agr-planner" style="width:100%;border-collapse:collapse;margin-top:4px">'
        f'<tr style="color:#666"><th align="left">action</th><th align="right">visits</th>'
        f'<th></th><th align="right">Q</th></tr>{"".join(rows)}</table></div>'
    )


def bars_svg(title: str, values: Mapping[str, float], colours: Mapping[str, Colour]) -> str:
    """Horizontal bars in [0, 1], one per part, in the part's colour."""
    if not values:
        return ""
    row, label_w, bar_w = 16, 92, 220
    height = row * len(values) + 20
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="100%" viewBox="0 0 '
        f'{label_w + bar_w + 40} {height}" style="font:11px sans-serif">'
        f'<text x="0" y="12" font-weight="bold">{escape(title)}</text>'
    ]
    for i, (part, p) in enumerate(values.items()):
        y = 18 + i * row
        colour = hex_colour(colours.get(part, (0.6, 0.6, 0.6)))
        w = max(0.0, min(1.0, p)) * bar_w
        out.append(
            f'<text x="0" y="{y + 11}">{escape(part)}</text>'
            f'<rect x="{label_w}" y="{y + 2}" width="{bar_w}" height="{row - 4}" fill="#eee"/>'
            f'<rect x="{label_w}" y="{y + 2}" width="{w:.1f}" height="{row - 4}" '
            f'fill="{colour}" stroke="#555" stroke-width="0.5"/>'
            f'<text x="{label_w + bar_w + 4}" y="{y + 11}">{p:.2f}</text>'
        )
    out.append("</svg>")
    return "".join(out)


def belief_html(belief: BeliefSeries, colours: Mapping[str, Colour]) -> str:
    """The belief's summary line and the per-part bars (assembled, container empty)."""
    if not belief.t:
        return f'<div style="{FONT};color:#888">no belief yet</div>'
    entropy = belief.entropy[-1] if belief.entropy else math.nan
    p_type = " · ".join(
        f"P({escape(k)}) <b>{_fmt(v[-1])}</b>" for k, v in belief.p_type.items() if v
    )
    if belief.assumed_type is not None:
        assumed = (
            f'type <b class="agr-assumed">{escape(belief.assumed_type)}</b> assumed at step '
            f"{belief.assumed_step} ({belief.assumed_t or 0.0:.1f} s)"
        )
    else:
        assumed = "type not assumed yet"
    return (
        f'<div style="{FONT}">{p_type}<br>entropy <b>{_fmt(entropy, 3)}</b> · '
        f"{belief.particles} particles · {assumed}</div>"
        + bars_svg("P(part assembled)", belief.p_assembled, colours)
        + bars_svg("P(container empty)", belief.p_empty, colours)
    )


def timeline_svg(timeline: Timeline, now: float, colours: Mapping[str, Colour]) -> str:
    """Worker and robot lanes over simulation time, like the paper's scenario figure."""
    end = max(now, timeline.end_time(), 1.0)
    left, width, lane_h, top = 44, 390, 30, 18
    scale = width / end
    lanes = {WORKER_LANE: top, ROBOT_LANE: top + lane_h + 10}
    height = top + 2 * lane_h + 34
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="agr-timeline" width="100%" '
        f'viewBox="0 0 {left + width + 10} {height}" style="font:10px sans-serif">'
    ]
    for lane, y in lanes.items():
        out.append(
            f'<text x="0" y="{y + lane_h / 2 + 4}" font-weight="bold">{lane}</text>'
            f'<rect x="{left}" y="{y}" width="{width}" height="{lane_h}" fill="#f7f7f7"/>'
        )
    for seg in timeline.segments:
        lane_y = lanes.get(seg.lane)
        if lane_y is None:
            continue
        y = lane_y
        stop = now if seg.end is None else seg.end
        x0 = left + seg.start * scale
        w = max(1.0, (stop - seg.start) * scale)
        if seg.kind in ("assemble", "bring", "remove"):
            fill = hex_colour(colours.get(seg.part or "", (0.6, 0.6, 0.6)))
        else:
            fill = KIND_FILL.get(seg.kind, KIND_FILL["task"])
        dash = ' stroke-dasharray="3 2"' if seg.kind in ("waiting", "search") else ""
        failed = seg.outcome not in (None, "succeeded", "assembled", "removed", "appeared")
        stroke = "#c53030" if failed and seg.end is not None else "#444"
        out.append(
            f'<rect data-kind="{escape(seg.kind)}" x="{x0:.1f}" y="{y + 2}" width="{w:.1f}" '
            f'height="{lane_h - 4}" fill="{fill}" stroke="{stroke}" stroke-width="0.7"{dash}>'
            f"<title>{escape(seg.label)} {seg.start:.1f}–{stop:.1f} s"
            f"{' (' + escape(seg.outcome) + ')' if seg.outcome else ''}</title></rect>"
        )
        if w > 6 * len(seg.label):
            out.append(
                f'<text x="{x0 + 3:.1f}" y="{y + lane_h / 2 + 3}" fill="#111">'
                f"{escape(seg.label)}</text>"
            )
    for mark in timeline.marks:
        y = lanes.get(mark.lane, top)
        x = left + mark.t * scale
        colour = MARK_FILL.get(mark.kind, "#333")
        out.append(
            f'<line x1="{x:.1f}" y1="{y - 2}" x2="{x:.1f}" y2="{y + lane_h + 2}" '
            f'stroke="{colour}" stroke-width="2"><title>{escape(mark.label)} at {mark.t:.1f} s'
            f"</title></line>"
        )
    axis_y = top + 2 * lane_h + 14
    step = _tick_step(end)
    tick = 0.0
    while tick <= end + 1e-9:
        x = left + tick * scale
        out.append(
            f'<line x1="{x:.1f}" y1="{axis_y}" x2="{x:.1f}" y2="{axis_y + 4}" stroke="#666"/>'
            f'<text x="{x:.1f}" y="{axis_y + 14}" text-anchor="middle" fill="#444">'
            f"{tick:.0f}</text>"
        )
        tick += step
    out.append(
        f'<line x1="{left + now * scale:.1f}" y1="{top - 4}" x2="{left + now * scale:.1f}" '
        f'y2="{axis_y}" stroke="#1e3799" stroke-width="1"/></svg>'
    )
    return "".join(out)


def _tick_step(end: float) -> float:
    for step in (1, 2, 5, 10, 20, 30, 60, 120, 300, 600, 1200, 3600):
        if end / step <= 10:
            return float(step)
    return 7200.0


def png_size(data: bytes) -> tuple[int, int] | None:
    """(width, height) from a PNG's header, or None when it is not a PNG."""
    if len(data) < 24 or data[:8] != b"\x89PNG\r\n\x1a\n":
        return None
    width, height = struct.unpack(">II", data[16:24])
    return int(width), int(height)


def camera_html(
    frame: CameraFrame, data: bytes | None = None, size: tuple[int, int] | None = None
) -> str:
    """One camera frame with its detections boxed and labelled (SVG over the PNG).

    ``data`` is the PNG's bytes; read from ``frame.path`` when not given. Without an
    image, the detections are drawn on a blank frame of ``size`` (the camera's image
    size) when one is given; otherwise a missing file is said in words.
    """
    if data is None:
        try:
            data = Path(frame.path).read_bytes() if str(frame.path) not in ("", ".") else b""
        except OSError:
            data = b""
    png = png_size(data)
    title = f"{escape(frame.name)} at {frame.t:.1f} s"
    if png is None and (size is None or not frame.detections):
        return f'<div style="{FONT}">{title}: <i>no image ({escape(str(frame.path))})</i></div>'
    w, h = png or size or (0, 0)
    if png is not None:
        encoded = base64.b64encode(data).decode("ascii")
        picture = (
            f'<image href="data:image/png;base64,{encoded}" x="0" y="0" width="{w}" height="{h}"/>'
        )
        note = ""
    else:
        picture = f'<rect x="0" y="0" width="{w}" height="{h}" fill="#3c3c3c"/>'
        note = " (no image sent: detections only)"
    out = [
        f'<div style="{FONT}">{title} · {len(frame.detections)} detections{note}</div>'
        f'<svg xmlns="http://www.w3.org/2000/svg" class="agr-camera" data-camera='
        f'"{escape(frame.name)}" width="100%" viewBox="0 0 {w} {h}">{picture}'
    ]
    for det in frame.detections:
        box = det.get("box")
        if not box or len(box) != 4:
            continue
        x0, y0, x1, y1 = (float(v) for v in box)
        part = det.get("part")
        label = f"{part if part else 'empty'} {float(det.get('confidence', 0.0)):.2f}"
        colour = "#ffffff" if not part else "#00ffff"
        out.append(
            f'<rect x="{x0}" y="{y0}" width="{x1 - x0}" height="{y1 - y0}" fill="none" '
            f'stroke="{colour}" stroke-width="1.5"/>'
            f'<text x="{x0 + 2}" y="{max(8.0, y0 - 2)}" fill="{colour}" font-size="9" '
            f'style="paint-order:stroke" stroke="#000" stroke-width="2">{escape(label)}</text>'
        )
    out.append("</svg>")
    return "".join(out)


def log_html(lines: list[str]) -> str:
    """The last log lines, newest last."""
    if not lines:
        return ""
    body = "<br>".join(escape(line) for line in lines[-8:])
    return f'<div style="font:11px monospace;color:#444">{body}</div>'
