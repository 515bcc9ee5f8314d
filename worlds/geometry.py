"""Small geometric value types shared by the world, the robot and perception."""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: position in metres, heading in radians (world frame)."""

    x: float
    y: float
    yaw: float = 0.0

    def distance_to(self, other: Pose2D) -> float:
        return math.hypot(self.x - other.x, self.y - other.y)


@dataclass(frozen=True)
class Obstacle2D:
    """An oriented rectangle on the floor that the robot base must not enter."""

    name: str
    cx: float
    cy: float
    size_x: float
    size_y: float
    yaw: float = 0.0

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether the point lies inside the rectangle grown by ``margin``."""
        c, s = math.cos(-self.yaw), math.sin(-self.yaw)
        dx, dy = x - self.cx, y - self.cy
        lx, ly = c * dx - s * dy, s * dx + c * dy
        return abs(lx) <= self.size_x / 2 + margin and abs(ly) <= self.size_y / 2 + margin


@dataclass(frozen=True)
class Pose3D:
    """A pose in space: position in metres and an (x, y, z, w) quaternion, as pybullet uses."""

    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    @staticmethod
    def from_yaw(x: float, y: float, z: float, yaw: float = 0.0) -> Pose3D:
        """An upright pose turned by ``yaw`` about the vertical axis."""
        return Pose3D((x, y, z), (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)))

    @property
    def x(self) -> float:
        return self.position[0]

    @property
    def y(self) -> float:
        return self.position[1]

    @property
    def z(self) -> float:
        return self.position[2]

    @property
    def yaw(self) -> float:
        """Heading about the vertical axis (exact for upright poses)."""
        qx, qy, qz, qw = self.orientation
        return math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))

    def planar(self) -> Pose2D:
        """The pose projected on the floor."""
        return Pose2D(self.position[0], self.position[1], self.yaw)
