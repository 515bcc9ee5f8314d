"""``agr bench skills`` runs a real bring task and reports its figures."""

from __future__ import annotations

import argparse
import json

from agr.app.bench import skills


def test_bench_reports_one_bring_task() -> None:
    parser = argparse.ArgumentParser()
    skills.add_arguments(parser)
    args = parser.parse_args(["--part", "yellow", "--settle", "0.5"])
    result = skills.run(args)
    json.dumps(result)  # serialisable as `--json` prints it
    (task,) = result["tasks"]
    assert task["succeeded"] and result["succeeded"] == 1
    assert [s["skill"] for s in task["skills"]] == ["navigate", "pick", "navigate", "place"]
    assert abs(sum(s["duration_s"] for s in task["skills"]) - task["sim_s"]) < 0.1
    assert result["real_time_factor"] > 0 and result["cores"] == 1
    text = skills.render(result)
    assert "bring yellow" in text and "real-time factor" in text
