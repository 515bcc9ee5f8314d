"""The decision inspector's judgements, as pure functions of recorded events.

For each decision of a run the page lists its candidate actions, the belief the robot
held when it decided, the observation that followed and the planning time; this
module says what a person cannot see at a glance:

- :func:`decision_warnings`: where a delivery looks wasteful *by the robot's own
  belief* at that moment (it believed the part was already assembled or already on
  the table, or that the type it was sure of does not use it);
- :func:`describe_observation`: an observation in words (``workspace: bright_green,
  magenta``), decoded with the encoding of :mod:`agr.perception.observations`
  (bits in the hotel's part order; an ``inspect_type`` answer of 0 is ambiguous,
  ``1 + k`` names type ``k``).

The verdict by the truth (needed / redundant / wrong) is :mod:`agr.app.summary`'s.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Final

from agr.app.events import BeliefUpdated, ObservationMade, TaskFinished

ASSEMBLED_AT_LEAST: Final = 0.95
"""A delivery of a part believed assembled with at least this probability is flagged."""
EMPTY_AT_MOST: Final = 0.05
"""A delivery of a part whose inventory container is believed empty with at most this
probability (so the part is believed on the table) is flagged."""
TYPE_SURE_AT_LEAST: Final = 0.9
"""A delivery of a part that the most likely type does not use is flagged when that
type's probability is at least this."""


def decision_warnings(
    part: str | None, belief: BeliefUpdated | None, types: Mapping[str, Sequence[str]]
) -> list[str]:
    """Why delivering ``part`` looks wasteful by ``belief`` (empty when it does not).

    ``part`` is None for a look (never flagged); without a belief nothing is flagged.
    """
    if part is None or belief is None:
        return []
    out = []
    assembled = belief.p_assembled.get(part)
    if assembled is not None and assembled >= ASSEMBLED_AT_LEAST:
        out.append(f"brings {part} while P({part} assembled) = {assembled:.2f}")
    empty = belief.p_empty.get(part)
    if empty is not None and empty <= EMPTY_AT_MOST:
        out.append(f"brings {part} while P({part} container empty) = {empty:.2f}")
    if belief.p_type:
        likely = max(belief.p_type, key=lambda k: belief.p_type[k])
        p = belief.p_type[likely]
        if p >= TYPE_SURE_AT_LEAST and likely in types and part not in types[likely]:
            out.append(f"brings {part}, which type {likely} does not use, at P({likely}) = {p:.2f}")
    return out


def describe_observation(
    obs: ObservationMade, parts: Sequence[str], type_names: Sequence[str]
) -> str:
    """An observation in words, e.g. ``workspace: bright_green, magenta``."""
    if obs.action == "find_box":
        seen = obs.seen or "nothing"
        confidence = f" ({obs.confidence:.2f})" if obs.confidence is not None else ""
        return f"box of {obs.part}: saw {seen}{confidence}"
    if not obs.ok:
        return f"{obs.action}: failed ({obs.reason or 'no reason given'})"
    if obs.action == "type":
        if obs.value is None or obs.value == 0:
            return "type: ambiguous"
        k = obs.value - 1
        return f"type: {type_names[k]}" if 0 <= k < len(type_names) else f"type: #{k}"
    named = [p for p, bit in zip(parts, obs.bits, strict=False) if bit]
    what = "parts on the table" if obs.action == "inventory" else "parts assembled"
    return f"{obs.action}: {', '.join(named) if named else 'none'}" + (
        "" if named else f" ({what})"
    )


def describe_outcome(finished: TaskFinished) -> str:
    """A task's end in words: ``bring:yellow succeeded in 36.6 s`` (or why it failed)."""
    label = finished.label or finished.task
    why = f" ({finished.reason})" if finished.reason and finished.outcome != "succeeded" else ""
    return f"{label} {finished.outcome} in {finished.duration:.1f} s{why}"
