"""Time-parameterised motions from ruckig: jerk-limited, one segment per path edge.

ruckig's offline (community) version computes state-to-state trajectories only, so a
path with waypoints becomes a chain of rest-to-rest segments. Joint segments use
phase synchronisation, which keeps every joint on the straight line in joint space
that the planner checked for collisions.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

import ruckig

from agr.worlds.geometry import Pose2D

from .model import BaseLimits, JointLimits


class TrajectoryError(RuntimeError):
    """ruckig could not time a segment (invalid input or limits)."""


def _rest_to_rest(
    start: Sequence[float],
    goal: Sequence[float],
    velocity: Sequence[float],
    acceleration: Sequence[float],
    jerk: Sequence[float],
    synchronization: ruckig.Synchronization,
) -> ruckig.Trajectory:
    n = len(start)
    otg = ruckig.Ruckig(n)
    inp = ruckig.InputParameter(n)
    inp.current_position = list(start)
    inp.current_velocity = [0.0] * n
    inp.current_acceleration = [0.0] * n
    inp.target_position = list(goal)
    inp.target_velocity = [0.0] * n
    inp.target_acceleration = [0.0] * n
    inp.max_velocity = list(velocity)
    inp.max_acceleration = list(acceleration)
    inp.max_jerk = list(jerk)
    inp.synchronization = synchronization
    traj = ruckig.Trajectory(n)
    result = otg.calculate(inp, traj)
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise TrajectoryError(f"ruckig failed with {result}")
    return traj


class _Piecewise:
    """Segments laid end to end in time."""

    def __init__(self) -> None:
        self.starts: list[float] = []
        self.segments: list[ruckig.Trajectory] = []
        self.duration = 0.0

    def append(self, traj: ruckig.Trajectory) -> None:
        self.starts.append(self.duration)
        self.segments.append(traj)
        self.duration += float(traj.duration)

    def locate(self, t: float) -> tuple[int, float]:
        """Index of the segment at time ``t`` and the time within it."""
        if not self.segments:
            return -1, 0.0
        t = min(max(t, 0.0), self.duration)
        i = max(bisect.bisect_right(self.starts, t) - 1, 0)
        return i, min(t - self.starts[i], float(self.segments[i].duration))


class JointTrajectory:
    """A jerk-limited joint motion through ``waypoints``, at rest at each of them."""

    def __init__(self, waypoints: Sequence[Sequence[float]], limits: JointLimits) -> None:
        if len(waypoints) < 1:
            raise ValueError("a trajectory needs at least one waypoint")
        self.waypoints = [tuple(float(v) for v in w) for w in waypoints]
        self.limits = limits
        self._pw = _Piecewise()
        for a, b in zip(self.waypoints, self.waypoints[1:], strict=False):
            if max(abs(x - y) for x, y in zip(a, b, strict=True)) < 1e-6:
                continue
            self._pw.append(
                _rest_to_rest(
                    a,
                    b,
                    limits.velocity,
                    limits.acceleration,
                    limits.jerk,
                    ruckig.Synchronization.Phase,
                )
            )

    @property
    def duration(self) -> float:
        return self._pw.duration

    def sample(self, t: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """Positions and velocities at time ``t`` (clamped to the ends)."""
        i, local = self._pw.locate(t)
        if i < 0:
            return self.waypoints[-1], (0.0,) * len(self.waypoints[-1])
        pos, vel, _ = self._pw.segments[i].at_time(local)
        return tuple(pos), tuple(vel)


def wrap_angle(a: float) -> float:
    """``a`` in (-pi, pi]."""
    return math.atan2(math.sin(a), math.cos(a))


@dataclass(frozen=True)
class BaseSample:
    """The base at one instant: pose, planar speed (m/s) and yaw rate (rad/s)."""

    pose: Pose2D
    speed: float
    yaw_rate: float


class BaseTrajectory:
    """A holonomic base motion along straight segments between planar waypoints.

    Each segment is timed as two degrees of freedom, the distance travelled along the
    segment and the heading, so the planar speed is bounded by the linear limit
    exactly and the base never leaves the straight edge the planner checked. The base
    turns to face its direction of travel (where the camera looks) and, on the last
    segment, to the goal heading.
    """

    def __init__(self, waypoints: Sequence[Pose2D], limits: BaseLimits) -> None:
        if len(waypoints) < 1:
            raise ValueError("a trajectory needs at least one waypoint")
        self.waypoints = list(waypoints)
        self.limits = limits
        self._pw = _Piecewise()
        self._frames: list[tuple[float, float, float, float]] = []  # x0, y0, ux, uy
        self._ends: list[int] = []  # the waypoint each segment ends at
        lim = limits
        yaw = waypoints[0].yaw
        n = len(waypoints)
        for i in range(n - 1):
            a, b = waypoints[i], waypoints[i + 1]
            length = a.distance_to(b)
            if i == n - 2:
                target = b.yaw
            elif length > 0.3:
                target = math.atan2(b.y - a.y, b.x - a.x)
            else:
                target = yaw
            goal_yaw = yaw + wrap_angle(target - yaw)
            if length < 1e-6 and abs(goal_yaw - yaw) < 1e-6:
                continue
            ux, uy = ((b.x - a.x) / length, (b.y - a.y) / length) if length > 1e-9 else (1, 0)
            self._frames.append((a.x, a.y, ux, uy))
            self._ends.append(i + 1)
            self._pw.append(
                _rest_to_rest(
                    (0.0, yaw),
                    (length, goal_yaw),
                    (lim.linear_velocity, lim.angular_velocity),
                    (lim.linear_acceleration, lim.angular_acceleration),
                    (lim.linear_jerk, lim.angular_jerk),
                    ruckig.Synchronization.Time,
                )
            )
            yaw = goal_yaw

    @property
    def duration(self) -> float:
        return self._pw.duration

    def sample(self, t: float) -> BaseSample:
        i, local = self._pw.locate(t)
        if i < 0:
            return BaseSample(self.waypoints[-1], 0.0, 0.0)
        (s, yaw), (ds, dyaw), _ = self._pw.segments[i].at_time(local)
        x0, y0, ux, uy = self._frames[i]
        return BaseSample(Pose2D(x0 + s * ux, y0 + s * uy, wrap_angle(yaw)), abs(ds), dyaw)

    def braking(self, t: float) -> BaseTrajectory:
        """A trajectory that stops, within the limits, from the state at time ``t``.

        The base keeps to the line of the segment it is on while it slows down.
        """
        i, local = self._pw.locate(t)
        out = BaseTrajectory([self.sample(t).pose], self.limits)
        if i < 0:
            return out
        pos, vel, acc = self._pw.segments[i].at_time(local)
        lim = self.limits
        otg = ruckig.Ruckig(2)
        inp = ruckig.InputParameter(2)
        inp.control_interface = ruckig.ControlInterface.Velocity
        inp.current_position = list(pos)
        inp.current_velocity = list(vel)
        inp.current_acceleration = list(acc)
        inp.target_velocity = [0.0, 0.0]
        inp.target_acceleration = [0.0, 0.0]
        inp.max_velocity = [lim.linear_velocity, lim.angular_velocity]
        inp.max_acceleration = [lim.linear_acceleration, lim.angular_acceleration]
        inp.max_jerk = [lim.linear_jerk, lim.angular_jerk]
        traj = ruckig.Trajectory(2)
        result = otg.calculate(inp, traj)
        if result not in (ruckig.Result.Working, ruckig.Result.Finished):
            raise TrajectoryError(f"ruckig failed to brake: {result}")
        out._frames.append(self._frames[i])
        out._ends.append(0)
        out._pw.append(traj)
        return out

    def segment_end(self, t: float) -> int:
        """The index of the waypoint that the segment running at ``t`` ends at."""
        i, _ = self._pw.locate(t)
        return self._ends[i] if i >= 0 else len(self.waypoints) - 1
