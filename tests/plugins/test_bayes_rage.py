"""The ``bayes-rage`` planner: RAGE's search from the exact belief, as an installed plugin."""

from __future__ import annotations

import pytest

from agr import _native
from agr.plugins import conformance
from agr.plugins.api import PLANNER_GROUP, Budget, load_plugin
from agr.plugins.planners.bayes_rage import BayesRagePlanner
from agr.plugins.pomdp import Problem


@pytest.mark.parametrize("check", conformance.CHECKS, ids=lambda c: c.__name__)
def test_bayes_rage_conforms(check: conformance.Callable[..., None]) -> None:
    check(load_plugin(PLANNER_GROUP, "bayes-rage"))


def test_its_belief_is_the_exact_posterior(workshop: Problem) -> None:
    planner = load_plugin(PLANNER_GROUP, "bayes-rage")()
    planner.reset(workshop, seed=3, particles=256)
    reference = _native.ExactBelief(workshop.model)
    m = workshop.model
    red = 1 << workshop.hotel.index("red")
    for action, obs in [(_native.PERCEIVE, m.encode(red)), (_native.INSPECT_TYPE, 1)]:
        planner.update(action, obs)
        reference.update(action, obs)
    belief = planner.belief()
    assert list(belief.p_type.values()) == pytest.approx(reference.p_type)
    assert list(belief.p_assembled.values()) == pytest.approx(reference.p_assembled)
    decision = planner.plan(Budget(simulations=256))
    assert decision.extra["belief"] == "exact"
    assert decision.extra["belief_states"] == len(reference)
    assert decision.simulations == 256


@pytest.mark.parametrize("root", ["ucb", "halving"])
def test_root_rules_spend_the_budget_and_pick_a_legal_action(small: Problem, root: str) -> None:
    planner = BayesRagePlanner(root=root)  # type: ignore[arg-type]
    planner.reset(small, seed=1, particles=512)
    decision = planner.plan(Budget(simulations=512))
    assert 0 <= decision.action < small.num_actions
    assert sum(a.visits for a in decision.actions) == 512
    if root == "halving":
        # the first round gives every root action the same share
        assert min(a.visits for a in decision.actions) >= 512 // small.num_actions // 3


def test_a_bad_root_rule_is_refused() -> None:
    with pytest.raises(ValueError, match="root"):
        BayesRagePlanner(root="best")  # type: ignore[arg-type]


def test_a_16_part_world_plans_from_the_exact_belief() -> None:
    """Beyond the old 2^20 joint space (6 types × 2^16 × 2^16): the lazy exact belief."""
    from pathlib import Path

    from agr.plugins.pomdp import load_problem

    problem = load_problem(Path(__file__).parent.parent / "data" / "hotel_16parts.yaml")
    assert problem.num_parts == 16
    planner = BayesRagePlanner()
    planner.reset(problem, seed=5, particles=128)
    for action, obs in [(_native.PERCEIVE, 0), (_native.INSPECT_INVENTORY, 0b1111)]:
        planner.update(action, problem.model.encode(obs))
        decision = planner.plan(Budget(simulations=128))
        assert decision.extra["belief"] == "exact"
        assert 0 < decision.extra["belief_states"] <= 2**17  # the real-time cap
        assert 0 <= decision.action < problem.num_actions


def test_without_the_exact_belief_it_keeps_rage_particles() -> None:
    from agr.plugins.pomdp import load_problem

    problem = load_problem("small_hotel")
    planner = BayesRagePlanner(exact=False)
    planner.reset(problem, seed=2, particles=128)
    assert planner.plan(Budget(simulations=128)).extra["belief"] == "particles"


def test_a_bad_type_evidence_is_refused() -> None:
    with pytest.raises(ValueError, match="informed"):
        BayesRagePlanner(informed="belief")  # type: ignore[arg-type]


def test_both_type_evidences_plan_from_the_same_exact_belief(workshop: Problem) -> None:
    """informed only changes what the roots' estimate reads, not the belief itself."""
    decisions = {}
    for informed in ("answers", "posterior", "world"):
        planner = BayesRagePlanner(informed=informed)  # type: ignore[arg-type]
        assert not planner.params.shaping  # the search runs unshaped (README)
        planner.reset(workshop, seed=4, particles=128)
        planner.update(_native.PERCEIVE, workshop.model.encode(0))
        decisions[informed] = planner.plan(Budget(simulations=128))
        assert decisions[informed].extra["belief"] == "exact"
    assert len({d.extra["belief_states"] for d in decisions.values()}) == 1


def test_informed_world_plans_with_its_own_rules_on_timed_models_only(
    small: Problem, workshop: Problem
) -> None:
    """The objective and rollouts of informed="world" are the planner's: the problem's
    model is untouched, and the untimed published model keeps its objective."""
    planner = BayesRagePlanner()
    assert planner.informed == "world"
    searched = planner.planning_model(workshop.model).rules
    assert searched.type_guesses_by_world and searched.blind_guided_rollouts
    assert not workshop.model.rules.type_guesses_by_world
    assert planner.planning_model(small.model) is small.model
    assert BayesRagePlanner(informed="posterior").planning_model(workshop.model) is workshop.model


def test_where_no_reading_can_tell_the_type_it_guesses_instead_of_looking_forever() -> None:
    """Small hotel at α = 0.65: both type-specific parts missing, none on the hotel.

    The guided rollouts brought the part the worker waits for, reading the type off the
    hidden world, so a look always seemed better than a guess and these two episodes of
    ``agr bench figure`` looked until the horizon; now the rollouts guess by the estimate.
    """
    from agr.app.bench.figure import _plugin_episodes
    from agr.plugins.pomdp import load_problem

    problem = load_problem("small_hotel", accuracy=0.65)
    episodes = _plugin_episodes("bayes-rage", problem, 256, [1_000_003, 1_000_013])
    assert all(e["terminated"] for e in episodes)
    assert all(e["steps"] < problem.hotel.model.horizon for e in episodes)
    doubt = BayesRagePlanner().doubt
    assert doubt == 0.005  # the workshop's delivery rules; the untimed small hotel ignores them


def test_a_bad_doubt_is_refused() -> None:
    with pytest.raises(ValueError, match="doubt"):
        BayesRagePlanner(doubt=0.7)


def test_it_searches_on_the_budgets_threads(workshop: Problem) -> None:
    """Budget.threads is the search's thread count (it once searched on every core
    whatever the budget said), and a count repeats its decision for a seed."""

    def root(threads: int) -> tuple[int, tuple[tuple[int, float], ...]]:
        planner = BayesRagePlanner()
        planner.reset(workshop, seed=4, particles=1024)
        decision = planner.plan(Budget(simulations=1024, threads=threads))
        assert decision.extra["threads"] == threads
        return decision.action, tuple((a.visits, a.value) for a in decision.actions)

    assert root(1) == root(1)
    assert root(2) == root(2)
    assert root(1) != root(2)  # two trees, other streams: other statistics
