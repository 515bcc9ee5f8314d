"""Accepted mutants run: a file that validates starts a run that reaches its first decision.

"The run trusts validation": for one accepted, meaningfully changed mutant of the
shipped world, tree and scenario each (drawn from a seeded generator, the same every
run), a short run in a subprocess (60 s limit) must end without a traceback, with
status 0 or 1 (completed or not in the short time), and log at least one decision.
"""

from __future__ import annotations

import random
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from mutants import SEEDS, SPECIAL_VALUES, Edit, mutate
from test_fuzz_validate import Layout

from agr.app.commands.validate import validate_file
from agr.worlds import paths
from agr.worlds.yamlio import ConfigError, parse_yaml

pytestmark = pytest.mark.slow

KINDS = ["delete", "value", "number", "duplicate", "swap", "misspell"]


def _accepted_mutant(name: str, target: Path, rng: random.Random) -> bytes:
    """The first mutant of ``name`` that validates and changes the parsed data."""
    text = SEEDS[name].read_text()
    original = parse_yaml(text).data
    for _ in range(2000):
        value = rng.choice(SPECIAL_VALUES) if rng.random() < 0.5 else str(rng.randint(-5, 50))
        edit = Edit(rng.choice(KINDS), rng.randrange(10_000), value)
        data = mutate(text, [edit])
        target.write_bytes(data)
        try:
            validate_file(str(target))
        except ConfigError:
            continue
        if parse_yaml(data.decode()).data != original:
            return data
    raise AssertionError(f"no accepted mutant of {name} in 2000 tries")


def _run_scenario(layout: Layout, data: dict[str, object], out: Path) -> subprocess.Popen[str]:
    data = dict(data)
    data["limits"] = {"sim_seconds": 3}  # the first decision comes within a second
    file = layout.worlds / "scenarios" / f"run-{out.name}.yaml"
    file.write_text(yaml.safe_dump(data))
    validate_file(str(file))
    command = [sys.executable, "-m", "agr.app.cli", "run", str(file), "--out", str(out)]
    command += ["--quiet", "--path", str(layout.worlds), "--path", str(layout.trees)]
    return subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def test_accepted_mutants_reach_their_first_decision(tmp_path: Path) -> None:
    saved = paths.declared_folders()
    layout = Layout(tmp_path / "project")
    paths.declare_folders([layout.worlds, layout.trees])
    try:
        rng = random.Random(16)
        scenario = yaml.safe_load(SEEDS["scenarios/archetypal.yaml"].read_text())
        runs: dict[str, dict[str, object]] = {}
        # The world: a mutant in the scenario's world.
        world = layout.place("workshop.yaml", SEEDS["workshop.yaml"])
        world.write_bytes(_accepted_mutant("workshop.yaml", world, rng))
        runs["world"] = {**scenario, "world": str(world)}
        # The tree: a mutant of the assistant's tree.
        tree = layout.place("trees/assist.yaml", SEEDS["trees/assist.yaml"])
        tree.write_bytes(_accepted_mutant("trees/assist.yaml", tree, rng))
        runs["tree"] = {**scenario, "world": "workshop", "tree": str(tree)}
        # The scenario itself.
        mutant = layout.place("scenarios/archetypal.yaml", SEEDS["scenarios/archetypal.yaml"])
        accepted = _accepted_mutant("scenarios/archetypal.yaml", mutant, rng)
        runs["scenario"] = yaml.safe_load(accepted.decode())
        for kind, data in runs.items():  # one at a time: each gets its own 60 s
            process = _run_scenario(layout, data, tmp_path / kind)
            try:
                _, err = process.communicate(timeout=60)
            except subprocess.TimeoutExpired:
                process.kill()
                process.communicate()
                raise AssertionError(f"the {kind} mutant's run took more than 60 s") from None
            assert "Traceback" not in err, err
            assert process.returncode in (0, 1), (kind, err)
            events = (tmp_path / kind / "events.jsonl").read_text()
            assert '"kind": "decision"' in events, (kind, err)
    finally:
        paths._declared[:] = saved
