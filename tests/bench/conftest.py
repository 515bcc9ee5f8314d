"""Fixtures of the sweep tests: a short scenario file of the user's own."""

from __future__ import annotations

from pathlib import Path

import pytest

SHORT = """\
# Only yellow is missing, the worker is quick and the budget small: a short run.
scenario: sweep-test
world: scenarios/suite/worlds/workshop-fast-worker.yaml
tree: assist
planner: {name: rage, simulations: 256, time_limit: 0, charge: 1.0}
perception: {plugin: oracle}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green, dark_green]
seed: 1
faults: false
limits: {sim_seconds: 600}
"""


@pytest.fixture
def short_scenario(tmp_path: Path) -> Path:
    """A user's scenario file in a folder outside the repository."""
    folder = tmp_path / "my-scenarios"
    folder.mkdir()
    path = folder / "short.yaml"
    path.write_text(SHORT)
    return path
