"""Collision checks of arm configurations against the scene and the robot itself.

The arm planner calls :meth:`ArmCollisionChecker.valid` thousands of times, so each
check is one ``performCollisionDetection`` (arm and held box against everything
else) plus a short list of closest-point queries for the link pairs of the robot that
can actually meet (pybullet's physics self-collision is off for this robot). The
checks move joints with ``resetJointState`` (and the held box): callers wrap them in
:func:`~agr.robot.world_state.saved_state`, and a check called outside one wraps itself.
"""

from __future__ import annotations

from dataclasses import dataclass

import pybullet as p

from .model import MobileManipulator
from .world_state import inside_saved_state, saved_state

__all__ = ["ArmCollisionChecker", "HeldObject", "saved_state"]


@dataclass(frozen=True)
class HeldObject:
    """A body held in the hand: its pose in the hand link's frame.

    ``riders`` are bodies carried inside it (the parts in a box): checks ignore them.
    """

    body: int
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]
    riders: frozenset[int] = frozenset()


class ArmCollisionChecker:
    """Is an arm configuration free of collisions (with a margin, in metres)?"""

    def __init__(self, robot: MobileManipulator, margin: float = 0.005) -> None:
        self.robot = robot
        self.margin = margin
        self.checks = 0
        r = robot
        # The pairs that joint limits leave able to meet: the wrist and hand against the
        # shoulder, and everything from the elbow out against the base, riser and mast.
        distal = (*r.arm_links[5:7], r.hand_link, *r.finger_links)  # link6, link7, hand …
        proximal = (-1, r.arm_joints[0] - 1, r.arm_links[0], r.arm_links[1])
        pairs = {(a, b) for a in distal for b in proximal}
        pairs |= {(-1, link) for link in r.arm_links[2:]}
        self._self_pairs = sorted(pairs)
        self._arm = set(r.arm_links)
        self._gripper = {r.hand_link, *r.finger_links, r.grasp_link}

    def valid(
        self,
        q: tuple[float, ...],
        ignore: frozenset[int] = frozenset(),
        held: HeldObject | None = None,
    ) -> bool:
        """Whether the arm at ``q`` (and ``held``) touches nothing but ``ignore``.

        The check moves the arm and the held box; outside a caller's
        :func:`saved_state` it restores the world itself (a planner's thousands of
        checks share the planner's one).
        """
        if not inside_saved_state(self.robot.client):
            with saved_state(self.robot.client):
                return self._valid(q, ignore, held)
        return self._valid(q, ignore, held)

    def _valid(self, q: tuple[float, ...], ignore: frozenset[int], held: HeldObject | None) -> bool:
        self.checks += 1
        r, c, m = self.robot, self.robot.client, self.margin
        for j, v in zip(r.arm_joints, q, strict=True):
            p.resetJointState(r.body, j, v, physicsClientId=c)
        if held is not None:
            hand_pos, hand_orn = r.link_pose(r.hand_link)
            pos, orn = p.multiplyTransforms(hand_pos, hand_orn, held.position, held.orientation)
            p.resetBasePositionAndOrientation(held.body, pos, orn, physicsClientId=c)
        if held is not None:
            ignore = ignore | held.riders | {held.body}
        p.performCollisionDetection(physicsClientId=c)
        for contact in p.getContactPoints(bodyA=r.body, physicsClientId=c):
            other = contact[2]
            if other in ignore:
                continue
            if contact[3] in self._arm and contact[8] < m:
                return False
        if held is not None:
            for contact in p.getContactPoints(bodyA=held.body, physicsClientId=c):
                other, other_link = contact[2], contact[4]
                if (other in ignore and other != r.body) or (
                    other == r.body and other_link in self._gripper
                ):
                    continue
                if contact[8] < m:
                    return False
            if p.getClosestPoints(held.body, r.body, m, linkIndexB=-1, physicsClientId=c):
                return False
        for a, b in self._self_pairs:
            if p.getClosestPoints(r.body, r.body, m, linkIndexA=a, linkIndexB=b, physicsClientId=c):
                return False
        return True
