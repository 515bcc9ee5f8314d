"""``agr bench hostile``: every hostile file is refused with status 2 and a located error."""

from __future__ import annotations

import json

import pytest

from agr.app.cli import main


@pytest.mark.slow
def test_every_hostile_file_is_refused(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "hostile", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["all_refused_with_status_2"]
    for name, row in result["files"].items():
        assert row["exit"] == 2 and not row["hung"], name
        assert row["message"].startswith("error: "), name
        assert ":" in row["message"].removeprefix("error: "), name  # file:line
    assert result["baseline"]["exit"] == 0
