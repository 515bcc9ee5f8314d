"""The scenario suite shipped in worlds/scenarios/suite/, and the commands over it."""

from __future__ import annotations

import dataclasses
import json
import shutil
from pathlib import Path

import pytest

from agr.app.bench.faults import CELLS
from agr.app.bench.suite import suite_files, suite_folder
from agr.app.cli import main
from agr.app.scenario import load_scenario


def test_the_suite_spans_types_missing_patterns_paces_sensors_and_faults() -> None:
    files = suite_files(suite_folder(), None)
    assert 12 <= len(files) <= 20
    scenarios = [load_scenario(f) for f in files]
    types = {s.spec.hotel_type for s in scenarios}
    assert {"A", "B"} <= types
    missing = []
    for s in scenarios:
        wanted = set(s.world.hotel.types[s.spec.hotel_type])
        missing.append(wanted - set(s.world.inventory.parts))
    assert set() in missing  # nothing missing
    assert any(len(m) == 1 for m in missing)
    assert any(len(m) >= 4 for m in missing)  # most parts
    hotel = scenarios[0].world.hotel
    shared = set.intersection(*(set(parts) for parts in hotel.types.values()))
    assert any(m and m <= shared for m in missing)  # shared parts only
    assert any(m and not m & shared for m in missing)  # type-specific only
    assert len({s.world.worker.pace for s in scenarios}) >= 3
    assert len({s.spec.perception.accuracy for s in scenarios}) >= 3
    assert any(s.spec.faults and s.world.faults.pick.grasp_slip > 0 for s in scenarios)
    deployed = load_scenario(suite_folder().parent / "archetypal.yaml").spec.planner
    for s in scenarios:  # the deployed planner, at a load-independent setting
        assert s.spec.planner.name == deployed.name
        assert s.spec.planner.simulations == deployed.simulations
        assert s.spec.planner.time_limit == 0 and s.spec.planner.charge is not None


def test_the_suite_worlds_are_the_workshop_but_for_their_one_change() -> None:
    from agr.worlds.hotel import builtin_world
    from agr.worlds.loader import load_world

    workshop = load_world(builtin_world("workshop"))
    copies = sorted((suite_folder() / "worlds").glob("*.yaml"))
    assert len(copies) == 3
    for path in copies:
        world = load_world(path)
        timing = world.hotel.model.timing
        assert timing is not None and workshop.hotel.model.timing is not None
        undone = dataclasses.replace(
            world,
            worker=dataclasses.replace(world.worker, pace=workshop.worker.pace),
            faults=workshop.faults,
            hotel=dataclasses.replace(
                world.hotel,
                model=dataclasses.replace(
                    world.hotel.model,
                    timing=dataclasses.replace(timing, pace=workshop.hotel.model.timing.pace),
                ),
            ),
        )
        assert undone == workshop, f"{path.name} drifted from workshop.yaml"
        assert world != workshop


def test_every_file_in_the_folder_is_picked_up(tmp_path: Path) -> None:
    folder = tmp_path / "suite"
    shutil.copytree(suite_folder(), folder)
    extra = folder / "zz-added.yaml"
    extra.write_text(
        (folder / "a-nothing-missing.yaml")
        .read_text()
        .replace("scenario: a-nothing-missing", "scenario: zz-added")
    )
    files = suite_files(folder, None)
    assert files[-1] == extra and len(files) == len(suite_files(suite_folder(), None)) + 1


def test_bad_suite_arguments_are_clear_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["bench", "suite", "--scenarios", "a-nothng-missing", "--out", str(tmp_path)]) == 2
    assert "error: --scenarios: no scenario 'a-nothng-missing'" in capsys.readouterr().err
    assert main(["bench", "faults", "--cells", "slip", "--out", str(tmp_path)]) == 2
    assert "error: --cells: unknown cell 'slip'" in capsys.readouterr().err


def test_the_fault_matrix_has_issue_12s_seven_cells() -> None:
    assert len(CELLS) == 7
    assert [CELLS[f"grasp slip {v}"]["pick"]["grasp_slip"] for v in ("0", "0.15", "0.30")] == [
        0.0,
        0.15,
        0.30,
    ]
    assert CELLS["path blocked 0.5"] == {"navigate": {"path_blocked": 0.5}}
    assert {s["extra_delay"] for s in CELLS["extra delay 5 s"].values()} == {5.0}
    assert CELLS["combined"] == {
        "pick": {"grasp_slip": 0.30},
        "navigate": {"path_blocked": 0.5},
        "perception": {"dropout": 0.3},
    }


@pytest.mark.slow
def test_a_suite_scenario_runs_with_its_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["bench", "suite", "--scenarios", "a-nothing-missing", "--runs", "1", "--sims", "256"]
    assert main([*args, "--quiet", "--json", "--out", str(tmp_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    (row,) = result["rows"]
    assert row["scenario_name"] == "a-nothing-missing" and row["runs"] == 1
    assert row["needs_missed"] == 0  # nothing was missing
    assert result["total"]["runs"] == 1 and result["sweep"]["failed"] == []
