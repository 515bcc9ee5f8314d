"""navigate_to: reaches goals from anywhere, keeps the speed limit, re-plans or gives up."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import pybullet as p
import pytest
from robot_helpers import START_POSES, World

from agr.robot.faults import FaultInjector, SkillFaults
from agr.robot.model import ARM_MOUNT_X
from agr.robot.outcome import FailureReason
from agr.robot.skills import run_skill
from agr.robot.skills.navigate import NavigateTo
from agr.worlds.geometry import Obstacle2D, Pose2D


def _rack_approach(world: World, robot_start: Pose2D | None = None) -> tuple[NavigateTo, Pose2D]:
    robot = world.robot(start=robot_start)
    box = world.scene.box_body("yellow")
    pos, _ = p.getBasePositionAndOrientation(box, physicsClientId=world.scene.client)
    goal = robot.approach_pose((pos[0], pos[1]))
    assert goal is not None
    return robot.navigate_to(goal), goal


def _speeds(nav: NavigateTo, dt: float) -> list[float]:
    tr = nav.trace
    return [
        a[1].distance_to(b[1]) / (b[0] - a[0])
        for a, b in itertools.pairwise(tr)
        if b[0] - a[0] > dt / 2
    ]


@pytest.mark.parametrize("start", START_POSES[1:])
def test_reaches_the_rack_from_several_starts_within_the_speed_limit(
    world: World, start: Pose2D
) -> None:
    nav, goal = _rack_approach(world, start)
    outcome = run_skill(nav, world.clock)
    assert outcome.succeeded, outcome.detail
    end = nav.robot.model.base_pose()
    assert end.distance_to(goal) < 1e-6 and abs(math.remainder(end.yaw - goal.yaw, math.tau)) < 1e-6
    assert outcome.duration_s >= start.distance_to(goal) / 0.5  # no faster than 0.5 m/s
    speeds = _speeds(nav, world.clock.time_step)
    assert max(speeds) <= nav.robot.model.base_limits.linear_velocity * 1.001
    # every pose it drove through keeps the base rectangle off every obstacle
    robot = nav.robot
    assert all(robot.rect_free(pose) or pose.distance_to(goal) < 0.5 for _, pose in nav.trace)


def test_cut_off_goal_fails_with_no_path_without_moving(world: World) -> None:
    robot = world.robot()
    robot.add_temporary_obstacle(Obstacle2D("barrier", 1.0, 0.0, 0.2, 6.0))
    nav = robot.navigate_to(Pose2D(3.0, 0.0, 0.0))
    outcome = run_skill(nav, world.clock)
    assert outcome.reason is FailureReason.NO_PATH
    assert robot.model.base_pose() == Pose2D(0.0, 0.0, 0.0)


def test_injected_block_is_driven_around_after_a_replan(world: World) -> None:
    faults = FaultInjector(5, {"navigate": SkillFaults(path_blocked=1.0)})
    robot = world.robot(faults=faults)
    goal = Pose2D(-3.0, 1.5, 0.0)
    nav = robot.navigate_to(goal)
    outcome = run_skill(nav, world.clock)
    assert outcome.succeeded, outcome.detail
    assert nav.injected is not None and nav.replans >= 1 and len(nav.paths) >= 2
    block = nav.injected
    inside = [pose for _, pose in nav.trace if block.contains(pose.x, pose.y, robot.model.radius)]
    assert not inside  # the base never came within its radius of the block
    speeds = _speeds(nav, world.clock.time_step)
    assert max(speeds) <= robot.model.base_limits.linear_velocity * 1.001
    # the block was temporary: gone from the map and from pybullet
    assert all(o.name != block.name for o in robot.obstacles())


def test_injected_block_in_a_corridor_is_no_path(world: World) -> None:
    faults = FaultInjector(5, {"navigate": SkillFaults(path_blocked=1.0)})
    robot = world.robot(faults=faults)
    # walls leave a 1.2 m corridor along y = 0 between x = -0.5 and x = 2.5
    robot.add_temporary_obstacle(Obstacle2D("north", 1.0, 1.9, 3.0, 2.6))
    robot.add_temporary_obstacle(Obstacle2D("south", 1.0, -1.9, 3.0, 2.6))
    nav = robot.navigate_to(Pose2D(4.0, 0.0, 0.0))
    outcome = run_skill(nav, world.clock)
    assert outcome.reason is FailureReason.NO_PATH, outcome.detail
    assert nav.injected is not None
    assert robot.model.base_pose().x < nav.injected.cx  # it stopped in front of the block


def test_extra_delay_and_cancel(world: World) -> None:
    faults = FaultInjector(0, {"navigate": SkillFaults(extra_delay=1.5)})
    robot = world.robot(faults=faults)
    nav = robot.navigate_to(Pose2D(-1.0, 0.0, 0.0))
    plain = run_skill(nav, world.clock)
    assert plain.succeeded
    assert plain.duration_s >= 1.5 + 1.0 / 0.5
    nav = robot.navigate_to(Pose2D(3.0, 0.0, 0.0))
    nav.start()
    while world.clock.now < 12.0:
        nav.step(world.clock.step())
    nav.cancel()
    assert nav.outcome is not None and nav.outcome.reason is FailureReason.CANCELED
    here = robot.model.base_pose()
    for _ in range(50):
        nav.step(world.clock.step())
    assert robot.model.base_pose() == here and -1.0 < here.x < 3.0


def test_seeded_navigation_repeats_exactly(make_world: Callable[[], World]) -> None:
    traces = []
    for _ in range(2):
        world = make_world()
        robot = world.robot(faults=FaultInjector(9, {"navigate": SkillFaults(path_blocked=1.0)}))
        nav = robot.navigate_to(Pose2D(-3.0, 1.5, 0.0))
        run_skill(nav, world.clock)
        traces.append([(t, pose) for t, pose in nav.trace])
    assert traces[0] == traces[1]


def test_leaves_a_docked_start_forwards_or_backwards(world: World) -> None:
    # close to the rack (2.15 m is its south edge): too close for the planning disc
    for yaw in (math.pi / 2, -math.pi / 2):  # facing the rack, then with the back to it
        robot = world.robot(start=Pose2D(1.0, 1.78, yaw))
        assert robot.rect_free(robot.model.base_pose())
        assert not robot.footprint_map().free(1.0, 1.78)
        nav = robot.navigate_to(Pose2D(0.0, 0.0, 0.0))
        outcome = run_skill(nav, world.clock)
        assert outcome.succeeded, outcome.detail
        first = nav.trace[1][1]
        assert first.y < 1.78 and abs(first.x - 1.0) < 1e-9  # straight out, away from it
        p.removeBody(robot.model.body, physicsClientId=world.scene.client)


def test_the_approach_pose_is_the_nearest_free_pose_of_an_exhaustive_search(
    world: World,
) -> None:
    """Each direction's closest free mount distance, then the nearest to the robot: the
    same choice a pose-by-pose search with ``rect_free`` makes, for every box and drop."""
    robot = world.robot()
    scene = world.scene

    def exhaustive(target: tuple[float, float], reach: tuple[float, float]) -> Pose2D | None:
        here, best = robot.model.base_pose(), None
        for k in range(32):
            a = math.pi * (k / 16 - 1)
            for i in range(int((reach[1] - reach[0]) / 0.02) + 1):
                d = reach[0] + i * 0.02 + ARM_MOUNT_X
                pose = Pose2D(target[0] - d * math.cos(a), target[1] - d * math.sin(a), a)
                if robot.rect_free(pose):
                    key = (round(d, 3), here.distance_to(pose))
                    if best is None or key < best[0]:
                        best = (key, pose)
                    break
        return best[1] if best else None

    targets = [
        p.getBasePositionAndOrientation(scene.box_body(part), physicsClientId=scene.client)[0]
        for part in scene.box_parts()
    ] + [(0.0, 0.0), (9.0, 9.0)]
    for target in targets:
        for reach in ((0.45, 0.7), robot.floor_reach):
            want = exhaustive((target[0], target[1]), reach)
            got = robot.approach_pose((target[0], target[1]), reach)
            assert (got is None) == (want is None)
            if got is not None and want is not None:
                assert math.isclose(got.x, want.x, abs_tol=1e-9)
                assert math.isclose(got.y, want.y, abs_tol=1e-9) and got.yaw == want.yaw
