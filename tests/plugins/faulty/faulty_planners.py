"""Planner plugins that misbehave on purpose, one way each (installed by the tests as a
third-party package with entry points, see ``tests/plugins/conftest.py``).

Each plans like RAGE except on its second plan (and, for some, later ones too), where
it fails in its own way; the run must go on with a fallback and its belief kept. And
one well-behaved reference planner, which is shown the true world.
"""

from __future__ import annotations

import threading
import time
from typing import Any, ClassVar

from agr.plugins.api import BeliefSummary, Budget, Decision, TrueState
from agr.plugins.planners.native import RagePlanner

RELEASE = threading.Event()
"""Set at the end of a test to let a plan that "never returns" go."""


class _Faulty(RagePlanner):
    faulty_plans: ClassVar[tuple[int, ...]] = (2,)

    def __init__(self) -> None:
        super().__init__()
        self.plans = 0

    def _plan(self, budget: Budget) -> Decision:
        self.plans += 1
        if self.plans in self.faulty_plans:
            return self._misbehave(budget)
        return super()._plan(budget)

    def _misbehave(self, budget: Budget) -> Any:
        raise NotImplementedError


class Raises(_Faulty):
    name = "faulty-raises"
    faulty_plans = (2, 5)

    def _misbehave(self, budget: Budget) -> Any:
        raise ZeroDivisionError("the plugin divided by zero")


class IllegalAction(_Faulty):
    name = "faulty-illegal"

    def _misbehave(self, budget: Budget) -> Any:
        return Decision(action=1000, name="bring:unicorn", simulations=0, seconds=0.0, particles=0)


class WrongType(_Faulty):
    name = "faulty-type"

    def _misbehave(self, budget: Budget) -> Any:
        return {"action": 0}


class NoneBelief(_Faulty):
    name = "faulty-belief"

    def __init__(self) -> None:
        super().__init__()
        self.beliefs = 0

    def _belief(self) -> BeliefSummary:
        self.beliefs += 1
        if self.beliefs in (2, 3):
            return None  # type: ignore[return-value]
        return super()._belief()

    def _plan(self, budget: Budget) -> Decision:
        return RagePlanner._plan(self, budget)


class Sleeps(_Faulty):
    """Sleeps past its limit and ignores the stop request (but does return)."""

    name = "faulty-sleeps"

    def _misbehave(self, budget: Budget) -> Any:
        time.sleep(0.9)
        return RagePlanner._plan(self, budget)


class NeverReturns(_Faulty):
    """One plan in the process never returns (until the test releases it)."""

    name = "faulty-hangs"
    hung: ClassVar[threading.Event] = threading.Event()

    def _misbehave(self, budget: Budget) -> Any:
        if not self.hung.is_set():
            self.hung.set()
            RELEASE.wait()
        return RagePlanner._plan(self, budget)


class Peeking(RagePlanner):
    """A reference planner: it plans like RAGE and keeps every true world it was shown."""

    name = "peeking"
    reference: ClassVar[bool] = True
    shown: ClassVar[list[TrueState]] = []

    def set_truth(self, truth: TrueState) -> None:
        super().set_truth(truth)
        self.shown.append(truth)
