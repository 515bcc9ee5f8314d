"""Fixtures of the world tests."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import pytest

from agr.worlds.scene import Scene
from agr.worlds.world import World


@pytest.fixture
def scene_of() -> Iterator[Callable[[World], Scene]]:
    """Build scenes that are closed at the end of the test."""
    made: list[Scene] = []

    def make(world: World) -> Scene:
        scene = Scene(world)
        made.append(scene)
        return scene

    yield make
    for scene in made:
        scene.close()
