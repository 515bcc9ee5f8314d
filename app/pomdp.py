"""The POMDP facade: builds the native AGR-POMDP from a world file's hotel section.

The hotel is defined once, in the world file; this is the only place that turns it
into the native core's description, so planners, benchmarks and the decision node
all run on the same model.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import TypeVar

from agr import _native
from agr.worlds.hotel import HotelSpec, builtin_world, load_hotel


@dataclass(frozen=True)
class Problem:
    """A hotel instance ready for planning: the spec it came from and its native model."""

    hotel: HotelSpec
    model: _native.AgrModel

    @property
    def num_actions(self) -> int:
        return self.model.num_actions

    @property
    def num_parts(self) -> int:
        return self.model.num_parts

    def action_name(self, action: int) -> str:
        """Readable name of an action id (``bring:yellow`` for deliveries)."""
        return action_name(self.hotel, action)


def action_name(hotel: HotelSpec, action: int) -> str:
    """``perceive``, ``inspect_type``, ``inspect_inventory`` or ``bring:<part>``."""
    names = {
        _native.PERCEIVE: "perceive",
        _native.INSPECT_TYPE: "inspect_type",
        _native.INSPECT_INVENTORY: "inspect_inventory",
    }
    if action in names:
        return names[action]
    part = action - _native.FIRST_BRING
    if 0 <= part < len(hotel.parts):
        return f"bring:{hotel.parts[part].name}"
    raise ValueError(f"action {action} is out of range [0, {len(hotel.parts) + 3})")


_T = TypeVar("_T")


def _copied(spec: object, native: _T) -> _T:
    """``native`` with every field of the dataclass ``spec`` copied onto it."""
    for field in fields(spec):  # type: ignore[arg-type]
        setattr(native, field.name, getattr(spec, field.name))
    return native


def describe(
    hotel: HotelSpec, accuracy: float | None = None, storage: Sequence[str] = ()
) -> _native.HotelDescription:
    """The native description of ``hotel``; ``accuracy`` overrides the file's α.

    ``storage`` names the parts with one box each in storage (profile 'assist': a
    delivery takes the box); empty, storage never runs out, as in the published model.
    """
    m = hotel.model
    d = _native.HotelDescription()
    d.profile = getattr(_native.Profile, m.profile)
    d.type_rule = getattr(_native.TypeRule, m.type_rule)
    d.part_names = hotel.part_names
    d.type_names = hotel.type_names
    d.types = [hotel.type_parts(t) for t in hotel.type_names]
    d.accuracy = m.accuracy if accuracy is None else accuracy
    d.expertise = m.expertise
    d.pause = m.pause
    d.bring_success = m.bring_success
    d.discount = m.discount
    d.horizon = m.horizon
    d.entropy_threshold = m.entropy_threshold
    d.assembled_floor = m.assembled_floor
    d.rewards = _copied(m.rewards, _native.Rewards())
    d.shaping = _copied(m.shaping, _native.Shaping())
    if m.timing is not None:
        d.timing = _copied(m.timing, _native.Timing())
    d.storage_parts = [hotel.index(part) for part in storage]
    return d


def make_problem(
    hotel: HotelSpec, accuracy: float | None = None, storage: Sequence[str] = ()
) -> Problem:
    """A :class:`Problem` for ``hotel`` (optionally at another sensor accuracy).

    ``storage``: the parts with one box each in storage (see :func:`describe`).
    """
    if accuracy is not None and not 0.5 <= accuracy <= 1.0:
        raise ValueError(f"accuracy: must lie in [0.5, 1], got {accuracy}")
    if accuracy is not None:
        hotel = replace(hotel, model=replace(hotel.model, accuracy=accuracy))
    return Problem(hotel, _native.AgrModel(describe(hotel, storage=storage)))


def load_problem(world: str | Path, accuracy: float | None = None) -> Problem:
    """Load a world file (a path, or a built-in name like ``small_hotel``) as a Problem."""
    path = Path(world)
    if not path.suffix and not path.exists():
        path = builtin_world(str(world))
    return make_problem(load_hotel(path), accuracy)
