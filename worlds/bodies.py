"""Pybullet bodies of the workshop, made of simple shapes: floor, walls, tables, boxes, worker.

Every body is built from boxes, spheres and cylinders only (no meshes), so a scene with
a few dozen of them still steps at thousands of physics steps per second. Each builder
takes the pybullet client id explicitly: a process may hold several scenes at once.
"""

from __future__ import annotations

import pybullet as p

from .geometry import Pose3D
from .hotel import Colour

Vec3 = tuple[float, float, float]
_Shape = tuple[Vec3, Vec3]
"""A box as (half extents, centre in the body frame)."""


def _rgba(colour: Colour, alpha: float = 1.0) -> list[float]:
    return [colour[0], colour[1], colour[2], alpha]


def compound_box_body(
    client: int,
    boxes: list[_Shape],
    colour: Colour,
    pose: Pose3D,
    mass: float = 0.0,
    collision: list[_Shape] | None = None,
    inertial_offset: Vec3 = (0.0, 0.0, 0.0),
) -> int:
    """One rigid body made of boxes (visual ``boxes``, collision ``collision`` or the same)."""
    col_boxes = boxes if collision is None else collision
    col = p.createCollisionShapeArray(
        shapeTypes=[p.GEOM_BOX] * len(col_boxes),
        halfExtents=[list(h) for h, _ in col_boxes],
        collisionFramePositions=[list(c) for _, c in col_boxes],
        physicsClientId=client,
    )
    vis = p.createVisualShapeArray(
        shapeTypes=[p.GEOM_BOX] * len(boxes),
        halfExtents=[list(h) for h, _ in boxes],
        visualFramePositions=[list(c) for _, c in boxes],
        physicsClientId=client,
    )
    body = int(
        p.createMultiBody(
            baseMass=mass,
            baseCollisionShapeIndex=col,
            baseVisualShapeIndex=vis,
            basePosition=list(pose.position),
            baseOrientation=list(pose.orientation),
            baseInertialFramePosition=list(inertial_offset),
            physicsClientId=client,
        )
    )
    p.changeVisualShape(body, -1, rgbaColor=_rgba(colour), physicsClientId=client)
    return body


def slab(client: int, size: Vec3, colour: Colour, pose: Pose3D, mass: float = 0.0) -> int:
    """A plain box of ``size`` centred on ``pose`` (floor, walls, parts, markers)."""
    half = (size[0] / 2, size[1] / 2, size[2] / 2)
    return compound_box_body(client, [(half, (0.0, 0.0, 0.0))], colour, pose, mass)


def table(
    client: int, size: tuple[float, float], height: float, colour: Colour, pose: Pose3D
) -> int:
    """A static table: a top and four legs to look at, one solid block to collide with.

    ``pose`` is the centre of the table's footprint on the floor. The solid collision
    block keeps the robot base and falling parts from getting under the top.
    """
    top = 0.04
    leg = 0.05
    sx, sy = size
    boxes: list[_Shape] = [((sx / 2, sy / 2, top / 2), (0.0, 0.0, height - top / 2))]
    for kx in (-1, 1):
        for ky in (-1, 1):
            centre = (kx * (sx / 2 - leg), ky * (sy / 2 - leg), (height - top) / 2)
            boxes.append(((leg / 2, leg / 2, (height - top) / 2), centre))
    solid: list[_Shape] = [((sx / 2, sy / 2, height / 2), (0.0, 0.0, height / 2))]
    return compound_box_body(client, boxes, colour, pose, 0.0, collision=solid)


