"""Located YAML loading: every value knows its file, line and column."""

from __future__ import annotations

import pytest

from agr.worlds.yamlio import ConfigError, load_yaml, parse_yaml


def test_marks_point_at_keys_and_items() -> None:
    doc = parse_yaml("a: 1\nb:\n  - x: 2\n  - y: 3\n", "f.yaml")
    assert doc.data == {"a": 1, "b": [{"x": 2}, {"y": 3}]}
    assert str(doc.location(("b", 1, "y"))) == "f.yaml:4:5"
    assert str(doc.location(("b", 1, "y", "deeper"))) == "f.yaml:4:5"


def test_duplicate_keys_are_errors() -> None:
    with pytest.raises(ConfigError, match="duplicate key 'a'") as info:
        parse_yaml("a: 1\na: 2\n", "f.yaml")
    assert info.value.location is not None and info.value.location.line == 2


def test_syntax_errors_are_located() -> None:
    with pytest.raises(ConfigError, match="YAML syntax error") as info:
        parse_yaml("a: [1, 2\nb: 3\n", "f.yaml")
    assert info.value.location is not None


def test_missing_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ConfigError, match="file not found"):
        load_yaml(tmp_path / "nope.yaml")


def test_error_text_names_place_field_and_hint() -> None:
    doc = parse_yaml("a:\n  b: 3\n", "f.yaml")
    text = str(doc.error(("a", "b"), "too big", "use 2"))
    assert text == "f.yaml:2:3: a.b: too big\n  hint: use 2"
