"""Fixtures of the dashboard tests: the workshop world, a real recorded run, a free port.

``recorded`` runs the real scenario runner once per test session on the short
``worlds/scenarios/quick.yaml`` (rage at 2048 simulations, a fixed charge: the seed
fixes the run) and hands out its run folder; the state, replay and page tests read
that folder, so they see exactly what the runner writes. Under pytest-xdist the
workers share one recording (the first takes a lock and runs it, the others wait).
"""

from __future__ import annotations

import socket
from pathlib import Path

import pytest
from recorded_run import RecordedRun, record

from agr.worlds.hotel import builtin_world
from agr.worlds.loader import load_world
from agr.worlds.world import World


@pytest.fixture(scope="session")
def world() -> World:
    return load_world(builtin_world("workshop"))


def _shared_dir(factory: pytest.TempPathFactory) -> Path:
    base = factory.getbasetemp()
    # xdist workers get basetemp/popen-gwN; their parent is shared by the session.
    return base.parent if base.name.startswith("popen-gw") else base


@pytest.fixture(scope="session")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> RecordedRun:
    """A real run of the quick scenario, recorded once per session."""
    return record(_shared_dir(tmp_path_factory))


@pytest.fixture
def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on right now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])
