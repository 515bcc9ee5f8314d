"""The ranges of the numbers the planning core takes, as the schemas see them.

The ranges are declared once, in the native core (``native/include/agr/limits.hpp``),
which checks its inputs against them; ``agr.app`` registers the core's table here
when it is imported (this package imports nothing of ours), and schema fields name
their range with ``spec(..., limit="hotel.model.rewards")``. So ``agr validate`` and
the core reject the same values, with the same bounds.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass


@dataclass(frozen=True)
class Range:
    """A closed, half-open or open interval of numbers (integers only if ``integer``)."""

    lo: float
    hi: float
    lo_open: bool = False
    hi_open: bool = False
    integer: bool = False

    def contains(self, value: float) -> bool:
        below = value <= self.lo if self.lo_open else value < self.lo
        above = value >= self.hi if self.hi_open else value > self.hi
        whole = not self.integer or float(value).is_integer()
        return not below and not above and whole

    def describe(self) -> str:
        return (
            f"{'(' if self.lo_open else '['}{_num(self.lo)}, {_num(self.hi)}"
            f"{')' if self.hi_open else ']'}"
        )


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


_REGISTERED: dict[str, Range] = {}


def register(limits: Mapping[str, tuple[float, float, bool, bool, bool]]) -> None:
    """Install the core's table (``agr._native.limits()``); called by ``agr.app``."""
    _REGISTERED.update({name: Range(*spec) for name, spec in limits.items()})


def limit(name: str) -> Range | None:
    """The registered range called ``name`` (None before the core's table is registered)."""
    return _REGISTERED.get(name)


def registered() -> dict[str, Range]:
    """Every registered range, by name."""
    return dict(_REGISTERED)
