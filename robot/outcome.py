"""What a skill reports when it ends: success, or failure with one reason of a fixed set.

Trees and the benchmark branch on :class:`FailureReason`, so the set is closed; the
free-text ``detail`` is for people reading logs.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field


class FailureReason(enum.Enum):
    """Why a skill failed (the only reasons a skill may report)."""

    NO_PATH = "no_path"
    PLANNING_TIMEOUT = "planning_timeout"
    COLLISION = "collision"
    GRASP_SLIPPED = "grasp_slipped"
    TARGET_MISSING = "target_missing"
    PART_MISSING = "part_missing"  # the box was delivered, but without its part
    CANCELED = "canceled"


class SkillStatus(enum.Enum):
    """Where a skill is in its life: not started, running, or ended with an outcome."""

    IDLE = "idle"
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@dataclass(frozen=True)
class Outcome:
    """The end of one skill run.

    ``duration_s`` is in simulation seconds from ``start()`` to the end;
    ``planning_wall_s`` is the wall-clock time spent in motion planners (planning does
    not advance the simulation clock, so runs stay repeatable).
    """

    skill: str
    succeeded: bool
    reason: FailureReason | None
    duration_s: float
    planning_wall_s: float = 0.0
    detail: str = ""
    children: tuple[Outcome, ...] = field(default_factory=tuple)

    @property
    def status(self) -> SkillStatus:
        return SkillStatus.SUCCEEDED if self.succeeded else SkillStatus.FAILED

    def as_dict(self) -> dict[str, object]:
        """A JSON-friendly form (for logs, events and the benchmark)."""
        return {
            "skill": self.skill,
            "status": self.status.value,
            "reason": self.reason.value if self.reason else None,
            "duration_s": self.duration_s,
            "planning_wall_s": self.planning_wall_s,
            "detail": self.detail,
            "children": [c.as_dict() for c in self.children],
        }
