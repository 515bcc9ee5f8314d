"""The regression corpus: hostile and crashing files found so far stay refused cleanly.

Each file in ``corpus/`` starts with ``# expect: TEXT``; validating it must raise a
:class:`ConfigError` whose message contains TEXT (never another exception), quickly.
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from agr.app.commands.validate import validate_file
from agr.worlds.yamlio import ConfigError

CORPUS = sorted((Path(__file__).parent / "corpus").glob("*.yaml"))


def _expected(path: Path) -> str:
    first = path.read_bytes().split(b"\n", 1)[0].decode()
    assert first.startswith("# expect: "), f"{path.name} must start with '# expect: TEXT'"
    return first.removeprefix("# expect: ")


def test_the_corpus_is_there() -> None:
    assert len(CORPUS) >= 15


@pytest.mark.parametrize("path", CORPUS, ids=[p.name for p in CORPUS])
def test_corpus_file_is_refused_cleanly(path: Path) -> None:
    started = time.perf_counter()
    with pytest.raises(ConfigError) as info:
        validate_file(str(path))
    assert _expected(path) in str(info.value)
    assert info.value.location is not None
    assert time.perf_counter() - started < 2.0  # a hang or an expansion, not a benchmark
