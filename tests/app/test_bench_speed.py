"""``agr bench speed`` prints figures for every world, planner, budget and thread count."""

from __future__ import annotations

import json

import pytest

from agr.app.cli import main


def test_speed_json(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["bench", "speed", "--sims", "64,128", "--threads", "1,2", "--decisions", "4"]
    code = main([*args, "--memory-sims", "256", "--json"])
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    rows = {(r["world"], r["planner"], r["simulations"], r["threads"]) for r in result["rows"]}
    assert rows == {
        (w, p, s, t)
        for w in ("small_hotel", "workshop")
        for p in ("pomcp", "rage")
        for s in (64, 128)
        for t in (1, 2)
    }
    for row in result["rows"]:
        assert row["simulations_per_second"] > 1000 and row["decisions"] == 4
        assert row["simulations_per_cpu_second"] > 0 and 0 <= row["reused_fraction"] < 1
        assert row["speedup"] > 0 and (row["threads"] > 1 or row["speedup"] == 1.0)
        assert max(row["latency_ms_mean"], row["latency_ms_p95"]) <= row["latency_ms_max"]
        assert row["latency_ms_max"] > 0 and row["update_ms_max"] > 0  # updates were timed
    assert set(result["peak_memory_mb"]) == {
        f"{w}/{p}" for w in ("small_hotel", "workshop") for p in ("pomcp", "rage")
    }
    for figures in result["peak_memory_mb"].values():
        assert 0 < figures["baseline_mb"] <= figures["peak_mb"] < 1024


def test_speed_table_of_any_plugin_and_rocksample(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["bench", "speed", "--sims", "32", "--decisions", "2", "--threads", "1", "--no-memory"]
    assert main([*args, "--world", "workshop", "--planner", "omniscient"]) == 0
    assert main([*args, "--world", "rocksample"]) == 0
    text = capsys.readouterr().out
    assert "sims/s" in text and "omniscient" in text and "rocksample" in text


@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [
        ("--world", "nowhere", "no world file"),
        ("--planner", "nosuch", "nosuch"),
        ("--threads", "x", "--threads"),
        ("--sims", "0", "--sims"),
    ],
)
def test_bad_arguments_are_one_error_line(
    capsys: pytest.CaptureFixture[str], flag: str, value: str, message: str
) -> None:
    code = main(["bench", "speed", "--decisions", "1", "--no-memory", flag, value])
    assert code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err and "Traceback" not in err


def test_every_thread_count_plans_along_the_first_counts_episode() -> None:
    """The speed-up compares equal work: a decision from the prior costs about twice a
    later one, so the rows of other thread counts take the first row's actions."""
    from agr.app.bench.speed import measure
    from agr.plugins.pomdp import deployed_problem

    problem = deployed_problem("workshop")
    first, actions = measure(problem, "rage", 64, 1, 12, seed=3)
    row, replayed = measure(problem, "rage", 64, 2, 12, seed=3, script=actions)
    assert replayed == actions and first["decisions"] == row["decisions"] == 12
    # a script the planner would not choose is followed all the same
    looks = [0] * 12
    assert measure(problem, "rage", 64, 2, 12, seed=3, script=looks)[1] == looks
