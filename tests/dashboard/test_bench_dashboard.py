"""``agr bench dashboard``: its arguments and its table (the bench itself runs the real
scenario twice per pair with Chromium attached, too long for a test)."""

from __future__ import annotations

import pytest

from agr.app.bench import dashboard as bench
from agr.app.cli import main


def test_bad_arguments_are_one_error_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "dashboard", "--pairs", "0"]) == 2
    assert "--pairs 0" in capsys.readouterr().err
    assert main(["bench", "dashboard", "--scenario", "/nonexistent.yaml"]) == 2
    assert "no such scenario file" in capsys.readouterr().err


def test_the_table_gives_the_ratio_and_where_the_cpu_went() -> None:
    result = {
        "pairs": 2,
        "headless_rtf": [10.0, 12.0],
        "dashboard_rtf": [9.0, 10.0],
        "headless_median": 11.0,
        "dashboard_median": 9.5,
        "ratio": 9.5 / 11.0,
        "page_speed_median": 9.8,
        "browser_cpu_per_s": [0.4, 0.5],
        "update_thread_cpu_share": [0.02, 0.03],
        "load_average": [3.0, 2.5, 2.0],
    }
    text = bench.render(result)
    assert "10.0x" in text and "9.0x" in text and "ratio 0.86 (target >= 0.8)" in text
    assert "the browser 0.45 of a core" in text and "update thread 0.025" in text
    assert "load average at the end 3.0, 2.5, 2.0" in text
