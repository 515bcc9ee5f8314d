"""The POMDP layer a planner sees: the problem, its actions, observations and beliefs.

A world file's ``hotel`` section becomes a :class:`Problem`: the hotel it came from and
the native generative model built from it. Everything a planner needs to know about
the model is asked of the native core and handed out typed, so that no plugin (and
no part of the app) re-implements it:

- :class:`Action` — an action id with its kind and, for a delivery, the part it brings
  (``problem.actions``, ``problem.action(3)``, ``problem.bring("yellow")``); an
  ``Action`` *is* its id, an ``int``, as an ``IntEnum`` member is;
- :meth:`Problem.legal_actions` — the actions a state allows (a delivery needs a box
  left in storage under the workshop's finite storage);
- :class:`Observation` — an observation value decoded: the parts a look reports, the
  hotel type an inspection reports, whether a delivery succeeded
  (``problem.observation(action, value)``, :meth:`Problem.step`); it *is* its value;
- :class:`BeliefSummary` — a belief by name; :meth:`Problem.summarise` computes it from
  any particle set with the same code as the native planners' beliefs;
- :class:`TrueState` — the true world, for reference planners only (see
  ``agr.plugins.api.PlannerBase.reference``).

This module sits below both ``agr.plugins`` and ``agr.app``: the plugins and the app
import it, it imports neither.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, fields, replace
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal, TypeVar, get_args

from agr import _native
from agr.worlds.hotel import HotelSpec, ModelSpec, builtin_world, load_hotel

if TYPE_CHECKING:
    from agr.worlds.world import World

ActionKind = Literal["perceive", "inspect_type", "inspect_inventory", "bring"]
"""What an action does: look at the workspace, inspect the hotel type, look at the
inventory, or bring a part from storage."""

ACTION_KINDS: tuple[ActionKind, ...] = get_args(ActionKind)
_KIND_OF_ID: dict[int, ActionKind] = {
    _native.PERCEIVE: "perceive",
    _native.INSPECT_TYPE: "inspect_type",
    _native.INSPECT_INVENTORY: "inspect_inventory",
}


class _Frozen(int):
    """An int with read-only attributes: the base of the typed action and observation.

    Like an ``IntEnum`` member, a value *is* its integer (``model.step``, a bit mask or
    a plain ``==`` take it as one), so code written for bare ids keeps working, while
    its attributes name what the integer means.
    """

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only: cannot set {name!r}")

    def __delattr__(self, name: str) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only: cannot delete {name!r}")

    def _set(self, **attributes: object) -> None:
        for name, value in attributes.items():
            object.__setattr__(self, name, value)


class Action(_Frozen):
    """One action of the problem: its id in the model, its kind and the part it brings.

    An ``Action`` is its id (an ``int``): ``model.step(state, action, rng)`` takes it,
    and ``problem.actions[action]`` gives it back. ``name`` is what logs and
    ``Decision.name`` show (``perceive``, ``bring:yellow``). Get them from the problem
    (``problem.actions``, ``problem.action(3)``, ``problem.bring("yellow")``,
    ``problem.legal_actions(state)``), never build them.
    """

    kind: ActionKind
    part: str | None
    """The part a delivery brings; None for the three looks."""

    def __new__(cls, id: int, kind: ActionKind, part: str | None = None) -> Action:
        self = super().__new__(cls, id)
        self._set(kind=kind, part=part)
        return self

    def __reduce__(self) -> tuple[type[Action], tuple[int, ActionKind, str | None]]:
        return Action, (int(self), self.kind, self.part)

    @property
    def id(self) -> int:
        """The plain integer id (for JSON, native calls and masks)."""
        return int(self)

    @property
    def name(self) -> str:
        return f"bring:{self.part}" if self.kind == "bring" else self.kind

    @property
    def is_bring(self) -> bool:
        return self.kind == "bring"

    def same(self, other: object) -> bool:
        """Whether ``other`` is this action with the same kind and part (``==`` compares ids
        only, as for ints)."""
        return (
            isinstance(other, Action)
            and int(other) == int(self)
            and (other.kind, other.part) == (self.kind, self.part)
        )

    def __str__(self) -> str:
        return self.name

    def __repr__(self) -> str:
        part = f", {self.part!r}" if self.part is not None else ""
        return f"Action({int(self)}, {self.kind!r}{part})"


class Observation(_Frozen):
    """An observation of the model, decoded; it *is* its raw value (an ``int``).

    - after ``perceive``: ``parts`` are the parts reported assembled;
    - after ``inspect_inventory``: ``parts`` are the parts reported in the inventory;
    - after ``inspect_type``: ``hotel_type`` is the type reported, None when the
      workspace was ambiguous (no type-specific part mounted);
    - after a delivery: ``delivered`` says whether the box arrived, ``lost`` whether it
      was lost for good (dropped where the robot could not find or reach it: the part
      is out of stock from then on).

    ``action`` is the action that gave it; fields that do not apply are None. Get one
    with ``problem.observation(action, value)`` (or ``problem.step``); a planner's
    ``update`` receives it.
    """

    action: Action
    parts: frozenset[str] | None
    hotel_type: str | None
    delivered: bool | None
    lost: bool | None

    def __new__(
        cls,
        action: Action,
        value: int,
        parts: frozenset[str] | None = None,
        hotel_type: str | None = None,
        delivered: bool | None = None,
        lost: bool | None = None,
    ) -> Observation:
        self = super().__new__(cls, value)
        self._set(action=action, parts=parts, hotel_type=hotel_type, delivered=delivered, lost=lost)
        return self

    def __reduce__(self) -> tuple[type[Observation], tuple[Any, ...]]:
        return Observation, (
            self.action,
            int(self),
            self.parts,
            self.hotel_type,
            self.delivered,
            self.lost,
        )

    @property
    def value(self) -> int:
        """The raw observation as a plain int (what ``model.step`` returned)."""
        return int(self)

    @property
    def ambiguous(self) -> bool:
        """An ``inspect_type`` answer that names no type."""
        return self.action.kind == "inspect_type" and self.hotel_type is None

    def describe(self) -> str:
        """A readable line, e.g. ``perceive: assembled {magenta, purple}``."""
        kind = self.action.kind
        if kind == "bring":
            outcome = "delivered" if self.delivered else "lost" if self.lost else "not delivered"
            return f"{self.action.name}: {outcome}"
        if kind == "inspect_type":
            return f"inspect_type: {self.hotel_type or 'ambiguous'}"
        what = "assembled" if kind == "perceive" else "in the inventory"
        return f"{kind}: {what} {{{', '.join(sorted(self.parts or ()))}}}"

    def __str__(self) -> str:
        return self.describe()

    def __repr__(self) -> str:
        return f"Observation({self.describe()!r}, value={int(self)})"


@dataclass(frozen=True)
class Step:
    """What one step of the model gave (:meth:`Problem.step`): the decoded observation,
    the reward and whether the episode ended (the hotel is complete)."""

    observation: Observation
    reward: float
    terminal: bool


@dataclass(frozen=True)
class BeliefSummary:
    """What a planner believes about the world, by name (for the dashboard and logs).

    ``p_type`` sums to 1 over the hotel types; ``p_assembled`` and ``p_empty`` are per
    part, each in [0, 1]. ``particles`` is the size of a particle belief (0 for a
    planner that keeps none).
    """

    p_type: dict[str, float]
    p_assembled: dict[str, float]
    p_empty: dict[str, float]
    particles: int
    type_assumed: bool = False

    @property
    def entropy(self) -> float:
        """Entropy of the hotel-type distribution in bits."""
        return -sum(p * math.log2(p) for p in self.p_type.values() if p > 0)


@dataclass(frozen=True)
class TrueState:
    """The true world, which only a reference planner is shown (before every plan).

    ``inventory``: parts on the inventory table; ``assembled``: parts in the hotel;
    ``in_storage``: parts whose box is still in storage; ``needed``: parts the worker
    found missing and waits for (the model's ``needed``; a real worker waits for one).
    """

    hotel_type: str
    inventory: frozenset[str]
    assembled: frozenset[str]
    in_storage: frozenset[str]
    needed: frozenset[str] = frozenset()


@dataclass(frozen=True)
class Problem:
    """A hotel instance ready for planning: the spec it came from and its native model.

    ``model`` is the native generative model (``step(state, action_id, rng)``,
    ``sample_initial(rng)``, ``local_move(...)``, ``discount(action_id)``); the
    methods here name and decode what it speaks in integers.
    """

    hotel: HotelSpec
    model: _native.AgrModel

    @property
    def num_actions(self) -> int:
        return self.model.num_actions

    @property
    def num_parts(self) -> int:
        return self.model.num_parts

    @cached_property
    def actions(self) -> tuple[Action, ...]:
        """Every action of the model, indexed by id."""
        looks = [Action(i, kind) for i, kind in sorted(_KIND_OF_ID.items())]
        brings = [
            Action(_native.FIRST_BRING + i, "bring", part.name)
            for i, part in enumerate(self.hotel.parts)
        ]
        return (*looks, *brings)

    def action(self, action: int) -> Action:
        """The action with this id (an :class:`Action` or a bare int); ValueError when
        there is none, TypeError for something that is no action id."""
        if isinstance(action, bool) or not isinstance(action, int):
            raise TypeError(f"action: expected an Action or an int id, got {type(action).__name__}")
        if not 0 <= action < self.num_actions:
            raise ValueError(f"action {int(action)} is out of range [0, {self.num_actions})")
        return self.actions[action]

    def action_name(self, action: int) -> str:
        """Readable name of an action id (``bring:yellow`` for deliveries)."""
        return self.action(action).name

    def action_named(self, name: str) -> Action:
        """The action called ``name`` (``perceive``, ``bring:yellow``, ...)."""
        for a in self.actions:
            if a.name == name:
                return a
        raise ValueError(f"no action named '{name}' (actions: {', '.join(map(str, self.actions))})")

    def bring(self, part: str) -> Action:
        """The delivery of ``part``."""
        return self.actions[_native.FIRST_BRING + self.hotel.index(part)]

    def legal_mask(self, state: _native.AgrState) -> int:
        """The model's legal actions in ``state`` as a bit mask (bit a: action a)."""
        return self.model.legal_actions(state)

    def legal_actions(self, state: _native.AgrState) -> tuple[Action, ...]:
        """The actions the model allows in ``state``: every look, and a delivery of each
        part with a box left in storage (all parts when storage never runs out)."""
        mask = self.legal_mask(state)
        return tuple(a for a in self.actions if (mask >> a.id) & 1)

    def observation_count(self, action: int) -> int:
        """How many observation values ``action`` can give (they are 0 .. count − 1)."""
        kind = self.action(action).kind
        if kind == "bring":
            return _native.BRING_LOST + 1  # failed, delivered, lost
        if kind == "inspect_type":
            return 1 + self.model.num_types
        return 1 << self.num_parts

    def observation(self, action: int, value: int) -> Observation:
        """Decode the observation ``value`` that ``action`` gave (ValueError if it cannot).

        Both may be typed already or bare ints (an :class:`Observation` is decoded again
        for ``action``)."""
        a = self.action(action)
        if isinstance(value, bool) or not isinstance(value, int):
            raise TypeError(f"observation: expected an int value, got {type(value).__name__}")
        value = int(value)
        count = self.observation_count(action)
        if not 0 <= value < count:
            raise ValueError(f"observation {value} of {a.name} is out of range [0, {count})")
        if a.kind == "bring":
            return Observation(
                a,
                value,
                delivered=value == _native.BRING_DELIVERED,
                lost=value == _native.BRING_LOST,
            )
        if a.kind == "inspect_type":
            reported = self.hotel.type_names[value - 1] if value > 0 else None
            return Observation(a, value, hotel_type=reported)
        mask = self.model.decode(value)
        names = self.hotel.part_names
        return Observation(a, value, parts=frozenset(names[p] for p in _bits(mask)))

    def step(self, state: _native.AgrState, action: int, rng: _native.Rng) -> Step:
        """Step the generative model (``state`` changes in place) and decode what it gave.

        The typed form of ``model.step(state, action, rng)``, which returns the raw
        ``(observation, reward, terminal)``; planners' rollouts call the raw one (it is
        the fast path), episode loops call this one and pass ``step.observation`` on to
        ``Planner.update``.
        """
        a = self.action(action)
        value, reward, terminal = self.model.step(state, int(a), rng)
        return Step(self.observation(a, value), reward, terminal)

    def encode_parts(self, parts: Iterable[str]) -> int:
        """The observation value of a look that reports exactly ``parts``."""
        mask = 0
        for part in parts:
            mask |= 1 << self.hotel.index(part)
        return self.model.encode(mask)

    def parts_of(self, mask: int) -> frozenset[str]:
        """The part names of a state's part mask (``state.assembled``, ``.available``)."""
        names = self.hotel.part_names
        return frozenset(names[p] for p in _bits(mask) if p < len(names))

    def prior(self) -> BeliefSummary:
        """What is known with no evidence: the initial state's distribution (spec §2)."""
        hotel = self.hotel
        k = len(hotel.types)
        return BeliefSummary(
            p_type={t: 1.0 / k for t in hotel.type_names},
            p_assembled=dict.fromkeys(hotel.part_names, 0.0),
            p_empty=dict.fromkeys(hotel.part_names, 0.5),
            particles=0,
        )

    def summarise(self, particles: Sequence[_native.AgrState]) -> BeliefSummary:
        """The belief of a particle set, computed natively (an empty set: the prior)."""
        return self.summary_from_native(_native.summarise_particles(self.model, list(particles)))

    def summary_from_native(self, native: dict[str, Any]) -> BeliefSummary:
        """Name the fractions of a native belief summary (``agr_belief``)."""
        hotel = self.hotel
        if int(native["particles"]) == 0:
            return self.prior()
        estimates = native.get("estimates", {})
        return BeliefSummary(
            p_type=dict(zip(hotel.type_names, native["p_type"], strict=True)),
            p_assembled=dict(zip(hotel.part_names, native["p_assembled"], strict=True)),
            p_empty=dict(zip(hotel.part_names, native["p_empty"], strict=True)),
            particles=int(native["particles"]),
            type_assumed=bool(estimates.get("type_assumed", False)),
        )

    def true_state(self, state: _native.AgrState) -> TrueState:
        """A model state's true world by name (what a reference planner is told)."""
        return TrueState(
            hotel_type=self.hotel.type_names[state.type],
            inventory=self.parts_of(state.available),
            assembled=self.parts_of(state.assembled),
            in_storage=self.parts_of(state.stocked),
            needed=self.parts_of(state.needed),
        )


def _bits(mask: int) -> list[int]:
    return [p for p in range(mask.bit_length()) if (mask >> p) & 1]


_T = TypeVar("_T")


def _copied(spec: object, native: _T) -> _T:
    """``native`` with every field of the dataclass ``spec`` copied onto it."""
    for field in fields(spec):  # type: ignore[arg-type]
        setattr(native, field.name, getattr(spec, field.name))
    return native


def rules_of(model: ModelSpec) -> _native.Rules:
    """The rule switches of a world's model: its profile's preset and the file's overrides."""
    rules = _native.Rules.preset(getattr(_native.Profile, model.profile))
    for rule, value in model.rules.overrides().items():
        setattr(rules, rule, value)
    return rules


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
    d.rules = rules_of(m)
    d.part_names = hotel.part_names
    d.type_names = hotel.type_names
    d.types = [hotel.type_parts(t) for t in hotel.type_names]
    d.accuracy = m.accuracy if accuracy is None else accuracy
    d.expertise = m.expertise
    d.pause = m.pause
    d.bring_success = m.bring_success
    d.bring_lost = m.bring_lost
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


def world_storage(world: World) -> list[str]:
    """The parts the model knows to have one box each in storage (rule finite_storage).

    Empty when the world's rules keep storage unlimited (the published model).
    """
    if not rules_of(world.hotel.model).finite_storage:
        return []
    return [box.part for box in world.storage.boxes]


def deployed_problem(world: str | Path, accuracy: float | None = None) -> Problem:
    """The model a scenario run on this world file plans with: its hotel and its storage."""
    from agr.worlds.loader import load_world

    path = Path(world)
    if not path.suffix and not path.exists():
        path = builtin_world(str(world))
    loaded = load_world(path)
    return make_problem(loaded.hotel, accuracy, storage=world_storage(loaded))


def load_problem(
    world: str | Path, accuracy: float | None = None, storage: Sequence[str] = ()
) -> Problem:
    """Load a world file (a path, or a built-in name like ``small_hotel``) as a Problem."""
    path = Path(world)
    if not path.suffix and not path.exists():
        path = builtin_world(str(world))
    return make_problem(load_hotel(path), accuracy, storage)


__all__ = [
    "ACTION_KINDS",
    "Action",
    "ActionKind",
    "BeliefSummary",
    "Observation",
    "Problem",
    "Step",
    "TrueState",
    "describe",
    "load_problem",
    "make_problem",
]
