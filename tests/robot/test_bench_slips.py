"""``agr bench slips``: one slipped box and one box stood on the floor, through the CLI."""

from __future__ import annotations

import json

import pytest

from agr.app.cli import main


@pytest.mark.slow
@pytest.mark.parametrize("floor", [False, True])
def test_the_box_lands_or_stands_is_picked_up_again_and_delivered(
    capsys: pytest.CaptureFixture[str], floor: bool
) -> None:
    args = ["bench", "slips", "--seeds", "1", "--part", "dark_green", "--json"]
    assert main(args + (["--floor"] if floor else [])) == 0
    result = json.loads(capsys.readouterr().out)
    (slip,) = result["slips"]
    assert slip["slipped"] and slip["landing"] == ("floor" if floor else "deck")
    assert slip["repicked"] and slip["delivered"], slip["detail"]
    landing = "floor, upright" if floor else "deck, upright"
    assert result["table"] == [{"landing": landing, "boxes": 1, "repicked": 1, "delivered": 1}]
