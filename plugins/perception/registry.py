"""Finding perception plugins by name: the ``agr.perception`` entry points.

The built-ins are entry points in pyproject.toml like any third-party plugin; lookup
and its errors are the shared ones of :func:`agr.plugins.api.load_plugin`.
"""

from __future__ import annotations

from importlib.metadata import entry_points
from typing import Any

from agr.plugins.api import PERCEPTION_GROUP, load_plugin
from agr.worlds.yamlio import Location

BUILTIN = ("oracle", "hsv", "cnn")
"""The plugins agr-assist ships."""


def available() -> dict[str, str]:
    """Plugin names and the ``module:Class`` they load."""
    return {ep.name: ep.value for ep in entry_points(group=PERCEPTION_GROUP)}


def load_class(name: str, where: Location | None = None) -> Any:
    """The plugin class registered as ``name``; an unknown name is a PluginError."""
    return load_plugin(PERCEPTION_GROUP, name, where)


def create(name: str, **kwargs: Any) -> Any:
    """A new, not yet set up instance of plugin ``name``."""
    return load_class(name)(**kwargs)
