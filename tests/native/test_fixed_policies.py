"""The fixed-policy checks of the model (spec §10): every row within three s.e.

The reference figures come from the published model; ours are measured with 200 000
episodes per row, so the test has power against small model differences (a reward
rule, the worker's pause, the noise model each move these means by far more).
"""

from __future__ import annotations

import math

import pytest

from agr import _native
from agr.plugins.pomdp import load_problem

ROWS = [
    # α, policy, shaped, mean, standard error
    (0.50, "random", False, -95.37, 0.09),
    (0.50, "scripted", False, -71.04, 0.10),
    (0.85, "random", False, -93.54, 0.09),
    (0.85, "scripted", False, -60.74, 0.10),
    (0.85, "perceive", False, -57.0, 0.04),
    (0.85, "bring", False, -126.1, 0.06),
    (0.50, "random", True, -60.9, 0.13),
    (0.50, "scripted", True, -36.3, 0.15),
    (0.85, "random", True, -48.3, 0.2),
    (0.85, "scripted", True, 8.13, 0.05),
]
LENGTHS = {"random": 18.4, "scripted": 33.2}


@pytest.mark.parametrize(("accuracy", "policy", "shaped", "mean", "se"), ROWS)
def test_fixed_policy_matches_the_published_model(
    accuracy: float, policy: str, shaped: bool, mean: float, se: float
) -> None:
    problem = load_problem("small_hotel", accuracy=accuracy)
    ours = _native.evaluate_fixed_policy(problem.model, policy, 200_000, 11, 100, shaped)
    combined = math.hypot(se, ours["standard_error"])
    assert abs(ours["mean"] - mean) <= 3 * combined, (ours, mean, se)
    if policy in LENGTHS:
        assert ours["mean_length"] == pytest.approx(LENGTHS[policy], abs=0.25)
    if policy == "random":
        assert ours["terminated_fraction"] > 0.995
    if policy == "scripted":
        assert 0.98 <= ours["terminated_fraction"] <= 0.995


def test_unknown_policy_is_a_clear_error() -> None:
    problem = load_problem("small_hotel")
    with pytest.raises(ValueError, match="unknown policy 'randon'"):
        _native.evaluate_fixed_policy(problem.model, "randon", 10, 1)
