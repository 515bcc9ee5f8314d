"""The test plugin package: planners installed the way a third-party package is."""

from __future__ import annotations

import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

FAULTY = Path(__file__).parent / "faulty" / "faulty_planners.py"
PLUGINS = {
    "faulty-raises": "Raises",
    "faulty-illegal": "IllegalAction",
    "faulty-type": "WrongType",
    "faulty-belief": "NoneBelief",
    "faulty-sleeps": "Sleeps",
    "faulty-hangs": "NeverReturns",
}
"""The misbehaving planners, by entry-point name."""
OTHERS = {"peeking": "Peeking"}


@pytest.fixture(scope="session")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """The faulty planners as an installed package: module + dist-info on sys.path."""
    site = tmp_path_factory.mktemp("site")
    shutil.copy(FAULTY, site / FAULTY.name)
    dist = site / "agr_faulty_planners-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: agr-faulty-planners\nVersion: 1.0\n"
    )
    entries = {**PLUGINS, **OTHERS}
    lines = [f"{name} = faulty_planners:{cls}" for name, cls in entries.items()]
    (dist / "entry_points.txt").write_text("[agr.planners]\n" + "\n".join(lines) + "\n")
    sys.path.insert(0, str(site))
    try:
        yield site
    finally:
        module = sys.modules.get("faulty_planners")
        if module is not None:
            module.RELEASE.set()  # let a plan that never returned go
        sys.path.remove(str(site))
