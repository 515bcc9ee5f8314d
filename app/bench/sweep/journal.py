"""``chunks.jsonl``: the journal of a sweep's finished items, the basis of resuming.

Every outcome is appended as one JSON line and flushed as soon as it arrives, so an
interrupted sweep (Ctrl-C, a killed driver, a lost cluster) loses at most the items
in flight. Started again with the same flags and ``--resume``, a sweep skips the
items whose key has a successful line and runs the rest; failed items run again.
A line cut short by the interruption is dropped (and the file rewritten without it).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import IO

from .items import Outcome

JOURNAL = "chunks.jsonl"


class Journal:
    """The journal in a sweep's output folder."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / JOURNAL
        self._sink: IO[str] | None = None

    def load(self) -> dict[str, Outcome]:
        """Successful outcomes of earlier invocations, by key (the last line wins).

        Rewrites the file with only the lines it could read, so that a torn last line
        is not followed by a new one.
        """
        done: dict[str, Outcome] = {}
        kept: list[str] = []
        if not self.path.exists():
            return done
        for line in self.path.read_text().splitlines():
            try:
                outcome = Outcome.from_json(json.loads(line))
            except (json.JSONDecodeError, KeyError, TypeError, AttributeError):
                continue  # torn by an interruption, or an older format: the item runs again
            kept.append(line)
            if outcome.ok:
                done[outcome.key] = outcome
            else:
                done.pop(outcome.key, None)
        self.path.write_text("".join(f"{line}\n" for line in kept))
        return done

    def clear(self) -> None:
        """Start afresh (a sweep without ``--resume``)."""
        self.path.unlink(missing_ok=True)

    def append(self, outcome: Outcome) -> None:
        if self._sink is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._sink = self.path.open("a")
        self._sink.write(json.dumps(outcome.to_json(), sort_keys=True) + "\n")
        self._sink.flush()

    def close(self) -> None:
        if self._sink is not None:
            self._sink.close()
            self._sink = None
