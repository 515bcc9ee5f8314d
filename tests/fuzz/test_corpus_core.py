"""Files that validate but that the native core cannot take (found by the fuzz runs).

``corpus/core/`` holds scenarios whose numbers pass the schema but break the run in
the core: a seed of 2^64 or more, a simulation budget beyond 64 bits, a charge that
pushes the clock past every limit. Numeric ranges shared by schema and core are
another issue's work (h5-faults); until they land, validation accepts these files,
so the test is a strict xfail: when the schema refuses them it passes, fails as
XPASS, and the files move up into ``corpus/`` with the other regression files.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from agr.app.commands.validate import validate_file
from agr.worlds.yamlio import ConfigError

CORE = sorted((Path(__file__).parent / "corpus" / "core").glob("*.yaml"))


@pytest.mark.xfail(strict=True, reason="numeric ranges the core can take: h5-faults")
@pytest.mark.parametrize("path", CORE, ids=[p.name for p in CORE])
def test_numbers_the_core_cannot_take_are_refused(path: Path) -> None:
    expected = path.read_text().splitlines()[0].removeprefix("# expect: ")
    with pytest.raises(ConfigError, match=expected):
        validate_file(str(path))
