"""Finding perception plugins by name: the ``agr.perception`` entry points.

Built-ins are declared as entry points in pyproject.toml like any third-party
plugin; :data:`BUILTIN` repeats their class paths so that they load from a source
tree that is not installed yet (tests, the type-check tree).
"""

from __future__ import annotations

import importlib
from importlib.metadata import entry_points
from typing import Any

from agr.worlds.yamlio import ConfigError, did_you_mean

GROUP = "agr.perception"
BUILTIN = {
    "oracle": "agr.plugins.perception.oracle:OraclePerception",
    "hsv": "agr.plugins.perception.hsv:HsvPerception",
    "cnn": "agr.plugins.perception.cnn:CnnPerception",
}


def available() -> dict[str, str]:
    """Plugin names and the ``module:Class`` they load."""
    found = dict(BUILTIN)
    for ep in entry_points(group=GROUP):
        found[ep.name] = ep.value
    return found


def load_class(name: str) -> Any:
    """The plugin class registered as ``name``; an unknown name is a ConfigError."""
    table = available()
    if name not in table:
        raise ConfigError(
            f"unknown perception plugin '{name}'",
            hint=did_you_mean(name, table) or f"known plugins: {', '.join(sorted(table))}",
        )
    module_name, _, attr = table[name].partition(":")
    try:
        module = importlib.import_module(module_name)
        return getattr(module, attr)
    except (ImportError, AttributeError) as exc:
        raise ConfigError(
            f"perception plugin '{name}' ({table[name]}) cannot be loaded: {exc}",
            hint="check that the package providing it is installed",
        ) from None


def create(name: str, **kwargs: Any) -> Any:
    """A new, not yet set up instance of plugin ``name``."""
    return load_class(name)(**kwargs)
