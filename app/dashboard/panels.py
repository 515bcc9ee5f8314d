"""HTML and SVG for the dashboard's panels, as pure functions of the state.

Each function returns a string for a viser ``add_html`` element: the run header, the
failure banner, the current task, the decision inspector, the belief's bars and
summary, the timeline lanes, a camera frame with its detections, the log and the
summary card of a finished run. Nothing here touches viser, so the panels are tested
by looking at the strings.
"""

from __future__ import annotations

import base64
import math
import struct
from collections.abc import Mapping
from html import escape
from pathlib import Path
from typing import Final

from .state import BeliefSeries, CameraFrame, Colour, DashboardState, Decision, fill_in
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
VERDICT_COLOUR: Final = {"needed": "#2f855a", "redundant": "#b7791f", "wrong": "#c53030"}


def hex_colour(colour: Colour) -> str:
    """``#rrggbb`` of an RGB colour in [0, 1]."""
    r, g, b = (max(0, min(255, round(c * 255))) for c in colour)
    return f"#{r:02x}{g:02x}{b:02x}"


def _fmt(value: float, digits: int = 2) -> str:
    return "–" if math.isnan(value) else f"{value:.{digits}f}"


def run_html(state: DashboardState, paused: bool = False, speed: float | None = None) -> str:
    """The header: scenario, planner, perception, seed, simulation time, tick, status and
    the achieved speed (simulated seconds per wall second)."""
    r = state.run
    if r is None:
        return f'<div style="{FONT};color:#888">starting… (waiting for the run)</div>'
    if state.finished is not None:
        status = "finished" + (
            ' <span style="color:#c53030">(with errors)</span>' if state.errors else ""
        )
    elif state.errors:
        status = '<span style="color:#c53030">failed</span>'
    elif paused:
        status = '<span style="color:#c53030">paused</span>'
    else:
        status = "running"
    fields = [
        ("scenario", r.scenario),
        ("type", r.hotel_type),
        ("planner", r.planner or "the tree's"),
        ("perception", r.perception),
        ("seed", r.seed),
    ]
    cells = " · ".join(f"{k} <b>{escape(str(v))}</b>" for k, v in fields)
    achieved = f' · achieved <b class="agr-speed">{speed:.1f}×</b>' if speed is not None else ""
    return (
        f'<div style="{FONT}">{cells}<br>'
        f'sim time <b class="agr-sim-time">{state.t:.1f}</b> s · tick {state.tick} · '
        f'<b class="agr-status">{status}</b>{achieved}</div>'
    )


def banner_html(errors: list[str]) -> str:
    """A red banner with the latest failure (empty when there is none)."""
    if not errors:
        return ""
    more = f" (+{len(errors) - 1} earlier, see the log)" if len(errors) > 1 else ""
    return (
        f'<div class="agr-error" style="{FONT};background:#c53030;color:white;'
        f'padding:6px;border-radius:4px">⚠ {escape(errors[-1])}{more}</div>'
    )


def task_html(state: DashboardState) -> str:
    """The task being done (or the last one, with its outcome) and the current skill."""
    lines = []
    for title, task in (("task", state.task), ("skill", state.skill)):
        if task is None:
            continue
        shown = {k: v for k, v in task.params.items() if k not in HIDDEN_PARAMS}
        if title == "skill":
            shown = {
                k: fill_in(v, state.current_task) if isinstance(v, str) else v
                for k, v in shown.items()
            }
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
        if last.accepted:
            lines.append(f'<span style="color:#2f855a">tree reloaded at {last.t:.1f} s</span>')
        else:
            error = escape(str(last.error or ""))
            lines.append(
                f'<span style="color:#c53030">tree edit rejected at {last.t:.1f} s: '
                f"{error}</span> (the old tree keeps running)"
            )
    return f'<div style="{FONT}">{"<br>".join(lines)}</div>'


