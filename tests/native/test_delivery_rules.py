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
delivery back again: 400 steps of looks in ``archetypal-sensor-0.8``, seed 4).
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
        # With the rule the search is the same (the delivery stays open: only the doubt
        # holds it back), but where it brings bright green the robot looks at the hotel,
        # where the doubt lies; elsewhere it does what the search says.
        assert visits(decisions[0.01]) == visits(decisions[0.0])
        if decisions[0.0]["action"] == bring:
            brought += 1
            assert decisions[0.01]["action"] == _native.PERCEIVE
        else:
            assert decisions[0.01]["action"] == decisions[0.0]["action"]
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
