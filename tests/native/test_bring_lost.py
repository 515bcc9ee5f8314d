"""The lost delivery (BRING observation ``BRING_LOST``): a box the robot dropped where
it could not find or reach it. The part is then out of stock: the model never brings
it again, and a belief told so keeps only particles that lost it too.
"""

from __future__ import annotations

import pytest

from agr import _native
from agr.plugins.pomdp import describe, load_problem
from agr.worlds.hotel import builtin_world, load_hotel

WORKSHOP = load_hotel(builtin_world("workshop"))
STORAGE = WORKSHOP.part_names  # the workshop's storage: one box per part


def model(bring_lost: float) -> _native.AgrModel:
    d = describe(WORKSHOP, storage=STORAGE)
    d.bring_lost = bring_lost
    return _native.AgrModel(d)


def test_a_lost_delivery_leaves_the_part_out_of_stock() -> None:
    m = model(0.3)
    rng = _native.Rng(4)
    yellow = _native.FIRST_BRING + WORKSHOP.index("yellow")
    outcomes = {}
    for _ in range(400):
        s = m.sample_initial(rng)
        obs, _, _ = m.step(s, yellow, rng)
        outcomes[obs] = outcomes.get(obs, 0) + 1
        legal = bool(m.legal_actions(s) >> yellow & 1)
        # delivered or lost: the box left storage either way; never both
        assert obs in (_native.BRING_DELIVERED, _native.BRING_LOST)
        assert not legal
    assert 0.2 < outcomes[_native.BRING_LOST] / 400 < 0.4  # about bring_lost


def test_without_bring_lost_a_delivery_is_never_lost() -> None:
    m = model(0.0)
    rng = _native.Rng(4)
    yellow = _native.FIRST_BRING + WORKSHOP.index("yellow")
    for _ in range(200):
        obs, _, _ = m.step(m.sample_initial(rng), yellow, rng)
        assert obs == _native.BRING_DELIVERED


def test_bring_lost_needs_finite_storage() -> None:
    d = describe(WORKSHOP)
    rules = d.rules
    rules.finite_storage = False  # storage never runs out: a box cannot be lost for good
    d.rules = rules
    d.bring_lost = 0.1
    with pytest.raises(ValueError, match="finite_storage"):
        _native.AgrModel(d)


@pytest.mark.parametrize("rage", [False, True])
def test_a_belief_told_lost_stops_counting_on_the_part(rage: bool) -> None:
    problem = load_problem("workshop")
    m = problem.model
    params = _native.SearchParams()
    params.shaping = params.pgs_rollouts = rage
    planner = _native.AgrPlanner(m, params, 3)
    planner.reset(2048)
    planner.plan(2048, 0.0)
    yellow = _native.FIRST_BRING + problem.hotel.index("yellow")
    assert planner.update(yellow, _native.BRING_LOST)  # particles are left
    out = planner.plan(2048, 0.0)
    assert out["action"] != yellow
    visited = {a["action"]: a["visits"] for a in out["actions"]}
    assert visited[yellow] == 0  # the search never tries it: it is not legal any more
