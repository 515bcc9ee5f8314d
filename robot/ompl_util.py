"""Small helpers around the OMPL 2.0 (nanobind) bindings shared by both planners."""

from __future__ import annotations

from typing import Any

from ompl import base as ob
from ompl import util as ou


def seed_ompl(seed: int) -> None:
    """Seed OMPL's global generator before a plan, so a seeded run repeats exactly.

    OMPL logs an error when it is re-seeded after its first use; re-seeding does take
    effect with these bindings (planners and simplifiers built afterwards draw from the
    new seed), so the message is silenced.
    """
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(max(int(seed) % (2**31 - 1), 1))
    finally:
        ou.setLogLevel(level)


def quiet_ompl() -> None:
    """Keep OMPL's planner chatter (info and debug lines) off the terminal."""
    if ou.getLogLevel() in (
        ou.LogLevel.LOG_DEBUG,
        ou.LogLevel.LOG_INFO,
        ou.LogLevel.LOG_DEV1,
        ou.LogLevel.LOG_DEV2,
    ):
        ou.setLogLevel(ou.LogLevel.LOG_WARN)


def solved_exactly(setup: Any, status: Any) -> bool:
    """Whether ``SimpleSetup.solve`` found an exact (not approximate) solution."""
    return bool(
        status.getStatus() == ob.PlannerStatus.EXACT_SOLUTION and setup.haveExactSolutionPath()
    )


def solve_seeded(setup: Any, seed: int, seconds: float, simplify: float) -> Any | None:
    """Seed OMPL, solve ``setup`` within ``seconds`` and simplify the path (for up to
    ``simplify`` seconds): its solution path, or None without an exact solution (the
    status is then ``setup.getLastPlannerStatus()``)."""
    seed_ompl(seed)
    status = setup.solve(seconds)
    if not solved_exactly(setup, status):
        return None
    setup.simplifySolution(simplify)
    return setup.getSolutionPath()
