"""Turning a particle belief's native summary into a named :class:`BeliefSummary`."""

from __future__ import annotations

from typing import Any

from agr.app.pomdp import Problem
from agr.plugins.api import BeliefSummary


def prior_summary(problem: Problem) -> BeliefSummary:
    """What is known with no evidence: the initial state's distribution (spec §2)."""
    hotel = problem.hotel
    k = len(hotel.types)
    return BeliefSummary(
        p_type={t: 1.0 / k for t in hotel.type_names},
        p_assembled=dict.fromkeys(hotel.part_names, 0.0),
        p_empty=dict.fromkeys(hotel.part_names, 0.5),
        particles=0,
    )


def summary_from_native(problem: Problem, native: dict[str, Any]) -> BeliefSummary:
    """Name the per-type and per-part fractions of a native belief summary.

    An empty belief (out of particles) reports the prior: nothing is known any more.
    """
    hotel = problem.hotel
    if int(native["particles"]) == 0:
        return prior_summary(problem)
    estimates = native.get("estimates", {})
    return BeliefSummary(
        p_type=dict(zip(hotel.type_names, native["p_type"], strict=True)),
        p_assembled=dict(zip(hotel.part_names, native["p_assembled"], strict=True)),
        p_empty=dict(zip(hotel.part_names, native["p_empty"], strict=True)),
        particles=int(native["particles"]),
        type_assumed=bool(estimates.get("type_assumed", False)),
    )