def planner_html(decision: Decision | None, colours: Mapping[str, Colour] | None = None) -> str:
    """One decision: candidate actions with visits and Q, the search's figures, the belief
    it was made on, the observation that followed, and warnings."""
    if decision is None:
        return f'<div style="{FONT};color:#888">no decision yet</div>'
    total = max(1, max((a.visits for a in decision.actions), default=1))
    rows = []
    for a in sorted(decision.actions, key=lambda a: -a.visits):
        chosen = a.action == decision.action
        width = round(100 * a.visits / total)
        value = math.nan if a.value is None else a.value
        rows.append(
            f'<tr style="{"font-weight:bold;background:#fff3cd" if chosen else ""}">'
            f"<td>{escape(a.name)}</td>"
            f'<td style="text-align:right">{a.visits}</td>'
            f'<td style="width:70px"><div style="background:#5b8def;height:8px;'
            f'width:{width}%"></div></td>'
            f'<td style="text-align:right">{_fmt(value)}</td></tr>'
        )
    fallback = (
        f' · <b style="color:#c53030">fallback: {escape(decision.fallback)}</b>'
        if decision.fallback
        else ""
    )
    verdict = (
        f' · <b class="agr-verdict" data-verdict="{decision.verdict}" style="color:'
        f'{VERDICT_COLOUR[decision.verdict]}">{decision.verdict}</b>'
        if decision.verdict is not None
        else ""
    )
    header = (
        f'decision <b class="agr-decision-index">#{decision.index}</b>: chose '
        f"<b>{escape(decision.name)}</b> at {decision.t:.1f} s{fallback}{verdict}<br>"
        f"{decision.simulations} simulations in {decision.seconds * 1000:.0f} ms "
        f"({decision.sims_per_second:,.0f} sims/s) · {decision.particles} particles"
    )
    warnings = "".join(
        f'<div class="agr-warning" style="color:#b7791f">⚠ wasteful by its own belief: '
        f"{escape(w)}</div>"
        for w in decision.warnings
    )
    after = decision.observation or decision.outcome
    obs = (
        f'<br>then: <b class="agr-observation">{escape(after)}</b>'
        if after
        else "<br>then: <i>(its task is still running)</i>"
    )
    if decision.outcome and decision.observation:
        obs += f" · {escape(decision.outcome)}"
    belief = ""
    if decision.belief is not None:
        b = decision.belief
        p_type = " · ".join(f"P({escape(k)}) {v:.2f}" for k, v in b.p_type.items())
        belief = (
            f'<div style="margin-top:4px">belief then: {p_type}</div>'
            + bars_svg("P(part assembled) then", b.p_assembled, colours or {})
            + bars_svg("P(container empty) then", b.p_empty, colours or {})
        )
    else:
        belief = '<div style="margin-top:4px;color:#888">belief then: the prior</div>'
    return (
        f'<div class="agr-inspector" style="{FONT}">{header}{obs}{warnings}'
        f'<table class="agr-planner" style="width:100%;border-collapse:collapse;margin-top:4px">'
        f'<tr style="color:#666"><th align="left">action</th><th align="right">visits</th>'
        f'<th></th><th align="right">Q</th></tr>{"".join(rows)}</table>{belief}</div>'
    )


def decision_label(decision: Decision) -> str:
    """The inspector list's entry of one decision."""
    flag = " ⚠" if decision.warnings else ""
    verdict = f" [{decision.verdict}]" if decision.verdict else ""
    return f"#{decision.index} {decision.t:.1f} s {decision.name}{verdict}{flag}"


