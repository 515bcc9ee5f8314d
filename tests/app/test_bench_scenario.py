"""``agr bench scenario``: the robot's model switch, and a real run summarised."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agr.app.bench.scenario import with_model
from agr.app.cli import main
from agr.app.commands.run import resolve
from agr.app.scenario import load_scenario


def test_the_published_model_keeps_only_accuracy_and_expertise() -> None:
    scenario = load_scenario(resolve("archetypal"))
    own = scenario.world.hotel.model
    assert own.profile == "assist" and own.timing is not None
    published = with_model(scenario, "published").world.hotel.model
    assert published.profile == "ecmr2025" and published.timing is None
    assert (published.accuracy, published.expertise) == (own.accuracy, own.expertise)
    assert published.rewards.perceive == -0.5 and published.rewards.bring_unused == 0.0
    assert with_model(scenario, "world") is scenario
    with pytest.raises(ValueError, match="published"):
        with_model(scenario, "paper")


@pytest.mark.slow
def test_one_run_is_summarised(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    args = ["bench", "scenario", "--runs", "1", "--jobs", "1", "--seed", "13", "--json"]
    assert main([*args, "--quiet", "--out", str(tmp_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert (result["runs"], result["model"]) == (1, "world")
    (run,) = result["per_run"]
    assert run["seed"] == 13 and run["completed"] and result["completed"] == 1
    assert result["mean_completion_time"] == run["completion_time"]
    assert result["mean_worker_waiting_time"] == run["worker_waiting_time"]
    wrong = 1 if run["wrong_parts_brought"] else 0
    assert result["runs_with_wrong"] == wrong
    (row,) = result["rows"]
    assert row["completed"] == 1 and row["needs_missed"] == 0
