"""Observation encoding (spec §4): MSB-first bit vectors and the type answer."""

from __future__ import annotations

import pytest

from agr.perception.observations import (
    FAILED,
    Observation,
    bits_of,
    decode_bits,
    encode_bits,
    indicated_type,
    type_specific,
    type_value,
)
from agr.worlds.hotel import HotelSpec, PartSpec


def test_part_zero_is_the_most_significant_bit() -> None:
    assert encode_bits([True, False, False, False, False]) == 16
    assert encode_bits([False, False, False, False, True]) == 1
    assert encode_bits([True, True, False, True]) == 0b1101


def test_decode_inverts_encode() -> None:
    for value in range(32):
        assert encode_bits(decode_bits(value, 5)) == value
    with pytest.raises(ValueError):
        decode_bits(32, 5)


def test_bits_follow_the_hotel_part_order(hotel: HotelSpec) -> None:
    bits = bits_of(hotel, {"bright_green", "orange"})
    assert bits == (True, False, False, False, False, False, False, True)
    assert encode_bits(bits) == 128 + 1


def test_workshop_type_specific_parts(hotel: HotelSpec) -> None:
    spec = type_specific(hotel)
    assert spec == {"A": {"dark_green", "red"}, "B": {"black", "orange"}}


def test_type_answer_from_assembled_parts(hotel: HotelSpec) -> None:
    assert type_value(indicated_type(hotel, set())) == 0
    assert type_value(indicated_type(hotel, {"bright_green", "magenta"})) == 0  # common only
    assert type_value(indicated_type(hotel, {"red"})) == 1
    assert type_value(indicated_type(hotel, {"orange", "purple"})) == 2
    assert type_value(indicated_type(hotel, {"red", "orange"})) == 0  # contradictory


def test_type_answer_with_three_types() -> None:
    parts = [PartSpec(name=n, colour=(0.5, 0.5, 0.5)) for n in "abcd"]
    hotel = HotelSpec(parts=parts, types={"X": ["a", "b"], "Y": ["a", "c"], "Z": ["a", "b", "d"]})
    assert indicated_type(hotel, {"c"}) == 1
    assert indicated_type(hotel, {"d"}) == 2
    assert indicated_type(hotel, {"b"}) is None  # b is in X and Z
    assert indicated_type(hotel, {"a"}) is None  # in every type


def test_failed_observation_has_no_value() -> None:
    obs = Observation.failed("perceive", ["a", "b"], "no frame")
    assert not obs.ok and obs.value == FAILED and obs.reason == "no frame"
