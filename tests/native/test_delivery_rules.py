"""bayes-rage's root delivery rules (``BeliefPlanner.doubt``), on the real exact belief.

Why they exist (README, "Decision quality"): with nothing missing the search brought a
part the posterior gave a few per cent of being mounted already (the model's worker
may take a part between two looks), and with a part surely missing it kept looking
while the worker waited. Rule (1): no root delivery more than ``doubt`` likely to be
redundant. Rule (2): when some delivery is useful with probability ≥ 1 − ``doubt``, the
root brings one of those and does not look. Rule (3): a delivery that only rule (1)'s
doubt holds back stays open to the search, and when the search picks it the robot takes
the look that settles the doubt instead (without it, the search saw every look followed
by that delivery, chose one that could not settle it, and the next root held the
delivery back again: 400 steps of looks in ``archetypal-sensor-0.8``, seed 4). Rule (4):
when the search picks a look while a held delivery is more likely useful than not, the
robot takes the look that settles it (the search's looks stood within its noise of each
other, and it took three INSPECT_TYPE before the inventory look that made yellow sure:
``a-one-shared-missing``, seed 1).
"""

from __future__ import annotations

from agr import _native
from agr.plugins.planners.bayes_rage import BayesRagePlanner
from agr.plugins.pomdp import Problem

SIMULATIONS = 1024


def planner(problem: Problem, doubt: float, seed: int = 7) -> _native.BeliefPlanner:
    params = BayesRagePlanner().params
    params.threads = 1
    p = _native.BeliefPlanner(problem.model, params, seed, True, posterior_type=True)
    p.doubt = doubt
    p.reset(SIMULATIONS)
    return p


def visits(decision: dict[str, object]) -> dict[int, int]:
    rows = decision["actions"]
    assert isinstance(rows, list)
    return {int(r["action"]): int(r["visits"]) for r in rows}


def mask(problem: Problem, *parts: str) -> int:
    return sum(1 << problem.hotel.index(p) for p in parts)


def doubtful_bright_green(p: _native.BeliefPlanner, problem: Problem) -> None:
    """Seed 4 of a-nothing-missing: the worker mounts red, then bright green between looks.

    The inventory look misses both; the hotel look before it saw nothing mounted, so by
    the model the belief gives bright green a few per cent of being mounted already.
    """
    m = problem.model
    p.update(_native.PERCEIVE, m.encode(0))
    p.update(_native.INSPECT_TYPE, 1)
    everything = (1 << len(problem.hotel.parts)) - 1
    p.update(
        _native.INSPECT_INVENTORY, m.encode(everything & ~mask(problem, "red", "bright_green"))
    )


def test_a_doubtful_delivery_is_settled_by_a_look_first(workshop: Problem) -> None:
    bring = _native.FIRST_BRING + workshop.hotel.index("bright_green")
    brought = 0
    for seed in range(7, 15):
        decisions = {}
        for doubt in (0.0, 0.01):
            p = planner(workshop, doubt, seed)
            doubtful_bright_green(p, workshop)
            support = p.support()
            on_hand = sum(w for world, w in support if (world[1] | world[2]) & (1 << (bring - 3)))
            assert 0.01 < on_hand < 0.2  # the belief's doubt that the rule reads
            decisions[doubt] = p.plan(SIMULATIONS)
        # With the rules the search is the same (the delivery stays open: only the doubt
        # holds it back), but where it brings bright green (rule 3) or looks (rule 4:
        # bright green is useful with P ≈ 0.96) the robot looks at the hotel, where the
        # doubt lies; where it brings another part it does what the search says.
        assert visits(decisions[0.01]) == visits(decisions[0.0])
        searched = decisions[0.0]["action"]
        assert isinstance(searched, int)
        if searched == bring:
            brought += 1
        if searched == bring or searched < _native.FIRST_BRING:
            assert decisions[0.01]["action"] == _native.PERCEIVE
        else:
            assert decisions[0.01]["action"] == searched
    assert brought > 0  # the search alone does bring it


def test_the_settling_look_is_where_the_doubt_lies(workshop: Problem) -> None:
    p = planner(workshop, 0.01)
    doubtful_bright_green(p, workshop)
    green = workshop.hotel.index("bright_green")
    assert p.root_rules()["settle"][green] == _native.PERCEIVE  # mounted between looks
    # Nothing mounted, seen three times, and no inventory look: a shared part's doubt is
    # whether it is on the table.
    p = planner(workshop, 0.01)
    for _ in range(3):
        p.update(_native.PERCEIVE, workshop.model.encode(0))
    rules = p.root_rules()
    shared = [workshop.hotel.index(n) for n in ("bright_green", "magenta", "purple", "yellow")]
    assert sorted(rules["settle"]) == sorted(shared)
    assert all(rules["settle"][part] == _native.INSPECT_INVENTORY for part in shared)


def yellow_missing_after_one_inventory_look(p: _native.BeliefPlanner, problem: Problem) -> None:
    """Seed 1 of a-one-shared-missing up to 7.4 s: nothing mounted, every part but yellow
    on the table, then bright green mounted. One inventory look leaves yellow 0.6 % of
    being on the table after all (one flipped bit at α = 0.95)."""
    m = problem.model
    everything = (1 << len(problem.hotel.parts)) - 1
    p.update(_native.PERCEIVE, m.encode(0))
    p.update(_native.INSPECT_INVENTORY, m.encode(everything & ~mask(problem, "yellow")))
    p.update(_native.PERCEIVE, m.encode(mask(problem, "bright_green")))


