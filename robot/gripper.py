"""The two-finger hand: closing on a handle, holding a box, letting it go (or slip).

A box is attached to the hand with a fixed constraint only once both fingers touch
it, and only for as long as it is held: the constraint stands in for the friction a
real Panda hand relies on, which pybullet cannot keep stable through fast base
motions. A scheduled slip (fault injection) removes the constraint and opens the
fingers, so the box falls under physics and nothing is left attached.
"""

from __future__ import annotations

import dataclasses
import math

import pybullet as p

from .collision import HeldObject
from .model import MobileManipulator

OPEN = 0.04  # per finger, metres
GRIP_FORCE = 40.0  # N per finger
HOLD_FORCE = 300.0  # N, the strength of the attachment


class Gripper:
    """Finger commands, contact tests and the attachment of the held box."""

    def __init__(self, robot: MobileManipulator) -> None:
        self.robot = robot
        self.held: HeldObject | None = None
        self.held_part: str | None = None
        self._constraint: int | None = None
        self._slip_at: float | None = None
        self.slipped = False

    # --- fingers --------------------------------------------------------------------
    def open(self) -> None:
        self.robot.command_fingers(OPEN, force=GRIP_FORCE)

    def close(self) -> None:
        self.robot.command_fingers(0.0, force=GRIP_FORCE)

    def touching(self, body: int) -> tuple[bool, bool]:
        """Whether the left and the right finger are in contact with ``body``."""
        r = self.robot
        left, right = (
            bool(p.getContactPoints(r.body, body, linkIndexA=link, physicsClientId=r.client))
            for link in r.finger_links
        )
        return left, right

    # --- attachment -----------------------------------------------------------------
    def attach(self, body: int, part: str) -> HeldObject:
        """Fix ``body`` to the hand where it is now (both fingers must touch it)."""
        r, c = self.robot, self.robot.client
        riders = _riders(c, body, r.body)  # before the filter change below clears contacts
        _wake(c, body)
        hand = p.getLinkState(r.body, r.hand_link, computeForwardKinematics=True, physicsClientId=c)
        box_pos, box_orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
        # the constraint frame is relative to the hand's centre of mass ...
        inv_pos, inv_orn = p.invertTransform(hand[0], hand[1])
        rel_pos, rel_orn = p.multiplyTransforms(inv_pos, inv_orn, box_pos, box_orn)
        self._constraint = p.createConstraint(
            r.body,
            r.hand_link,
            body,
            -1,
            p.JOINT_FIXED,
            (0, 0, 0),
            rel_pos,
            (0, 0, 0),
            rel_orn,
            (0, 0, 0, 1),
            physicsClientId=c,
        )
        p.changeConstraint(self._constraint, maxForce=HOLD_FORCE, physicsClientId=c)
        # The constraint is the grasp now: finger contacts would only fight it (and make
        # each physics step several times dearer), so they are off while it holds.
        self._finger_contacts(body, enabled=False)
        r.command_fingers(min(r.finger_openings()), force=GRIP_FORCE)  # stay on the handle
        # ... while collision checks place the box relative to the hand's link frame
        inv_pos, inv_orn = p.invertTransform(hand[4], hand[5])
        link_pos, link_orn = p.multiplyTransforms(inv_pos, inv_orn, box_pos, box_orn)
        self.held = HeldObject(
            body,
            tuple(link_pos),
            tuple(link_orn),
            riders,
        )
        self.held_part = part
        self.slipped = False
        return self.held

    def release(self) -> None:
        """Let go: remove the attachment and open the fingers."""
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=self.robot.client)
        if self.held is not None:
            self._finger_contacts(self.held.body, enabled=True)
            _wake(self.robot.client, self.held.body)
        self._constraint = None
        self.held = None
        self.held_part = None
        self._slip_at = None
        self.open()

    def holding(self, tolerance: float = 0.02) -> bool:
        """Whether the held box is still where the hand holds it (within ``tolerance`` m)."""
        if self.held is None or self._constraint is None:
            return False
        r, c = self.robot, self.robot.client
        hand_pos, hand_orn = r.link_pose(r.hand_link)
        want, _ = p.multiplyTransforms(
            hand_pos, hand_orn, self.held.position, self.held.orientation
        )
        have, _ = p.getBasePositionAndOrientation(self.held.body, physicsClientId=c)
        return math.dist(want, have) < tolerance

    def riders_in_box(self) -> frozenset[int]:
        """The riders of the held box that still lie in it; the others are riders no more.

        The base moves the held box and its riders together (kinematically); a part that
        has left the box (thrown out, fallen off) must stay where physics put it, not be
        dragged through walls and floors with the robot.
        """
        held = self.held
        if held is None:
            return frozenset()
        inside = frozenset(b for b in held.riders if _inside(self.robot.client, held.body, b))
        if inside != held.riders:
            self.held = dataclasses.replace(held, riders=inside)
        return inside

    def _finger_contacts(self, body: int, enabled: bool) -> None:
        r = self.robot
        for link in (r.hand_link, *r.finger_links):
            p.setCollisionFilterPair(r.body, body, link, -1, int(enabled), physicsClientId=r.client)

    # --- fault injection ------------------------------------------------------------
    def schedule_slip(self, at_time: float) -> None:
        """Make the held box slip out of the hand at simulation time ``at_time``."""
        self._slip_at = at_time

    def step(self, now: float) -> None:
        """Called by every skill each step while the hand may hold something."""
        if self._slip_at is not None and now >= self._slip_at and self.held is not None:
            self.release()
            self.slipped = True


def _wake(client: int, body: int) -> None:
    """Wake a body that may be sleeping (scenes let resting boxes sleep)."""
    p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_WAKE_UP, physicsClientId=client)


def _riders(client: int, box: int, robot: int) -> frozenset[int]:
    """Bodies lying in the box (touching it, their centre above its bottom, inside its rim)."""
    out = set()
    for c in p.getContactPoints(bodyA=box, physicsClientId=client):
        other = c[2]
        if other != robot and _inside(client, box, other):
            out.add(other)
    return frozenset(out)


def _inside(client: int, box: int, body: int) -> bool:
    """Whether the centre of ``body`` lies within the box's bounding box."""
    lo, hi = p.getAABB(box, physicsClientId=client)
    pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=client)
    return all(lo[i] < pos[i] < hi[i] for i in range(3))
