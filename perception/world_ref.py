"""Naming a world on the command line: a built-in name or a path to a world file."""

from __future__ import annotations

from pathlib import Path

from agr.worlds.hotel import builtin_world
from agr.worlds.loader import load_world
from agr.worlds.world import World


def resolve_world(ref: str) -> tuple[str, World]:
    """(world name, world) for ``'workshop'``, ``'small_hotel'`` or ``path/to/world.yaml``.

    The name (the file's stem) keys shipped weights and calibration. A missing or bad
    file raises the world loader's ConfigError.
    """
    path = Path(ref)
    if path.suffix not in (".yaml", ".yml") and not path.exists():
        path = builtin_world(ref)
    return path.stem, load_world(path)