def summary_html(summary: Mapping[str, object] | None) -> str:
    """The card shown when a run ends: completion, waiting, bringing, deliveries by verdict,
    decisions and the achieved real-time factor."""
    if summary is None:
        return ""

    def number(key: str, unit: str = " s", digits: int = 1) -> str:
        value = summary.get(key)
        return f"{value:.{digits}f}{unit}" if isinstance(value, int | float) else "–"

    counts = summary.get("deliveries")
    counts = counts if isinstance(counts, Mapping) else {}
    done = (
        f"completed in {number('completion_time')}"
        if summary.get("completed")
        else "<b style='color:#c53030'>not completed</b>"
    )
    rows = [
        ("completion", done),
        ("worker waiting", number("worker_waiting_time")),
        ("robot bringing", number("robot_bring_time")),
        ("robot perceiving", number("robot_perception_time")),
        ("deliveries needed", str(counts.get("needed", 0))),
        ("deliveries redundant", str(counts.get("redundant", 0))),
        ("deliveries wrong", str(counts.get("wrong", 0))),
        ("failed deliveries", str(summary.get("failed_deliveries", 0))),
        ("decisions", str(summary.get("decisions", 0))),
        ("real-time factor", number("real_time_factor", "×")),
    ]
    body = "".join(
        f'<tr data-field="{escape(k)}"><td>{escape(k)}</td><td align="right"><b>{v}</b></td></tr>'
        for k, v in rows
    )
    return (
        f'<div class="agr-summary" style="{FONT};border:1px solid #2f855a;border-radius:4px;'
        f'padding:4px"><b>Run finished</b><table style="width:100%">{body}</table></div>'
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


TIMELINE_LEFT: Final = 44
"""Where the time axis starts in the timeline and the belief plots (SVG units)."""
TIMELINE_WIDTH: Final = 390


def timeline_svg(
    timeline: Timeline, now: float, colours: Mapping[str, Colour], end: float | None = None
) -> str:
    """Worker and robot lanes over simulation time, like the paper's scenario figure.

    Bars are drawn up to ``now``; the axis runs to ``end`` (a replay's whole run) or
    ``now``, whichever is later."""
    end = max(now, end or 0.0, timeline.end_time(), 1.0)
    left, width, lane_h, top = TIMELINE_LEFT, TIMELINE_WIDTH, 30, 18
    scale = width / end
    lanes = {WORKER_LANE: top, ROBOT_LANE: top + lane_h + 10}
    height = top + 2 * lane_h + 34
    view = left + width + 10
    onclick = escape(seek_script(left, scale, view), quote=True)
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" class="agr-timeline" width="100%" '
        f'viewBox="0 0 {view} {height}" style="font:10px sans-serif;cursor:crosshair" '
        f'onclick="{onclick}">'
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
    step = tick_step(end)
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


def tick_step(end: float) -> float:
    """The spacing of an axis's ticks over ``[0, end]`` seconds (at most ten ticks)."""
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
    """The run's log: warnings, errors, reloads and every task's outcome, newest last."""
    if not lines:
        return f'<div style="{FONT};color:#888">nothing logged yet</div>'
    body = "<br>".join(
        f'<span style="color:{_log_colour(line)}">{escape(line)}</span>' for line in lines
    )
    return (
        f'<div class="agr-log" style="font:11px monospace;color:#444;max-height:420px;'
        f'overflow-y:auto">{body}</div>'
    )


def _log_colour(line: str) -> str:
    if "[error]" in line:
        return "#c53030"
    if "[warning]" in line or " failed" in line:
        return "#b7791f"
    return "#444"


CURSOR_PREFIX: Final = "t = "
"""How the time cursor's text starts (a click on the timeline finds the field by it)."""


def cursor_text(t: float | None) -> str:
    """The time cursor's text: ``t = 12.3 s``, or ``t = live`` when following the run."""
    return f"{CURSOR_PREFIX}live" if t is None else f"{CURSOR_PREFIX}{t:.1f} s"


def parse_cursor(text: str) -> float | None:
    """The time a person typed into the cursor (``12.3``, ``t = 12.3 s``); None: live."""
    cleaned = text.strip().removeprefix(CURSOR_PREFIX.strip()).strip(" =s")
    try:
        t = float(cleaned)
    except ValueError:
        return None
    return t if math.isfinite(t) and t >= 0 else None


def past_note(t: float) -> str:
    """Under the header while a live run's past moment is shown."""
    return (
        f'<div style="{FONT};color:#1e3799">showing the run at {t:.1f} s — '
        "type 'live' in the time cursor to follow it again</div>"
    )


def seek_script(left: float, scale: float, view_width: float) -> str:
    """An ``onclick`` for the timeline: put the clicked time into the time cursor field.

    The page's HTML is static, so the click writes into the cursor's text input (found
    by its ``t = `` prefix) the way typing would, and the server seeks on that update.
    """
    return (
        "var r=this.getBoundingClientRect();"
        f"var t=Math.max(0,((event.clientX-r.left)/r.width*{view_width:.1f}-{left})/{scale:.6f});"
        "var i=Array.from(document.querySelectorAll('input')).find("
        f"function(n){{return n.value.indexOf('{CURSOR_PREFIX}')===0;}});"
        "if(!i)return;"
        "var s=Object.getOwnPropertyDescriptor(HTMLInputElement.prototype,'value').set;"
        "s.call(i,t.toFixed(1));i.dispatchEvent(new Event('input',{bubbles:true}));"
        "i.dispatchEvent(new Event('change',{bubbles:true}));i.blur();"
    )
