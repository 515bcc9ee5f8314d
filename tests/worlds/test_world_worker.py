"""The simulated worker plays the task model of spec §5 in continuous time."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TypeVar

import numpy as np
import pytest
from world_helpers import workshop_variant

from agr.app.runner import true_world
from agr.worlds.clock import SimClock
from agr.worlds.geometry import Pose3D
from agr.worlds.scene import Scene
from agr.worlds.worker import SimWorker
from agr.worlds.worker_events import (
    Assembled,
    Failed,
    HotelComplete,
    Removed,
    StepStarted,
    WaitingEnded,
    WaitingStarted,
    WorkerEvent,
)
from agr.worlds.world import World

MakeScene = Callable[[World], Scene]
ALL_PARTS = "[bright_green, dark_green, magenta, purple, red, yellow, black, orange]"
PACE = 10.0
CARRY = 1.0
DT = 0.01


def world(
    expertise: float = 1.0,
    pause: float = 0.0,
    inventory: str = ALL_PARTS,
    seed: int = 0,
    mistakes: str = "remove",
) -> World:
    """The workshop with a faster worker and a coarser time step, so tests run quickly."""
    return workshop_variant(
        (
            "  pace: 12.5\n  carry_time: 2.0\n  mistakes: remove\n  pause: 0.25",
            f"  pace: {PACE}\n  carry_time: {CARRY}\n  mistakes: {mistakes}\n"
            f"  expertise: {expertise}\n  pause: {pause}",
        ),
        ("time_step: 0.005", f"time_step: {DT}"),
        ("parts: [red, purple, magenta, orange, bright_green]", f"parts: {inventory}"),
        ("  seed: 0", f"  seed: {seed}"),
    )


def run(scene: Scene, hotel_type: str, seconds: float) -> tuple[SimWorker, SimClock]:
    clock = SimClock.for_scene(scene)
    worker = SimWorker(scene, hotel_type)
    clock.add(worker)
    clock.run_until(lambda: worker.complete, timeout=seconds, check_every=1.0)
    return worker, clock


E = TypeVar("E", bound=WorkerEvent)


def of(events: list[WorkerEvent], kind: type[E]) -> list[E]:
    return [e for e in events if isinstance(e, kind)]


def test_completes_the_hotel_in_parts_times_pace(scene_of: MakeScene) -> None:
    scene = scene_of(world())
    worker, _ = run(scene, "A", seconds=30 * PACE)
    assert worker.complete
    required = set(scene.world.hotel.types["A"])
    assert scene.assembled_parts() == required
    assert {e.part for e in of(worker.events, Assembled)} == required
    steps = of(worker.events, StepStarted)
    done = of(worker.events, HotelComplete)
    assert len(done) == 1
    # One step per pace; completion is noticed at the step after the last part.
    assert done[0].time == pytest.approx(len(steps) * PACE, abs=2 * DT)
    assert len(required) * PACE <= done[0].time <= 2.5 * len(required) * PACE
    assert not of(worker.events, Failed)
    # Each carry takes carry_time and starts on a step.
    starts = {e.part: e.time for e in steps}
    for e in of(worker.events, Assembled):
        assert e.time - starts[e.part] == pytest.approx(CARRY, abs=2 * DT)


def test_pauses_stretch_the_build(scene_of: MakeScene) -> None:
    scene = scene_of(world(pause=0.5, seed=3))
    worker, _ = run(scene, "B", seconds=60 * PACE)
    assert worker.complete
    assert scene.assembled_parts() == set(scene.world.hotel.types["B"])
    pauses = [e for e in of(worker.events, StepStarted) if e.action == "pause"]
    assert pauses
    done = of(worker.events, HotelComplete)[0]
    assert done.time >= (6 + len(pauses)) * PACE - 2 * DT


def test_waits_for_a_missing_part_and_goes_on_once_it_arrives(scene_of: MakeScene) -> None:
    inventory = "[red, purple, magenta, orange, bright_green, dark_green]"  # no yellow
    scene = scene_of(world(inventory=inventory))
    clock = SimClock.for_scene(scene)
    worker = SimWorker(scene, "A")
    clock.add(worker)
    clock.run_for(12 * PACE)
    assert not worker.complete
    assert scene.assembled_parts() == set(scene.world.hotel.types["A"]) - {"yellow"}
    failed = of(worker.events, Failed)
    assert failed and all(e.part == "yellow" for e in failed)
    assert worker.activity == "waiting" and worker.waiting_for == "yellow"
    assert len(of(worker.events, WaitingStarted)) == len(failed)
    # A reference planner is told what the worker waits for (the model's `needed`).
    assert true_world(scene, worker, "A").needed == {"yellow"}
    # A delivery: the yellow part appears on the inventory table.
    delivered_at = clock.now
    spot = scene.inventory_spot("yellow")
    scene.set_body_pose(scene.part_body("yellow"), Pose3D((spot.x, spot.y, spot.z + 0.011)))
    clock.run_until(lambda: worker.complete, timeout=5 * PACE)
    assert worker.complete
    assert scene.assembled_parts() == set(scene.world.hotel.types["A"])
    appeared = [e for e in of(worker.events, WaitingEnded) if e.reason == "appeared"]
    assert len(appeared) == 1
    assert delivered_at <= appeared[0].time <= delivered_at + 0.5  # noticed within a poll
    yellow = [e for e in of(worker.events, Assembled) if e.part == "yellow"]
    assert yellow[0].time == pytest.approx(appeared[0].time + CARRY, abs=2 * DT)
    assert true_world(scene, worker, "A").needed == frozenset()


def test_without_a_delivery_the_hotel_never_completes(scene_of: MakeScene) -> None:
    scene = scene_of(world(inventory="[red, purple, magenta, bright_green, dark_green]"))
    worker, clock = run(scene, "A", seconds=15 * PACE)
    assert not worker.complete
    assert clock.now == pytest.approx(15 * PACE)
    assert {e.part for e in of(worker.events, Failed)} == {"yellow"}


def test_a_novice_mounts_wrong_parts_and_removes_them(scene_of: MakeScene) -> None:
    scene = scene_of(world(expertise=0.5, seed=1))
    worker, _ = run(scene, "A", seconds=80 * PACE)
    assert worker.complete
    required = set(scene.world.hotel.types["A"])
    wrong = {e.part for e in of(worker.events, Assembled)} - required
    assert wrong, "with expertise 0.5 some part of type B is mounted"
    removed = {e.part for e in of(worker.events, Removed)}
    assert wrong <= removed
    assert scene.assembled_parts() == required
    # Removed parts lie on the inventory table again.
    assert wrong <= scene.available_parts()


def test_a_worker_who_keeps_mistakes_never_removes(scene_of: MakeScene) -> None:
    scene = scene_of(world(expertise=0.5, seed=1, mistakes="keep"))
    worker, _ = run(scene, "A", seconds=20 * PACE)
    assert not of(worker.events, Removed)
    wrong = scene.assembled_parts() - set(scene.world.hotel.types["A"])
    assert wrong and not worker.complete


def _trace(scene: Scene, seed: int) -> tuple[list[dict[str, object]], list[tuple[float, ...]]]:
    clock = SimClock.for_scene(scene)
    worker = SimWorker(scene, "A", rng=np.random.default_rng(seed))
    clock.add(worker)
    clock.run_for(12 * PACE)
    poses = [scene.body_pose(scene.part_body(n)).position for n in scene.world.hotel.part_names]
    return [e.as_dict() for e in worker.events], poses


def test_seeded_runs_are_identical(scene_of: MakeScene) -> None:
    w = world(expertise=0.7, pause=0.25, inventory="[red, purple, magenta, orange, bright_green]")
    first = _trace(scene_of(w), seed=7)
    second = _trace(scene_of(w), seed=7)
    other = _trace(scene_of(w), seed=8)
    assert first == second
    assert first[0] != other[0]


def test_events_are_reported_as_they_happen(scene_of: MakeScene) -> None:
    scene = scene_of(world())
    clock = SimClock.for_scene(scene)
    seen: list[WorkerEvent] = []
    worker = SimWorker(scene, "A", on_event=seen.append)
    clock.add(worker)
    clock.run_for(PACE + 2 * CARRY)
    assert seen == worker.events
    assert [e.as_dict()["event"] for e in seen] == [
        "step_started",
        "assembled",
        "step_started",
        "assembled",
    ]
    first = of(seen, StepStarted)[0]
    assert seen[1].as_dict() == {"t": seen[1].time, "event": "assembled", "part": first.part}


def test_a_carried_part_is_neither_available_nor_assembled(scene_of: MakeScene) -> None:
    scene = scene_of(world())
    clock = SimClock.for_scene(scene)
    worker = SimWorker(scene, "A")
    clock.add(worker)
    clock.run_for(CARRY / 2)
    part = worker.holding
    assert part is not None and worker.activity == "carrying"
    assert worker.carrying == (part, "assemble")
    assert part not in scene.available_parts() | scene.assembled_parts()
    # The true world a reference planner is shown counts it as mounted, as the model does.
    truth = true_world(scene, worker, "A")
    assert part in truth.assembled and part not in truth.inventory
    clock.run_for(CARRY)
    assert worker.holding is None and worker.carrying is None
    assert part in scene.assembled_parts()
    assert true_world(scene, worker, "A").assembled == truth.assembled


def test_the_worker_turns_toward_the_part_in_hand(scene_of: MakeScene) -> None:
    scene = scene_of(world())
    clock = SimClock.for_scene(scene)
    worker = SimWorker(scene, "A")
    clock.add(worker)
    home = scene.world.worker.pose
    standing = scene.body_pose(scene.worker_body)
    clock.run_for(CARRY / 2)
    part = worker.holding
    assert part is not None
    carried = next(b for b in scene.part_bodies(part) if scene.is_held(b))
    at = scene.body_pose(carried)
    facing = scene.body_pose(scene.worker_body)
    bearing = math.atan2(at.y - home.y, at.x - home.x)
    assert abs(math.remainder(facing.yaw - bearing, 2 * math.pi)) < 0.05
    assert facing.position == pytest.approx(standing.position)  # turns on the spot
    clock.run_for(CARRY)
    assert worker.holding is None
    assert scene.body_pose(scene.worker_body).yaw == pytest.approx(home.yaw, abs=1e-6)


def test_unknown_hotel_type_is_refused(scene_of: MakeScene) -> None:
    scene = scene_of(world())
    with pytest.raises(ValueError, match="unknown hotel type 'C'"):
        SimWorker(scene, "C")
