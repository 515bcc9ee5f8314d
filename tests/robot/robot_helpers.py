"""Helpers of the robot tests: the workshop world, its clock and the robot in it."""

from __future__ import annotations

from pathlib import Path

from agr.robot.faults import FaultInjector
from agr.robot.robot import Robot
from agr.worlds.clock import SimClock
from agr.worlds.geometry import Pose2D
from agr.worlds.scene import Scene

WORKSHOP = Path(__file__).resolve().parents[2] / "worlds" / "workshop.yaml"

# Free base poses spread over the workshop (room 10 x 6 m, rack at the north wall,
# tables at the south-west).
START_POSES = (
    Pose2D(0.0, 0.0, 0.0),
    Pose2D(-3.5, 0.8, 1.0),
    Pose2D(4.0, -1.5, 3.0),
    Pose2D(0.5, -2.2, -1.57),
)


class World:
    """A scene, its clock and (once made) its robot."""

    def __init__(self) -> None:
        self.scene = Scene.from_file(WORKSHOP)
        self.clock = SimClock.for_scene(self.scene, real_time_factor=None)
        self.clock.real_time_factor = None

    def robot(self, start: Pose2D | None = None, faults: FaultInjector | None = None) -> Robot:
        return Robot(self.scene, start=start, faults=faults)
