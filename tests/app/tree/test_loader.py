"""Loading tree files: every node type, includes with parameters, remapping, errors."""

from __future__ import annotations

import contextlib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from agr.app.tree.loader import load_tree, trees_root
from agr.app.tree.registry import default_registry
from agr.worlds.yamlio import ConfigError

MINIMAL = {
    "sequence": "sequence: {children: [success: {}]}",
    "selector": "selector: {memory: false, children: [failure: {}, success: {}]}",
    "parallel": "parallel: {policy: success_on_one, children: [success: {}, running: {}]}",
    "retry": "retry: {attempts: 2, child: {success: {}}}",
    "repeat": "repeat: {times: 2, child: {success: {}}}",
    "timeout": "timeout: {seconds: 3, child: {running: {}}}",
    "inverter": "inverter: {child: {failure: {}}}",
    "one_shot": "one_shot: {policy: on_completion, child: {success: {}}}",
    "eternal_guard": "eternal_guard: {key: task, child: {running: {}}}",
    "condition": "condition: {key: task.name, op: eq, value: bring}",
    "wait": "wait: {seconds: 1.5}",
    "set": "set: {key: flag, value: 3}",
    "success": "success: {}",
    "failure": "failure: {}",
    "running": "running: {}",
    "agr_decision": "agr_decision: {planner: pomcp, simulations: 64}",
    "task_switch": "task_switch: {"
    + ", ".join(
        f"{t}: {{report_outcome: {{result: observation}}}}"
        for t in ("observe_workspace", "observe_inventory", "inspect_type", "bring")
    )
    + "}",
    "perceive": "perceive: {observe: inventory}",
    "report_outcome": "report_outcome: {result: delivered}",
    "navigate": "navigate: {to: storage, part: '{task.part}'}",
    "look_at": "look_at: {target: box, part: red}",
    "find_box": "find_box: {part: red}",
    "pick_box": "pick_box: {part: red}",
    "place_box": "place_box: {part: red}",
    "locate_box": "locate_box: {part: red}",
    "holding": "holding: {part: red}",
    "box_lost": "box_lost: {part: red}",
}


def write(tmp: Path, name: str, text: str) -> Path:
    path = tmp / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def test_every_registered_node_type_has_a_loading_example() -> None:
    assert set(MINIMAL) == set(default_registry().names())


@pytest.mark.parametrize("type_name", sorted(MINIMAL))
def test_every_node_type_loads_from_yaml(tmp_path: Path, type_name: str) -> None:
    text = f"tree: t\ninputs: [task]\nroot:\n  {MINIMAL[type_name]}\n"
    tree = load_tree(write(tmp_path, "t.yaml", text))
    assert tree.root.type.name == type_name
    assert tree.root.location.line == 4


def test_shipped_trees_load() -> None:
    tree = load_tree(trees_root() / "assist.yaml")
    types = [n.type.name for n in tree.nodes()]
    assert types[:3] == ["sequence", "agr_decision", "task_switch"]
    switch = tree.nodes()[2]
    assert switch.labels == ["observe_workspace", "observe_inventory", "inspect_type", "bring"]
    assert len(tree.files) == 5


def test_include_parameters_and_runtime_references(tmp_path: Path) -> None:
    write(
        tmp_path,
        "sub.yaml",
        (
            "tree: sub\nparams: {part: the part, secs: seconds}\ninputs: [task]\nroot:\n"
            "  sequence:\n    name: fetch {part}\n    children:\n"
            "      - pick_box: {part: '{part}'}\n      - wait: {seconds: '{secs}'}\n"
        ),
    )
    main = write(
        tmp_path,
        "main.yaml",
        (
            "tree: main\nroot:\n  sequence:\n    children:\n"
            "      - set: {key: task, value: {part: red}}\n"
            "      - include: sub.yaml\n        with: {part: '{task.part}', secs: 2.5}\n"
        ),
    )
    tree = load_tree(main)
    nodes = {n.type.name: n for n in tree.nodes()}
    assert nodes["pick_box"].params.part == "{task.part}"  # resolved on the blackboard later
    assert nodes["wait"].params.seconds == 2.5  # a whole-string placeholder keeps its type
    assert [f.name for f in tree.files] == ["main.yaml", "sub.yaml"]


def test_remapping_renames_blackboard_keys(tmp_path: Path) -> None:
    write(tmp_path, "sub.yaml", "tree: sub\nroot:\n  set: {key: result, value: 1}\n")
    main = write(
        tmp_path,
        "main.yaml",
        (
            "tree: main\nroot:\n  sequence:\n    children:\n"
            "      - {include: sub.yaml, remap: {result: answer}}\n"
            "      - condition: {key: answer, op: eq, value: 1}\n"
        ),
    )
    tree = load_tree(main)
    setter = next(n for n in tree.nodes() if n.type.name == "set")
    assert setter.key("result") == "answer"


