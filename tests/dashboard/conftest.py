"""Fixtures of the dashboard tests: the workshop world, a real recorded run, a free port.

``recorded`` runs the real scenario runner once per test session on the short
``worlds/scenarios/quick.yaml`` (rage at 2048 simulations, a fixed charge: the seed
fixes the run) and hands out its run folder; the state, replay and page tests read
that folder, so they see exactly what the runner writes. Under pytest-xdist the
workers share one recording (the first takes a lock and runs it, the others wait).
"""

from __future__ import annotations

import fcntl
import json
import socket
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

from agr.app.events import Event, read_log
from agr.worlds.hotel import builtin_world
from agr.worlds.loader import load_world
from agr.worlds.world import World

QUICK = Path(__file__).resolve().parents[2] / "worlds" / "scenarios" / "quick.yaml"


@dataclass(frozen=True)
class RecordedRun:
    """The folder of one real run of the quick scenario and what it holds."""

    run_dir: Path
    events: list[Event]
    summary: dict[str, Any]

    def first(self, kind: type[Event]) -> Any:
        return next(e for e in self.events if isinstance(e, kind))

    def all(self, kind: type[Event]) -> list[Any]:
        return [e for e in self.events if isinstance(e, kind)]


@pytest.fixture(scope="session")
def world() -> World:
    return load_world(builtin_world("workshop"))


def _shared_dir(factory: pytest.TempPathFactory) -> Path:
    base = factory.getbasetemp()
    # xdist workers get basetemp/popen-gwN; their parent is shared by the session.
    return base.parent if base.name.startswith("popen-gw") else base


@pytest.fixture(scope="session")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Iterator[RecordedRun]:
    """A real run of the quick scenario, recorded once per session."""
    from agr.app.runner import run_scenario

    shared = _shared_dir(tmp_path_factory)
    run_dir = shared / "quick-run"
    with (shared / "quick-run.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (run_dir / "summary.json").is_file():
            run_scenario(QUICK, out_dir=run_dir)
        fcntl.flock(lock, fcntl.LOCK_UN)
    log = read_log(run_dir / "events.jsonl")
    assert not log.problems, log.problems[:3]
    summary = json.loads((run_dir / "summary.json").read_text())
    yield RecordedRun(run_dir, log.events, summary)


@pytest.fixture
def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])
