"""``agr bench suite --native``: the suite's situations as native model episodes."""

from __future__ import annotations

import json

import pytest

from agr.app.cli import main


def test_native_suite_rows_carry_the_omniscient_reference(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["bench", "suite", "--native", "--json", "--runs", "2", "--sims", "32"]
    args += ["--scenarios", "a-nothing-missing,archetypal-sensor-0.8"]
    assert main([*args, "--planners", "bayes-rage,omniscient"]) == 0
    result = json.loads(capsys.readouterr().out)
    rows = {(r["scenario_name"], r["planner"]): r for r in result["rows"]}
    assert set(rows) == {
        (s, p)
        for s in ("a-nothing-missing", "archetypal-sensor-0.8")
        for p in ("bayes-rage", "omniscient")
    }
    reference = rows[("archetypal-sensor-0.8", "omniscient")]
    # the omniscient robot brings yellow and dark green, nothing else, in both runs
    assert reference["runs"] == 2 and reference["completed"] == 2
    assert reference["redundant_deliveries"] == reference["wrong_deliveries"] == 0
    assert rows[("a-nothing-missing", "omniscient")]["mean_waiting"] == 0.0
    for r in rows.values():
        assert (
            r["omniscient_mean_waiting"] == rows[(r["scenario_name"], "omniscient")]["mean_waiting"]
        )


def test_a_planner_without_a_native_loop_is_a_clear_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["bench", "suite", "--native", "--scenarios", "a-nothing-missing"]
    assert main([*args, "--planners", "pomcp"]) == 2
    err = capsys.readouterr().err
    assert "error: --native: no native loop for planner 'pomcp'" in err
