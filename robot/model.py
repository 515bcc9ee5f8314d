"""The mobile manipulator in pybullet: its URDF, joints, limits and low-level commands.

The robot is one fixed-base multibody (see ``worlds/assets/mobile_panda``): the base
is moved kinematically along timed trajectories, the arm, fingers and camera head are
position-controlled joints that pybullet simulates. Everything above this module
(planners, skills) talks to the robot only through :class:`MobileManipulator`.
"""

from __future__ import annotations

import atexit
import math
import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path

import pybullet as p
import pybullet_data

from agr.worlds.geometry import Pose2D

from .world_state import inside_saved_state, saved_state

ASSET_DIR = Path(__file__).resolve().parent.parent / "worlds" / "assets" / "mobile_panda"
URDF_PATH = ASSET_DIR / "mobile_panda.urdf"

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
FINGER_JOINTS = ("panda_finger_joint1", "panda_finger_joint2")
HEAD_JOINTS = ("head_pan", "head_tilt")

# Franka Emika Panda limits as published in the libfranka documentation
# ("Robot and interface specifications"): per-joint velocity, acceleration and jerk.
PANDA_MAX_VELOCITY = (2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100)
PANDA_MAX_ACCELERATION = (15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0)
PANDA_MAX_JERK = (7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0)
PANDA_MAX_TORQUE = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)

# Arm configurations: ``READY`` is Franka's usual start pose, ``TUCKED`` keeps the arm
# and a held box inside the base footprint while driving.
READY = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
TUCKED = (0.0, -1.2, 0.0, -2.75, 0.0, 1.75, 0.785)

# Dimensions of the base (metres), as in the URDF.
BASE_LENGTH = 0.64
BASE_WIDTH = 0.48
RECT_MARGIN = 0.03  # clearance of the base rectangle when docked at a table, metres
DECK_TOP = 0.40  # height of the base's top (the deck), metres
ARM_MOUNT_X = -0.04  # panda_link0 (and the riser under it) ahead of the base centre, metres
RISER_FRONT = ARM_MOUNT_X + 0.11  # the riser's front face; the free deck runs from here


@dataclass(frozen=True)
class JointLimits:
    """Per-joint kinematic limits used to time trajectories (velocity, acceleration, jerk)."""

    velocity: tuple[float, ...]
    acceleration: tuple[float, ...]
    jerk: tuple[float, ...]

    def scaled(self, velocity: float, acceleration: float, jerk: float) -> JointLimits:
        """These limits times the given factors (a real cell rarely runs at 100 %)."""
        return JointLimits(
            tuple(v * velocity for v in self.velocity),
            tuple(a * acceleration for a in self.acceleration),
            tuple(j * jerk for j in self.jerk),
        )


PANDA_LIMITS = JointLimits(PANDA_MAX_VELOCITY, PANDA_MAX_ACCELERATION, PANDA_MAX_JERK)
# The arm moves at 50 % speed, 30 % acceleration and 10 % jerk of the hardware limits,
# typical settings for carrying loads near people.
ARM_LIMITS = PANDA_LIMITS.scaled(0.5, 0.3, 0.1)
HEAD_LIMITS = JointLimits((2.0, 2.0), (4.0, 4.0), (40.0, 40.0))


@dataclass(frozen=True)
class BaseLimits:
    """Limits of the holonomic base: translation along a path, and rotation."""

    linear_velocity: float = 0.5
    linear_acceleration: float = 0.5
    linear_jerk: float = 2.0
    angular_velocity: float = 1.0
    angular_acceleration: float = 1.5
    angular_jerk: float = 6.0


def resolved_urdf() -> Path:
    """The robot URDF with ``package://franka_panda/`` pointing at pybullet_data.

    pybullet does not resolve ``package://`` URIs through its search path, so the file
    is rewritten once per process into a temporary folder.
    """
    global _RESOLVED
    if _RESOLVED is None or not _RESOLVED.exists():
        text = URDF_PATH.read_text()
        panda = Path(pybullet_data.getDataPath()) / "franka_panda"
        text = text.replace("package://franka_panda/", f"{panda.as_posix()}/")
        folder = Path(tempfile.mkdtemp(prefix="agr-robot-"))
        atexit.register(shutil.rmtree, folder, ignore_errors=True)
        _RESOLVED = folder / URDF_PATH.name
        _RESOLVED.write_text(text)
    return _RESOLVED


