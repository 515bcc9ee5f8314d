"""Bit-vector observations are encoded most-significant-bit first (spec §4)."""

from __future__ import annotations

from agr.plugins.pomdp import Problem


def test_part_zero_is_the_most_significant_bit(small: Problem) -> None:
    assert small.model.encode(0b00001) == 0b10000  # part 0 → 2^(N-1)
    assert small.model.encode(0b10000) == 0b00001  # part 4 → 2^0


def test_encode_and_decode_are_inverse(small: Problem, workshop: Problem) -> None:
    for problem in (small, workshop):
        n = problem.num_parts
        for mask in range(1 << n):
            obs = problem.model.encode(mask)
            assert 0 <= obs < (1 << n)
            assert problem.model.decode(obs) == mask


def test_encoding_matches_the_spec_formula(workshop: Problem) -> None:
    n = workshop.num_parts
    mask = 0b10100110
    expected = sum(((mask >> p) & 1) << (n - 1 - p) for p in range(n))
    assert workshop.model.encode(mask) == expected
