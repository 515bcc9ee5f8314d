"""What the robot needs from the world, named as structural types.

The robot is written against these protocols rather than against
``agr.worlds.scene.Scene`` directly, so the skills can be tested on a small fixture
scene and the world side can change its internals freely. ``Scene`` satisfies
:class:`SceneLike` and ``SimClock`` satisfies :class:`ClockLike`.
"""

from __future__ import annotations

from typing import Protocol

from agr.worlds.geometry import Obstacle2D


class PlacePose(Protocol):
    """Where a box goes: the centre of its bottom face (world, metres) and its heading."""

    @property
    def x(self) -> float: ...
    @property
    def y(self) -> float: ...
    @property
    def z(self) -> float: ...
    @property
    def yaw(self) -> float: ...


class SceneLike(Protocol):
    """The pybullet scene the robot lives in (one pybullet client per scene)."""

    @property
    def client(self) -> int:
        """The pybullet physics client id: pass it as ``physicsClientId`` to every call."""
        ...

    def footprints(self) -> list[Obstacle2D]:
        """Everything on the floor the base must keep out of (tables, shelves, walls)."""
        ...

    def box_parts(self) -> list[str]:
        """The parts that have a storage box in the world."""
        ...

    def box_body(self, part_name: str) -> int:
        """The pybullet body id of the box of ``part_name`` (it has a handle on top)."""
        ...

    def inventory_drop_pose(self, part_name: str) -> PlacePose:
        """Where on the inventory table the box of ``part_name`` should be put."""
        ...

    def storage_home_pose(self, part_name: str) -> PlacePose:
        """Where the box of ``part_name`` stands in storage (a box put back goes there)."""
        ...

    def reached_bodies(self, part_name: str) -> list[int]:
        """The bodies of ``part_name`` on the inventory table (loose or in a box), in the
        worker's hands or mounted.

        The simulation's ground truth: ``place_box`` asks it before and after a place, in
        place of looking at the table, to tell a delivered part from an empty box.
        """
        ...


class ClockLike(Protocol):
    """The one simulation clock: ``step()`` advances pybullet by one time step."""

    @property
    def now(self) -> float:
        """Simulation time in seconds."""
        ...

    def step(self) -> float:
        """Advance the physics by one step; return the new time."""
        ...
