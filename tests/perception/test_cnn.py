"""The cnn plugin with the shipped weights, on freshly rendered scenes."""

from __future__ import annotations

import numpy as np
import pytest

from agr.perception.checkpoint import find_weights
from agr.perception.evaluate import evaluate
from agr.perception.views import SampleView
from agr.plugins.perception.cnn import CnnPerception
from agr.worlds.hotel import HotelSpec

TARGET = 0.97


@pytest.fixture(scope="module")
def cnn(hotel: HotelSpec) -> CnnPerception:
    plugin = CnnPerception()
    plugin.setup(hotel, 0)
    return plugin


def test_shipped_weights_are_small_and_found(hotel: HotelSpec) -> None:
    path = find_weights(hotel)
    assert path.name == "cnn-workshop.pt"
    assert path.stat().st_size < 3 * 1024 * 1024


def test_cnn_matches_ground_truth(cnn: CnnPerception, heldout_views: list[SampleView]) -> None:
    right = total = 0
    for view in heldout_views:
        truth = view.sample.truth
        for obs, want in (
            (cnn.perceive(view), truth.assembled),
            (cnn.inspect_inventory(view), truth.available),
        ):
            assert obs.ok, obs.reason
            right += obs.present() == want
            total += 1
            assert all(0.0 <= d.confidence <= 1.0 for d in obs.detections)
    assert right / total >= 0.9


def test_cnn_type_answer_follows_the_parts_it_sees(
    cnn: CnnPerception, heldout_views: list[SampleView]
) -> None:
    for view in heldout_views:
        seen = cnn.perceive(view)
        typed = cnn.inspect_type(view)
        assert typed.ok and typed.bits == seen.bits
        specific_a = {"dark_green", "red"} & seen.present()
        specific_b = {"black", "orange"} & seen.present()
        want = 0 if bool(specific_a) == bool(specific_b) else (1 if specific_a else 2)
        assert typed.value == want


def test_cnn_reads_storage_boxes(cnn: CnnPerception, heldout_views: list[SampleView]) -> None:
    right = sum(
        cnn.classify_box(v.sample.frames["robot"]).part == v.sample.truth.box_content
        for v in heldout_views
    )
    assert right / len(heldout_views) >= 0.9


def test_inference_is_deterministic(cnn: CnnPerception, heldout_views: list[SampleView]) -> None:
    view = heldout_views[0]
    a, b = cnn.inspect_inventory(view), cnn.inspect_inventory(view)
    assert a.value == b.value
    assert np.allclose([d.confidence for d in a.detections], [d.confidence for d in b.detections])


@pytest.mark.slow
def test_shipped_weights_reach_the_target_on_fresh_heldout_scenes(
    hotel: HotelSpec, cnn: CnnPerception
) -> None:
    result = evaluate(
        hotel, {"cnn": cnn}, scenes=150, condition_scenes=0, seed=31337, splits=("heldout",)
    )
    assert result["plugins"]["cnn"]["observation_accuracy"] >= TARGET