_RESOLVED: Path | None = None


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) of a rotation about +z."""
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


class MobileManipulator:
    """One robot in one pybullet client: joint indices, limits, state and commands."""

    def __init__(
        self,
        client: int,
        start: Pose2D,
        base_limits: BaseLimits | None = None,
        arm_limits: JointLimits = ARM_LIMITS,
    ) -> None:
        self.client = client
        self.base_limits = base_limits or BaseLimits()
        self.arm_limits = arm_limits
        self.head_limits = HEAD_LIMITS
        self.body = p.loadURDF(
            str(resolved_urdf()),
            basePosition=(start.x, start.y, 0.0),
            baseOrientation=yaw_quaternion(start.yaw),
            useFixedBase=True,
            flags=p.URDF_ENABLE_CACHED_GRAPHICS_SHAPES,
            physicsClientId=client,
        )
        names: dict[str, int] = {}
        links: dict[str, int] = {}
        lower: dict[int, float] = {}
        upper: dict[int, float] = {}
        for j in range(p.getNumJoints(self.body, physicsClientId=client)):
            info = p.getJointInfo(self.body, j, physicsClientId=client)
            names[info[1].decode()] = j
            links[info[12].decode()] = j
            lower[j], upper[j] = float(info[8]), float(info[9])
        self.arm_joints = tuple(names[n] for n in ARM_JOINTS)
        self.finger_joints = tuple(names[n] for n in FINGER_JOINTS)
        self.head_joints = tuple(names[n] for n in HEAD_JOINTS)
        self.arm_lower = tuple(lower[j] for j in self.arm_joints)
        self.arm_upper = tuple(upper[j] for j in self.arm_joints)
        self.head_lower = tuple(lower[j] for j in self.head_joints)
        self.head_upper = tuple(upper[j] for j in self.head_joints)
        self._lower, self._upper = lower, upper
        self.hand_link = links["panda_hand"]
        self.grasp_link = links["panda_grasptarget"]
        self.finger_links = (links["panda_leftfinger"], links["panda_rightfinger"])
        self.camera_link = links["camera_link"]
        self.arm_links = (
            tuple(links[n] for n in [f"panda_link{i}" for i in range(1, 8)] + ["panda_hand"])
            + self.finger_links
        )
        # pybullet's IK works on all movable joints (arm, fingers, head) in index order.
        self._movable = tuple(
            j
            for j in range(p.getNumJoints(self.body, physicsClientId=client))
            if p.getJointInfo(self.body, j, physicsClientId=client)[2] != p.JOINT_FIXED
        )
        self._base_pose = start
        self.reset_arm(TUCKED)
        self.reset_fingers(0.04)
        for j in self.head_joints:
            p.resetJointState(self.body, j, 0.0, physicsClientId=client)
        self.hold_head((0.0, 0.0))

    # --- the base -------------------------------------------------------------------
    @property
    def radius(self) -> float:
        """The radius of the circle around the base centre that holds the robot.

        The tucked arm and a held box stay inside it; the base planner inflates
        obstacles by this much.
        """
        return math.hypot(BASE_LENGTH / 2, BASE_WIDTH / 2) + 0.02

    def base_pose(self) -> Pose2D:
        return self._base_pose

    def set_base_pose(self, pose: Pose2D) -> None:
        """Move the base kinematically (the arm and anything attached follow)."""
        self._base_pose = pose
        p.resetBasePositionAndOrientation(
            self.body, (pose.x, pose.y, 0.0), yaw_quaternion(pose.yaw), physicsClientId=self.client
        )

    # --- the arm --------------------------------------------------------------------
    def arm_positions(self) -> tuple[float, ...]:
        states = p.getJointStates(self.body, self.arm_joints, physicsClientId=self.client)
        return tuple(float(s[0]) for s in states)

    def arm_velocities(self) -> tuple[float, ...]:
        states = p.getJointStates(self.body, self.arm_joints, physicsClientId=self.client)
        return tuple(float(s[1]) for s in states)

    def reset_arm(self, q: tuple[float, ...]) -> None:
        """Set the arm joints directly and hold them there (for set-up and for checks)."""
        self.set_arm_joints(q)
        self.command_arm(q, (0.0,) * len(q))

    def set_arm_joints(self, q: tuple[float, ...]) -> None:
        """Move the arm joints without touching the motors' commands.

        A what-if query (IK) must leave the motors driving where the running skill
        commanded: :func:`saved_state` restores joints, not motor targets.
        """
        for j, v in zip(self.arm_joints, q, strict=True):
            p.resetJointState(self.body, j, v, physicsClientId=self.client)

    def command_arm(self, q: tuple[float, ...], qd: tuple[float, ...]) -> None:
        """Position control towards ``q`` with feed-forward velocity ``qd``."""
        p.setJointMotorControlArray(
            self.body,
            self.arm_joints,
            p.POSITION_CONTROL,
            targetPositions=q,
            targetVelocities=qd,
            forces=PANDA_MAX_TORQUE,
            positionGains=[0.3] * len(q),
            velocityGains=[1.0] * len(q),
            physicsClientId=self.client,
        )

    # --- the fingers ----------------------------------------------------------------
    def reset_fingers(self, opening: float) -> None:
        """Set each finger's opening (0 … 0.04 m) directly."""
        for j in self.finger_joints:
            p.resetJointState(self.body, j, opening, physicsClientId=self.client)
        self.command_fingers(opening, force=20.0)

    def command_fingers(self, opening: float, force: float) -> None:
        """Drive both fingers towards ``opening`` (per finger, metres) with ``force`` N."""
        p.setJointMotorControlArray(
            self.body,
            self.finger_joints,
            p.POSITION_CONTROL,
            targetPositions=[opening, opening],
            forces=[force, force],
            positionGains=[0.05, 0.05],
            physicsClientId=self.client,
        )

    def finger_openings(self) -> tuple[float, float]:
        states = p.getJointStates(self.body, self.finger_joints, physicsClientId=self.client)
        return float(states[0][0]), float(states[1][0])

    # --- the camera head ------------------------------------------------------------
    def head_positions(self) -> tuple[float, ...]:
        states = p.getJointStates(self.body, self.head_joints, physicsClientId=self.client)
        return tuple(float(s[0]) for s in states)

    def hold_head(self, q: tuple[float, ...], qd: tuple[float, ...] = (0.0, 0.0)) -> None:
        p.setJointMotorControlArray(
            self.body,
            self.head_joints,
            p.POSITION_CONTROL,
            targetPositions=q,
            targetVelocities=qd,
            forces=[10.0, 10.0],
            physicsClientId=self.client,
        )

    def camera_pose(self) -> tuple[tuple[float, float, float], tuple[float, ...]]:
        """The camera's position and orientation (it looks along its +x, +z up)."""
        state = p.getLinkState(
            self.body, self.camera_link, computeForwardKinematics=True, physicsClientId=self.client
        )
        return tuple(state[4]), tuple(state[5])

    def camera_view_matrix(self) -> list[float]:
        """A pybullet view matrix for ``getCameraImage`` from the robot's camera."""
        pos, orn = self.camera_pose()
        m = p.getMatrixFromQuaternion(orn)
        forward = (m[0], m[3], m[6])
        up = (m[2], m[5], m[8])
        target = tuple(pos[i] + forward[i] for i in range(3))
        return list(p.computeViewMatrix(pos, target, up))

    # --- kinematics -----------------------------------------------------------------
    def link_pose(self, link: int) -> tuple[tuple[float, float, float], tuple[float, ...]]:
        """World pose of a link's frame under the current joint positions."""
        state = p.getLinkState(
            self.body, link, computeForwardKinematics=True, physicsClientId=self.client
        )
        return tuple(state[4]), tuple(state[5])

    def inverse_kinematics(
        self,
        position: tuple[float, float, float],
        orientation: tuple[float, ...],
        rest: tuple[float, ...],
        tolerance: float = 0.003,
    ) -> tuple[float, ...] | None:
        """Arm joints that put the grasp frame at a world pose, or None if unreachable.

        pybullet's damped-least-squares IK with null-space bias towards ``rest``; the
        answer is checked with forward kinematics. It moves the arm joints (never the
        motors' commands), so callers call it inside a saved-state block; called
        outside one, it restores the world itself.
        """
        if not inside_saved_state(self.client):
            with saved_state(self.client):
                return self._inverse_kinematics(position, orientation, rest, tolerance)
        return self._inverse_kinematics(position, orientation, rest, tolerance)

    def _inverse_kinematics(
        self,
        position: tuple[float, float, float],
        orientation: tuple[float, ...],
        rest: tuple[float, ...],
        tolerance: float,
    ) -> tuple[float, ...] | None:
        movable = self._movable
        arm_index = [movable.index(j) for j in self.arm_joints]
        lower = [self._lower[j] for j in movable]
        upper = [self._upper[j] for j in movable]
        ranges = [max(u - lo, 1e-3) for u, lo in zip(upper, lower, strict=True)]
        current = p.getJointStates(self.body, movable, physicsClientId=self.client)
        full_rest = [float(s[0]) for s in current]
        for i, v in zip(arm_index, rest, strict=True):
            full_rest[i] = v
        self.set_arm_joints(rest)
        for k in range(12):
            # the first solve is biased towards ``rest``; later ones refine from there
            null_space = (
                {
                    "lowerLimits": lower,
                    "upperLimits": upper,
                    "jointRanges": ranges,
                    "restPoses": full_rest,
                }
                if k == 0
                else {}
            )
            sol = p.calculateInverseKinematics(
                self.body,
                self.grasp_link,
                position,
                orientation,
                maxNumIterations=100,
                residualThreshold=1e-6,
                physicsClientId=self.client,
                **null_space,
            )
            q = tuple(min(max(float(sol[i]), lower[i]), upper[i]) for i in arm_index)
            self.set_arm_joints(q)
            pos, orn = self.link_pose(self.grasp_link)
            err = math.dist(pos, position)
            dot = abs(sum(a * b for a, b in zip(orn, orientation, strict=True)))
            if err < tolerance and dot > math.cos(0.01):
                return q
        return None