GOOD_SUB = "tree: sub\nparams: {part: p}\nroot:\n  pick_box: {part: '{part}'}\n"

BAD: list[tuple[str, str, int, str]] = [
    ("tree: t\nroot:\n  navigte: {to: storage}\n", "unknown node 'navigte'", 3, "navigate"),
    ("tree: t\nroot:\n  navigate: {}\n", "missing required field 'to'", 3, ""),
    ("tree: t\nroot:\n  navigate: {to: kitchen}\n", "expected one of", 3, ""),
    ("tree: t\nroot:\n  wait: {seconds: soon}\n", "expected a number", 3, ""),
    ("tree: t\nroot:\n  wait: {seconds: -1}\n", "greater than 0", 3, ""),
    ("tree: t\nroot:\n  retry: {attempts: 2}\n", "needs a 'child'", 3, ""),
    ("tree: t\nroot:\n  sequence: {memory: true}\n", "non-empty 'children'", 3, ""),
    ("tree: t\nroot:\n  success: {child: {success: {}}}\n", "is a leaf", 3, ""),
    (
        "tree: t\nroot:\n  sequence: {children: [success: {}], memroy: true}\n",
        "unknown key 'memroy'",
        3,
        "memory",
    ),
    ("tree: t\nroot:\n  success: {}\n  failure: {}\n", "exactly one type key", 4, ""),
    ("tree: t\nroot:\n  condition: {key: nobody_writes_this}\n", "no node writes", 3, ""),
    ("tree: t\nroot:\n  include: missing.yaml\n", "not found", 3, ""),
    ("tree: t\nroot:\n  include: self.yaml\n", "include cycle", 3, "itself"),
    ("tree: t\nroot:\n  {include: sub.yaml}\n", "needs parameter(s): part", 3, ""),
    (
        "tree: t\nroot:\n  {include: sub.yaml, with: {part: x, prat: y}}\n",
        "no parameter 'prat'",
        3,
        "",
    ),
    (
        "tree: t\nroot:\n  {include: sub.yaml, wiht: {part: x}}\n",
        "unknown include key 'wiht'",
        3,
        "with",
    ),
    ("tree: t\nrooot:\n  success: {}\n", "unknown key 'rooot'", 2, "root"),
    ("root:\n  success: {}\n", "missing required key 'tree'", 1, ""),
    ("tree: t\nroot:\n  task_switch: {}\n", "at least one task", 3, ""),
    (
        "tree: t\nroot:\n  sequence:\n    children:\n      - [not, a, node]\n",
        "a node is a mapping",
        5,
        "",
    ),
    ("tree: t\nroot:\n  agr_decision: {simulations: 0}\n", "at least 1", 3, ""),
    ("tree: t\nroot: [\n", "YAML syntax error", 3, ""),
]


@pytest.mark.parametrize(("text", "message", "line", "hint"), BAD)
def test_malformed_trees_give_located_errors(
    tmp_path: Path, text: str, message: str, line: int, hint: str
) -> None:
    write(tmp_path, "sub.yaml", GOOD_SUB)
    write(tmp_path, "self.yaml", "tree: s\nroot:\n  include: self.yaml\n")
    path = write(tmp_path, "t.yaml", text)
    with pytest.raises(ConfigError) as info:
        load_tree(path)
    error = info.value
    assert message in error.message
    assert error.location is not None
    assert error.location.line == line, str(error)
    if hint:
        assert error.hint is not None and hint in error.hint


yaml_scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-3, 3),
    st.floats(-2, 2),
    st.sampled_from(["sequence", "wait", "{task.part}", "children", "x"]),
)
yaml_values = st.recursive(
    yaml_scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3),
        st.dictionaries(
            st.sampled_from(
                [
                    "sequence",
                    "children",
                    "child",
                    "wait",
                    "seconds",
                    "include",
                    "memory",
                    "name",
                    "selector",
                    "retry",
                ]
            ),
            inner,
            max_size=3,
        ),
    ),
    max_leaves=12,
)


@settings(
    max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(root=yaml_values)
def test_random_trees_fail_only_with_config_errors(tmp_path: Path, root: object) -> None:
    import yaml

    path = tmp_path / "fuzz.yaml"
    path.write_text(yaml.safe_dump({"tree": "fuzz", "root": root}))
    with contextlib.suppress(ConfigError):
        load_tree(path)
