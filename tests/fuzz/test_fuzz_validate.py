"""Fuzzing ``agr validate``: mutants of every shipped file raise ConfigError or pass.

Each shipped world, tree and scenario file gets :data:`EXAMPLES` seeded mutants
(hypothesis, derandomised: the same mutants every run), 5 000+ files in all, written
into a copy of the project layout and checked by :func:`validate_file`, the whole of
``agr validate`` for one file. Anything but a :class:`ConfigError` is a bug. Each
refusal is also timed against the 2 s budget of a hostile file (not a benchmark: the
answer is milliseconds; 2 s means the reader hung or expanded something).

Set ``AGR_FUZZ_RECORD=1`` to keep going past crashes and save each crashing mutant
into ``tests/fuzz/corpus/`` (how the regression corpus was built).
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from mutants import SEEDS, Edit, mutate, mutations

from agr.app.commands.validate import validate_file
from agr.worlds import paths
from agr.worlds.yamlio import ConfigError

TOTAL = 5_120
"""Mutants per run, shared out over the shipped files."""
EXAMPLES = math.ceil(TOTAL / len(SEEDS))
"""Mutants per shipped file (28 files: 183 each, 5 124 in all)."""

CORPUS = Path(__file__).parent / "corpus"

pytestmark = pytest.mark.slow


class Layout:
    """A throw-away copy of worlds/ (and a trees/ folder) where mutants are written.

    A mutant takes its original's place, so relative references (a scenario's
    ``world: ../workshop.yaml``) mean what they mean in the shipped tree.
    """

    def __init__(self, root: Path) -> None:
        self.worlds = root / "worlds"
        self.trees = root / "trees"
        shutil.copytree(paths.worlds_root(), self.worlds, ignore=_only_yaml)
        (self.trees / "tasks").mkdir(parents=True)

    def place(self, name: str, seed: Path) -> Path:
        if seed.is_relative_to(paths.trees_root()):
            return self.trees / seed.relative_to(paths.trees_root())
        return self.worlds / seed.relative_to(paths.worlds_root())


def _only_yaml(folder: str, names: list[str]) -> list[str]:
    return [n for n in names if not (n.endswith(".yaml") or Path(folder, n).is_dir())]


@pytest.fixture(scope="module")
def layout() -> Iterator[Layout]:
    saved = paths.declared_folders()
    with tempfile.TemporaryDirectory() as tmp:
        found = Layout(Path(tmp))
        paths.declare_folders([found.worlds, found.trees])
        yield found
    paths._declared[:] = saved


def check_mutant(path: Path, data: bytes) -> None:
    """Write and validate one mutant; a crash is recorded or re-raised."""
    path.write_bytes(data)
    started = time.perf_counter()
    try:
        validate_file(str(path))
    except ConfigError:
        pass
    except Exception:
        if not os.environ.get("AGR_FUZZ_RECORD"):
            raise
        CORPUS.mkdir(exist_ok=True)
        digest = hashlib.sha1(data).hexdigest()[:12]
        (CORPUS / f"{path.stem}-{digest}.yaml").write_bytes(data)
    elapsed = time.perf_counter() - started
    assert elapsed < 2.0, f"{path} took {elapsed:.1f} s"


@pytest.mark.parametrize("name", sorted(SEEDS))
def test_mutants_raise_config_errors_only(layout: Layout, name: str) -> None:
    seed = SEEDS[name]
    text = seed.read_text()
    target = layout.place(name, seed)
    original = target.read_bytes() if target.exists() else None

    @settings(
        max_examples=EXAMPLES,
        derandomize=True,
        database=None,
        deadline=None,
        suppress_health_check=list(HealthCheck),
    )
    @given(chosen=mutations)
    def run(chosen: list[Edit]) -> None:
        check_mutant(target, mutate(text, chosen))

    try:
        run()
    finally:
        if original is not None:
            target.write_bytes(original)
        else:
            target.unlink(missing_ok=True)
