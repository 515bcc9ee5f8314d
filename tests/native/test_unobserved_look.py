"""A look that observed nothing (a lost camera frame) still took its time:
``ExactBelief.elapse`` pushes the belief through the look's transition with no
likelihood, and the running estimates stay as they were.

Why: the decision node used to skip the update, leaving the belief a look younger than
the world. Traced on a real run (archetypal-faults, seed 5): the first inventory look's
frame was lost while the worker mounted purple; the next inventory look saw purple gone
from the table, and the belief, which had given the worker no time for it, held purple
99.99 % missing.
"""

from __future__ import annotations

from collections import defaultdict

import pytest

from agr import _native
from agr.plugins.pomdp import Problem

LOOKS = (_native.PERCEIVE, _native.INSPECT_TYPE, _native.INSPECT_INVENTORY)


def mask(problem: Problem, *parts: str) -> int:
    return sum(1 << problem.hotel.index(p) for p in parts)


def mid_episode(problem: Problem) -> _native.ExactBelief:
    """Two looks and a delivery in: the worker has had time to move."""
    m = problem.model
    b = _native.ExactBelief(m)
    b.update(_native.PERCEIVE, m.encode(0))
    everything = (1 << len(problem.hotel.parts)) - 1
    b.update(_native.INSPECT_INVENTORY, m.encode(everything & ~mask(problem, "yellow")))
    b.update(_native.FIRST_BRING + problem.hotel.index("yellow"), _native.BRING_DELIVERED)
    return b


@pytest.mark.parametrize("look", LOOKS)
def test_an_unobserved_look_is_its_transition_without_a_likelihood(
    workshop: Problem, look: int
) -> None:
    b = mid_episode(workshop)
    expected: dict[tuple[object, ...], float] = defaultdict(float)
    for world, p in b.support():
        for after, q in b.transition(world, look, 0, False):
            expected[after] += p * q
    total = sum(expected.values())
    estimates = (b.p_type, b.p_empty)
    b.elapse(look)
    got = dict(b.support())
    assert set(got) == {w for w, q in expected.items() if q / total >= 1e-13}
    for world, p in got.items():
        assert p == pytest.approx(expected[world] / total, rel=1e-9, abs=1e-15)
    if look == _native.INSPECT_TYPE:
        assert b.p_type == pytest.approx(estimates[0], abs=1e-12)  # no answer, no evidence


def test_the_worker_had_time_to_mount_the_part_the_table_lacks(workshop: Problem) -> None:
    """The traced run: a lost inventory frame, then two looks without purple."""
    m = workshop.model
    seen = m.encode(mask(workshop, "red", "magenta", "orange", "bright_green"))
    purple = workshop.hotel.index("purple")

    def p_purple_mounted(lost_frame_ages: bool) -> float:
        b = _native.ExactBelief(m)
        if lost_frame_ages:
            b.elapse(_native.INSPECT_INVENTORY)
        for _ in range(2):
            b.update(_native.INSPECT_INVENTORY, seen)
        return b.p_assembled[purple]

    # Skipping the lost look leaves the worker too little time to have mounted purple
    # (1.5e-4: below bayes-rage's doubt of 0.005, so purple was "surely missing" and
    # brought); aging by it gives the worker its seconds (0.021: a look settles it first).
    aged, skipped = p_purple_mounted(lost_frame_ages=True), p_purple_mounted(lost_frame_ages=False)
    assert aged > 0.01 and skipped < 0.001


def test_a_delivery_always_has_an_outcome(workshop: Problem) -> None:
    b = _native.ExactBelief(workshop.model)
    with pytest.raises(ValueError, match="only a look"):
        b.elapse(_native.FIRST_BRING)


def test_a_particle_planner_says_it_cannot(workshop: Problem) -> None:
    from agr.plugins.planners.bayes_rage import BayesRagePlanner

    params = BayesRagePlanner().params
    params.threads = 1
    particles = _native.BeliefPlanner(workshop.model, params, 3, False)
    particles.reset(256)
    assert particles.elapse(_native.PERCEIVE) is False
    exact = _native.BeliefPlanner(workshop.model, params, 3, True)
    exact.reset(256)
    assert exact.elapse(_native.PERCEIVE) is True
