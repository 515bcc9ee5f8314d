"""The staged workshop: places lie where the scene says and staged parts show there."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

from agr.perception.cameras import render
from agr.perception.layout import pixel_box
from agr.perception.synth import Randomisation, SynthWorkshop, Truth
from agr.worlds.hotel import HotelSpec, PartSpec


def test_places_match_the_scene(shop: SynthWorkshop) -> None:
    assert shop.scene is not None
    spots = [r for r in shop.layout.inventory if not r.in_box]
    assert [r.parts[0] for r in spots] == shop.hotel.part_names
    for region in spots:
        spot = shop.scene.inventory_spot(region.parts[0])
        assert np.allclose(region.center[:2], (spot.x, spot.y))
    for region in shop.layout.slots:
        pose = shop.scene.slot_pose(region.name.removeprefix("slot/"))
        assert np.allclose(region.center[:2], (pose.x, pose.y))
    assert {r.name for r in shop.layout.slots} == {f"slot/{role}" for role in shop.roles}


def test_every_place_is_in_view(shop: SynthWorkshop) -> None:
    for region in (*shop.layout.inventory, *shop.layout.slots):
        assert pixel_box(region, shop.cameras[region.camera]) is not None, region.name


def test_staged_parts_are_seen_in_their_places(shop: SynthWorkshop) -> None:
    hotel = shop.hotel
    truth = Truth(
        frozenset({"red", "black"}),
        frozenset({"bright_green", "dark_green"}),
        "A",
        "yellow",
        in_box=frozenset({"black"}),
    )
    cfg = Randomisation.condition("nominal")
    shop.sample(np.random.default_rng(1), cfg, cameras=(), truth=truth)
    for camera in ("inventory", "workspace"):
        frame = render(shop.client, shop.cameras[camera], segmentation=True)
        assert frame.segmentation is not None
        for region in (*shop.layout.inventory, *shop.layout.slots):
            if region.camera != camera:
                continue
            box = pixel_box(region, frame.camera, 0.0)
            assert box is not None
            x0, y0, x1, y1 = box
            seen = set(np.unique(frame.segmentation[y0:y1, x0:x1]).tolist())
            if region.kind == "slot":
                want = {n for n in region.parts if n in truth.assembled}
                bodies = {shop.slot_bodies[n] for n in region.parts}
            elif region.in_box:
                want = {n for n in region.parts if n in truth.in_box}
                bodies = {shop.drop_pieces[n] for n in region.parts}
            else:
                want = {n for n in region.parts if n in truth.available - truth.in_box}
                bodies = {shop.inv_bodies[n] for n in region.parts}
            shown = {
                hotel.part_names[hotel.index(n)]
                for n in region.parts
                if (
                    shop.slot_bodies
                    if region.kind == "slot"
                    else shop.drop_pieces
                    if region.in_box
                    else shop.inv_bodies
                )[n]
                in seen
            }
            assert shown == want, region.name
            assert bodies  # the region has staged bodies


def test_same_seed_same_images(shop: SynthWorkshop) -> None:
    a = shop.sample(np.random.default_rng(5), Randomisation.heldout())
    b = shop.sample(np.random.default_rng(5), Randomisation.heldout())
    assert a.truth == b.truth
    for name in a.frames:
        assert np.array_equal(a.frames[name].rgb, b.frames[name].rgb)


def test_stand_alone_workshop_for_a_hotel_without_world() -> None:
    parts = [
        PartSpec(name="red", colour=(0.9, 0.1, 0.1), role="wall"),
        PartSpec(name="blue", colour=(0.1, 0.2, 0.9), role="roof"),
        PartSpec(name="yellow", colour=(0.95, 0.9, 0.1), role="roof"),
    ]
    hotel = HotelSpec(parts=parts, types={"X": ["red", "blue"], "Y": ["red", "yellow"]})
    with SynthWorkshop(hotel) as shop:
        sample = shop.sample(np.random.default_rng(0))
        assert set(sample.frames) == {"inventory", "workspace", "robot"}
        assert len(shop.layout.inventory) == 3 and len(shop.layout.slots) == 2
        for region in shop.layout.inventory:
            assert pixel_box(region, shop.cameras["inventory"]) is not None


_HASH_SCRIPT = """
import hashlib, numpy as np
from agr.worlds.hotel import builtin_world
from agr.worlds.loader import load_world
from agr.perception.synth import Randomisation, SynthWorkshop
with SynthWorkshop.of_world(load_world(builtin_world("workshop"))) as shop:
    rng = np.random.default_rng([1000, 1])
    digest = hashlib.md5()
    for _ in range(8):
        sample = shop.sample(rng, Randomisation.heldout())
        for frame in sample.frames.values():
            digest.update(frame.rgb.tobytes())
    print(digest.hexdigest())
"""


def test_same_seed_same_images_in_another_process() -> None:
    """Training data must not depend on the process (e.g. on set order via hash seeds)."""
    digests = []
    for hash_seed in ("1", "2"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        done = subprocess.run(
            [sys.executable, "-c", _HASH_SCRIPT],
            env=env,
            check=True,
            capture_output=True,
            text=True,
            timeout=120,
        )
        digests.append(done.stdout.strip())
    assert digests[0] == digests[1] and len(digests[0]) == 32
