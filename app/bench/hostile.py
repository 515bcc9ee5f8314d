"""``agr bench hostile``: how fast and in how much memory hostile files are refused.

Each hostile file (an alias bomb, "billion laughs", a recursive anchor, ``/dev/zero``, a
FIFO, a folder, a 1 GB file named directly and as an include, ``/proc/self/environ`` as
an include, random bytes, deep nesting, a huge value, a huge integer, a large but legal
file) is written to a temporary folder (the bytes are seeded: the same every run) and
checked by ``agr validate`` in a fresh process. The figures are that process's wall time
(start-up included) and peak resident memory; the targets are 2 s and 500 MB a file,
and exit status 2 with a located ``error:`` line.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import random
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from agr.app.bench._table import render_table
from agr.app.commands import args as arg

NAME = "hostile"
HELP = "hostile YAML files: seconds and peak memory until agr validate refuses each"

TARGET_SECONDS = 2.0
TARGET_MB = 500.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--timeout",
        type=arg.positive_float,
        default=30.0,
        help="seconds before a file counts as hung",
    )


def _alias_bomb(folder: Path) -> Path:
    lines = ["a0: &a0 [" + ", ".join(["x"] * 10) + "]"]
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 11)]
    return _write(folder / "alias-bomb.yaml", "\n".join(lines) + "\n")


def _laughs(folder: Path) -> Path:
    text = 'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n'
    for prev, name in zip("abcdefgh", "bcdefghi", strict=True):
        text += f"{name}: &{name} [" + ",".join([f"*{prev}"] * 9) + "]\n"
    return _write(folder / "billion-laughs.yaml", text)


def _big(folder: Path) -> Path:
    path = folder / "huge.yaml"
    with path.open("wb") as handle:
        handle.truncate(1 << 30)  # 1 GB, sparse: no disk is used
    return path


def _include(folder: Path, target: str, name: str) -> Path:
    return _write(folder / name, f"tree: t\nroot:\n  include: {target}\n")


def _fifo(folder: Path) -> Path:
    path = folder / "fifo.yaml"
    os.mkfifo(path)
    return path


def _random_bytes(folder: Path) -> Path:
    path = folder / "random.yaml"
    path.write_bytes(random.Random(16).randbytes(65536))
    return path


def _wide(folder: Path) -> Path:
    return _write(folder / "wide.yaml", "".join(f"k{i}: {i}\n" for i in range(60_000)))


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


CASES: dict[str, Callable[[Path], Path]] = {
    "alias bomb (10^10 values)": _alias_bomb,
    "billion laughs": _laughs,
    "recursive anchor": lambda d: _write(d / "recursive.yaml", "a: &a\n  - *a\n"),
    "/dev/zero": lambda d: Path("/dev/zero"),
    "a FIFO": _fifo,
    "a folder": lambda d: d,
    "1 GB file": _big,
    "include of a 1 GB file": lambda d: (_big(d), _include(d, "huge.yaml", "inc-big.yaml"))[1],
    "include of /proc/self/environ": lambda d: _include(d, "/proc/self/environ", "inc-proc.yaml"),
    "include of /dev/zero": lambda d: _include(d, "/dev/zero", "inc-zero.yaml"),
    "64 KiB of random bytes": _random_bytes,
    "nesting 100 000 deep": lambda d: _write(d / "deep.yaml", "a: " + "[" * 100_000 + "\n"),
    "a 1 MB value": lambda d: _write(d / "long.yaml", "a: " + "x" * 1_000_000 + "\n"),
    "a 5 000-digit integer": lambda d: _write(d / "int.yaml", "a: " + "9" * 5000 + "\n"),
    "60 000 keys (legal YAML)": _wide,
}


def _in_process(path: Path) -> float:
    """Seconds ``validate_file`` takes in this process (no interpreter start-up)."""
    from agr.app.commands.validate import validate_file
    from agr.worlds.yamlio import ConfigError

    started = time.perf_counter()
    with contextlib.suppress(ConfigError):
        validate_file(str(path))
    return time.perf_counter() - started


def _measure(path: Path, timeout: float) -> dict[str, Any]:
    command = [sys.executable, "-m", "agr.app.cli", "validate", str(path)]
    started = time.perf_counter()
    process = subprocess.Popen(
        command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True
    )
    deadline = started + timeout
    while True:
        pid, status, usage = os.wait4(process.pid, os.WNOHANG)
        if pid:
            break
        if time.perf_counter() > deadline:
            process.kill()
            pid, status, usage = os.wait4(process.pid, 0)
            break
        time.sleep(0.01)
    seconds = time.perf_counter() - started
    assert process.stderr is not None
    first = (process.stderr.read().splitlines() or [""])[0]
    process.stderr.close()
    code = os.waitstatus_to_exitcode(status)
    return {
        "seconds": round(seconds, 3),
        "validate_seconds": round(_in_process(path), 4) if code == 2 else None,
        "peak_mb": round(usage.ru_maxrss / 1024, 1),
        "exit": code,
        "hung": seconds >= timeout,
        "message": first.replace(str(path), "FILE")[:90],
    }


def run(args: argparse.Namespace) -> dict[str, Any]:
    files: dict[str, dict[str, Any]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (name, make) in enumerate(CASES.items()):
            folder = Path(tmp) / f"case{i}"
            folder.mkdir()
            files[name] = _measure(make(folder), float(args.timeout))
        trees = Path(__file__).resolve().parents[2] / "trees"
        shipped = trees / "tasks" / "observe_workspace.yaml"
        baseline = _measure(shipped, float(args.timeout)) if shipped.is_file() else None
    worst_s = max(f["seconds"] for f in files.values())
    worst_mb = max(f["peak_mb"] for f in files.values())
    worst_validate = max(f["validate_seconds"] or 0.0 for f in files.values())
    return {
        "files": files,
        "baseline": baseline,
        "max_seconds": worst_s,
        "max_peak_mb": worst_mb,
        "max_validate_seconds": worst_validate,
        "all_refused_with_status_2": all(f["exit"] == 2 for f in files.values()),
        "targets": {"seconds": TARGET_SECONDS, "peak_mb": TARGET_MB},
        "meets_targets": worst_s <= TARGET_SECONDS and worst_mb <= TARGET_MB,
    }


def render(result: dict[str, Any]) -> str:
    rows = [
        [
            name,
            f"{f['seconds']:.2f}",
            f"{f['peak_mb']:.0f}",
            f"{1000 * f['validate_seconds']:.1f}" if f["validate_seconds"] is not None else "-",
            str(f["exit"]),
            f["message"],
        ]
        for name, f in result["files"].items()
    ]
    header = ["file", "process s", "peak MB", "validate ms", "exit", "first line"]
    table = render_table(header, rows)
    verdict = "meets" if result["meets_targets"] else "MISSES"
    base = result.get("baseline")
    start = (
        f"\nbaseline: a valid shipped tree takes {base['seconds']:.2f} s, {base['peak_mb']:.0f} MB"
        " (interpreter start-up and imports)"
        if base
        else ""
    )
    return (
        f"{table}\n\nworst: {result['max_seconds']:.2f} s, {result['max_peak_mb']:.0f} MB "
        f"({verdict} the targets of {TARGET_SECONDS:.0f} s and {TARGET_MB:.0f} MB a file); "
        f"validation alone at most {1000 * result['max_validate_seconds']:.0f} ms"
        f"{start}"
    )
