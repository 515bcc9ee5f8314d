"""``agr demo`` plays episodes and prints every decision."""

from __future__ import annotations

import pytest

from agr.app.cli import main


def test_demo_prints_decisions_and_returns(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(["demo", "--planning", "--episodes", "1", "--simulations", "256", "--seed", "3"]) == 0
    )
    out = capsys.readouterr().out
    assert "episode 1: the worker builds type" in out
    assert "t=  0" in out and "discounted return" in out


def test_demo_with_unknown_planner_is_a_located_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["demo", "--planning", "--planner", "ragee", "--episodes", "1"]) == 2
    assert "unknown planner 'ragee'" in capsys.readouterr().err


def test_the_demo_runs_the_scenarios_own_planner() -> None:
    """`make demo` runs the archetypal scenario as its file says: the planning mode's
    default planner (rage) is no override of the scenario's."""
    from agr.app.cli import build_parser

    assert build_parser().parse_args(["demo"]).planner is None
    assert build_parser().parse_args(["demo", "--planner", "pomcp"]).planner == "pomcp"
