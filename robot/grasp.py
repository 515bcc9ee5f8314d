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


UPRIGHT = 0.999  # cos of the tilt below which a box counts as tilted
MAX_TILT_COS = 0.75  # boxes tilted further (about 41°) cannot be grasped from above


def box_up(client: int, body: int) -> Vec3:
    """The box's up axis in world coordinates (z is 1 for a box standing upright)."""
    _, orn = p.getBasePositionAndOrientation(body, physicsClientId=client)
    m = p.getMatrixFromQuaternion(orn)
    return (m[2], m[5], m[8])


def aligned_grasp_orientations(closing_axis_world: Vec3, up: Vec3) -> list[Quat]:
    """The two hand orientations that point along ``-up`` and close along the axis.

    For a box that came to rest tilted (a dropped one): the hand comes down along the
    box's own up axis. For an upright box these are :func:`top_grasp_orientations`.
    """
    if up[2] >= UPRIGHT:
        return top_grasp_orientations(closing_axis_world)
    z = (-up[0], -up[1], -up[2])
    # the closing axis, made orthogonal to the approach direction
    a = closing_axis_world
    dot = a[0] * z[0] + a[1] * z[1] + a[2] * z[2]
    y = _unit((a[0] - dot * z[0], a[1] - dot * z[1], a[2] - dot * z[2]))
    out: list[Quat] = []
    for sign in (1.0, -1.0):
        ys = (sign * y[0], sign * y[1], sign * y[2])
        x = (ys[1] * z[2] - ys[2] * z[1], ys[2] * z[0] - ys[0] * z[2], ys[0] * z[1] - ys[1] * z[0])
        out.append(_quaternion(x, ys, z))
    return out


def _unit(v: Vec3) -> Vec3:
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    return (v[0] / n, v[1] / n, v[2] / n)


def _quaternion(x: Vec3, y: Vec3, z: Vec3) -> Quat:
    """The rotation whose matrix has the columns x, y, z, as (x, y, z, w)."""
    m00, m11, m22 = x[0], y[1], z[2]
    trace = m00 + m11 + m22
    if trace > 0:
        s = 0.5 / math.sqrt(trace + 1.0)
        return ((y[2] - z[1]) * s, (z[0] - x[2]) * s, (x[1] - y[0]) * s, 0.25 / s)
    if m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        return (0.25 * s, (y[0] + x[1]) / s, (z[0] + x[2]) / s, (y[2] - z[1]) / s)
    if m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        return ((y[0] + x[1]) / s, 0.25 * s, (z[1] + y[2]) / s, (z[0] - x[2]) / s)
    s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
    return ((z[0] + x[2]) / s, (z[1] + y[2]) / s, 0.25 * s, (x[1] - y[0]) / s)
