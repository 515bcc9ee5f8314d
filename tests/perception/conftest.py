"""Shared fixtures: the workshop hotel and a few rendered synthetic scenes."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from agr.perception.synth import Randomisation, Sample, SynthWorkshop
from agr.perception.views import SampleView
from agr.worlds.hotel import HotelSpec, builtin_world
from agr.worlds.loader import load_world
from agr.worlds.world import World


@pytest.fixture(scope="session")
def world() -> World:
    return load_world(builtin_world("workshop"))


@pytest.fixture(scope="session")
def hotel(world: World) -> HotelSpec:
    return world.hotel


@pytest.fixture(scope="session")
def shop(world: World) -> Iterator[SynthWorkshop]:
    """The workshop world's real scene, staged with randomised contents."""
    with SynthWorkshop.of_world(world) as workshop:
        yield workshop


@pytest.fixture(scope="session")
def nominal_views(shop: SynthWorkshop) -> list[SampleView]:
    """Scenes in plain white light without clutter, several seeds."""
    views = []
    for seed in range(12):
        rng = np.random.default_rng([4242, seed])
        sample: Sample = shop.sample(rng, Randomisation.condition("nominal"))
        views.append(SampleView(sample, shop.layout))
    return views


@pytest.fixture(scope="session")
def heldout_views(shop: SynthWorkshop) -> list[SampleView]:
    """Scenes under the held-out randomisation (clutter, shadows, occlusion, tints)."""
    views = []
    for seed in range(12):
        rng = np.random.default_rng([777, seed])
        views.append(SampleView(shop.sample(rng, Randomisation.heldout()), shop.layout))
    return views
