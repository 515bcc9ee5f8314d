"""Fixtures for the app tests: a hand-driven simulation clock, a clean blackboard."""

from __future__ import annotations

import py_trees
import pytest


class ManualClock:
    """Simulation time that a test advances by hand (``clock.t += dt``)."""

    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t


@pytest.fixture(autouse=True)
def fresh_blackboard() -> None:
    """py_trees keeps one global blackboard: every test starts with an empty one."""
    py_trees.blackboard.Blackboard.clear()


@pytest.fixture
def clock() -> ManualClock:
    """A simulation clock at t = 0 that the test advances."""
    return ManualClock()
