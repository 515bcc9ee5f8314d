"""A real scenario run that something in the world interferes with, for recovery tests.

A test names what interferes (:meth:`TamperedRun.tamper`: a clock component stepped with
the physics, e.g. one that knocks a part out of a carried box) and when the case under
test is over (:meth:`TamperedRun.done`); every event of the run is kept in ``seen``.
"""

from __future__ import annotations

from typing import Any

from agr.app import events
from agr.app.runner import ScenarioRun


class TamperedRun(ScenarioRun):
    """A scenario run with one interfering clock component, ended by :meth:`done`."""

    def tamper(self) -> Any:
        """The clock component (``step(now, dt)``) that interferes with the world."""
        raise NotImplementedError

    def done(self, event: events.Event) -> bool:
        """Whether ``event`` (already in ``seen``) ends the case under test."""
        raise NotImplementedError

    def _setup(self) -> None:
        super()._setup()
        self.seen: list[events.Event] = []
        self.tamperer = self.tamper()
        self.clock.add(self.tamperer)
        self.bus.listen(self._keep)

    def _keep(self, event: events.Event) -> None:
        self.seen.append(event)
        if self.done(event):
            self.interrupt("the case under test has ended")
