"""Confined references: include:, world: and tree: resolve only inside the search path."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from agr.app.scenario import builtin_scenario, load_scenario
from agr.app.tree.loader import load_tree
from agr.worlds import paths
from agr.worlds.yamlio import ConfigError

LEAF = "tree: leaf\nroot:\n  success: {}\n"


@pytest.fixture(autouse=True)
def _no_declared_folders() -> Iterator[None]:
    saved = paths.declared_folders()
    yield
    paths._declared[:] = saved


def _tree_including(folder: Path, target: str) -> Path:
    tree = folder / "main.yaml"
    tree.write_text(f"tree: main\nroot:\n  sequence:\n    children:\n      - include: {target}\n")
    return tree


def test_include_beside_and_below_the_file(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "leaf.yaml").write_text(LEAF)
    tree = load_tree(_tree_including(tmp_path, "sub/leaf.yaml"))
    assert len(tree.files) == 2


@pytest.mark.parametrize("target", ["/proc/self/environ", "/etc/passwd", "../outside.yaml"])
def test_include_outside_the_search_path_is_refused(tmp_path: Path, target: str) -> None:
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "outside.yaml").write_text(LEAF)
    with pytest.raises(ConfigError, match="outside the search path") as info:
        load_tree(_tree_including(inner, target))
    assert info.value.location is not None and info.value.location.line == 5
    assert info.value.hint and "--path" in info.value.hint


def test_a_link_pointing_outside_is_refused(tmp_path: Path) -> None:
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "outside.yaml").write_text(LEAF)
    (inner / "link.yaml").symlink_to(tmp_path / "outside.yaml")
    with pytest.raises(ConfigError, match="outside the search path"):
        load_tree(_tree_including(inner, "link.yaml"))


def test_declared_folder_allows_it(tmp_path: Path) -> None:
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "outside.yaml").write_text(LEAF)
    paths.declare_folders([tmp_path])
    assert len(load_tree(_tree_including(inner, "../outside.yaml")).files) == 2


def test_shipped_trees_are_found_from_anywhere(tmp_path: Path) -> None:
    tree = tmp_path / "t.yaml"
    tree.write_text("tree: t\ninputs: [task]\nroot:\n  include: tasks/observe_workspace.yaml\n")
    assert load_tree(tree).files[-1] == paths.trees_root() / "tasks" / "observe_workspace.yaml"


@pytest.mark.parametrize("target", ["x" * 300, "a/" * 600, "/dev/zero", "."])
def test_odd_include_names_are_config_errors(tmp_path: Path, target: str) -> None:
    with pytest.raises(ConfigError, match="include"):
        load_tree(_tree_including(tmp_path, target))


def test_shipped_scenario_world_stays_valid() -> None:
    scenario = load_scenario(builtin_scenario("archetypal"))
    assert scenario.world_path == paths.worlds_root() / "workshop.yaml"


def _scenario(folder: Path, world: str, extra: str = "") -> Path:
    file = folder / "s.yaml"
    file.write_text(f"scenario: s\nworld: {world}\nhotel_type: A\n{extra}")
    return file


def test_scenario_world_outside_is_refused_then_allowed_by_paths(tmp_path: Path) -> None:
    inner = tmp_path / "inner"
    inner.mkdir()
    (tmp_path / "w.yaml").write_text((paths.worlds_root() / "workshop.yaml").read_text())
    with pytest.raises(ConfigError, match=r"world '\.\./w\.yaml' is outside") as info:
        load_scenario(_scenario(inner, "../w.yaml"))
    assert info.value.field == "world"
    ok = load_scenario(_scenario(inner, "../w.yaml", "paths: [..]\n"))
    assert ok.world_path == (tmp_path / "w.yaml").resolve()


def test_scenario_builtin_world_by_name(tmp_path: Path) -> None:
    assert load_scenario(_scenario(tmp_path, "small_hotel")).world_path.name == "small_hotel.yaml"


def test_scenario_paths_must_be_folders(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="not a folder"):
        load_scenario(_scenario(tmp_path, "workshop", "paths: [nowhere]\n"))
