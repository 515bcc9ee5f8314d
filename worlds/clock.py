"""The one simulation clock: simulated seconds, stepping pybullet and everything that acts.

A run has exactly one :class:`SimClock`. Components that act over time (the simulated
worker, robot skills, a scenario runner's timers) are added to it and get
``step(now, dt)`` once per physics step, *before* pybullet integrates that step, so a
kinematic pose they set is the one the physics sees. Simulated time is ``steps × dt``
(no drift from summing floats). By default the clock runs as fast as the CPU allows;
with a real-time factor it sleeps so that ``factor`` simulated seconds take one wall
second (a demo in a browser wants 1.0).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

import pybullet as p

if TYPE_CHECKING:
    from .scene import Scene


class Steppable(Protocol):
    """Something that acts in simulated time."""

    def step(self, now: float, dt: float) -> None:
        """Act for the physics step that starts at ``now`` and lasts ``dt`` seconds."""
        ...


class SimClock:
    """Simulated time of one pybullet client, advanced one fixed time step at a time."""

    def __init__(
        self, client: int, time_step: float, *, real_time_factor: float | None = None
    ) -> None:
        if time_step <= 0:
            raise ValueError(f"time_step must be positive, got {time_step}")
        if real_time_factor is not None and real_time_factor <= 0:
            raise ValueError(f"real_time_factor must be positive, got {real_time_factor}")
        self.client = client
        self.time_step = time_step
        self.real_time_factor = real_time_factor
        self.steps = 0
        self._components: list[Steppable] = []
        self._wall_start: float | None = None
        p.setTimeStep(time_step, physicsClientId=client)

    @classmethod
    def for_scene(cls, scene: Scene, real_time_factor: float | None = None) -> SimClock:
        """A clock for a scene, with the world's time step (and real-time factor unless given)."""
        sim = scene.world.simulation
        factor = real_time_factor if real_time_factor is not None else sim.real_time_factor
        return cls(scene.client, sim.time_step, real_time_factor=factor)

    @property
    def now(self) -> float:
        """Simulated seconds since the clock was made."""
        return self.steps * self.time_step

    def add(self, component: Steppable) -> None:
        """Step ``component`` from the next step on (in the order components were added)."""
        self._components.append(component)

    def remove(self, component: Steppable) -> None:
        self._components.remove(component)

    def step(self) -> float:
        """Step every component, then the physics, by one time step; return the new time."""
        now, dt = self.now, self.time_step
        for component in list(self._components):
            component.step(now, dt)
        p.stepSimulation(physicsClientId=self.client)
        self.steps += 1
        if self.real_time_factor is not None:
            self._keep_pace()
        return self.now

    def run_for(self, seconds: float) -> float:
        """Step until ``seconds`` more simulated time has passed; return the new time."""
        end = self.steps + round(seconds / self.time_step)
        while self.steps < end:
            self.step()
        return self.now

    def run_until(self, done: Callable[[], bool], timeout: float, check_every: float = 0.0) -> bool:
        """Step until ``done()`` is true (checked every ``check_every`` simulated seconds).

        Returns False when ``timeout`` simulated seconds pass first.
        """
        end = self.steps + round(timeout / self.time_step)
        every = max(1, round(check_every / self.time_step))
        while self.steps < end:
            if (self.steps % every == 0) and done():
                return True
            self.step()
        return done()

    def _keep_pace(self) -> None:
        assert self.real_time_factor is not None
        wall = time.perf_counter()
        if self._wall_start is None:
            self._wall_start = wall - self.now / self.real_time_factor
        ahead = self._wall_start + self.now / self.real_time_factor - wall
        if ahead > 0:
            time.sleep(ahead)
