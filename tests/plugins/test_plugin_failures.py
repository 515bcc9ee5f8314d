"""A misbehaving planner plugin never stops a run: each failure is a fallback that is
logged (with the plugin's traceback) and printed, and the belief is kept.

The plugins (``tests/plugins/faulty/faulty_planners.py``) are installed the way a
third-party package is: a dist-info with entry points on the path, found by the same
lookup as the built-ins, and run through ``agr run --planner NAME`` on a short scenario.
"""

from __future__ import annotations

import json
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from agr.app.cli import main
from agr.app.events import read_events
from agr.plugins.api import PLANNER_GROUP, available
from agr.worlds.hotel import builtin_world

FAULTY = Path(__file__).parent / "faulty" / "faulty_planners.py"
PLUGINS = {
    "faulty-raises": "Raises",
    "faulty-illegal": "IllegalAction",
    "faulty-type": "WrongType",
    "faulty-belief": "NoneBelief",
    "faulty-sleeps": "Sleeps",
    "faulty-hangs": "NeverReturns",
}
SCENARIO = """scenario: faulty
world: {world}
planner: {{name: rage, simulations: 1024, time_limit: 0.2, charge: 0.5}}
perception: {{plugin: oracle}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 2
limits: {{sim_seconds: 45}}
"""


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """The faulty planners as an installed package: module + dist-info on sys.path."""
    site = tmp_path_factory.mktemp("site")
    shutil.copy(FAULTY, site / FAULTY.name)
    dist = site / "agr_faulty_planners-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: agr-faulty-planners\nVersion: 1.0\n"
    )
    lines = [f"{name} = faulty_planners:{cls}" for name, cls in PLUGINS.items()]
    (dist / "entry_points.txt").write_text("[agr.planners]\n" + "\n".join(lines) + "\n")
    sys.path.insert(0, str(site))
    try:
        yield site
    finally:
        module = sys.modules.get("faulty_planners")
        if module is not None:
            module.RELEASE.set()  # let a plan that never returned go
        sys.path.remove(str(site))


FAST = ("faulty-raises", "faulty-hangs")
"""Run by default; the other four are slow tests (each is a scenario run of ~10 s)."""


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=() if n in FAST else pytest.mark.slow) for n in PLUGINS]
)
def test_a_faulty_plugin_runs_the_scenario_to_the_end(
    name: str, installed: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert name in available(PLANNER_GROUP)
    scenario = tmp_path / "faulty.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop")))
    out = tmp_path / "run"
    code = main(["run", str(scenario), "--planner", name, "--out", str(out)])
    captured = capsys.readouterr()
    assert code in (0, 1)  # completed or not within the short limit; never a crash
    assert "Traceback" not in captured.out + captured.err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["planner"] == name and summary["decisions"] >= 5
    assert summary["fallbacks"] >= 1 and summary["belief_resets"] == 0
    assert summary["belief_updates"] >= summary["decisions"] - 2  # the belief went on
    printed = [line for line in captured.err.splitlines() if "warning:" in line]
    assert printed and all(f"'{name}'" in line for line in printed)
    events = list(read_events(out / "events.jsonl"))
    warnings = [e for e in events if e.kind == "log" and e.data.get("level") == "warning"]
    assert warnings and f"'{name}'" in warnings[0].data["message"]
    if name == "faulty-raises":
        assert "ZeroDivisionError" in warnings[0].data["traceback"]
    if name == "faulty-hangs":
        assert summary["plans_left_behind"] == 1
