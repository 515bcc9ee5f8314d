"""Loading planners by name: clear errors for unknown or broken plugins."""

from __future__ import annotations

import pytest

from agr.plugins.api import Budget, PluginError, load_planner
from agr.plugins.planners.native import RagePlanner
from agr.worlds.yamlio import Location


def test_load_by_name() -> None:
    assert isinstance(load_planner("rage"), RagePlanner)


def test_unknown_planner_lists_the_names_and_the_place() -> None:
    where = Location("trees/assist.yaml", 7, 25)
    with pytest.raises(PluginError) as info:
        load_planner("ragee", where)
    text = str(info.value)
    assert "trees/assist.yaml:7:25" in text and "unknown planner 'ragee'" in text
    assert "did you mean 'rage'?" in text


def test_unknown_planner_without_close_match_lists_available() -> None:
    with pytest.raises(PluginError, match=r"available: .*pomcp.*rage"):
        load_planner("zzz")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({}, "give simulations"),
        ({"simulations": 0}, "must be > 0"),
        ({"simulations": -5}, "must be > 0"),
        ({"time_limit": 0.0}, "must be > 0 seconds"),
        ({"time_limit": float("nan")}, "must be > 0 seconds"),
    ],
)
def test_bad_budgets(kwargs: dict[str, float], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        Budget(**kwargs)  # type: ignore[arg-type]
