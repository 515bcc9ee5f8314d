"""POMDP observations as perception produces them, and their encoding (spec §4).

An :class:`Observation` carries what the planner needs (``value``, the encoded
integer, valid only when ``ok``) and what the dashboard and logs need (the per-part
bits, one :class:`Detection` per looked-at place with its confidence and image box,
and a ``reason`` when it failed). Bit vectors are encoded most-significant-bit
first: ``value = Σ bits[p]·2^(N−1−p)``.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import Literal

from agr.worlds.hotel import HotelSpec

ObservationKind = Literal["perceive", "inspect_inventory", "inspect_type"]

FAILED = -1
"""``Observation.value`` of a failed observation (never a valid POMDP observation)."""


@dataclass(frozen=True)
class Detection:
    """One judged place: which part the detector sees there (None: empty), how sure."""

    region: str
    part: str | None
    confidence: float
    box: tuple[int, int, int, int] | None
    """x0, y0, x1, y1 in pixels of ``camera`` (end exclusive), None if not in view."""
    camera: str


@dataclass(frozen=True)
class Observation:
    """A perception result for one POMDP action.

    ``bits`` follow the hotel's part order (``parts``); for ``inspect_type`` they are
    the assembled parts the type answer was decided from. When ``ok`` is False,
    ``value`` is :data:`FAILED` and ``reason`` says why (no frame, black frame, a
    place out of view or occluded, ...); the planner must not use it.
    """

    kind: ObservationKind
    value: int
    parts: tuple[str, ...]
    bits: tuple[bool, ...] = ()
    detections: tuple[Detection, ...] = ()
    ok: bool = True
    reason: str = ""
    camera: str = ""

    @staticmethod
    def failed(
        kind: ObservationKind,
        parts: Sequence[str],
        reason: str,
        camera: str = "",
        detections: Sequence[Detection] = (),
    ) -> Observation:
        return Observation(kind, FAILED, tuple(parts), (), tuple(detections), False, reason, camera)

    def present(self) -> frozenset[str]:
        """Names of the parts whose bit is set (none for a failed observation)."""
        if not self.ok:
            return frozenset()
        return frozenset(n for n, b in zip(self.parts, self.bits, strict=True) if b)


@dataclass(frozen=True)
class BoxReading:
    """What the robot camera sees in a storage box: a part name (None: nothing) and confidence."""

    part: str | None
    confidence: float
    ok: bool = True
    reason: str = ""


def encode_bits(bits: Sequence[bool]) -> int:
    """MSB-first encoding of a bit vector: part 0 is the most significant bit."""
    value = 0
    for bit in bits:
        value = (value << 1) | int(bool(bit))
    return value


def decode_bits(value: int, n: int) -> tuple[bool, ...]:
    """Inverse of :func:`encode_bits` for ``n`` parts."""
    if not 0 <= value < (1 << n):
        raise ValueError(f"observation {value} out of range for {n} parts")
    return tuple(bool((value >> (n - 1 - i)) & 1) for i in range(n))


def bits_of(hotel: HotelSpec, present: Collection[str]) -> tuple[bool, ...]:
    """The bit vector (hotel part order) of a set of part names."""
    return tuple(name in present for name in hotel.part_names)


def type_specific(hotel: HotelSpec) -> dict[str, frozenset[str]]:
    """Per type, its parts that are not in every type (spec §1, §4)."""
    every = frozenset.intersection(*(frozenset(m) for m in hotel.types.values()))
    return {name: frozenset(m) - every for name, m in hotel.types.items()}


def consistent_types(hotel: HotelSpec, assembled: Collection[str]) -> list[int]:
    """Indices of the types whose parts include every assembled part."""
    present = set(assembled)
    return [k for k, name in enumerate(hotel.type_names) if present <= set(hotel.types[name])]


def type_informative(hotel: HotelSpec, assembled: Collection[str]) -> bool:
    """Whether INSPECT_TYPE answers with a type (the model's rule switch ``consistent_types``).

    consistent_types: the assembled parts rule out some types but not all; otherwise:
    see :func:`indicated_type`. The native core's ``AgrModel.type_informative`` is the
    reference; ``tests/native/test_type_rule.py`` checks that the two agree.
    """
    if hotel.model.rules.consistent_types:
        return 1 <= len(consistent_types(hotel, assembled)) < len(hotel.types)
    return indicated_type(hotel, assembled) is not None


def indicated_type(hotel: HotelSpec, assembled: Collection[str]) -> int | None:
    """The type index the assembled type-specific parts point to, None if ambiguous.

    For two types this is spec §4's test: uA = some A-only part assembled, uB = some
    B-only part; informative iff uA ≠ uB. With K types: informative iff exactly one
    type has an assembled type-specific part of its own. Under the rule
    consistent_types: the one type consistent with the assembled parts (a camera cannot tell more).
    """
    if hotel.model.rules.consistent_types:
        left = consistent_types(hotel, assembled)
        return left[0] if len(left) == 1 else None
    specific = type_specific(hotel)
    hits = [k for k, name in enumerate(hotel.type_names) if specific[name] & set(assembled)]
    return hits[0] if len(hits) == 1 else None


def type_value(type_index: int | None) -> int:
    """INSPECT_TYPE observation: 0 ambiguous, 1 + type index otherwise."""
    return 0 if type_index is None else 1 + type_index
