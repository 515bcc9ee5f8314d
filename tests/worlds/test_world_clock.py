"""The simulation clock: fixed steps, components before physics, optional real-time pace."""

from __future__ import annotations

import time
from collections.abc import Callable

import pybullet as p
import pytest
from world_helpers import WORKSHOP

from agr.worlds.clock import SimClock
from agr.worlds.geometry import Pose3D
from agr.worlds.loader import load_world
from agr.worlds.scene import Scene
from agr.worlds.world import World


class Recorder:
    def __init__(self, name: str, log: list[tuple[str, float, float]]) -> None:
        self.name, self.log = name, log

    def step(self, now: float, dt: float) -> None:
        self.log.append((self.name, now, dt))


@pytest.fixture
def client() -> object:
    cid = p.connect(p.DIRECT)
    yield cid
    p.disconnect(physicsClientId=cid)


def test_time_is_steps_times_dt(client: int) -> None:
    clock = SimClock(client, 0.01)
    assert clock.now == 0.0
    assert clock.run_for(1.0) == pytest.approx(1.0)
    assert clock.steps == 100
    clock.step()
    assert clock.now == 101 * 0.01


def test_components_step_in_order_before_physics(client: int) -> None:
    log: list[tuple[str, float, float]] = []
    clock = SimClock(client, 0.5)
    a, b = Recorder("a", log), Recorder("b", log)
    clock.add(a)
    clock.add(b)
    clock.run_for(1.0)
    clock.remove(a)
    clock.step()
    assert log == [
        ("a", 0.0, 0.5),
        ("b", 0.0, 0.5),
        ("a", 0.5, 0.5),
        ("b", 0.5, 0.5),
        ("b", 1.0, 0.5),
    ]


def test_run_until_stops_at_the_condition_or_the_timeout(client: int) -> None:
    clock = SimClock(client, 0.1)
    assert clock.run_until(lambda: clock.now >= 0.35, timeout=5.0)
    assert clock.steps == 4
    assert not clock.run_until(lambda: False, timeout=1.0)
    assert clock.steps == 14


def test_the_clock_drives_the_physics(scene_of: Callable[[World], Scene]) -> None:
    scene = scene_of(load_world(WORKSHOP))
    clock = SimClock.for_scene(scene)
    assert clock.time_step == scene.world.simulation.time_step
    body = scene.part_body("red")
    start = scene.body_pose(body)
    scene.set_body_pose(body, Pose3D((start.x, start.y, start.z + 0.2)))
    clock.run_for(0.1)
    fallen = 0.2 - (scene.body_pose(body).z - start.z)
    assert fallen == pytest.approx(0.5 * 9.81 * 0.1**2, rel=0.1)
    clock.run_for(1.0)
    assert scene.body_pose(body).z == pytest.approx(start.z, abs=0.002)


def test_real_time_factor_paces_the_clock(client: int) -> None:
    clock = SimClock(client, 0.01, real_time_factor=10.0)
    t0 = time.perf_counter()
    clock.run_for(0.5)
    assert time.perf_counter() - t0 >= 0.045  # 0.5 simulated s at 10× take ≥ 0.05 wall s


def test_bad_arguments_are_refused(client: int) -> None:
    with pytest.raises(ValueError, match="time_step"):
        SimClock(client, 0.0)
    with pytest.raises(ValueError, match="real_time_factor"):
        SimClock(client, 0.01, real_time_factor=-1.0)
