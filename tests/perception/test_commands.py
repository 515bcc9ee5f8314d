"""``agr perception eval`` and ``agr bench perception`` on the command line."""

from __future__ import annotations

import json

import pytest

from agr.app.cli import main


def test_eval_prints_json(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(
        [
            "perception",
            "eval",
            "--plugin",
            "oracle",
            "--plugin",
            "hsv",
            "--scenes",
            "2",
            "--condition-scenes",
            "1",
            "--no-write",
            "--json",
        ]
    )
    assert code == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result["plugins"]) == {"oracle", "hsv"}
    hsv = result["plugins"]["hsv"]
    assert set(hsv["splits"]) == {"heldout", "nominal", "dim", "coloured", "clutter"}
    assert 0.5 <= hsv["alpha"] <= 0.999
    assert "bright_green" in hsv["splits"]["heldout"]["parts"]


def test_eval_readable_report(capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(
            [
                "perception",
                "eval",
                "--plugin",
                "cnn",
                "--scenes",
                "1",
                "--condition-scenes",
                "1",
                "--no-write",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "cnn: observation accuracy" in out and "calibrated α" in out


def test_unknown_plugin_is_a_located_error(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["perception", "eval", "--plugin", "hvs", "--scenes", "1", "--no-write"])
    assert code == 2
    assert "did you mean 'hsv'" in capsys.readouterr().err


def test_bench_reports_ms_per_frame(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "perception", "--scenes", "1", "--repeat", "1", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    for name in ("cnn", "hsv"):
        assert result["plugins"][name]["per_frame"]["median_ms"] > 0
    assert result["threads"] == 1
