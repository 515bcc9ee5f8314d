"""What the simulated worker reports: timestamped events a scenario runner logs.

One frozen dataclass per kind of event; ``as_dict()`` gives the flat record written
to a run's log (``{"t": ..., "event": "assembled", "part": "red"}``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar, Literal

StepAction = Literal["assemble", "remove", "pause", "idle"]


@dataclass(frozen=True)
class WorkerEvent:
    """Something the worker did at simulated time ``time`` (seconds)."""

    time: float
    kind: ClassVar[str] = "event"

    def as_dict(self) -> dict[str, object]:
        out: dict[str, object] = {"t": self.time, "event": self.kind}
        for f in dataclasses.fields(self):
            if f.name != "time":
                out[f.name] = getattr(self, f.name)
        return out


@dataclass(frozen=True)
class StepStarted(WorkerEvent):
    """A step of the task model began: what the worker set out to do, and with which part.

    ``idle`` is a step in which every part the worker drew was already mounted.
    """

    action: StepAction
    part: str | None = None
    kind: ClassVar[str] = "step_started"


@dataclass(frozen=True)
class Assembled(WorkerEvent):
    """The worker put ``part`` into its slot."""

    part: str
    kind: ClassVar[str] = "assembled"


@dataclass(frozen=True)
class Failed(WorkerEvent):
    """The worker wanted ``part`` but it was not on the inventory table."""

    part: str
    reason: Literal["missing"] = "missing"
    kind: ClassVar[str] = "failed"


@dataclass(frozen=True)
class Removed(WorkerEvent):
    """The worker took a wrong ``part`` off the hotel and put it back on the inventory table."""

    part: str
    kind: ClassVar[str] = "removed"


@dataclass(frozen=True)
class WaitingStarted(WorkerEvent):
    """The worker waits for a missing ``part``."""

    part: str
    kind: ClassVar[str] = "waiting_started"


@dataclass(frozen=True)
class WaitingEnded(WorkerEvent):
    """The wait for ``part`` ended: it ``appeared`` on the table, or the step ran out."""

    part: str
    reason: Literal["appeared", "timeout"]
    kind: ClassVar[str] = "waiting_ended"


@dataclass(frozen=True)
class HotelComplete(WorkerEvent):
    """Every part of the worker's hotel type is mounted and no wrong part is."""

    kind: ClassVar[str] = "hotel_complete"
