"""A scenario's independent errors are reported together, with its world's."""

from __future__ import annotations

from pathlib import Path

import pytest

from agr.app.scenario import load_scenario
from agr.worlds.hotel import builtin_world
from agr.worlds.yamlio import ConfigError, each_error

SCENARIO = """scenario: many
world: {world}
planner: {{name: rgae, simulations: 1024}}
perception: {{plugin: orcale}}
hotel_type: Z
inventory: [red, blu]
"""


def _errors(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_scenario(path)
    return [str(e) for e in each_error(info.value)]


def test_every_error_of_a_scenario_at_once(tmp_path: Path) -> None:
    scenario = tmp_path / "many.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop")))
    errors = _errors(scenario)
    assert len(errors) == 4, errors
    for where, what in [
        ("planner.name", "'rgae'"),
        ("perception.plugin", "'orcale'"),
        ("hotel_type", "'Z'"),
        ("inventory[1]", "'blu'"),
    ]:
        assert any(f"{where}: " in e and what in e for e in errors), (where, errors)


def test_a_broken_world_and_the_scenarios_own_errors_together(tmp_path: Path) -> None:
    text = builtin_world("workshop").read_text()
    world = tmp_path / "world.yaml"
    world.write_text(text.replace("accuracy:", "acuracy:", 1))
    scenario = tmp_path / "many.yaml"
    scenario.write_text(SCENARIO.format(world=world))
    errors = _errors(scenario)
    assert any("world.yaml" in e and "acuracy" in e for e in errors), errors
    assert any("'rgae'" in e for e in errors) and any("'orcale'" in e for e in errors)
