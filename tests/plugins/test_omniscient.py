"""The omniscient reference planner: told the truth, it brings what the worker misses.

Both policies (the native rule, the default, and RAGE on the fully observed model) are
held to the same behaviour; the rule is also checked against the native core's own
reference, which it must ask rather than re-implement."""

from __future__ import annotations

from dataclasses import replace

import pytest

from agr import _native
from agr.plugins.api import Budget, is_reference, load_planner
from agr.plugins.planners.omniscient import (
    OBSERVED,
    OmniscientPlanner,
    informed_particle,
    missing_for_good,
    observed_problem,
    useful_parts,
)
from agr.plugins.pomdp import Problem, TrueState, deployed_problem

POLICIES = pytest.mark.parametrize("policy", ["rule", "search"])

ARCHETYPAL = TrueState(
    hotel_type="A",
    inventory=frozenset({"red", "purple", "magenta", "orange", "bright_green"}),
    assembled=frozenset(),
    in_storage=frozenset(
        {"bright_green", "dark_green", "magenta", "purple", "red", "yellow", "black", "orange"}
    ),
)


@pytest.fixture(scope="module")
def deployed() -> Problem:
    return deployed_problem("workshop")


def test_it_is_a_registered_reference_planner() -> None:
    assert is_reference(load_planner("omniscient"))
    assert not is_reference(load_planner("rage"))


@POLICIES
def test_told_the_truth_it_brings_a_missing_part_at_once(deployed: Problem, policy: str) -> None:
    planner = OmniscientPlanner(policy=policy)  # type: ignore[arg-type]
    planner.reset(deployed, seed=3, particles=4096)
    planner.set_truth(ARCHETYPAL)  # type: ignore[attr-defined]
    decision = planner.plan(Budget(simulations=4096, threads=1))
    assert decision.name in {"bring:yellow", "bring:dark_green"}


@POLICIES
def test_it_follows_the_truth_it_is_shown(deployed: Problem, policy: str) -> None:
    """Type B with black and orange missing: now black is the part to bring."""
    truth = TrueState(
        hotel_type="B",
        inventory=frozenset({"bright_green", "magenta", "purple", "yellow"}),
        assembled=frozenset(),
        in_storage=ARCHETYPAL.in_storage,
    )
    planner = OmniscientPlanner(policy=policy)  # type: ignore[arg-type]
    planner.reset(deployed, seed=4, particles=4096)
    planner.set_truth(truth)  # type: ignore[attr-defined]
    decision = planner.plan(Budget(simulations=4096, threads=1))
    assert decision.name in {"bring:black", "bring:orange"}


@POLICIES
def test_with_every_missing_part_at_hand_it_brings_nothing(deployed: Problem, policy: str) -> None:
    """The archetypal run's state once yellow and dark green are on the table: the worker
    can finish alone. Before rule own_effect_rollouts the reference brought a mounted
    part in 6 of these 8 searches (its rollouts did); now it only looks."""
    truth = TrueState(
        hotel_type="A",
        inventory=frozenset({"dark_green", "yellow", "orange"}),
        assembled=frozenset({"bright_green", "magenta", "red", "purple"}),
        in_storage=frozenset({"bright_green", "magenta", "purple", "red", "black"}),
    )
    chosen = []
    for seed in range(8):
        planner = OmniscientPlanner(policy=policy)  # type: ignore[arg-type]
        planner.reset(deployed, seed=seed, particles=8192)
        planner.set_truth(truth)  # type: ignore[attr-defined]
        chosen.append(planner.plan(Budget(simulations=8192, threads=1)).name)
    assert not [name for name in chosen if name.startswith("bring:")], chosen


