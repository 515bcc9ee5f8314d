"""The pure renderers: the behaviour tree as SVG and the panels' HTML."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from pathlib import Path

from dashboard_events import ev, scripted

from agr.app.dashboard import panels
from agr.app.dashboard.state import CameraFrame, DashboardState, TreeNode
from agr.app.dashboard.synthetic import png
from agr.app.dashboard.tree_svg import STATUS_FILL, glyph, ordered, render_tree_svg

SVG = "{http://www.w3.org/2000/svg}"


def _nodes() -> list[TreeNode]:
    return [
        TreeNode("root", "assist", "Sequence", None),
        TreeNode("b", "bring <x>", "Sequence", "root", {"part": "red"}),
        TreeNode("a", "decide", "AGRDecision", "root"),
        TreeNode("b1", "navigate", "Action", "b"),
        TreeNode("orphan", "lost", "Action", "nowhere"),
    ]


def test_nodes_are_laid_out_depth_first_in_listed_order() -> None:
    rows = [(n.id, depth) for n, depth in ordered(_nodes())]
    assert rows == [("root", 0), ("b", 1), ("b1", 2), ("a", 1), ("orphan", 0)]


def test_tree_svg_colours_statuses_and_marks_the_active_branch() -> None:
    svg = render_tree_svg(
        _nodes(),
        {"root": "RUNNING", "b": "RUNNING", "b1": "RUNNING", "a": "SUCCESS"},
        {"root", "b", "b1"},
    )
    tree = ET.fromstring(svg)  # well-formed XML
    groups = {g.get("data-node"): g for g in tree.iter(f"{SVG}g")}
    assert set(groups) == {"root", "b", "a", "b1", "orphan"}
    assert groups["b1"].get("data-status") == "RUNNING"
    assert groups["b1"].get("data-active") == "1"
    assert groups["a"].get("data-active") is None
    assert groups["orphan"].get("data-status") == "INVALID"
    fills = {k: g.find(f"{SVG}rect").get("fill") for k, g in groups.items()}  # type: ignore[union-attr]
    assert fills["a"] == STATUS_FILL["SUCCESS"]
    assert fills["b1"] == STATUS_FILL["RUNNING"]
    assert fills["orphan"] == STATUS_FILL["INVALID"]
    assert "bring &lt;x&gt;" in svg and "part=red" in svg


def test_failure_status_and_empty_tree() -> None:
    svg = render_tree_svg(_nodes()[:1], {"root": "FAILURE"})
    assert STATUS_FILL["FAILURE"] in svg
    assert "no tree yet" in render_tree_svg([], {})
    assert glyph("Sequence") == "→" and glyph("Selector") == "?" and glyph("Mystery") == "•"


def test_planner_table_sorted_by_visits_with_the_choice_highlighted() -> None:
    state = DashboardState.from_events(scripted()[:4])
    html = panels.planner_html(state.decision, None)
    assert html.index("bring yellow</td>") < html.index("perceive</td>")
    assert "4,000 sims/s" in html and "2000 simulations" in html and "1000 particles" in html
    assert "font-weight:bold;background:#fff3cd" in html
    assert "no decision yet" in panels.planner_html(None, None)


def test_belief_bars_use_the_part_colours() -> None:
    state = DashboardState.from_events(scripted())
    html = panels.belief_html(state.belief, state.part_colours)
    assert "P(part assembled)" in html and "P(container empty)" in html
    assert panels.hex_colour((0.9, 0.1, 0.1)) in html  # red
    assert 'type <b class="agr-assumed">A</b> assumed at step 2' in html


def test_timeline_svg_draws_both_lanes_and_grows_open_bars() -> None:
    state = DashboardState.from_events(scripted()[:7])
    svg = panels.timeline_svg(state.timeline, 5.0, state.part_colours)
    ET.fromstring(svg)
    kinds = re.findall(r'data-kind="(\w+)"', svg)
    assert kinds == ["assemble", "bring"]
    later = panels.timeline_svg(state.timeline, 50.0, state.part_colours)
    assert later != svg  # open bars are drawn up to "now"
    assert panels.hex_colour(state.colour("yellow")) in svg  # bring yellow in yellow


def test_camera_frame_draws_detection_boxes(tmp_path: Path) -> None:
    path = tmp_path / "f.png"
    path.write_bytes(png(4, 3, bytes(36)))
    assert panels.png_size(path.read_bytes()) == (4, 3)
    frame = CameraFrame(
        "workspace", 2.0, path, ({"part": "red", "confidence": 0.5, "box": [0, 0, 2, 2]},)
    )
    html = panels.camera_html(frame)
    assert 'viewBox="0 0 4 3"' in html and "data:image/png;base64," in html
    assert "red 0.50" in html and "<rect" in html
    missing = panels.camera_html(CameraFrame("x", 1.0, tmp_path / "nope.png", ()))
    assert "no image" in missing


def test_header_and_task_lines() -> None:
    state = DashboardState.from_events(scripted()[:7])
    assert "waiting for a run" in panels.run_html(DashboardState())
    header = panels.run_html(state)
    assert "rage" in header and 'class="agr-sim-time">1.0<' in header
    task = panels.task_html(state)
    assert "bring" in task and "part=yellow" in task and "running" in task


def test_detections_without_an_image_are_drawn_on_a_blank_frame() -> None:
    state = DashboardState()
    det = {
        "region": "r",
        "part": "red",
        "confidence": 0.75,
        "box": [5, 5, 50, 40],
        "camera": "inventory",
    }
    state.apply(
        ev("observation", 3.0, action="inventory", value=1, detections=[det], camera="inventory")
    )
    frame = state.seen["inventory"]
    html = panels.camera_html(frame, size=(320, 240))
    assert 'viewBox="0 0 320 240"' in html and "red 0.75" in html and "detections only" in html
    assert "no image" in panels.camera_html(frame)  # no size known: said in words


def test_the_task_line_says_how_a_tree_edit_went() -> None:
    state = DashboardState.from_events(scripted()[:7])
    state.apply(ev("reload", 9.0, file="assist.yaml", accepted=False, error="line 3: bad"))
    assert "tree edit rejected at 9.0 s: line 3: bad" in panels.task_html(state)
    state.apply(ev("reload", 10.0, file="assist.yaml", accepted=True, error=None))
    assert "tree reloaded at 10.0 s" in panels.task_html(state)
