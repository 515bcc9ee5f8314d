"""``agr validate`` reports every error of every file, and what used to pass but fail later."""

from __future__ import annotations

from pathlib import Path

import pytest
from world_helpers import WORKSHOP, edited

from agr.app.cli import main
from agr.worlds import paths

ARCHETYPAL = paths.worlds_root() / "scenarios" / "archetypal.yaml"


def _write(folder: Path, name: str, source: Path, *edits: tuple[str, str]) -> Path:
    path = folder / name
    path.write_text(edited(source.read_text(), list(edits)))
    return path


def _validate(capsys: pytest.CaptureFixture[str], *files: Path) -> tuple[int, list[str], str]:
    """Exit code, the ``error:`` lines (each with its hint line appended), stdout."""
    code = main(["validate", *map(str, files)])
    captured = capsys.readouterr()
    errors: list[str] = []
    for line in captured.err.splitlines():
        if line.startswith("error: "):
            errors.append(line)
        elif errors:
            errors[-1] += "\n" + line
    return code, errors, captured.out


def test_every_error_of_every_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    a = _write(
        tmp_path,
        "a.yaml",
        WORKSHOP,
        ("max_speed: 0.5", "max_speed: 0.9"),
        ("  pace: 12.5", "  pase: 12.5"),
    )
    b = _write(tmp_path, "b.yaml", WORKSHOP, ("seed: 0", "seed: -1"))
    code, errors, out = _validate(capsys, a, b, WORKSHOP)
    assert code == 2
    assert len(errors) == 3
    assert sum(str(a) in e for e in errors) == 2 and sum(str(b) in e for e in errors) == 1
    assert f"ok: {WORKSHOP}" in out


def test_the_list_is_capped(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    files = [
        _write(tmp_path, f"w{i}.yaml", WORKSHOP, ("max_speed: 0.5", "max_speed: 0.9"))
        for i in range(25)
    ]
    code, errors, _ = _validate(capsys, *files)
    assert code == 2
    assert len(errors) == 21 and errors[-1] == "error: … and 5 more"


@pytest.mark.parametrize(
    ("edit", "message", "hint"),
    [
        (("model: mobile_panda", "model: other"), "unknown robot model 'other'", "mobile_panda"),
        (("faults:\n", "faults:\n  pik: {grasp_slip: 0.1}\n"), "unknown key 'pik'", "'pick'"),
        (("faults:\n", "faults:\n  camera: {extra_delay: 1}\n"), "unknown key 'camera'", "look"),
    ],
)
def test_world_checks_a_run_would_make(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    edit: tuple[str, str],
    message: str,
    hint: str,
) -> None:
    bad = _write(tmp_path, "w.yaml", WORKSHOP, edit)
    code, errors, _ = _validate(capsys, bad)
    assert code == 2
    assert any(message in e and hint in e for e in errors), errors


def test_world_check_hints(tmp_path: Path) -> None:
    from agr.app.checks import check_world
    from agr.worlds.loader import world_from_document
    from agr.worlds.yamlio import ConfigError, load_yaml

    doc = load_yaml(_write(tmp_path, "w.yaml", WORKSHOP, ("model: mobile_panda", "model: other")))
    with pytest.raises(ConfigError) as info:
        check_world(world_from_document(doc), doc)
    assert info.value.hint == "agr.robot provides 'mobile_panda'"


def test_role_typo_hint_does_not_suggest_the_typo(tmp_path: Path) -> None:
    from agr.worlds.loader import load_world
    from agr.worlds.yamlio import ConfigError

    text = WORKSHOP.read_text()
    role = "role: right_roof"
    assert role in text
    bad = tmp_path / "w.yaml"
    bad.write_text(text.replace(role, "role: rigth_roof", 1))
    with pytest.raises(ConfigError) as info:
        load_world(bad)
    assert info.value.hint is not None
    assert "did you mean 'rigth_roof'" not in info.value.hint
    assert "'rigth_roof'" in info.value.hint and "rename one of the two" in info.value.hint


def _scenario(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    text = edited(ARCHETYPAL.read_text(), list(edits)).replace(
        "world: ../workshop.yaml", "world: workshop"
    )
    path = tmp_path / "s.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("name: bayes-rage", "name: rgae"), "planner.name: unknown planner 'rgae'"),
        (("plugin: oracle", "plugin: orcale"), "perception.plugin: unknown perception plugin"),
    ],
)
def test_scenario_plugins_are_checked_at_the_scenario_line(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    edit: tuple[str, str],
    message: str,
) -> None:
    bad = _scenario(tmp_path, edit)
    lines = bad.read_text().splitlines()
    line = next(i for i, text in enumerate(lines, 1) if edit[1] in text)
    code, errors, _ = _validate(capsys, bad)
    assert code == 2
    assert any(f"{bad}:{line}:" in e and message in e for e in errors), errors
