"""The hotel section of a world file: what loads, and the errors for bad input."""

from __future__ import annotations

import pytest

from agr.plugins.pomdp import make_problem
from agr.worlds.hotel import HotelSpec, hotel_from_document, load_hotel
from agr.worlds.yamlio import ConfigError, parse_yaml

GOOD = """\
hotel:
  parts:
    - {name: red, colour: [1, 0, 0]}
    - {name: blue, colour: [0, 0, 1]}
    - {name: green, colour: [0, 1, 0]}
  types:
    A: [red, blue]
    B: [red, green]
"""


def load(text: str) -> HotelSpec:
    return hotel_from_document(parse_yaml(text, "w.yaml"))


def test_shipped_worlds_define_the_spec_instances() -> None:
    from agr.worlds.hotel import builtin_world

    small = load_hotel(builtin_world("small_hotel"))
    assert [small.type_parts(t) for t in small.type_names] == [[0, 1, 2, 3], [0, 2, 3, 4]]
    workshop = load_hotel(builtin_world("workshop"))
    assert workshop.part_names[:2] == ["bright_green", "dark_green"]
    assert set(workshop.type_parts("A")) == {0, 1, 2, 3, 4, 5}
    assert set(workshop.type_parts("B")) == {0, 2, 3, 5, 6, 7}


def test_a_good_hotel_builds_a_model() -> None:
    problem = make_problem(load(GOOD))
    assert problem.num_parts == 3 and problem.num_actions == 6
    assert problem.model.specific_mask == 0b110


def too_many_parts() -> str:
    parts = "\n".join(f"    - {{name: p{i}, colour: [0, 0, 0]}}" for i in range(33))
    return f"hotel:\n  parts:\n{parts}\n  types:\n    A: [p0]\n    B: [p1]\n"


BAD = [
    (GOOD.replace("B: [red, green]", "B: [red, grene]"), 8, "unknown part 'grene'", "green"),
    (GOOD.replace("B: [red, green]", "B: []"), 8, "has no parts", None),
    (GOOD + "  model: {accuracy: 0.3}\n", 9, "must be at least 0.5", "[0.5, 1]"),
    (GOOD + "  model: {accuracy: 1.5}\n", 9, "must be at most 1.0", None),
    (GOOD.replace("{name: blue,", "{name: red,"), 4, "defined twice", None),
    (GOOD.replace("colour: [1, 0, 0]", "color: [1, 0, 0]"), 3, "unknown key 'color'", "colour"),
    (GOOD.replace("colour: [1, 0, 0]", "colour: [1, 0]"), 3, "expected a list of 3", None),
    (GOOD.replace("    B: [red, green]\n", ""), 6, "needs at least 2", None),
    (GOOD.replace("B: [red, green]", "B: [red, blue]"), 8, "same parts as 'A'", None),
    (GOOD + "  model: {expertise: high}\n", 9, "expected a number", None),
    (too_many_parts(), 2, "at most 32 item(s)", None),
    ("hotel:\n  parts: []\n  types: {A: [a], B: [b]}\n", 2, "at least 1 item", None),
    ("rooms: {}\n", 1, "missing required section 'hotel'", None),
]


@pytest.mark.parametrize(("text", "line", "message", "hint"), BAD)
def test_bad_hotels_give_located_errors(
    text: str, line: int, message: str, hint: str | None
) -> None:
    with pytest.raises(ConfigError) as info:
        load(text)
    error = info.value
    assert message in error.message
    assert error.location is not None and error.location.file == "w.yaml"
    assert error.location.line == line
    if hint:
        assert error.hint is not None and hint in error.hint


def test_native_core_rejects_what_python_would_catch() -> None:
    """The core validates too, naming the field, should someone bypass the loader."""
    from agr import _native

    d = _native.HotelDescription()
    d.part_names = ["a", "b"]
    d.types = [[0], [5]]
    with pytest.raises(ValueError, match="out of range"):
        _native.AgrModel(d)
    d.types = [[0], [1]]
    d.accuracy = 0.2
    with pytest.raises(ValueError, match=r"hotel\.model\.accuracy"):
        _native.AgrModel(d)
