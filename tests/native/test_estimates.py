"""The running information estimates and the entropy test (spec §4)."""

from __future__ import annotations

import pytest

from agr import _native
from agr.plugins.pomdp import Problem, load_problem

ALL_PRESENT = 0b11111


def test_entropy_test_thresholds(small: Problem) -> None:
    reliable = small.model.entropy_reliable
    assert reliable(0.11) and reliable(0.89) and reliable(0.01)
    assert not reliable(0.1101) and not reliable(0.8899) and not reliable(0.5)


def test_probability_exactly_zero_or_one_is_not_reliable(small: Problem) -> None:
    assert not small.model.entropy_reliable(0.0)
    assert not small.model.entropy_reliable(1.0)


def test_estimates_start_at_one_half(small: Problem) -> None:
    state = small.model.sample_initial(_native.Rng(1))
    est = small.model.estimates(state)
    assert est["p_type"] == pytest.approx([0.5, 0.5])
    assert est["p_assembled"] == pytest.approx([0.5] * 5)
    assert est["p_empty"] == pytest.approx([0.5] * 5)
    assert not est["type_assumed"]


def test_inventory_evidence_multiplies_likelihoods(small: Problem) -> None:
    model = small.model
    state = model.sample_initial(_native.Rng(1))
    model.observe(state, _native.INSPECT_INVENTORY, model.encode(ALL_PRESENT))
    # One "present" answer: P(empty) = (1 - α) / ((1 - α) + α) = 0.15.
    assert model.estimates(state)["p_empty"] == pytest.approx([0.15] * 5)
    model.observe(state, _native.INSPECT_INVENTORY, model.encode(ALL_PRESENT))
    p = 0.15**2 / (0.15**2 + 0.85**2)
    assert model.estimates(state)["p_empty"] == pytest.approx([p] * 5)


def test_perceive_likelihoods_are_clamped_and_forget(small: Problem) -> None:
    """Quirk: both likelihoods clamp at 0.001, so long agreement drifts back to 0.5."""
    model = small.model
    state = model.sample_initial(_native.Rng(1))
    for _ in range(3):
        model.observe(state, _native.PERCEIVE, model.encode(ALL_PRESENT))
    assert model.estimates(state)["p_assembled"][0] > 0.99
    for _ in range(60):  # L_A = 0.85^63 < 0.001 and L_NA long clamped: both at the floor
        model.observe(state, _native.PERCEIVE, model.encode(ALL_PRESENT))
    assert model.estimates(state)["p_assembled"] == pytest.approx([0.5] * 5)


def test_type_is_assumed_once_reliable_and_stays(small: Problem) -> None:
    model = small.model
    state = model.sample_initial(_native.Rng(1))
    model.observe(state, _native.INSPECT_TYPE, 1)  # P(A) = 0.85: H = 0.61 > 0.5
    assert not model.estimates(state)["type_assumed"]
    model.observe(state, _native.INSPECT_TYPE, 1)  # P(A) = 0.97: reliable
    est = model.estimates(state)
    assert est["type_assumed"] and est["p_type"][0] == pytest.approx(0.85**2 / (0.85**2 + 0.15**2))
    model.observe(state, _native.INSPECT_TYPE, 2)
    model.observe(state, _native.INSPECT_TYPE, 2)  # back to P(A) = 0.5, but assumed is sticky
    assert model.estimates(state)["type_assumed"]


def test_ambiguous_type_answer_changes_nothing(small: Problem) -> None:
    model = small.model
    state = model.sample_initial(_native.Rng(1))
    model.observe(state, _native.INSPECT_TYPE, 0)
    assert model.estimates(state)["p_type"] == pytest.approx([0.5, 0.5])


def test_perfect_sensor_never_makes_containers_reliable() -> None:
    """At α = 1 every P(empty) is exactly 0 or 1, which the entropy test rejects."""
    problem = load_problem("small_hotel", accuracy=1.0)
    model = problem.model
    state = model.sample_initial(_native.Rng(1))
    state.available = 0
    model.observe(state, _native.INSPECT_INVENTORY, model.encode(0))
    model.observe(state, _native.PERCEIVE, model.encode(0))
    assert model.estimates(state)["p_empty"] == pytest.approx([1.0] * 5)
    state.needed = 1
    assert model.bring_reward(state, 0) == -10.0
