"""ruckig-timed motions stay within their limits and on the planned straight lines."""

from __future__ import annotations

import math

import numpy as np

from agr.robot.model import ARM_LIMITS, BaseLimits
from agr.robot.trajectory import BaseTrajectory, JointTrajectory
from agr.worlds.geometry import Pose2D

DT = 0.002


def test_joint_trajectory_respects_limits_and_stays_on_the_line() -> None:
    a = (0.0, -0.8, 0.0, -2.3, 0.0, 1.6, 0.8)
    b = (1.2, -0.2, 0.5, -1.5, -0.4, 2.2, -0.6)
    c = (0.3, -1.0, -0.2, -2.6, 0.2, 1.2, 0.4)
    traj = JointTrajectory([a, b, c], ARM_LIMITS)
    ts = np.arange(0.0, traj.duration + DT, DT)
    q = np.array([traj.sample(t)[0] for t in ts])
    qd = np.array([traj.sample(t)[1] for t in ts])
    assert np.all(np.abs(qd) <= np.array(ARM_LIMITS.velocity) * (1 + 1e-6))
    acc = np.diff(qd, axis=0) / DT
    assert np.all(np.abs(acc) <= np.array(ARM_LIMITS.acceleration) * 1.02)
    np.testing.assert_allclose(q[0], a, atol=1e-9)
    np.testing.assert_allclose(q[-1], c, atol=1e-9)
    # phase synchronisation: on the first segment every joint is on the line from a to b
    first = q[: int(traj._pw.segments[0].duration / DT)]
    direction = np.subtract(b, a) / np.linalg.norm(np.subtract(b, a))
    offsets = first - np.array(a)
    off_line = offsets - np.outer(offsets @ direction, direction)
    assert np.max(np.linalg.norm(off_line, axis=1)) < 1e-6


def test_base_trajectory_keeps_speed_limit_and_reaches_goal() -> None:
    limits = BaseLimits()
    path = [Pose2D(0, 0, 0), Pose2D(2.0, 0.0), Pose2D(2.0, 1.5), Pose2D(0.5, 2.0, math.pi)]
    traj = BaseTrajectory(path, limits)
    samples = [traj.sample(t) for t in np.arange(0, traj.duration + DT, DT)]
    speeds = [s.speed for s in samples]
    assert max(speeds) <= limits.linear_velocity + 1e-9
    assert max(speeds) > 0.9 * limits.linear_velocity  # it does drive at speed
    assert max(abs(s.yaw_rate) for s in samples) <= limits.angular_velocity + 1e-9
    # speeds from finite differences of the poses agree (no jumps between segments)
    xy = np.array([(s.pose.x, s.pose.y) for s in samples])
    fd = np.linalg.norm(np.diff(xy, axis=0), axis=1) / DT
    assert fd.max() <= limits.linear_velocity * 1.001
    end = samples[-1].pose
    assert math.hypot(end.x - 0.5, end.y - 2.0) < 1e-9
    assert abs(math.remainder(end.yaw - math.pi, 2 * math.pi)) < 1e-9


def test_braking_stops_within_limits_on_the_segment() -> None:
    limits = BaseLimits()
    traj = BaseTrajectory([Pose2D(0, 0, 0), Pose2D(4.0, 0.0, 0.0)], limits)
    t = traj.duration / 2  # cruising
    brake = traj.braking(t)
    start = traj.sample(t)
    samples = [brake.sample(k * DT) for k in range(int(brake.duration / DT) + 2)]
    assert samples[0].pose.x == start.pose.x
    assert samples[-1].speed < 1e-9
    speeds = np.array([s.speed for s in samples])
    assert np.all(np.abs(np.diff(speeds) / DT) <= limits.linear_acceleration * 1.02)
    stop = samples[-1].pose
    assert abs(stop.y) < 1e-12 and start.pose.x < stop.x < 4.0
