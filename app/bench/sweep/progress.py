"""Progress of a sweep: a bar on a terminal, a plain line per item otherwise.

On a terminal (stderr is a TTY) one line is redrawn in place: items done / total,
failed, rate and ETA. In a log (CI, ``nohup``, a pipe) every finished item prints one
line with the same figures, so the log says what ran and how fast.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

from .items import Outcome


def _duration(seconds: float) -> str:
    seconds = max(0.0, seconds)
    if seconds < 60:
        return f"{seconds:.0f}s"
    if seconds < 3600:
        return f"{seconds // 60:.0f}m{seconds % 60:02.0f}s"
    return f"{seconds // 3600:.0f}h{seconds % 3600 // 60:02.0f}m"


class Progress:
    """Counts finished items and reports them on ``stream`` (stderr by default)."""

    def __init__(
        self,
        total: int,
        already: int = 0,
        *,
        label: str = "sweep",
        quiet: bool = False,
        stream: TextIO | None = None,
        tty: bool | None = None,
    ) -> None:
        self.total = total
        self.done = already
        self.failed = 0
        self.label = label
        self.quiet = quiet
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty() if tty is None else tty
        self._already = already
        self._started = time.monotonic()

    def line(self) -> str:
        ran = self.done - self._already
        elapsed = time.monotonic() - self._started
        rate = ran / elapsed if elapsed > 0 else 0.0
        left = self.total - self.done
        eta = _duration(left / rate) if rate > 0 else "?"
        failed = f", {self.failed} failed" if self.failed else ""
        return (
            f"{self.label}: {self.done}/{self.total} items{failed}, "
            f"{rate * 60:.1f}/min, elapsed {_duration(elapsed)}, ETA {eta}"
        )

    def start(self) -> None:
        if self.quiet:
            return
        if self.tty:
            self._draw()
        else:
            print(
                f"{self.label}: {self.total} items, {self._already} already done",
                file=self.stream,
                flush=True,
            )

    def item(self, outcome: Outcome) -> None:
        """One more item finished (or failed)."""
        self.done += 1
        if not outcome.ok:
            self.failed += 1
        if self.quiet:
            return
        if self.tty:
            self._draw()
            if self.done >= self.total:
                self.stream.write("\n")
                self.stream.flush()
        else:
            status = "ok" if outcome.ok else f"FAILED ({outcome.error})"
            print(
                f"{self.line()} | {outcome.key} {status} in {outcome.seconds:.1f}s",
                file=self.stream,
                flush=True,
            )

    def note(self, message: str) -> None:
        """A message between progress updates (a retry, a timeout)."""
        if self.quiet:
            return
        if self.tty:
            self.stream.write("\r\033[K")
        print(message, file=self.stream, flush=True)
        if self.tty:
            self._draw()

    def _draw(self) -> None:
        width = 24
        filled = int(width * self.done / max(self.total, 1))
        bar = "#" * filled + "." * (width - filled)
        self.stream.write(f"\r\033[K[{bar}] {self.line()}")
        self.stream.flush()
