"""The oracle plugin: ground truth through spec §4's noise, at the rate α says."""

from __future__ import annotations

import math
from collections.abc import Collection
from dataclasses import dataclass

import numpy as np

from agr.perception.cameras import Frame
from agr.perception.layout import Layout
from agr.perception.observations import encode_bits, indicated_type
from agr.plugins.perception.oracle import OraclePerception
from agr.worlds.hotel import HotelSpec


@dataclass
class Truth:
    available: frozenset[str]
    assembled: frozenset[str]
    kind: str = "A"

    @property
    def layout(self) -> Layout:
        return Layout((), ())

    def frame(self, camera: str) -> Frame | None:
        return None

    def available_parts(self) -> Collection[str]:
        return self.available

    def assembled_parts(self) -> Collection[str]:
        return self.assembled

    def hotel_type(self) -> str:
        return self.kind


def _within(count: int, n: int, p: float, sigmas: float = 4.5) -> bool:
    return abs(count - n * p) <= sigmas * math.sqrt(n * p * (1 - p))


def test_exact_when_alpha_is_one(hotel: HotelSpec) -> None:
    oracle = OraclePerception(alpha=1.0)
    oracle.setup(hotel, 3)
    view = Truth(frozenset({"red", "yellow"}), frozenset({"bright_green", "dark_green"}))
    for _ in range(50):
        assert oracle.inspect_inventory(view).present() == {"red", "yellow"}
        assert oracle.perceive(view).present() == {"bright_green", "dark_green"}
        assert oracle.inspect_type(view).value == 1


def test_bit_flip_rate_matches_alpha(hotel: HotelSpec) -> None:
    alpha, n = 0.8, 4000
    oracle = OraclePerception(alpha=alpha)
    oracle.setup(hotel, 11)
    truth = frozenset({"magenta", "black"})
    view = Truth(truth, frozenset())
    want = encode_bits([name in truth for name in hotel.part_names])
    wrong, flipped_bits = 0, np.zeros(len(hotel.part_names))
    for _ in range(n):
        obs = oracle.inspect_inventory(view)
        if obs.value != want:
            wrong += 1
            diff = [
                a != (name in truth) for a, name in zip(obs.bits, hotel.part_names, strict=False)
            ]
            assert sum(diff) == 1  # one flip at most (spec §4)
            flipped_bits += diff
    assert _within(wrong, n, 1 - alpha)
    # the flipped bit is uniform over the parts
    expected = wrong / len(hotel.part_names)
    assert np.all(np.abs(flipped_bits - expected) < 5 * math.sqrt(expected))


def test_type_answer_rate_matches_alpha(hotel: HotelSpec) -> None:
    alpha, n = 0.7, 3000
    oracle = OraclePerception(alpha=alpha)
    oracle.setup(hotel, 5)
    view = Truth(frozenset(), frozenset({"orange", "purple"}), kind="B")
    answers = [oracle.inspect_type(view).value for _ in range(n)]
    assert set(answers) <= {1, 2}
    assert _within(answers.count(2), n, alpha)
    ambiguous = Truth(frozenset(), frozenset({"red", "orange"}), kind="A")
    assert indicated_type(hotel, ambiguous.assembled) is None
    assert {oracle.inspect_type(ambiguous).value for _ in range(100)} == {0}


def test_alpha_defaults_to_the_world_model(hotel: HotelSpec) -> None:
    oracle = OraclePerception()
    oracle.setup(hotel, 0)
    assert oracle.alpha == hotel.model.accuracy


def test_same_seed_same_answers(hotel: HotelSpec) -> None:
    view = Truth(frozenset({"red"}), frozenset({"yellow"}))
    runs = []
    for _ in range(2):
        oracle = OraclePerception(alpha=0.6)
        oracle.setup(hotel, 99)
        runs.append([oracle.perceive(view).value for _ in range(200)])
    assert runs[0] == runs[1]
    other = OraclePerception(alpha=0.6)
    other.setup(hotel, 100)
    assert [other.perceive(view).value for _ in range(200)] != runs[0]


def test_oracle_without_ground_truth_fails_cleanly(hotel: HotelSpec) -> None:
    @dataclass
    class FramesOnly:
        @property
        def layout(self) -> Layout:
            return Layout((), ())

        def frame(self, camera: str) -> Frame | None:
            return None

    oracle = OraclePerception()
    oracle.setup(hotel, 0)
    obs = oracle.perceive(FramesOnly())
    assert not obs.ok and "ground truth" in obs.reason
    assert oracle.classify_box(None, truth="red").part == "red"
    assert not oracle.classify_box(None).ok
