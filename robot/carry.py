"""Where the arm holds a box while the base drives, and straight hand motions near boxes.

A held box is carried low, level, just above the robot's deck in front of the arm's
riser, its long side across the robot: the strip of deck there (18 cm) is longer than
the box is wide (16 cm), so a box that slips from the hand drops 1.5 cm and lands
flat on the deck, where the hand picks it up again. (Carried high in the stowed pose,
a slipped box fell 55 cm and mostly tipped over or bounced off the deck.)

The same module gives the straight-line hand motions of the last centimetres to a
handle: IK along a straight segment of the grasp frame, each solve seeded from the
last, so the fingers come straight down around the handle instead of sweeping
sideways through the box as a joint-space line can.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import pybullet as p

from .arm_planner import Config
from .collision import HeldObject, saved_state
from .grasp import BoxGeometry, Quat, Vec3
from .model import BASE_LENGTH, DECK_TOP, RISER_FRONT

if TYPE_CHECKING:
    from .robot import Robot

CARRY_GAP = 0.015  # metres between the carried box's bottom and the deck
CARRY_ABOVE = 0.12  # metres above the carrying pose that the arm comes down from
DECK_CENTRE_X = (RISER_FRONT + BASE_LENGTH / 2) / 2  # base frame, the free strip's middle
LINE_STEP = 0.03  # metres between IK solves along a straight hand motion
MAX_LINE_JOINT_STEP = 0.25  # rad: the most a joint may turn between two solves on a line


def grasp_frame_for_box(
    robot: Robot, held: HeldObject, box_pos: Vec3, box_orn: Quat
) -> tuple[Vec3, Quat]:
    """Where the grasp frame must be for the held box to stand at ``box_pos``/``box_orn``."""
    m = robot.model
    # hand = box * inverse(hand->box); grasp frame = hand * (hand->grasp)
    inv_pos, inv_orn = p.invertTransform(held.position, held.orientation)
    hand_pos, hand_orn = p.multiplyTransforms(box_pos, box_orn, inv_pos, inv_orn)
    hand_now = m.link_pose(m.hand_link)
    grasp_now = m.link_pose(m.grasp_link)
    hinv_pos, hinv_orn = p.invertTransform(*hand_now)
    rel_pos, rel_orn = p.multiplyTransforms(hinv_pos, hinv_orn, *grasp_now)
    g_pos, g_orn = p.multiplyTransforms(hand_pos, hand_orn, rel_pos, rel_orn)
    return (g_pos[0], g_pos[1], g_pos[2]), (g_orn[0], g_orn[1], g_orn[2], g_orn[3])


def carry_configs(
    robot: Robot, held: HeldObject, geometry: BoxGeometry
) -> tuple[Config, ...] | None:
    """Arm waypoints straight down to the carrying pose, from ``CARRY_ABOVE`` above it.

    The box is level with its long side across the base; of the two such yaws the first
    that IK reaches without a collision is taken. None when neither works (an odd
    grasp): the caller then carries the box in the stowed pose.
    """
    m = robot.model
    base = m.base_pose()
    c, s = math.cos(base.yaw), math.sin(base.yaw)
    x, y = base.x + c * DECK_CENTRE_X, base.y + s * DECK_CENTRE_X
    z = DECK_TOP + CARRY_GAP - geometry.bottom_z
    checker = robot.arm_planner.checker
    with saved_state(m.client):
        current = m.arm_positions()
        for flip in (0.0, math.pi):
            q = p.getQuaternionFromEuler((0.0, 0.0, base.yaw + math.pi / 2 + flip))
            orn = (q[0], q[1], q[2], q[3])
            above_pose = grasp_frame_for_box(robot, held, (x, y, z + CARRY_ABOVE), orn)
            at_pose = grasp_frame_for_box(robot, held, (x, y, z), orn)
            for start in (current, robot.stow):
                # solved at the carrying pose and traced up from there: IK from the
                # arm's usual poses finds the low pose more reliably than the one above
                at = m.inverse_kinematics(*at_pose, start)
                if at is None or not checker.valid(at, held=held):
                    continue
                # as far up as the arm can go straight (close to the shoulder the
                # elbow soon reaches its limit); the planner brings it to the top
                line = straight_line(
                    robot, at, above_pose[0], above_pose[1], held=held, partial=True
                )
                if line is not None:
                    return tuple(reversed(line))
    return None


def straight_line(
    robot: Robot,
    start: Config,
    goal: Vec3,
    orientation: Quat,
    ignore: frozenset[int] = frozenset(),
    held: HeldObject | None = None,
    partial: bool = False,
) -> tuple[Config, ...] | None:
    """Joint waypoints that move the grasp frame in a straight line from ``start`` to ``goal``.

    The orientation stays; every waypoint is collision-checked (``ignore`` may be
    touched) and no joint turns more than ``MAX_LINE_JOINT_STEP`` between two of them.
    None when IK loses the line (a joint limit, another branch) or a waypoint collides;
    with ``partial``, the stretch of the line up to there instead.
    """
    m = robot.model
    checker = robot.arm_planner.checker
    with saved_state(m.client):
        m.set_arm_joints(start)
        here, _ = m.link_pose(m.grasp_link)
        n = max(math.ceil(math.dist(here, goal) / LINE_STEP), 1)
        out: list[Config] = [start]
        for k in range(1, n + 1):
            f = k / n
            point = (
                here[0] + (goal[0] - here[0]) * f,
                here[1] + (goal[1] - here[1]) * f,
                here[2] + (goal[2] - here[2]) * f,
            )
            q = m.inverse_kinematics(point, orientation, out[-1])
            if (
                q is None
                or max(abs(a - b) for a, b in zip(q, out[-1], strict=True)) > MAX_LINE_JOINT_STEP
                or not checker.valid(q, ignore, held)
            ):
                return tuple(out) if partial else None
            out.append(q)
    return tuple(out)
