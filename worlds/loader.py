"""Read world files: :func:`load_world` for a path, :func:`world_schema` for editors.

Every consumer of a world (the scene, the robot, perception, the scenario runner and
``agr validate``) goes through here, so a file is checked the same way everywhere.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from .schema import build, json_schema
from .world import World
from .yamlio import Document, load_yaml, parse_yaml


def world_from_document(doc: Document) -> World:
    """Build and check a world from an already-parsed file (raises ConfigError)."""
    if not isinstance(doc.data, dict):
        raise doc.error((), "a world file is a mapping of sections", "start with 'hotel:'")
    return build(World, doc)


def load_world(path: str | Path) -> World:
    """Read, validate and build the world file at ``path`` (raises ConfigError)."""
    return world_from_document(load_yaml(path))


def parse_world(text: str, file: str = "<string>") -> World:
    """Build a world from YAML text (tests and tools that generate worlds)."""
    return world_from_document(parse_yaml(text, file))


def world_schema() -> dict[str, Any]:
    """The JSON Schema of world files, generated from the declarations in ``world.py``."""
    return json_schema(World, "agr-assist world file")
