"""The command line starts fast: building the parser loads no simulator or learner."""

from __future__ import annotations

import argparse
import os
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from agr.app.cli import build_parser, main


def test_cli_start_up_imports_nothing_heavy() -> None:
    probe = (
        "import sys; from agr.app.cli import build_parser; build_parser(); "
        "print(','.join(m for m in ('pybullet', 'torch', 'viser', 'cv2', 'ompl') "
        "if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


# --- the argument layer: every command line of issue 16 ------------------------------

ROOT = Path(__file__).resolve().parents[2]

BAD_COMMAND_LINES = [
    ("demo --planning --simulations -5 --episodes 1", "--simulations: must be at least 1"),
    ("demo --planning --episodes -1", "--episodes: must be at least 1"),
    ("demo --planning --planner rgae", "did you mean 'rage'?"),
    ("run archetypal --seed -3", "--seed: must be at least 0"),
    ("run archetypal --perception orcale", "did you mean 'oracle'?"),
    ("bench speed --sims -4 --no-memory", "--sims: '-4': must be at least 1"),
    ("bench speed --accuracy 3 --no-memory", "--accuracy: must be between 0.5 and 1.0"),
    ("bench perception --scenes -1 --plugin hsv", "--scenes: must be at least 1"),
    ("bench perception --plugin hvs", "did you mean 'hsv'?"),
    ("render trees/assist.yaml --format svg --out missing/dir/x.svg", "'missing/dir' does not"),
    ("dashboard --port -1", "--port: must be between 0 and 65535"),
    ("dashboard --port 70000", "--port: must be between 0 and 65535"),
    ("dashboard --host 'not a host'", "is not an IP address or host name"),
    ("dashboard archetypal --replay .", "scenario and --replay exclude each other"),
    ("perception train --epochs -1", "--epochs: must be at least 1"),
    ("perception eval --scenes -2", "--scenes: must be at least 1"),
    ("perception train --out /no/such/dir/w.pt", "the folder '/no/such/dir' does not exist"),
    ("perception train --cache /", "is a folder; name a file in it"),
    ("perception eval --weights /no/such/w.pt", "no file '/no/such/w.pt'"),
    ("bench figure --sims 4,,16", "expected a comma-separated list"),
    ("bench figure --runs 0", "--runs: must be at least 1"),
    ("bench figure --accuracies 1.7", "--accuracies: 1.7 is outside [0.5, 1]"),
    ("bench figure --planners no-such", "unknown planner 'no-such'"),
    ("bench speed --sims 4,,16", "expected a comma-separated list"),
    ("bench scenario --runs -3", "--runs: must be at least 1"),
    ("bench speed --accuracy nan", "expected a finite number"),
    ("validate --path /no/such/folder x.yaml", "no folder '/no/such/folder'"),
    ("no-such-command", "invalid choice"),
    ("demo --planning --world /dev/zero --episodes 1", "is not a regular file"),
    ("demo --planning --world nosuch --episodes 1", "file not found"),
]


@pytest.mark.parametrize(("line", "message"), BAD_COMMAND_LINES)
def test_bad_arguments_are_one_error_line_and_status_2(
    line: str, message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(shlex.split(line)) == 2
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert lines[0].startswith("error: ") and message in lines[0], err
    assert lines[1].startswith("  hint: ") and len(lines) == 2, err


def test_bench_skills_unknown_part(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "skills", "--part", "foo"]) == 2
    err = capsys.readouterr().err
    assert "error: argument --part: unknown part 'foo'" in err
    assert "hint: parts of this world:" in err


def _subcommand_parsers() -> list[argparse.ArgumentParser]:
    top = build_parser()
    return [top, *_subcommand_parsers_of(top)]


def _subcommand_parsers_of(parser: argparse.ArgumentParser) -> list[argparse.ArgumentParser]:
    out: list[argparse.ArgumentParser] = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in dict.fromkeys(action.choices.values()):
                out.append(sub)
                out.extend(_subcommand_parsers_of(sub))
    return out


def test_every_help_lists_the_exit_codes() -> None:
    parsers = _subcommand_parsers()
    assert len(parsers) > 15  # agr, its commands, bench and perception subcommands
    for parser in parsers:
        text = parser.format_help()
        assert "exit status:" in text and "2    bad input" in text, parser.prog


def test_help_exits_0(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--help"]) == 0
    assert "141" in capsys.readouterr().out


def test_a_closed_pipe_ends_quietly() -> None:
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        done = subprocess.run(
            [sys.executable, "-m", "agr.app.cli", "render", "trees/assist.yaml", "--format", "dot"],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=60,
            cwd=ROOT,
        )
    finally:
        os.close(write_end)
    assert done.returncode == 141
    assert "Traceback" not in done.stderr and "Error" not in done.stderr


def test_a_folder_for_a_file_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", str(ROOT / "trees")]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {ROOT / 'trees'}:1:1: is a folder, not a file\n  hint: ")


def test_an_unexpected_exception_is_one_line(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    from agr.app.commands import nodes

    def broken(args: argparse.Namespace) -> int:
        raise TypeError("first line\nsecond line")

    monkeypatch.setattr(nodes, "run", broken)
    parser_code = main(["nodes"])
    err = capsys.readouterr().err
    assert parser_code == 1
    assert err.splitlines() == [
        "error: internal error: TypeError: first line",
        "  hint: this is a bug; AGR_TRACEBACK=1 shows the traceback",
    ]