@POLICIES
def test_with_the_last_part_at_hand_it_brings_nothing(deployed: Problem, policy: str) -> None:
    """Later in such a run: every part mounted but purple, which is at hand. The tree
    valued deliveries of mounted parts above every look here (6 of 6 searches of 4096
    and of 65 536 simulations), so the reference searches over the deliveries that can
    help only: none."""
    truth = TrueState(
        hotel_type="A",
        inventory=frozenset({"purple", "orange"}),
        assembled=frozenset({"bright_green", "red", "dark_green", "yellow", "magenta"}),
        in_storage=frozenset({"bright_green", "magenta", "purple", "red", "black", "orange"}),
    )
    assert useful_parts(deployed, truth) == frozenset()
    for seed in range(4):
        planner = OmniscientPlanner(policy=policy)  # type: ignore[arg-type]
        planner.reset(deployed, seed=seed, particles=4096)
        planner.set_truth(truth)  # type: ignore[attr-defined]
        assert not planner.plan(Budget(simulations=4096, threads=1)).name.startswith("bring:")


@POLICIES
def test_in_a_dead_end_it_looks_without_searching(deployed: Problem, policy: str) -> None:
    """Type B with orange nowhere (it fell out of its box): no simulation would end."""
    truth = TrueState(
        hotel_type="B",
        inventory=frozenset({"bright_green", "magenta", "purple", "yellow", "black"}),
        assembled=frozenset(),
        in_storage=frozenset({"red", "dark_green"}),
    )
    planner = OmniscientPlanner(policy=policy)  # type: ignore[arg-type]
    planner.reset(deployed, seed=1, particles=4096)
    planner.set_truth(truth)  # type: ignore[attr-defined]
    decision = planner.plan(Budget(simulations=4096, threads=1))
    assert decision.name == "perceive" and decision.simulations == 0
    assert "orange" in decision.extra["dead_end"]


def test_it_plans_on_a_model_whose_looks_see_the_truth(deployed: Problem) -> None:
    observed = observed_problem(deployed)
    assert observed.hotel.model.accuracy == OBSERVED
    start = observed.model.sample_initial(_native.Rng(1))
    assert start.stocked == deployed.model.sample_initial(_native.Rng(1)).stocked
    state = informed_particle(observed, ARCHETYPAL, start)
    rng = _native.Rng(2)
    answers = {observed.model.step(state.copy(), _native.PERCEIVE, rng)[0] for _ in range(200)}
    assert len(answers) == 1  # one observation: the truth


def test_the_rule_brings_the_part_the_worker_waits_for_first(deployed: Problem) -> None:
    """Yellow and dark green both missing: dark green comes first in part order, unless
    the worker is waiting for yellow."""
    planner = load_planner("omniscient")  # the registered default: the rule
    planner.reset(deployed, seed=3, particles=64)
    planner.set_truth(ARCHETYPAL)  # type: ignore[attr-defined]
    first = planner.plan(Budget(simulations=4096, threads=1))
    assert first.name == "bring:dark_green" and first.simulations == 0
    planner.set_truth(replace(ARCHETYPAL, needed=frozenset({"yellow"})))  # type: ignore[attr-defined]
    assert planner.plan(Budget(simulations=4096, threads=1)).name == "bring:yellow"


def test_the_rule_is_the_native_episodes_reference(deployed: Problem) -> None:
    """On model worlds along random episodes, the plugin told a world's truth acts as
    the core's reference (the robot of ``run_quality_episodes(omniscient=True)``)."""
    model = deployed.model
    planner = OmniscientPlanner()
    planner.reset(deployed, seed=5, particles=64)
    rng = _native.Rng(11)
    kinds: set[str] = set()
    for episode in range(40):
        world = model.sample_initial(rng)
        for _ in range(30):
            planner.set_truth(deployed.true_state(world))
            decision = planner.plan(Budget(simulations=64, threads=1))
            if not missing_for_good(deployed, deployed.true_state(world)):
                assert decision.action == model.omniscient_action(world), episode
            kinds.add(decision.name.split(":")[0])
            action = rng.below(model.num_actions) if episode % 2 else decision.action
            if model.step(world, int(action), rng)[2]:
                break
    assert {"bring", "perceive"} <= kinds
