"""Signals on a real run (``agr run`` in a subprocess): the run folder survives each.

SIGINT and SIGTERM end the run cleanly with a partial summary; a second SIGINT ends
it at once, still cleanly; after SIGKILL the log is valid up to its last line.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from agr.app.events import read_events
from agr.worlds.hotel import builtin_world

SCENARIO = """scenario: signals
world: {world}
tree: assist
planner: {{name: rage, simulations: 256, time_limit: 0, charge: 0.5}}
hotel_type: A
inventory: [red, purple, magenta, orange, bright_green]
seed: 3
limits: {{sim_seconds: 1200}}
"""


FAULTY = Path(__file__).parents[1] / "plugins" / "faulty" / "faulty_planners.py"


def install_hanging_planner(site: Path) -> None:
    """The test suite's never-returning planner, installed as a package is (entry point)."""
    site.mkdir()
    shutil.copy(FAULTY, site / FAULTY.name)
    dist = site / "agr_faulty_planners-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text(
        "Metadata-Version: 2.1\nName: agr-faulty-planners\nVersion: 1.0\n"
    )
    (dist / "entry_points.txt").write_text(
        "[agr.planners]\nfaulty-hangs = faulty_planners:NeverReturns\n"
    )


def start_run(
    tmp_path: Path,
    extra: tuple[str, ...] = (),
    site: Path | None = None,
    until: bytes = b'"kind": "task_started"',
) -> tuple[subprocess.Popen[str], Path]:
    scenario = tmp_path / "signals.yaml"
    scenario.write_text(SCENARIO.format(world=builtin_world("workshop")))
    out = tmp_path / "run"
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    if site is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(site), env.get("PYTHONPATH", "")])
    proc = subprocess.Popen(
        [sys.executable, "-m", "agr.app.cli", "run", str(scenario), "--out", str(out), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    log = out / "events.jsonl"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:  # wait until the robot is at work
        if log.exists() and until in log.read_bytes():
            return proc, out
        if proc.poll() is not None:
            break
        time.sleep(0.2)
    proc.kill()
    raise AssertionError(f"the run did not start: {proc.communicate()[1][-2000:]}")


def finish(proc: subprocess.Popen[str], timeout: float = 60) -> tuple[int, str, str]:
    stdout, stderr = proc.communicate(timeout=timeout)
    return proc.returncode, stdout, stderr


def every_line_parses(log: Path) -> list[dict[str, object]]:
    lines = log.read_text(encoding="utf-8").splitlines()
    assert lines
    return [json.loads(line) for line in lines]


def assert_interrupted_folder(out: Path, signame: str, decisions: int = 1) -> dict[str, object]:
    lines = every_line_parses(out / "events.jsonl")
    assert lines[-1]["kind"] == "run_finished"
    assert any(
        e["kind"] == "log" and str(e["message"]).startswith("interrupted at t = ") for e in lines
    )
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True and summary["ended"] == "interrupted"
    assert str(summary["interrupted_by"]).startswith(signame) or signame in str(
        summary["interrupted_by"]
    )
    assert summary["decisions"] >= decisions
    return summary


@pytest.mark.parametrize(("sig", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_signal_ends_the_run_cleanly_with_a_partial_summary(
    tmp_path: Path, sig: signal.Signals, code: int
) -> None:
    proc, out = start_run(tmp_path)
    proc.send_signal(sig)
    returncode, stdout, stderr = finish(proc)
    assert returncode == code, stderr[-2000:]
    assert "interrupted at t = " in stderr
    assert "Traceback" not in stderr and "terminate called" not in stderr
    assert "interrupted by" in stdout  # the summary is printed as after any run
    assert_interrupted_folder(out, sig.name)
    assert (out / "timeline.png").exists()


def test_a_second_sigint_ends_the_run_at_once_and_still_cleanly(tmp_path: Path) -> None:
    proc, out = start_run(tmp_path)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    returncode, _, stderr = finish(proc, timeout=30)
    assert returncode == 130, stderr[-2000:]
    assert "Traceback" not in stderr and "terminate called" not in stderr
    assert "interrupted at t = " in stderr
    assert_interrupted_folder(out, "SIGINT", decisions=0)


def test_after_sigkill_the_log_is_valid_up_to_its_last_line(tmp_path: Path) -> None:
    proc, out = start_run(tmp_path)
    time.sleep(1.0)
    proc.kill()
    finish(proc)
    log = out / "events.jsonl"
    data = log.read_bytes()
    lines = every_line_parses(log)
    assert data.endswith(b"\n")  # every event written is a whole line (one write each)
    assert any(e["kind"] == "decision" for e in lines)  # flushed per event, not per 8 KiB
    # a reader skips a torn last line, with a warning
    with log.open("ab") as f:
        f.write(b'{"kind": "poses", "t": 12.5, "bodi')
    warnings: list[str] = []
    events = read_events(log, warn=warnings.append)
    assert len(events) == len(lines)
    assert len(warnings) == 1 and "cut short" in warnings[0]


@pytest.mark.slow
def test_sigint_ends_a_run_whose_planner_never_returns(tmp_path: Path) -> None:
    """A plugin thread stuck in plan() holds neither the run nor the process's exit."""
    site = tmp_path / "site"
    install_hanging_planner(site)
    proc, out = start_run(tmp_path, ("--planner", "faulty-hangs"), site, b'"kind": "tree"')
    time.sleep(2.0)  # the first plan hangs for good on its thread
    proc.send_signal(signal.SIGINT)
    returncode, _, stderr = finish(proc, timeout=60)
    assert returncode == 130, stderr[-2000:]
    assert "Traceback" not in stderr and "terminate called" not in stderr
    assert "interrupted at t = " in stderr
    assert_interrupted_folder(out, "SIGINT", decisions=0)
