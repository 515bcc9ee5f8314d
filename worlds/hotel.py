"""The ``hotel`` section of a world file: the parts, the hotel types and the model.

This is the one place a hotel is defined. The planning core is built from it (see
``agr.plugins.pomdp``) and the simulated workshop reads the same parts for its bodies,
so a part's name, colour and role are written once, in the world file.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from . import limits
from .schema import build, spec
from .yamlio import Document, Path_, did_you_mean, load_yaml

MAX_PARTS = 32
"""Parts per hotel: the native core keeps part sets as 32-bit masks."""
MAX_TYPES = 8
"""Hotel types per world: the native core keeps per-type evidence in a fixed array."""

Colour = tuple[float, float, float]


@dataclass(frozen=True)
class PartSpec:
    """One colour-coded part of the insect hotel."""

    name: str = spec("unique name of the part, e.g. 'red'")
    colour: Colour = spec("RGB colour, each channel in [0, 1]", ge=0.0, le=1.0)
    role: str = spec("which place of the hotel it fills, e.g. 'right_wall'", default="")
    size: tuple[float, float, float] = spec(
        "box size in metres (x, y, z) of the physical part",
        default=(0.12, 0.08, 0.02),
        gt=0.0,
        le=1.0,
    )


@dataclass(frozen=True)
class RewardSpec:
    """Reward values of the AGR-POMDP (spec §6); the defaults are the published ones."""

    perceive: float = spec("PERCEIVE", default=-0.5, limit="hotel.model.rewards")
    inspect_type: float = spec(
        "INSPECT_TYPE with an informative answer", default=-0.5, limit="hotel.model.rewards"
    )
    inspect_type_ambiguous: float = spec(
        "INSPECT_TYPE answered 'ambiguous'", default=-1.0, limit="hotel.model.rewards"
    )
    inspect_inventory: float = spec("INSPECT_INVENTORY", default=-0.5, limit="hotel.model.rewards")
    bring_failed: float = spec("a delivery that failed", default=-2.0, limit="hotel.model.rewards")
    bring_uninformed: float = spec(
        "a delivery without enough information, of a part already there, or of a part "
        "the believed type does not use",
        default=-10.0,
        limit="hotel.model.rewards",
    )
    bring_needed: float = spec(
        "a delivery of a part the worker found missing", default=2.0, limit="hotel.model.rewards"
    )
    bring_anticipated: float = spec(
        "a correct delivery before it was needed", default=-2.0, limit="hotel.model.rewards"
    )
    bring_unused: float = spec(
        "added to a delivery of a part the worker's true type does not use (beyond the "
        "published model, where it is 0)",
        default=0.0,
        limit="hotel.model.rewards",
    )
    assemble_ok: float = spec("the worker mounts a part", default=2.0, limit="hotel.model.rewards")
    assemble_failed: float = spec(
        "the worker finds a part missing", default=-2.0, limit="hotel.model.rewards"
    )
    complete: float = spec("the hotel is complete", default=5.0, limit="hotel.model.rewards")


@dataclass(frozen=True)
class ShapingSpec:
    """Potential-based goal shaping of RAGE (spec §8); the defaults are the published ones."""

    weight: float = spec(
        "α_PGS: weight of the shaping term inside search",
        default=10.0,
        limit="hotel.model.shaping.weight",
    )
    goal: float = spec(
        "potential of a satisfied goal term", default=1.0, limit="hotel.model.shaping"
    )
    not_goal: float = spec(
        "potential of a violated goal term", default=-1.0, limit="hotel.model.shaping"
    )
    uncertain: float = spec(
        "potential of an uncertain term", default=-0.5, limit="hotel.model.shaping"
    )
    done_bonus: float = spec(
        "Δ when the worker finishes the hotel", default=1.5, limit="hotel.model.shaping"
    )
    needed_bonus: float = spec(
        "Δ when a delivery targets a needed part", default=1.0, limit="hotel.model.shaping"
    )


@dataclass(frozen=True)
class TimingSpec:
    """How long robot actions take and how often the worker decides (profile 'assist').

    With timing, one model step is one robot action of its real duration: during an
    action of d seconds the worker makes d / pace decisions on average. Without it (the
    published model) the worker takes one step of its chain per robot action.
    """

    pace: float = spec(
        "seconds between two decisions of the worker", limit="hotel.model.timing.pace"
    )
    perceive: float = spec(
        "seconds a PERCEIVE takes, planning included", limit="hotel.model.timing"
    )
    inspect_type: float = spec("seconds an INSPECT_TYPE takes", limit="hotel.model.timing")
    inspect_inventory: float = spec(
        "seconds an INSPECT_INVENTORY takes", limit="hotel.model.timing"
    )
    bring: float = spec(
        "seconds a delivery takes, from the decision to the box set down",
        limit="hotel.model.timing",
    )

    def check(self, doc: Document, path: Path_) -> None:
        """An action may last at most so many worker decisions (the core's limit)."""
        most = limits.limit("hotel.model.timing.decisions")
        if most is None:
            return
        for name in ("perceive", "inspect_type", "inspect_inventory", "bring"):
            seconds = float(getattr(self, name))
            if not most.contains(seconds / self.pace):
                raise doc.error(
                    (*path, name),
                    f"{name} lasts {seconds / self.pace:.0f} worker decisions ({seconds} s at "
                    f"a pace of {self.pace} s); at most {most.hi:.0f} are allowed",
                    "shorten the action or lengthen the pace",
                )


@dataclass(frozen=True)
class RulesSpec:
    """Single rule switches on top of the profile's preset (None: as the profile says).

    The names and meanings are the native core's (``agr._native.RULES``); a test keeps
    this list and the core's equal.
    """

    certain_unreliable: bool | None = spec(
        "a probability of exactly 0 or 1 fails the entropy test (published quirk)", default=None
    )
    clamp_assembled: bool | None = spec(
        "PERCEIVE likelihoods are clamped at assembled_floor after every update (published quirk)",
        default=None,
    )
    delivery_zeroes_empty: bool | None = spec(
        "a delivery sets P(empty) of its container to exactly 0 (published quirk)", default=None
    )
    completion_paid_twice: bool | None = spec(
        "the completion reward is paid on the completion and the terminal step (published quirk)",
        default=None,
    )
    published_delta: bool | None = spec(
        "RAGE's Δ ignores new needed flags and the P(empty) reset (published; off: the exact "
        "potential difference)",
        default=None,
    )
    reward_aware_rollouts: bool | None = spec(
        "RAGE's rollouts maximise r + α_PGS·Δ instead of Δ alone (assist)", default=None
    )
    own_effect_rollouts: bool | None = spec(
        "RAGE's rollout trials score the robot's own effect, not the worker's moves during "
        "the action (assist)",
        default=None,
    )
    dead_end_rollouts: bool | None = spec(
        "a rollout at a dead end (a part of the true type nowhere) ends with the return of "
        "looking on (assist)",
        default=None,
    )
    stalled_rollouts: bool | None = spec(
        "a RAGE rollout that can only look on (what the type lacks is a guess it never "
        "makes) ends with that tail (assist)",
        default=None,
    )
    recent_assembled_evidence: bool | None = spec(
        "PERCEIVE evidence of a part is a net count held within the readings one estimate "
        "needs, plus one (assist)",
        default=None,
    )
    evidence_moves: bool | None = spec(
        "reinvigoration moves weigh a changed fact by the particle's evidence (assist)",
        default=None,
    )
    explain_last_observation: bool | None = spec(
        "a reinvigorated particle must explain the last observation (assist)", default=None
    )
    timed_steps: bool | None = spec(
        "the world may time the model with 'timing' (assist)", default=None
    )
    finite_storage: bool | None = spec(
        "storage holds one box per part and a delivery takes it (assist)", default=None
    )
    consistent_types: bool | None = spec(
        "INSPECT_TYPE and informed deliveries for any number of types: the consistent types "
        "and the still-likely ones (off in both presets: the published two-type rule)",
        default=None,
    )
    type_guesses_by_world: bool | None = spec(
        "a type-specific delivery is judged by the sampled world's type, not the type test "
        "(off in both presets; bayes-rage plans with it on)",
        default=None,
    )
    blind_guided_rollouts: bool | None = spec(
        "guided rollouts bring a type-specific part only once the estimates tell the type "
        "(off in both presets; bayes-rage plans with it on)",
        default=None,
    )

    def overrides(self) -> dict[str, bool]:
        """The switches this file sets, by name."""
        return {k: v for k, v in vars(self).items() if v is not None}


@dataclass(frozen=True)
class ModelSpec:
    """Parameters of the worker and sensor models (spec §4–§6)."""

    profile: Literal["ecmr2025", "assist"] = spec(
        "behaviour profile: 'ecmr2025' is the published model with its documented quirks; "
        "'assist' shapes RAGE with the exact potential difference, keeps only "
        "reinvigorated particles that explain the last observation and allows 'timing'",
        default="ecmr2025",
    )
    accuracy: float = spec(
        "sensor accuracy α, in [0.5, 1]", default=0.85, limit="hotel.model.accuracy"
    )
    expertise: float = spec(
        "worker expertise e, in [0, 1]", default=0.9, limit="hotel.model.expertise"
    )
    pause: float = spec(
        "probability that an idle worker pauses a step", default=0.25, limit="hotel.model.pause"
    )
    bring_success: float = spec(
        "probability that a delivery succeeds", default=1.0, limit="hotel.model.bring_success"
    )
    bring_lost: float = spec(
        "with finite storage (profile 'assist'): probability that a delivery loses the box "
        "for good (dropped where the robot cannot find or reach it; the part is then out of "
        "stock)",
        default=0.0,
        limit="hotel.model.bring_lost",
    )
    discount: float = spec("discount factor γ", default=0.99, limit="hotel.model.discount")
    horizon: int = spec("steps per episode", default=100, limit="hotel.model.horizon")
    entropy_threshold: float = spec(
        "ε of the entropy test: an estimate is reliable when H(p) ≤ ε",
        default=0.5,
        limit="hotel.model.entropy_threshold",
    )
    assembled_floor: float = spec(
        "lower clamp of the PERCEIVE likelihoods",
        default=0.001,
        limit="hotel.model.assembled_floor",
    )
    rewards: RewardSpec = spec("reward values", default_factory=RewardSpec)
    shaping: ShapingSpec = spec("RAGE shaping parameters", default_factory=ShapingSpec)
    timing: TimingSpec | None = spec(
        "action durations and the worker's pace (profile 'assist' only); without it the "
        "worker takes one step per robot action",
        default=None,
    )
    rules: RulesSpec = spec(
        "single rule switches on top of the profile's preset, e.g. {reward_aware_rollouts: false}",
        default_factory=RulesSpec,
    )

    def timed_allowed(self) -> bool:
        """Whether this model may be timed: its profile's preset or rule timed_steps."""
        own = self.rules.timed_steps
        return own if own is not None else self.profile == "assist"

    def finite_storage(self) -> bool:
        """Whether storage holds one box per part: its profile's preset or rule finite_storage."""
        own = self.rules.finite_storage
        return own if own is not None else self.profile == "assist"


@dataclass(frozen=True)
class HotelSpec:
    """The parts, the hotel types (part sets) and the model parameters of one world."""

    parts: list[PartSpec] = spec("the parts, in index order", min_items=1, max_items=MAX_PARTS)
    types: dict[str, list[str]] = spec(
        "hotel types: a name and the parts it is built from", min_items=2
    )
    model: ModelSpec = spec("model parameters", default_factory=ModelSpec)
    _indices: dict[str, int] = field(default_factory=dict, init=False, repr=False, compare=False)

    def check(self, doc: Document, path: Path_) -> None:
        """Cross-field rules: unique names, types naming known parts, no empty type."""
        seen: dict[str, int] = {}
        for i, part in enumerate(self.parts):
            if part.name in seen:
                raise doc.error(
                    (*path, "parts", i, "name"),
                    f"part '{part.name}' is defined twice (also parts[{seen[part.name]}])",
                    "part names must be unique",
                )
            seen[part.name] = i
        if len(self.types) > MAX_TYPES:
            raise doc.error(
                (*path, "types"),
                f"at most {MAX_TYPES} hotel types are supported, got {len(self.types)}",
            )
        sets: dict[frozenset[str], str] = {}
        for name, members in self.types.items():
            where = (*path, "types", name)
            if not members:
                raise doc.error(where, f"hotel type '{name}' has no parts", "list its parts")
            for j, member in enumerate(members):
                if member not in seen:
                    raise doc.error(
                        (*where, j),
                        f"hotel type '{name}' names unknown part '{member}'",
                        did_you_mean(member, seen) or f"known parts: {', '.join(seen)}",
                    )
                if member in members[:j]:
                    raise doc.error((*where, j), f"part '{member}' is listed twice in '{name}'")
            key = frozenset(members)
            if key in sets:
                raise doc.error(where, f"hotel type '{name}' has the same parts as '{sets[key]}'")
            sets[key] = name
        self._check_type_rule(doc, path)
        if self.model.timing is not None and not self.model.timed_allowed():
            raise doc.error(
                (*path, "model", "timing"),
                "timing goes beyond the published model",
                "set 'profile: assist' (or rules: {timed_steps: true}) or remove 'timing'",
            )
        if self.model.bring_lost > 0 and not self.model.finite_storage():
            raise doc.error(
                (*path, "model", "bring_lost"),
                "bring_lost needs finite storage (a lost box leaves its part out of stock)",
                "set 'profile: assist' (or rules: {finite_storage: true}), or remove bring_lost",
            )
        self._indices.update(seen)

    def _check_type_rule(self, doc: Document, path: Path_) -> None:
        """Under the published rule a type needs a part no other type uses to be named."""
        if self.model.rules.consistent_types or len(self.types) <= 2:
            return
        for name, members in self.types.items():
            others = set().union(*(set(m) for n, m in self.types.items() if n != name))
            if not set(members) - others:
                raise doc.error(
                    (*path, "types", name),
                    f"hotel type '{name}' has no part of its own: with "
                    f"{len(self.types)} types the published type rule can never name it",
                    "set 'model.rules: {consistent_types: true}' (any number of types)",
                )

    @property
    def part_names(self) -> list[str]:
        return [p.name for p in self.parts]

    @property
    def type_names(self) -> list[str]:
        return list(self.types)

    def index(self, part: str) -> int:
        """Index of a part by name (KeyError for an unknown part)."""
        if not self._indices:
            self._indices.update({p.name: i for i, p in enumerate(self.parts)})
        return self._indices[part]

    def type_parts(self, type_name: str) -> list[int]:
        """Part indices of a hotel type, in the order the file lists them."""
        return [self.index(p) for p in self.types[type_name]]


def hotel_from_document(doc: Document, path: Path_ = ("hotel",)) -> HotelSpec:
    """Build the hotel section at ``path`` of an already-parsed world file."""
    if not isinstance(doc.data, dict) or "hotel" not in doc.data:
        raise doc.error((), "missing required section 'hotel'", "add 'hotel: {parts, types}'")
    return build(HotelSpec, doc, path)


def load_hotel(path: str | Path) -> HotelSpec:
    """Read the ``hotel`` section of a world file."""
    return hotel_from_document(load_yaml(path))


def builtin_world(name: str) -> Path:
    """Path of a world file shipped with agr-assist (``'workshop'``, ``'small_hotel'``)."""
    path = Path(__file__).parent / f"{name}.yaml"  # a path-like name: not found, no error
    return path
