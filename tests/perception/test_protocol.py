"""Every built-in perception plugin loads by name and speaks the one protocol."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from agr.perception.observations import Observation
from agr.perception.views import SampleView
from agr.plugins.perception.api import Perception
from agr.plugins.perception.registry import BUILTIN, available, create
from agr.worlds.hotel import HotelSpec
from agr.worlds.yamlio import ConfigError

ROOT = Path(__file__).resolve().parents[2]


def test_builtin_table_matches_pyproject_entry_points() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    declared = project["project"]["entry-points"]["agr.perception"]
    assert set(declared) == set(BUILTIN)
    assert set(BUILTIN) <= set(available())


@pytest.mark.parametrize("name", sorted(BUILTIN))
def test_plugin_implements_the_protocol(
    name: str, hotel: HotelSpec, nominal_views: list[SampleView]
) -> None:
    plugin = create(name)
    assert isinstance(plugin, Perception)
    assert plugin.name == name
    plugin.setup(hotel, 0)
    view = nominal_views[0]
    for kind, method in (
        ("perceive", plugin.perceive),
        ("inspect_inventory", plugin.inspect_inventory),
        ("inspect_type", plugin.inspect_type),
    ):
        obs = method(view)
        assert isinstance(obs, Observation) and obs.kind == kind and obs.ok
        assert obs.parts == tuple(hotel.part_names)
        limit = len(hotel.types) + 1 if kind == "inspect_type" else 1 << len(hotel.part_names)
        assert 0 <= obs.value < limit


def test_unknown_plugin_name() -> None:
    with pytest.raises(ConfigError, match="unknown perception plugin 'hvs'") as err:
        create("hvs")
    assert "did you mean 'hsv'" in str(err.value)
