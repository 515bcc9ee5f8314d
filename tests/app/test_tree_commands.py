"""``agr render``, ``agr nodes`` and ``agr validate`` on tree and scenario files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.scenario import builtin_scenario
from agr.app.tree.loader import trees_root

ASSIST = str(trees_root() / "assist.yaml")


def test_render_text_dot_and_svg(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", ASSIST]) == 0
    text = capsys.readouterr().out
    assert "[agr_decision] decide" in text and "bring: [selector]" in text
    assert main(["render", ASSIST, "--format", "dot"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith("digraph tree {") and '-> n3 [label="observe_workspace"]' in dot
    out = tmp_path / "tree.svg"
    assert main(["render", ASSIST, "--format", "svg", "--out", str(out)]) == 0
    assert out.read_text().startswith("<svg") and "agr_decision" in out.read_text()


def test_nodes_palette(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nodes"]) == 0
    text = capsys.readouterr().out
    for name in ("sequence", "retry", "agr_decision", "navigate", "perceive", "report_outcome"):
        assert f"{name}  (" in text
    assert main(["nodes", "navigte"]) == 2
    assert "did you mean 'navigate'?" in capsys.readouterr().err


def test_validate_trees_and_scenarios(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", ASSIST, str(builtin_scenario("archetypal"))]) == 0
    out = capsys.readouterr().out
    assert "ok:" in out and "(tree, tree 'assist'" in out and "(scenario, scenario" in out
    bad = tmp_path / "bad.yaml"
    bad.write_text("tree: t\nroot:\n  sequence:\n    children:\n      - navigte: {to: storage}\n")
    assert main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml:5:9" in err and "did you mean 'navigate'?" in err


def test_bad_scenarios(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("scenario: s\nworld: workshop\nhotel_type: C\n")
    assert main(["validate", str(path)]) == 2
    assert "unknown hotel type 'C'" in capsys.readouterr().err
    path.write_text("scenario: s\nworld: workshop\nhotel_type: A\ninventory: [yelow]\n")
    assert main(["validate", str(path)]) == 2
    assert "did you mean 'yellow'?" in capsys.readouterr().err


def test_tree_and_scenario_schemas(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "--schema", "tree"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert "node_navigate" in schema["$defs"] and schema["required"] == ["tree", "root"]
    assert main(["validate", "--schema", "scenario"]) == 0
    assert json.loads(capsys.readouterr().out)["title"] == "agr-assist scenario"
