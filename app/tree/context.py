"""What node builders may use: the simulation clock and the run's services.

The scenario runner fills a :class:`BuildContext` with the services of a run (the
robot, the scene, the perception plugin, the planning problem, the event bus, the
decision state that survives hot reloads); a node builder asks for the ones it
needs by name, so a tree can be built (and tested) with only those present.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from agr.worlds.yamlio import ConfigError


@dataclass
class BuildContext:
    """The clock and services that behaviours are built with."""

    now: Callable[[], float] = time.monotonic
    """Simulation time in seconds (wall time when no simulation runs)."""
    services: dict[str, Any] = field(default_factory=dict)

    def service(self, name: str, node: str) -> Any:
        """The service ``name`` for node ``node``; a clear error when the run lacks it."""
        if name not in self.services:
            raise ConfigError(
                f"node '{node}' needs the run's '{name}', which this run does not provide",
                hint="run the tree with `agr run SCENARIO`, which sets up the robot, "
                "perception and planner",
            )
        return self.services[name]
