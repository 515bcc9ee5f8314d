"""The robot as the rest of the system sees it: one object per robot in a scene.

:class:`Robot` owns the pybullet model, the hand, both planners and the fault
injector, keeps the temporary obstacles that faults put in the way, and makes the
skills (``navigate_to``, ``pick_box``, ``place_box``, ``look_at``, ``bring``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pybullet as p

from agr.worlds.geometry import Obstacle2D, Pose2D
from agr.worlds.layout import overlap, overlaps_any

from .arm_planner import ArmPlanner, Config
from .base_planner import Bounds2D, FootprintMap
from .carry import DECK_CENTRE_X
from .collision import saved_state
from .destination import Destination
from .faults import FaultInjector
from .gripper import Gripper
from .interface import SceneLike
from .model import (
    ARM_MOUNT_X,
    BASE_LENGTH,
    BASE_WIDTH,
    DECK_TOP,
    READY,
    RECT_MARGIN,
    BaseLimits,
    MobileManipulator,
)
from .ompl_util import quiet_ompl
from .skills import Bring, LookAt, NavigateTo, PickBox, PlaceBox

# Where the hand waits while the base drives: above the front of the deck, hand down
# (base-frame x and height of the grasp frame, in metres; the first that works wins).
STOW_CANDIDATES = ((0.20, 1.10), (0.18, 1.15), (0.22, 1.05), (0.15, 1.20), (0.25, 1.15))
# Stop-overs between reaching out and stowing, same convention.
VIA_CANDIDATES = ((0.45, 1.0), (0.40, 1.1), (0.50, 0.95))
MODEL_NAME = "mobile_panda"  # what world files name this robot (robot.model)
# How far from the arm mount the base stops to pick up a box from the floor (metres).
FLOOR_REACH = (0.52, 0.62)


def base_limits_of(world: Any) -> BaseLimits:
    """The base limits a world file asks for (``robot.base``), jerk from our defaults."""
    spec = world.robot.base
    d = BaseLimits()
    return BaseLimits(
        linear_velocity=float(spec.max_speed),
        linear_acceleration=float(spec.max_accel),
        linear_jerk=d.linear_jerk,
        angular_velocity=float(spec.max_yaw_rate),
        angular_acceleration=float(spec.max_yaw_accel),
        angular_jerk=d.angular_jerk,
    )


class Robot:
    """The mobile manipulator in a scene, and the factory of its skills."""

    def __init__(
        self,
        scene: SceneLike,
        start: Pose2D | None = None,
        faults: FaultInjector | None = None,
        base_limits: BaseLimits | None = None,
        bounds: Bounds2D | None = None,
    ) -> None:
        quiet_ompl()
        self.scene = scene
        world = getattr(scene, "world", None)
        if world is not None and world.robot.model != MODEL_NAME:
            raise ValueError(
                f"world asks for robot model '{world.robot.model}'; agr.robot provides "
                f"'{MODEL_NAME}'"
            )
        if start is None:
            if world is None:
                raise ValueError("a scene without a world file needs an explicit start pose")
            start = world.robot.start.planar()
        if base_limits is None and world is not None:
            base_limits = base_limits_of(world)
        if faults is None:
            faults = FaultInjector.from_world(world) if world is not None else FaultInjector()
        self.faults = faults
        self.model = MobileManipulator(scene.client, start, base_limits)
        self.gripper = Gripper(self.model)
        self.arm_planner = ArmPlanner(self.model)
        self.bounds = bounds
        self.floor_reach = FLOOR_REACH
        # where the camera looks for a box dropped on the deck (base frame, metres)
        self.deck_spot = (DECK_CENTRE_X, 0.0, DECK_TOP + 0.05)
        # the way from the stowed pose down into the carrying pose the last pick took:
        # the arm leaves that low pose the same way back, before planning anything else
        self.carry_line: tuple[Config, ...] = ()
        self.carry_approach: tuple[Config, ...] = ()  # its planned part, reused
        self._temporary: dict[str, tuple[Obstacle2D, int]] = {}
        self.stow = self._hand_down_configs(STOW_CANDIDATES, first_only=True)[0]
        self.vias = tuple(self._hand_down_configs(VIA_CANDIDATES))
        self.model.reset_arm(self.stow)

    @property
    def client(self) -> int:
        return self.scene.client

    # --- the floor map --------------------------------------------------------------
    def obstacles(self) -> list[Obstacle2D]:
        """What the base must avoid now: the scene's footprints and temporary obstacles."""
        return list(self.scene.footprints()) + [o for o, _ in self._temporary.values()]

    def footprint_map(self, radius: float | None = None) -> FootprintMap:
        obstacles = self.obstacles()
        bounds = self.bounds or Bounds2D.around(obstacles)
        return FootprintMap(obstacles, self.model.radius if radius is None else radius, bounds)

    def rect_free(self, pose: Pose2D, obstacles: list[Obstacle2D] | None = None) -> bool:
        """Whether the base rectangle (plus a margin) at ``pose`` touches no obstacle."""
        rect = Obstacle2D(
            "robot",
            pose.x,
            pose.y,
            BASE_LENGTH + 2 * RECT_MARGIN,
            BASE_WIDTH + 2 * RECT_MARGIN,
            pose.yaw,
        )
        reach = math.hypot(rect.size_x, rect.size_y) / 2
        for o in obstacles if obstacles is not None else self.obstacles():
            # bounding circles apart: no overlap, skip the separating-axis test
            if (
                math.hypot(o.cx - pose.x, o.cy - pose.y)
                > reach + math.hypot(o.size_x, o.size_y) / 2
            ):
                continue
            if overlap(rect, o):
                return False
        return True

    def add_temporary_obstacle(self, obstacle: Obstacle2D, height: float = 0.8) -> None:
        """Put a block on the floor (a fault: something left in the way)."""
        c = self.client
        half = (obstacle.size_x / 2, obstacle.size_y / 2, height / 2)
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=c)
        vis = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=(1.0, 0.5, 0.0, 1.0), physicsClientId=c
        )
        q = p.getQuaternionFromEuler((0, 0, obstacle.yaw))
        body = p.createMultiBody(
            0,
            col,
            vis,
            basePosition=(obstacle.cx, obstacle.cy, height / 2),
            baseOrientation=q,
            physicsClientId=c,
        )
        self._temporary[obstacle.name] = (obstacle, body)

    def remove_temporary_obstacle(self, name: str) -> None:
        entry = self._temporary.pop(name, None)
        if entry is not None:
            p.removeBody(entry[1], physicsClientId=self.client)

    def approach_pose(
        self, target: tuple[float, float], reach: tuple[float, float] = (0.45, 0.7)
    ) -> Pose2D | None:
        """A base pose facing ``target`` (x, y) with the arm mount within ``reach`` of it.

        Docked poses may be closer to tables than the planning radius allows (the base
        rectangle is checked); navigation drives the last stretch straight in. The
        nearest such pose to the robot among the directions that work is returned.
        """
        here = self.model.base_pose()
        steps = int((reach[1] - reach[0]) / 0.02) + 1
        yaw = np.pi * (np.arange(32) / 16 - 1)  # (32,) directions
        cos, sin = np.array([math.cos(a) for a in yaw]), np.array([math.sin(a) for a in yaw])
        d = reach[0] + np.arange(steps) * 0.02 + ARM_MOUNT_X  # (steps,) mount distances
        xs = target[0] - d[None, :] * cos[:, None]
        ys = target[1] - d[None, :] * sin[:, None]
        yaws = np.broadcast_to(yaw[:, None], xs.shape)
        size = (BASE_LENGTH + 2 * RECT_MARGIN, BASE_WIDTH + 2 * RECT_MARGIN)
        rects = np.stack(
            (xs, ys, np.full(xs.shape, size[0]), np.full(xs.shape, size[1]), yaws), axis=-1
        ).reshape(-1, 5)
        free = ~overlaps_any(rects, self.obstacles()).reshape(xs.shape)
        best: tuple[float, float, Pose2D] | None = None
        for k in np.flatnonzero(free.any(axis=1)):  # each direction's nearest free distance
            i = int(np.argmax(free[k]))
            pose = Pose2D(float(xs[k, i]), float(ys[k, i]), float(yaw[k]))
            key = (round(float(d[i]), 3), here.distance_to(pose))
            if best is None or key < best[:2]:
                best = (*key, pose)
        return best[2] if best else None

    # --- the arm --------------------------------------------------------------------
    def _hand_down_configs(
        self, candidates: tuple[tuple[float, float], ...], first_only: bool = False
    ) -> list[Config]:
        """Arm configurations with the hand pointing down at base-frame (x, height) spots.

        Found once by IK; joint configurations do not depend on where the base is.
        """
        m = self.model
        out: list[Config] = []
        with saved_state(self.client):
            base = m.base_pose()
            c, s = math.cos(base.yaw), math.sin(base.yaw)
            down = p.getQuaternionFromEuler((math.pi, 0.0, base.yaw + math.pi))
            for x, z in candidates:
                target = (base.x + c * x, base.y + s * x, z)
                q = m.inverse_kinematics(target, tuple(down), READY)
                if q is not None and self.arm_planner.checker.valid(q):
                    out.append(q)
                    if first_only:
                        break
        return out or [READY]

    def move_base(self, pose: Pose2D) -> None:
        """Move the base kinematically, and what the hand holds (and its contents) with it.

        The base is teleported each physics step along its timed trajectory, which the
        hand's constraint would only follow with a lag; moving the held box by the same
        rigid motion keeps the grasp exact, as on a real robot carrying it. A part that
        has left the box is no longer moved (:meth:`Gripper.riders_in_box`).
        """
        old = self.model.base_pose()
        self.model.set_base_pose(pose)
        held = self.gripper.held
        if held is None:
            return
        riders = self.gripper.riders_in_box()
        c = self.client
        old_pos, old_orn = (old.x, old.y, 0.0), p.getQuaternionFromEuler((0, 0, old.yaw))
        new_pos, new_orn = (pose.x, pose.y, 0.0), p.getQuaternionFromEuler((0, 0, pose.yaw))
        inv_pos, inv_orn = p.invertTransform(old_pos, old_orn)
        for body in (held.body, *riders):
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
            local = p.multiplyTransforms(inv_pos, inv_orn, pos, orn)
            moved = p.multiplyTransforms(new_pos, new_orn, *local)
            p.resetBasePositionAndOrientation(body, *moved, physicsClientId=c)

    def carry_exit(self) -> tuple[tuple[Config, ...], tuple[Config, ...]]:
        """The way from the carrying pose back to the stowed pose, if the arm is in it.

        Empty when the arm is elsewhere. From just above the deck the arm planner has
        little room to find a way out (with a box in the hand it often times out); back
        the way the arm came down, nothing needs planning. Two parts: the straight way
        up off the deck (to be run slowly, as it came down) and the planned way on.
        """
        line, way = self.carry_line, self.carry_approach
        here = self.model.arm_positions()
        if not line or max(abs(a - b) for a, b in zip(here, line[-1], strict=True)) > 0.05:
            return (), ()
        return tuple(reversed(line)), tuple(reversed(way))

    def hold_still(self) -> None:
        """Hold the arm and the head where they are."""
        m = self.model
        m.command_arm(m.arm_positions(), (0.0,) * len(m.arm_joints))
        m.hold_head(m.head_positions())

    # --- skills ---------------------------------------------------------------------
    def navigate_to(self, goal: Pose2D) -> NavigateTo:
        return NavigateTo(self, goal)

    def pick_box(self, part: str) -> PickBox:
        return PickBox(self, part)

    def place_box(self, part: str, to: Destination = "inventory") -> PlaceBox:
        return PlaceBox(self, part, to)

    def look_at(self, target: tuple[float, float, float]) -> LookAt:
        return LookAt(self, target)

    def bring(self, part: str) -> Bring:
        return Bring(self, part)
