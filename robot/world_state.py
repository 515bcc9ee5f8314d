"""Saving and restoring a whole pybullet world around what-if queries.

Collision checks and inverse kinematics answer their questions by moving the robot's
joints and the held box (``resetJointState``, ``resetBasePositionAndOrientation``).
Left moved, the next physics step starts from a world that never was: a held box
teleported 40 cm below the hand is pulled back by its grasp constraint within a few
steps and throws the part lying in it out of the box (the orange part that ended 50 m
below the floor, see the README's "Faults, recovery and crash safety"). So every such
query runs inside :func:`saved_state`; :func:`inside_saved_state` lets a query that
was called outside one protect the world itself instead of trusting its caller.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import pybullet as p

_open: dict[int, int] = {}
"""How many :func:`saved_state` blocks are open on each pybullet client."""


@contextmanager
def saved_state(client: int) -> Iterator[None]:
    """Restore the whole pybullet world (joints, bodies, velocities) on exit."""
    state = p.saveState(physicsClientId=client)
    _open[client] = _open.get(client, 0) + 1
    try:
        yield
    finally:
        left = _open[client] - 1
        if left:
            _open[client] = left
        else:
            del _open[client]
        p.restoreState(stateId=state, physicsClientId=client)
        p.removeState(state, physicsClientId=client)


def inside_saved_state(client: int) -> bool:
    """Whether a :func:`saved_state` block is open on ``client`` (this thread's world)."""
    return _open.get(client, 0) > 0
