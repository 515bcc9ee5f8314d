"""Evaluation and calibration: the accuracy figures and the α written for the planner."""

from __future__ import annotations

from pathlib import Path

import pytest

from agr.perception.evaluate import (
    calibrated_alpha,
    evaluate,
    load_alpha,
    wilson_lower,
    write_calibration,
)
from agr.plugins.perception.oracle import OraclePerception
from agr.worlds.hotel import HotelSpec


def test_wilson_lower_bound() -> None:
    assert wilson_lower(0, 0) == 0.0
    assert wilson_lower(50, 100) == pytest.approx(0.4038, abs=1e-3)
    assert wilson_lower(100, 100) == pytest.approx(0.963, abs=1e-3)


def test_calibrated_alpha_is_conservative_and_bounded() -> None:
    assert calibrated_alpha(1.0, 900) < 1.0
    assert calibrated_alpha(1.0, 900) > 0.99
    assert calibrated_alpha(0.2, 900) == 0.5
    assert calibrated_alpha(0.9, 900) < 0.9


def test_oracle_scores_as_its_alpha(hotel: HotelSpec) -> None:
    perfect, noisy = OraclePerception(alpha=1.0), OraclePerception(alpha=0.5)
    perfect.setup(hotel, 1)
    noisy.setup(hotel, 1)
    result = evaluate(
        hotel,
        {"perfect": perfect, "noisy": noisy},
        scenes=12,
        condition_scenes=0,
        seed=5,
        splits=("heldout",),
    )
    best = result["plugins"]["perfect"]
    assert best["observation_accuracy"] == 1.0
    assert all(
        v == {"precision": 1.0, "recall": 1.0, "support": v["support"]}
        for v in best["splits"]["heldout"]["parts"].values()
    )
    assert result["plugins"]["noisy"]["observation_accuracy"] < 0.9


def test_calibration_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "calibration.json"
    assert load_alpha("cnn", "workshop", path) is None
    result = {
        "scenes": 10,
        "seed": 1,
        "plugins": {"cnn": {"alpha": 0.9812, "observation_accuracy": 0.99}},
    }
    write_calibration("workshop", result, path)
    write_calibration("small_hotel", result, path)
    assert load_alpha("cnn", "workshop", path) == pytest.approx(0.9812)
    assert load_alpha("cnn", "small_hotel", path) == pytest.approx(0.9812)
    assert load_alpha("hsv", "workshop", path) is None


def test_the_oracle_is_not_recorded(hotel: HotelSpec, tmp_path: Path) -> None:
    oracle = OraclePerception(alpha=0.9)
    oracle.setup(hotel, 2)
    result = evaluate(
        hotel, {"oracle": oracle}, scenes=2, condition_scenes=0, seed=5, splits=("heldout",)
    )
    path = write_calibration("workshop", result, tmp_path / "calibration.json")
    assert load_alpha("oracle", "workshop", path) is None