def test_a_likely_useful_delivery_is_settled_before_any_other_look(workshop: Problem) -> None:
    yellow = workshop.hotel.index("yellow")
    searched_looks = set()
    for seed in range(7, 15):
        decisions = {}
        for doubt in (0.0, 0.005):
            p = planner(workshop, doubt, seed)
            yellow_missing_after_one_inventory_look(p, workshop)
            decisions[doubt] = p.plan(SIMULATIONS)
        rules = p.root_rules()
        assert rules["settle"][yellow] == _native.INSPECT_INVENTORY  # held: the doubt is the table
        assert rules["settle_first"] == _native.INSPECT_INVENTORY
        # The search is the same (held deliveries stay open); whatever look it picks, or
        # yellow, the robot takes the inventory look, the one that can make yellow sure.
        assert visits(decisions[0.005]) == visits(decisions[0.0])
        searched = decisions[0.0]["action"]
        assert isinstance(searched, int)
        if searched < _native.FIRST_BRING or searched == _native.FIRST_BRING + yellow:
            assert decisions[0.005]["action"] == _native.INSPECT_INVENTORY
            searched_looks.add(searched)
        else:
            assert decisions[0.005]["action"] == searched
    # The search alone does not settle on that look (its looks' values are within noise).
    assert searched_looks - {_native.INSPECT_INVENTORY}
    # After the inventory look agrees, yellow is sure (rule 2): brought, no look.
    p = planner(workshop, 0.005)
    yellow_missing_after_one_inventory_look(p, workshop)
    everything = (1 << len(workshop.hotel.parts)) - 1
    seen = everything & ~mask(workshop, "yellow", "bright_green")
    p.update(_native.INSPECT_INVENTORY, workshop.model.encode(seen))
    assert p.plan(SIMULATIONS)["action"] == _native.FIRST_BRING + yellow


def test_a_held_delivery_less_likely_useful_than_not_leaves_the_looks_to_the_search(
    workshop: Problem,
) -> None:
    """Everything seen on the table: each delivery is held (useful, or already there, by the
    doubt of one flipped bit), but none is more likely useful than not, so rule (4) leaves
    the robot's look to the search."""
    m = workshop.model
    everything = (1 << len(workshop.hotel.parts)) - 1
    looked = 0
    for seed in range(7, 11):
        decisions = {}
        for doubt in (0.0, 0.01):
            p = planner(workshop, doubt, seed)
            p.update(_native.PERCEIVE, m.encode(0))
            p.update(_native.INSPECT_INVENTORY, m.encode(everything))
            decisions[doubt] = p.plan(SIMULATIONS)
        rules = p.root_rules()
        assert rules["settle"]  # rule (3) holds deliveries back
        assert rules["settle_first"] == -1
        assert rules["allowed"] >> _native.FIRST_BRING == 0  # rule (1): no delivery open
        searched = decisions[0.0]["action"]
        assert isinstance(searched, int)
        if searched < _native.FIRST_BRING:
            looked += 1
            assert decisions[0.01]["action"] == searched
    assert looked > 0


def test_a_delivery_the_type_leaves_in_doubt_is_not_open(workshop: Problem) -> None:
    """From the prior a type-specific part may be unused: rule (1) removes it (rule (3)
    keeps only deliveries that the doubt alone holds back)."""
    p = planner(workshop, 0.01)
    tried = visits(p.plan(SIMULATIONS))
    for name in ("dark_green", "red", "black", "orange"):
        assert tried[_native.FIRST_BRING + workshop.hotel.index(name)] == 0
    for name in ("bright_green", "magenta", "purple", "yellow"):
        assert tried[_native.FIRST_BRING + workshop.hotel.index(name)] > 0
    rules = p.root_rules()
    assert not rules["allowed"] & rules["held"]


def test_a_sure_delivery_is_brought_instead_of_a_look(workshop: Problem) -> None:
    m = workshop.model
    p = planner(workshop, 0.01)
    on_table = mask(workshop, "bright_green", "magenta", "purple", "black", "orange", "dark_green")
    for _ in range(3):  # red mounted, yellow nowhere: type A, and yellow is missing
        p.update(_native.PERCEIVE, m.encode(mask(workshop, "red")))
        p.update(_native.INSPECT_INVENTORY, m.encode(on_table))
        p.update(_native.INSPECT_TYPE, 1)
    decision = p.plan(SIMULATIONS)
    yellow = _native.FIRST_BRING + workshop.hotel.index("yellow")
    tried = visits(decision)
    assert decision["action"] == yellow
    assert tried[yellow] == SIMULATIONS
    assert all(tried[a] == 0 for a in (_native.PERCEIVE, _native.INSPECT_TYPE))


def test_without_the_rules_the_same_belief_may_look(workshop: Problem) -> None:
    """doubt = 0 is the search alone: every legal root action is tried."""
    p = planner(workshop, 0.0)
    doubtful_bright_green(p, workshop)
    tried = visits(p.plan(SIMULATIONS))
    assert all(v > 0 for v in tried.values())


def test_the_untimed_model_keeps_every_root_action(small: Problem) -> None:
    """Untimed, a look costs a step like a delivery: the rules stay off."""
    p = planner(small, 0.01)
    tried = visits(p.plan(SIMULATIONS))
    assert all(v > 0 for v in tried.values())
