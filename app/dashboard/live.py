"""Live runs for the dashboard: the scenario runner on a thread, again after each restart.

:class:`LiveRuns` runs a scenario on its own thread and, whenever the page asks for a
restart — while a run goes on (the run stops at its next step and writes its folder)
or after it ended — runs it again with the page's next-run settings. Every run gets a
fresh folder (:func:`agr.app.runner.fresh_dir`), so no log is ever overwritten, and
each run removes its own log listener from the shared bus when it ends.

A failing run is reported (its log has the error, the console gets one line, the page
shows it in red through the bus) and the loop waits for a restart instead of dying.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable
from pathlib import Path

from agr.app.control import RunControl
from agr.app.events import EventBus
from agr.app.runner import fresh_dir, new_run_dir, run_scenario


class LiveRuns:
    """The runs of one dashboard session; :meth:`start` once, :meth:`stop` at the end."""

    def __init__(
        self,
        scenario: Path,
        name: str,
        bus: EventBus,
        control: RunControl,
        out: Path | None = None,
        say: Callable[[str], None] | None = None,
    ) -> None:
        self.scenario = scenario
        self.name = name
        self.bus = bus
        self.control = control
        self.out = out
        self.say = say or (lambda line: print(line, file=sys.stderr, flush=True))
        self.folders: list[Path] = []
        """Every run's folder, in order (the current run's last)."""
        self.failures: list[str] = []
        self.finished = 0
        self._thread = threading.Thread(target=self._runs, name="agr-runner", daemon=True)

    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout: float = 30.0) -> None:
        """Stop the current run (it still writes its folder) and the loop."""
        self.control.stop()
        self._thread.join(timeout)

    @property
    def alive(self) -> bool:
        return self._thread.is_alive()

    def _folder(self) -> Path:
        if self.out is None:
            return new_run_dir(self.name)
        return fresh_dir(self.out)  # DIR, then DIR-2, DIR-3 … on restarts

    def _runs(self) -> None:
        while not self.control.stopping:
            folder = self._folder()
            self.folders.append(folder)
            self.say(f"run folder: {folder}")
            try:
                run_scenario(self.scenario, bus=self.bus, control=self.control, out_dir=folder)
            except Exception as exc:  # the run's log has it; the page shows it
                self.failures.append(str(exc))
                self.say(f"error: the run failed: {exc}")
            self.finished += 1
            if self.control.take_restart():
                continue
            if not self.control.wait_for_restart():
                return
