"""Fixtures of the robot tests (see robot_helpers for the world they build)."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import pytest
from robot_helpers import World


@pytest.fixture
def world() -> Iterator[World]:
    w = World()
    yield w
    w.scene.close()


@pytest.fixture
def make_world() -> Iterator[Callable[[], World]]:
    """For tests that need more than one world (repeatability)."""
    made: list[World] = []

    def make() -> World:
        made.append(World())
        return made[-1]

    yield make
    for w in made:
        w.scene.close()
