"""Shared fixtures: the two shipped hotel instances as planning problems."""

from __future__ import annotations

import pytest

from agr.plugins.pomdp import Problem, load_problem


@pytest.fixture(scope="session")
def small() -> Problem:
    """The small hotel at α = 0.85 (the published experiment's instance)."""
    return load_problem("small_hotel", accuracy=0.85)


@pytest.fixture(scope="session")
def workshop() -> Problem:
    """The workshop hotel of the assistance scenario."""
    return load_problem("workshop")
