"""Where to hold a storage box: found from the box's own collision shapes.

A storage box is one rigid body made of boxes; its handle is the shape whose top is
highest. The gripper closes across the handle's narrower horizontal side, from above.
Reading the geometry from pybullet (rather than from the world file) keeps the robot
honest: it grasps what is there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pybullet as p

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]

MAX_OPENING = 0.08  # the Panda hand's full stroke, metres


@dataclass(frozen=True)
class BoxGeometry:
    """A box's handle and bottom, in the frame pybullet reports the box pose in."""

    handle_centre: Vec3
    closing_axis: Vec3  # unit, horizontal in the box frame
    handle_width: float
    bottom_z: float  # height of the bottom face below the body frame (negative)


class NotGraspableError(ValueError):
    """The box has no handle a two-finger hand can close on."""


def box_geometry(client: int, body: int) -> BoxGeometry:
    shapes = p.getCollisionShapeData(body, -1, physicsClientId=client)
    boxes = [s for s in shapes if s[2] == p.GEOM_BOX]
    if not boxes:
        raise NotGraspableError(f"body {body} has no box shapes")
    top = max(boxes, key=lambda s: s[5][2] + s[3][2] / 2)
    bottom = min(s[5][2] - s[3][2] / 2 for s in boxes)
    dx, dy = top[3][0], top[3][1]
    if min(dx, dy) > MAX_OPENING - 0.01:
        raise NotGraspableError(f"the handle of body {body} is {min(dx, dy):.3f} m wide")
    # the handle's own orientation within the body (usually none)
    m = p.getMatrixFromQuaternion(top[6])
    axis = (m[0], m[3], m[6]) if dx <= dy else (m[1], m[4], m[7])
    return BoxGeometry(tuple(top[5]), axis, min(dx, dy), bottom)


def top_grasp_orientations(closing_axis_world: Vec3) -> list[Quat]:
    """The two hand orientations that point down and close along the given axis."""
    ax, ay, _ = closing_axis_world
    yaw = math.atan2(ay, ax)
    out: list[Quat] = []
    for flip in (0.0, math.pi):
        # hand z down (roll pi about x), then the hand's y (closing) along the axis
        q = p.getQuaternionFromEuler((math.pi, 0.0, yaw + flip + math.pi / 2))
        out.append(tuple(q))
    return out


def world_grasp(client: int, body: int, geometry: BoxGeometry) -> tuple[Vec3, Vec3]:
    """The handle centre and the closing axis in world coordinates, now."""
    pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
    centre, _ = p.multiplyTransforms(pos, orn, geometry.handle_centre, (0, 0, 0, 1))
    m = p.getMatrixFromQuaternion(orn)
    a = geometry.closing_axis
    axis = (
        m[0] * a[0] + m[1] * a[1] + m[2] * a[2],
        m[3] * a[0] + m[4] * a[1] + m[5] * a[2],
        m[6] * a[0] + m[7] * a[1] + m[8] * a[2],
    )
    return tuple(centre), axis
