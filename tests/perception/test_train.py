"""Training end to end on a tiny data set: it runs, loads and beats chance."""

from __future__ import annotations

from pathlib import Path

import torch

from agr.perception.dataset import sample_patches
from agr.perception.train import TrainConfig, train
from agr.perception.views import SampleView
from agr.plugins.perception.cnn import CnnPerception
from agr.worlds.hotel import HotelSpec
from agr.worlds.world import World


def test_tiny_training_run_beats_chance(
    world: World, tmp_path: Path, nominal_views: list[SampleView]
) -> None:
    hotel = world.hotel
    out = tmp_path / "cnn-tiny.pt"
    report = train(hotel, out, TrainConfig(scenes=40, epochs=10, seed=3, threads=1), world=world)
    assert out.is_file() and report["weights_bytes"] == out.stat().st_size
    assert report["train_accuracy"] > report["chance"] + 0.05
    plugin = CnnPerception(weights=out)
    plugin.setup(hotel, 0)
    # per place, on scenes the run never saw, against always answering the commonest class
    right = total = empty = 0
    for view in nominal_views:
        truth = view.sample.truth
        for obs, want in (
            (plugin.perceive(view), truth.assembled),
            (plugin.inspect_inventory(view), truth.available),
        ):
            assert obs.ok
            for d in obs.detections:
                region = next(
                    r for r in (*view.layout.inventory, *view.layout.slots) if r.name == d.region
                )
                actual = next((p for p in region.parts if p in want), None)
                right += d.part == actual
                empty += actual is None
                total += 1
    majority = max(empty, total - empty) / total
    print(f"per-place accuracy {right / total:.3f}, majority {majority:.3f}")
    assert right / total > majority + 0.05


def test_same_seed_same_weights(world: World, tmp_path: Path) -> None:
    cfg = TrainConfig(scenes=4, epochs=1, seed=9, threads=1)
    a, b = tmp_path / "a.pt", tmp_path / "b.pt"
    train(world.hotel, a, cfg, world=world)
    train(world.hotel, b, cfg, world=world)
    sa = torch.load(a, weights_only=True)["state"]
    sb = torch.load(b, weights_only=True)["state"]
    assert sa.keys() == sb.keys()
    assert all(torch.equal(sa[k], sb[k]) for k in sa)


def test_patches_are_labelled_from_ground_truth(
    hotel: HotelSpec, shop: object, nominal_views: list[SampleView]
) -> None:
    from agr.perception.synth import SynthWorkshop

    assert isinstance(shop, SynthWorkshop)
    view = nominal_views[1]
    patches, labels = sample_patches(shop, view.sample)
    places = len(shop.layout.inventory) + len(shop.layout.slots)
    assert len(patches) == len(labels) == places + 1
    truth = view.sample.truth
    want = []
    for r in shop.layout.inventory:
        name = r.parts[0]
        here = name in truth.in_box if r.in_box else name in truth.available - truth.in_box
        want.append(1 + hotel.index(name) if here else 0)
    assert labels[: len(shop.layout.inventory)] == want
    assert labels[-1] == (0 if truth.box_content is None else 1 + hotel.index(truth.box_content))
