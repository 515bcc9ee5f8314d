"""The skill life cycle: ``start()``, ``step(now)`` each physics step, ``cancel()``.

A skill's behaviour is written as a generator (:meth:`Skill.behaviour`): each ``yield``
hands control back until the next physics step and receives the new simulation time,
so sequential logic (plan, move, close the fingers, lift …) reads top to bottom while
the skill never blocks the simulation. The generator returns ``None`` on success or a
:class:`FailureReason`.
"""

from __future__ import annotations

import abc
from collections.abc import Generator
from typing import TYPE_CHECKING

from ..interface import ClockLike
from ..outcome import FailureReason, Outcome, SkillStatus

if TYPE_CHECKING:
    from ..robot import Robot

Behaviour = Generator[None, float, FailureReason | None]


class Skill(abc.ABC):
    """One run of one skill on one robot."""

    name = "skill"

    def __init__(self, robot: Robot) -> None:
        self.robot = robot
        self.status = SkillStatus.IDLE
        self.outcome: Outcome | None = None
        self.detail = ""
        self.planning_wall_s = 0.0
        self.children: list[Outcome] = []
        self._gen: Behaviour | None = None
        self._t0: float | None = None
        self._now = 0.0

    # --- the life cycle -------------------------------------------------------------
    def start(self) -> None:
        """Begin; the first ``step(now)`` fixes the start time."""
        if self.status is not SkillStatus.IDLE:
            raise RuntimeError(f"{self.name} was started twice")
        self.status = SkillStatus.RUNNING
        self._gen = self.behaviour()
        next(self._gen)  # run up to the first yield, which waits for a time

    def step(self, now: float) -> SkillStatus:
        """Advance the skill to simulation time ``now`` (call after each physics step)."""
        if self.status is not SkillStatus.RUNNING or self._gen is None:
            return self.status
        if self._t0 is None:
            self._t0 = now
        self._now = now
        try:
            self._gen.send(now)
        except StopIteration as stop:
            self._finish(stop.value)
        return self.status

    def cancel(self) -> None:
        """Stop now: the robot holds still where it is and the skill fails as canceled."""
        if self.status is not SkillStatus.RUNNING:
            return
        if self._gen is not None:
            self._gen.close()
        self.halt()
        self.detail = self.detail or "canceled"
        self._finish(FailureReason.CANCELED)

    @property
    def now(self) -> float:
        """The simulation time of the latest step."""
        return self._now

    @property
    def done(self) -> bool:
        return self.status in (SkillStatus.SUCCEEDED, SkillStatus.FAILED)

    # --- for subclasses -------------------------------------------------------------
    @abc.abstractmethod
    def behaviour(self) -> Behaviour:
        """The skill as a generator: ``now = yield`` waits one physics step."""

    def halt(self) -> None:
        """Hold every joint where it is (on cancel and on failure)."""
        self.robot.hold_still()

    def fail(self, reason: FailureReason, detail: str) -> FailureReason:
        self.detail = detail
        return reason

    def wait(self, seconds: float) -> Generator[None, float, None]:
        """Let ``seconds`` of simulation time pass."""
        end = self._now + seconds
        while self._now < end - 1e-9:
            yield

    def run_child(self, child: Skill) -> Generator[None, float, Outcome]:
        """Run another skill to its end, one step per physics step."""
        child.start()
        while True:
            if child.step(self._now) is not SkillStatus.RUNNING:
                break
            try:
                yield
            except GeneratorExit:
                child.cancel()
                raise
        assert child.outcome is not None
        self.children.append(child.outcome)
        self.planning_wall_s += child.outcome.planning_wall_s
        return child.outcome

    def _finish(self, reason: FailureReason | None) -> None:
        if reason is not None:
            self.halt()
        self.status = SkillStatus.SUCCEEDED if reason is None else SkillStatus.FAILED
        start = self._t0 if self._t0 is not None else self._now
        self.outcome = Outcome(
            skill=self.name,
            succeeded=reason is None,
            reason=reason,
            duration_s=self._now - start,
            planning_wall_s=self.planning_wall_s,
            detail=self.detail,
            children=tuple(self.children),
        )


def run_skill(skill: Skill, clock: ClockLike, timeout_s: float = 600.0) -> Outcome:
    """Run ``skill`` to its end on ``clock`` (cancel it after ``timeout_s`` sim seconds)."""
    skill.start()
    t_end = clock.now + timeout_s
    skill.step(clock.now)
    while not skill.done:
        now = clock.step()
        skill.step(now)
        if now >= t_end and not skill.done:
            skill.cancel()
    assert skill.outcome is not None
    return skill.outcome
