"""Benchmarks behind ``agr bench NAME``: each module here is one benchmark.

A benchmark module defines:

- ``NAME``: the word after ``agr bench``;
- ``HELP``: one line for ``agr bench --help``;
- ``add_arguments(parser)``: its own flags (``--json`` is added for every benchmark);
- ``run(args) -> dict``: runs it and returns JSON-serialisable figures;
- ``render(result) -> str``: the readable table printed without ``--json``.
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType


def benchmark_modules() -> dict[str, ModuleType]:
    """Every benchmark module, by its ``NAME``."""
    found: dict[str, ModuleType] = {}
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        if hasattr(module, "NAME"):
            found[module.NAME] = module
    return found
