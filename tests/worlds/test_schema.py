"""Dataclass schemas: one declaration gives the validator and the JSON Schema."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import jsonschema
import pytest

from agr.worlds.hotel import HotelSpec
from agr.worlds.schema import build, json_schema, spec
from agr.worlds.yamlio import ConfigError, parse_yaml


@dataclass(frozen=True)
class Inner:
    """An inner block."""

    speed: float = spec("metres per second", default=0.5, gt=0, le=0.5)


@dataclass(frozen=True)
class Outer:
    """A test document."""

    name: str = spec("a name")
    mode: Literal["fast", "slow"] = spec("how", default="slow")
    inner: Inner = spec("nested", default_factory=Inner)
    tags: list[str] = spec("labels", default_factory=list)


def test_build_applies_defaults_and_types() -> None:
    doc = parse_yaml("name: x\ninner: {speed: 0.25}\n")
    assert build(Outer, doc) == Outer("x", "slow", Inner(0.25), [])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("mode: fast\n", "missing required field 'name'"),
        ("name: x\nmode: quick\n", "expected one of 'fast', 'slow'"),
        ("name: x\ninner: {speed: 0.9}\n", "must be at most 0.5"),
        ("name: x\ninner: {speed: 0}\n", "must be greater than 0"),
        ("name: x\ntags: nope\n", "expected a list"),
        ("name: 3\n", "expected a string"),
        ("name: x\nnmae: y\n", "unknown key 'nmae'"),
    ],
)
def test_build_rejects(text: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        build(Outer, parse_yaml(text))


def test_json_schema_agrees_with_the_loader() -> None:
    schema = json_schema(Outer, "outer")
    jsonschema.validate({"name": "x", "inner": {"speed": 0.5}}, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"name": "x", "inner": {"speed": 0.9}}, schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"nmae": "x"}, schema)


def test_hotel_schema_accepts_the_shipped_worlds() -> None:
    from agr.worlds.hotel import builtin_world
    from agr.worlds.yamlio import load_yaml

    schema = json_schema(HotelSpec, "hotel")
    for name in ("small_hotel", "workshop"):
        jsonschema.validate(load_yaml(builtin_world(name)).data["hotel"], schema)
