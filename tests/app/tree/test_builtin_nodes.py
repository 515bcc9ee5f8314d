"""The built-in nodes behave as py_trees' do, with simulation time for time-based nodes."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import py_trees
from py_trees.common import Status

from agr.app.tree.context import BuildContext
from agr.app.tree.loader import build_tree, load_tree


def tree_of(tmp_path: Path, root: str, clock: Any = None) -> py_trees.behaviour.Behaviour:
    path = tmp_path / "t.yaml"
    path.write_text(f"tree: t\nroot:\n  {root}\n")
    ctx = BuildContext(now=clock or (lambda: 0.0))
    behaviour = build_tree(load_tree(path), ctx)
    behaviour.setup_with_descendants()
    return behaviour


def tick(b: py_trees.behaviour.Behaviour) -> Status:
    for _ in b.tick():
        pass
    return b.status


def test_wait_counts_simulation_seconds(tmp_path: Path, clock: Any) -> None:
    b = tree_of(tmp_path, "wait: {seconds: 2}", clock)
    assert tick(b) == Status.RUNNING
    clock.t = 1.9
    assert tick(b) == Status.RUNNING
    clock.t = 2.0
    assert tick(b) == Status.SUCCESS


def test_timeout_cancels_a_running_child(tmp_path: Path, clock: Any) -> None:
    b = tree_of(tmp_path, "timeout: {seconds: 5, child: {running: {}}}", clock)
    assert tick(b) == Status.RUNNING
    clock.t = 5.0
    assert tick(b) == Status.FAILURE
    assert b.children[0].status == Status.INVALID


def test_retry_and_inverter(tmp_path: Path) -> None:
    assert tick(tree_of(tmp_path, "inverter: {child: {failure: {}}}")) == Status.SUCCESS
    b = tree_of(tmp_path, "retry: {attempts: 2, child: {failure: {}}}")
    assert tick(b) == Status.RUNNING  # first failure is retried
    assert tick(b) == Status.FAILURE


def test_sequence_memory(tmp_path: Path, clock: Any) -> None:
    root = "sequence: {memory: true, children: [wait: {seconds: 1}, running: {}]}"
    b = tree_of(tmp_path, root, clock)
    tick(b)
    clock.t = 1.0
    tick(b)
    clock.t = 0.5  # with memory the finished wait is not re-run
    assert tick(b) == Status.RUNNING and b.children[0].status == Status.SUCCESS


def test_set_condition_and_guard(tmp_path: Path) -> None:
    root = (
        "sequence: {children: [set: {key: task, value: {name: bring}},"
        " condition: {key: task.name, op: eq, value: bring},"
        " eternal_guard: {key: task.name, op: ne, value: stop, child: {success: {}}}]}"
    )
    assert tick(tree_of(tmp_path, root)) == Status.SUCCESS
    failing = (
        "sequence: {children: [set: {key: n, value: 2}, condition: {key: n, op: gt, value: 5}]}"
    )
    assert tick(tree_of(tmp_path, failing)) == Status.FAILURE


def test_parallel_policies(tmp_path: Path) -> None:
    one = "parallel: {policy: success_on_one, children: [success: {}, running: {}]}"
    assert tick(tree_of(tmp_path, one)) == Status.SUCCESS
    every = "parallel: {children: [success: {}, running: {}]}"
    assert tick(tree_of(tmp_path, every)) == Status.RUNNING


def test_one_shot_latches(tmp_path: Path) -> None:
    b = tree_of(tmp_path, "one_shot: {child: {success: {}}}")
    assert tick(b) == Status.SUCCESS
    assert tick(b) == Status.SUCCESS
