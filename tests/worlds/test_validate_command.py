"""``agr validate``: ok on the shipped worlds, a located error and status 2 on a bad file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from world_helpers import SMALL, WORKSHOP, edited

from agr.app.cli import main
from agr.app.commands import validate
from agr.worlds.yamlio import Document


def test_shipped_worlds_are_ok(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(WORKSHOP), str(SMALL)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out == [
        f"ok: {WORKSHOP} (world, 8 parts, 2 types)",
        f"ok: {SMALL} (world, 5 parts, 2 types)",
    ]


def test_a_bad_world_exits_2_with_file_and_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.yaml"
    text = edited(WORKSHOP.read_text(), [("max_speed: 0.5", "max_speed: 0.9")])
    bad.write_text(text)
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "max_speed: 0.9" in t)
    assert main(["validate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:{line}:" in err
    assert "robot.base.max_speed: must be at most 0.5, got 0.9" in err


def test_an_unknown_kind_of_file_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    odd = tmp_path / "odd.yaml"
    odd.write_text("recipe: {eggs: 2}\n")
    assert main(["validate", str(odd)]) == 2
    err = capsys.readouterr().err
    assert "cannot tell what kind of file this is" in err
    assert "'hotel:' (world)" in err


def test_schema_prints_the_world_json_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", "--schema", "world"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["title"] == "agr-assist world file"
    assert "cameras" in schema["properties"]


def test_new_file_kinds_plug_into_the_registry(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    def check_tree(doc: Document) -> str:
        return f"{len(doc.data['tree'])} nodes"

    registry = dict(validate.VALIDATORS)
    registry["tree"] = validate.Validator("tree", check_tree, lambda: {"title": "tree"})
    monkeypatch.setattr(validate, "VALIDATORS", registry)
    tree = tmp_path / "assist.yaml"
    tree.write_text("tree: [a, b, c]\n")
    assert main(["validate", str(tree)]) == 0
    assert capsys.readouterr().out.strip() == f"ok: {tree} (tree, 3 nodes)"


def test_nothing_to_validate_is_an_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate"]) == 2
    assert "nothing to validate" in capsys.readouterr().err
