"""Every registered planner passes the conformance kit."""

from __future__ import annotations

import pytest

from agr.plugins import conformance
from agr.plugins.api import PLANNER_GROUP, available, load_plugin

BUILT_INS = ["omniscient", "pomcp", "python-pomcp", "rage", "random"]


def test_built_ins_are_registered_through_entry_points() -> None:
    assert set(BUILT_INS) <= set(available(PLANNER_GROUP))


@pytest.mark.parametrize("name", BUILT_INS)
@pytest.mark.parametrize("check", conformance.CHECKS, ids=lambda c: c.__name__)
def test_planner_conforms(name: str, check: conformance.Callable[..., None]) -> None:
    factory = load_plugin(PLANNER_GROUP, name)
    check(factory)


def test_the_kit_catches_a_planner_that_ignores_its_seed() -> None:
    import random

    from agr.plugins.planners.random_planner import RandomPlanner

    class Unseeded(RandomPlanner):
        def _reset(self, problem, seed, particles):  # type: ignore[no-untyped-def]
            self._rng = random.Random()

    with pytest.raises(AssertionError, match="same seed"):
        conformance.check_determinism(Unseeded)
