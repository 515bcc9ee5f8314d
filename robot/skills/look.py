"""``look_at(target)``: turn the mast camera's pan-tilt head to look at a 3D point.

The pan and tilt angles come in closed form from the head's geometry (the camera sits
on both axes' line of sight), the motion is a ruckig trajectory for the two head
joints, and the skill succeeds once the camera's optical axis is within a degree of
the target.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import pybullet as p

from ..outcome import FailureReason
from ..trajectory import JointTrajectory
from .base import Behaviour, Skill

if TYPE_CHECKING:
    from ..robot import Robot

Vec3 = tuple[float, float, float]
AIM_TOLERANCE = math.radians(1.0)


class LookAt(Skill):
    """Point the robot's camera at ``target`` (world metres)."""

    name = "look"

    def __init__(self, robot: Robot, target: Vec3) -> None:
        super().__init__(robot)
        self.target = target
        self.aim_error = math.inf

    def behaviour(self) -> Behaviour:
        yield
        r = self.robot
        m = r.model
        faults, _, _ = r.faults.next_run("look")
        if faults.extra_delay > 0:
            yield from self.wait(faults.extra_delay)
        goal = self.head_angles()
        if goal is None:
            return self.fail(FailureReason.NO_PATH, "the target is outside the head's range")
        traj = JointTrajectory([m.head_positions(), goal], m.head_limits)
        t0 = self._now
        while self._now - t0 < traj.duration + 0.5:
            q, qd = traj.sample(self._now - t0)
            m.hold_head(q, qd)
            if self._now - t0 >= traj.duration:
                self.aim_error = self.camera_error()
                if self.aim_error < AIM_TOLERANCE:
                    return None
            yield
        return self.fail(FailureReason.COLLISION, f"the head stopped {self.aim_error:.3f} rad off")

    def head_angles(self) -> tuple[float, float] | None:
        """Pan and tilt that aim the camera at the target, or None if out of range."""
        m = self.robot.model
        pan_pos = m.link_pose(m.head_joints[0])[0]  # the pan link's frame is on its axis
        tilt_pos = m.link_pose(m.head_joints[1])[0]
        base = m.base_pose()
        dx, dy = self.target[0] - pan_pos[0], self.target[1] - pan_pos[1]
        pan = math.atan2(dy, dx) - base.yaw
        pan = math.atan2(math.sin(pan), math.cos(pan))
        horizontal = math.hypot(self.target[0] - tilt_pos[0], self.target[1] - tilt_pos[1])
        tilt = math.atan2(tilt_pos[2] - self.target[2], horizontal)
        lo, hi = m.head_lower, m.head_upper
        if not (lo[0] <= pan <= hi[0] and lo[1] <= tilt <= hi[1]):
            return None
        return pan, tilt

    def camera_error(self) -> float:
        """The angle between the camera's optical axis and the direction to the target."""
        pos, orn = self.robot.model.camera_pose()
        mat = p.getMatrixFromQuaternion(orn)
        forward = (mat[0], mat[3], mat[6])
        d = [self.target[i] - pos[i] for i in range(3)]
        n = math.sqrt(sum(v * v for v in d))
        if n < 1e-6:
            return math.inf
        cos = sum(forward[i] * d[i] for i in range(3)) / n
        return math.acos(max(-1.0, min(1.0, cos)))
