"""What the dashboard's control widgets do, as plain calls on a :class:`RunControl`.

Pause, resume, stepping to the next decision and the speed act on the running simulation at once.
Seed, hotel type, inventory, planner and budget, perception and α, and fault injection
only take effect when the run restarts: :meth:`Controls.stage` records them and says
which staged settings differ from the running run, so the page can say a restart is
needed; :meth:`Controls.restart` hands them to the runner through ``next_run``.
"""

from __future__ import annotations

import random
from dataclasses import dataclass, fields, replace
from typing import Any, Final

from agr.app.control import AS_FAST_AS_POSSIBLE, NextRun, RunControl
from agr.app.events import RunStarted

SPEEDS: Final = {
    "real time (1×)": 1.0,
    "2×": 2.0,
    "5×": 5.0,
    "10×": 10.0,
    "50×": 50.0,
    "as fast as possible": AS_FAST_AS_POSSIBLE,
}
"""Speed choices: label -> real-time factor (0 = as fast as possible)."""


def speed_label(factor: float) -> str:
    """The choice closest to a real-time factor."""
    if factor <= 0:
        return "as fast as possible"
    return min((k for k, v in SPEEDS.items() if v > 0), key=lambda k: abs(SPEEDS[k] - factor))


@dataclass(frozen=True)
class Settings:
    """The settings of a run that need a restart to change."""

    seed: int | None = None
    hotel_type: str | None = None
    inventory: tuple[str, ...] | None = None
    planner: str | None = None
    simulations: int | None = None
    perception: str | None = None
    accuracy: float | None = None
    faults: bool | None = None

    @staticmethod
    def from_run(run: RunStarted) -> Settings:
        """What a ``run_started`` event says about the running run (inventory sorted)."""
        return Settings(
            seed=run.seed,
            hotel_type=run.hotel_type or None,
            inventory=tuple(sorted(run.inventory)),
            planner=run.planner or None,
            simulations=run.simulations,
            perception=run.perception or None,
            accuracy=run.accuracy,
            faults=run.faults,
        )


class Controls:
    """The control panel's actions; safe to call from viser's callback thread."""

    def __init__(self, control: RunControl, current: Settings | None = None) -> None:
        self.control = control
        self.current = current or Settings()
        self.staged = self.current
        self.restarts = 0
        self.seeds_drawn = 0

    # -- at once --------------------------------------------------------------------------

    def pause(self) -> None:
        self.control.pause()

    def resume(self) -> None:
        self.control.resume()

    def step(self) -> None:
        """Run to the next decision and pause there (one 5 ms physics step shows nothing)."""
        self.control.run_to_next_decision()

    def set_speed(self, label: str) -> float:
        """Apply a speed choice by its label; returns the real-time factor."""
        factor = SPEEDS[label]
        self.control.set_speed(factor)
        return factor

    # -- on restart -----------------------------------------------------------------------

    def running(self, current: Settings) -> None:
        """A new run started with ``current``; unset staged fields follow it."""
        self.current = current
        self.staged = current

    def stage(self, **changes: Any) -> list[str]:
        """Record next-run settings; returns the names that differ from the running run."""
        self.staged = replace(self.staged, **changes)
        return self.pending()

    def new_seed(self, rng: random.Random | None = None) -> int:
        """Stage a fresh seed and return it: by default drawn from a stream seeded by the
        running run's seed and how many were drawn, so a session's seeds are reproducible."""
        if rng is None:
            rng = random.Random(f"agr-next-seed:{self.current.seed}:{self.seeds_drawn}")
        self.seeds_drawn += 1
        seed = rng.randrange(1, 2**31)
        self.stage(seed=seed)
        return seed

    def pending(self) -> list[str]:
        """Staged settings that differ from the running run (they need a restart)."""
        return [
            f.name
            for f in fields(Settings)
            if getattr(self.staged, f.name) is not None
            and getattr(self.staged, f.name) != getattr(self.current, f.name)
        ]

    def restart(self) -> NextRun:
        """Hand the staged settings to the runner and ask it to start a new run."""
        s = self.staged
        next_run = self.control.next_run
        next_run.seed = s.seed
        next_run.hotel_type = s.hotel_type
        next_run.inventory = None if s.inventory is None else list(s.inventory)
        next_run.planner = s.planner
        next_run.simulations = s.simulations
        next_run.perception = s.perception
        next_run.accuracy = s.accuracy
        next_run.faults = s.faults
        self.control.request_restart()
        self.restarts += 1
        return next_run


def pending_note(pending: list[str]) -> str:
    """The line shown under the next-run settings."""
    if not pending:
        return "Settings match the running run."
    return f"**Restart needed** for: {', '.join(p.replace('_', ' ') for p in pending)}."
