"""Checks that need more than one layer: what a run would refuse, found by validation.

A world file's schema (``agr.worlds``) knows nothing of the robot package or the
installed plugins; these checks do, and both ``agr validate`` and the scenario loader
(so every run) apply them, so a file that validates does not fail at start-up on its
own configuration:

- the robot model a world names is the one ``agr.robot`` provides;
- plugin names (planners, perception) are installed entry points, with a did-you-mean.
"""

from __future__ import annotations

import functools

from agr.worlds.world import World
from agr.worlds.yamlio import Document, Path_, did_you_mean


@functools.lru_cache(maxsize=8)
def installed(group: str) -> list[str]:
    """Names in an entry-point group, read once per process (a scan costs ~20 ms)."""
    from agr.plugins.api import available

    return available(group)


def check_plugin_name(doc: Document, path: Path_, group: str, name: str) -> None:
    """``name`` is registered in the entry-point ``group`` (found without importing it)."""
    from agr.plugins.api import KINDS

    names = installed(group)
    if name not in names:
        kind = KINDS.get(group, group)
        raise doc.error(
            path,
            f"unknown {kind} '{name}'",
            did_you_mean(name, names) or f"installed: {', '.join(names) or 'none'}",
        )


def check_world(world: World, doc: Document, path: Path_ = ()) -> None:
    """The world's robot model is the one the robot package builds."""
    from agr.robot.robot import MODEL_NAME

    if world.robot.model != MODEL_NAME:
        raise doc.error(
            (*path, "robot", "model"),
            f"unknown robot model '{world.robot.model}'",
            f"agr.robot provides '{MODEL_NAME}'",
        )