def open_box(
    client: int,
    size: Vec3,
    wall: float,
    handle: tuple[float, float, float],
    colour: Colour,
    pose: Pose3D,
    mass: float,
) -> int:
    """An open-top box with a carrying bar across its top; its frame is the bottom's centre.

    ``handle`` is (bar width along x, bar thickness, rise of the bar above the rim). The
    bar runs along local y on two posts standing on the long (±y) walls.
    """
    sx, sy, sz = size
    width, thick, rise = handle
    boxes: list[_Shape] = [
        ((sx / 2, sy / 2, wall / 2), (0.0, 0.0, wall / 2)),  # bottom
        ((wall / 2, sy / 2, sz / 2), (sx / 2 - wall / 2, 0.0, sz / 2)),  # end walls
        ((wall / 2, sy / 2, sz / 2), (-sx / 2 + wall / 2, 0.0, sz / 2)),
        ((sx / 2 - wall, wall / 2, sz / 2), (0.0, sy / 2 - wall / 2, sz / 2)),  # side walls
        ((sx / 2 - wall, wall / 2, sz / 2), (0.0, -sy / 2 + wall / 2, sz / 2)),
    ]
    post_h = rise + thick / 2
    for ky in (-1, 1):
        boxes.append(
            ((width / 2, wall / 2, post_h / 2), (0.0, ky * (sy / 2 - wall / 2), sz + post_h / 2))
        )
    boxes.append(((width / 2, sy / 2, thick / 2), (0.0, 0.0, sz + rise)))  # the bar
    # No inertial offset: pybullet reports a body's pose at its centre of mass, and the
    # box's frame must be the centre of its bottom face.
    return compound_box_body(client, boxes, colour, pose, mass)


def worker(client: int, pose: Pose3D, height: float) -> int:
    """A standing person of simple shapes facing along the pose's heading (massless: it
    stays where it is put; the simulated worker turns it toward the part in hand).

    Legs, torso, arms and head are links of one body so each keeps its own colour;
    a single cylinder is what the robot can bump into.
    """
    leg_h = 0.47 * height
    torso_h = 0.33 * height
    head_r = 0.07 * height
    trousers, shirt, skin = (0.15, 0.2, 0.35), (0.2, 0.45, 0.7), (0.85, 0.68, 0.55)
    radius = 0.2

    def visual(half: Vec3, colour: Colour) -> int:
        return int(
            p.createVisualShape(
                p.GEOM_BOX,
                halfExtents=list(half),
                rgbaColor=_rgba(colour),
                physicsClientId=client,
            )
        )

    legs = visual((0.1, 0.18, leg_h / 2), trousers)
    # The base frame sits at mid-leg height; the cylinder stands on the floor.
    col = p.createCollisionShape(
        p.GEOM_CYLINDER,
        radius=radius,
        height=height,
        collisionFramePosition=[0, 0, height / 2 - leg_h / 2],
        physicsClientId=client,
    )
    torso = visual((0.11, 0.2, torso_h / 2), shirt)
    arm = visual((0.045, 0.045, torso_h * 0.45), shirt)
    head = p.createVisualShape(
        p.GEOM_SPHERE, radius=head_r, rgbaColor=_rgba(skin), physicsClientId=client
    )
    links = [
        (torso, (0.0, 0.0, leg_h / 2 + torso_h / 2)),
        (head, (0.0, 0.0, leg_h / 2 + torso_h + head_r)),
        (arm, (0.05, 0.245, leg_h / 2 + torso_h * 0.5)),
        (arm, (0.05, -0.245, leg_h / 2 + torso_h * 0.5)),
    ]
    n = len(links)
    base = (pose.position[0], pose.position[1], pose.position[2] + leg_h / 2)
    return int(
        p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=col,
            baseVisualShapeIndex=legs,
            basePosition=list(base),
            baseOrientation=list(pose.orientation),
            linkMasses=[0.0] * n,
            linkCollisionShapeIndices=[-1] * n,
            linkVisualShapeIndices=[v for v, _ in links],
            linkPositions=[list(c) for _, c in links],
            linkOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
            linkInertialFramePositions=[[0.0, 0.0, 0.0]] * n,
            linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * n,
            linkParentIndices=[0] * n,
            linkJointTypes=[p.JOINT_FIXED] * n,
            linkJointAxis=[[0.0, 0.0, 1.0]] * n,
            physicsClientId=client,
        )
    )
