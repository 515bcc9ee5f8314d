"""Checks that catch at validation what used to fail (or silently misbehave) in a run.

Each case edits the shipped ``trees/assist.yaml`` the way a user might and expects a
located error; the edited tree includes the shipped task subtrees from ``trees/``.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from agr.app.nodes.decision import TASK_FIELDS
from agr.app.tasks import TASK_KINDS, Task
from agr.app.tree.loader import load_tree, task_types, trees_root
from agr.app.tree.registry import default_registry
from agr.worlds.yamlio import CombinedConfigError, ConfigError, each_error

ASSIST = (trees_root() / "assist.yaml").read_text()


def _edited(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    text = ASSIST
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "assist.yaml"
    path.write_text(text)
    return path


def _error(tmp_path: Path, *edits: tuple[str, str]) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        load_tree(_edited(tmp_path, *edits))
    return info.value


def test_the_shipped_tree_passes_every_check(tmp_path: Path) -> None:
    # with the dropped-box recovery, its part_missing guard and the put-back of a held box
    assert len(load_tree(_edited(tmp_path)).nodes()) == 41


def test_task_switch_before_agr_decision(tmp_path: Path) -> None:
    decide = (
        "      - agr_decision: {name: decide, planner: rage, simulations: 65536, time_limit: 1.0}\n"
    )
    text = ASSIST.replace(decide, "") + decide
    path = tmp_path / "assist.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match="reads blackboard key 'task' before any node") as info:
        load_tree(path)
    assert info.value.hint is not None and "'decide'" in info.value.hint


def test_misspelt_task_label(tmp_path: Path) -> None:
    errors = each_error(_error(tmp_path, ("      bring: {include", "      brign: {include")))
    texts = [str(e) for e in errors]
    assert any("no decision node produces a task 'brign'" in t and "'bring'" in t for t in texts)
    assert any("no branch for task(s): bring" in t for t in texts)


def test_missing_bring_branch(tmp_path: Path) -> None:
    line = '          bring: {include: tasks/bring_part.yaml, with: {part: "{task.part}"}}\n'
    error = _error(tmp_path, (line, ""))
    assert "no branch for task(s): bring" in str(error)
    assert error.location is not None and error.location.line == 13


def test_task_subtree_without_report_outcome(tmp_path: Path) -> None:
    error = _error(
        tmp_path,
        ("inspect_type: {include: tasks/inspect_type.yaml}", "inspect_type: {wait: {seconds: 1}}"),
    )
    assert "the 'inspect_type' subtree never reports an outcome" in str(error)
    assert error.hint is not None and "report_outcome" in error.hint


def test_unknown_task_field(tmp_path: Path) -> None:
    error = _error(tmp_path, ("{task.part}", "{task.prat}"))
    assert "a 'bring' task has no field 'prat'" in str(error)
    assert error.hint == "did you mean 'part'?"
    assert error.location is not None and error.location.line == 18


def test_unbalanced_placeholder(tmp_path: Path) -> None:
    error = _error(tmp_path, ('"{task.part}"', '"{task.part"'))
    assert "unbalanced or malformed placeholder" in str(error)


def test_unknown_planner_plugin(tmp_path: Path) -> None:
    error = _error(tmp_path, ("planner: rage", "planner: rgae"))
    assert "unknown planner 'rgae'" in str(error)
    assert error.hint == "did you mean 'rage'?"
    assert error.location is not None and error.location.line == 12


def test_params_given_as_a_list_of_mappings(tmp_path: Path) -> None:
    error = _error(tmp_path, ("doc: the paper's", "params: [{a: 1}]\ndoc: the paper's"))
    assert "params lists parameter names" in str(error)


def test_every_error_of_a_file_is_reported(tmp_path: Path) -> None:
    error = _error(
        tmp_path,
        ("planner: rage", "planner: rgae"),
        ("{task.part}", "{task.prat}"),
        ("memory: false", "memory: maybe"),
    )
    assert isinstance(error, CombinedConfigError)
    assert len(error.errors) == 3
    assert sorted(e.location.line for e in error.errors if e.location) == [10, 12, 18]


def test_task_declaration_is_the_typed_task() -> None:
    assert set(TASK_FIELDS) == set(TASK_KINDS) == set(task_types(default_registry()))
    for fields in TASK_FIELDS.values():
        assert fields == tuple(f.name for f in dataclasses.fields(Task))


def test_task_outcome_fields_are_checked_too(tmp_path: Path) -> None:
    decide = "      - agr_decision:"
    node = "      - set: {key: flag, value: '{task_outcome.stauts}'}\n"
    errors = each_error(_error(tmp_path, (decide, node + decide)))
    field = [e for e in errors if "'task_outcome' has no field 'stauts'" in str(e)]
    assert len(field) == 1 and field[0].hint == "did you mean 'status'?"
