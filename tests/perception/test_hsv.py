"""The hsv plugin: colour segmentation finds the parts on rendered scenes."""

from __future__ import annotations

import numpy as np

from agr.perception.hsv import HsvClassifier
from agr.perception.views import SampleView
from agr.plugins.perception.hsv import HsvPerception
from agr.worlds.hotel import HotelSpec


def test_segmentation_labels_pure_part_colours(hotel: HotelSpec) -> None:
    seg = HsvClassifier(hotel)
    for k, part in enumerate(hotel.parts):
        patch = np.zeros((20, 20, 3), dtype=np.uint8)
        patch[:] = np.round(np.asarray(part.colour) * 255).astype(np.uint8)
        labels = seg.segment(patch)
        assert np.all(labels == k), part.name
    grey = np.full((20, 20, 3), 128, dtype=np.uint8)
    assert np.all(seg.segment(grey) == -1)


def test_hsv_matches_ground_truth_in_plain_light(
    hotel: HotelSpec, nominal_views: list[SampleView]
) -> None:
    plugin = HsvPerception()
    plugin.setup(hotel, 0)
    right, bits_right, bits = 0, 0, 0
    for view in nominal_views:
        truth = view.sample.truth
        for obs, want in (
            (plugin.perceive(view), truth.assembled),
            (plugin.inspect_inventory(view), truth.available),
        ):
            assert obs.ok, obs.reason
            right += obs.present() == want
            bits_right += sum((n in want) == b for n, b in zip(obs.parts, obs.bits, strict=False))
            bits += len(obs.bits)
            assert len(obs.detections) > 0
            assert all(d.box is not None for d in obs.detections)
    # exact vectors in most plain-light scenes, and nearly every single bit
    assert right / (2 * len(nominal_views)) >= 0.75
    assert bits_right / bits >= 0.96


def test_hsv_reads_storage_boxes(hotel: HotelSpec, nominal_views: list[SampleView]) -> None:
    plugin = HsvPerception()
    plugin.setup(hotel, 0)
    right = sum(
        plugin.classify_box(v.sample.frames["robot"]).part == v.sample.truth.box_content
        for v in nominal_views
    )
    assert right / len(nominal_views) >= 0.75
