"""Tree leaves that drive the robot: navigate, look_at, find_box, pick_box, place_box.

Each wraps one robot skill (``agr.robot``): the skill starts when the node starts, is
stepped with every physics step by the run's clock, and its typed outcome decides the
node's status. A failure writes its reason (``no_path``, ``grasp_slipped``, ...) to
``failure`` so recovery branches and the delivery report can use it. A node stopped
from above (a timeout, a hot reload) cancels its skill.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from agr.app import events
from agr.app.tree.context import BuildContext
from agr.app.tree.registry import NodeSpec, NodeType
from agr.worlds.geometry import Pose2D
from agr.worlds.schema import spec

from .base import AgrLeaf


@dataclass(frozen=True)
class NavigateParams:
    """Parameters of navigate."""

    to: Literal["storage", "inventory", "home"] = spec(
        "storage: in front of the part's box; inventory: at the inventory table; home: start"
    )
    part: str = spec("the part whose box is fetched or delivered ({task.part})", default="")


@dataclass(frozen=True)
class PartParams:
    """Parameters of the box skills."""

    part: str = spec("the part whose box is meant ({task.part})")


@dataclass(frozen=True)
class LookParams:
    """Parameters of look_at."""

    target: Literal["box", "inventory", "workspace"] = spec("what the robot camera points at")
    part: str = spec("for target box: whose box", default="")


@dataclass(frozen=True)
class FindParams:
    """Parameters of find_box."""

    part: str = spec("the part whose box must be recognised ({task.part})")
    min_confidence: float = spec("the classifier's confidence needed", default=0.5, ge=0, le=1)


class _StepWithClock:
    """Steps a skill from the simulation clock (once per physics step)."""

    def __init__(self, skill: Any) -> None:
        self.skill = skill

    def step(self, now: float, dt: float) -> None:
        self.skill.step(now)


class SkillNode(AgrLeaf):
    """Runs one robot skill; subclasses say which (:meth:`make`)."""

    skill_name = "skill"

    def __init__(self, ctx: BuildContext, node: NodeSpec) -> None:
        super().__init__(ctx, node)
        self.skill: Any = None
        self.adapter: _StepWithClock | None = None
        self.params: dict[str, Any] = {}

    def make(self, robot: Any) -> Any:
        raise NotImplementedError

    def initialise(self) -> None:
        robot = self.ctx.service("robot", self.name)
        clock = self.ctx.service("clock", self.name)
        self.params = {k: self.param(k) for k in vars(self.spec.params)}
        self.skill = self.make(robot)
        self.publish(
            events.SKILL_STARTED, skill=self.skill_name, node=self.name, params=self.params
        )
        if self.skill is None:
            return
        self.skill.start()
        self.skill.step(clock.now)
        self.adapter = _StepWithClock(self.skill)
        clock.add(self.adapter)

    def update(self) -> Status:
        if self.skill is None:
            return self._finish(False, "target_missing", self.feedback_message)
        self.report_progress()
        outcome = self.skill.outcome
        if outcome is None:
            return Status.RUNNING
        reason = outcome.reason.value if outcome.reason is not None else None
        return self._finish(outcome.succeeded, reason, outcome.detail, outcome.duration_s)

    def report_progress(self) -> None:
        """Hook for skills with something to show while they run (a planned path)."""

    def _finish(self, ok: bool, reason: str | None, detail: str, duration: float = 0.0) -> Status:
        self._detach()
        if not ok:
            self.write("failure", reason)
        self.feedback_message = "succeeded" if ok else f"{reason}: {detail}"
        self.publish(
            events.SKILL_FINISHED,
            skill=self.skill_name,
            node=self.name,
            outcome="succeeded" if ok else "failed",
            reason=reason,
            detail=detail,
            duration=duration,
            params=self.params,
        )
        return Status.SUCCESS if ok else Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.skill is not None and self.skill.outcome is None:
            self.skill.cancel()
            self.publish(
                events.SKILL_FINISHED,
                skill=self.skill_name,
                node=self.name,
                outcome="failed",
                reason="canceled",
                detail="stopped by the tree",
                duration=0.0,
                params=self.params,
            )
        self._detach()

    def _detach(self) -> None:
        if self.adapter is not None:
            self.ctx.service("clock", self.name).remove(self.adapter)
            self.adapter = None


class Navigate(SkillNode):
    skill_name = "navigate"

    def make(self, robot: Any) -> Any:
        self.shown = 0
        to, part = self.params["to"], self.params["part"]
        scene = robot.scene
        goal: Pose2D | None
        if to == "home":
            goal = scene.world.robot.start.planar()
        else:
            if part not in scene.box_parts():
                self.feedback_message = f"no box of part '{part}'"
                return None
            if to == "storage":
                if not scene.box_in_storage(part):
                    self.feedback_message = f"the box of part '{part}' is not in storage"
                    return None
                box = scene.storage_box_pose(part)
                goal = robot.approach_pose((box.x, box.y))
            else:
                drop = scene.inventory_drop_pose(part)
                goal = robot.approach_pose((drop.x, drop.y))
        if goal is None:
            self.feedback_message = f"no base pose reaches the {to}"
            return None
        self.goal = (goal.x, goal.y, goal.yaw)
        self.publish(events.PLAN_PATH, points=[(goal.x, goal.y)], goal=self.goal)
        return robot.navigate_to(goal)

    shown = 0
    goal: tuple[float, float, float] | None = None

    def report_progress(self) -> None:
        paths = getattr(self.skill, "paths", [])
        if len(paths) > self.shown:  # a new plan (the first, or a re-plan)
            self.shown = len(paths)
            points = [(p.x, p.y) for p in paths[-1]]
            self.publish(events.PLAN_PATH, points=points, goal=self.goal)


class PickBox(SkillNode):
    skill_name = "pick_box"

    def make(self, robot: Any) -> Any:
        part = self.params["part"]
        if part in robot.scene.box_parts():
            grasp = robot.scene.box_grasp_pose(part)
            self.publish(events.PLAN_PATH, points=[], arm_goal=(grasp.x, grasp.y, grasp.z))
        return robot.pick_box(part)


class PlaceBox(SkillNode):
    skill_name = "place_box"

    def make(self, robot: Any) -> Any:
        part = self.params["part"]
        if part in robot.scene.box_parts():
            drop = robot.scene.inventory_drop_pose(part)
            self.publish(events.PLAN_PATH, points=[], arm_goal=(drop.x, drop.y, drop.z))
        return robot.place_box(part)


class LookAt(SkillNode):
    skill_name = "look_at"

    def make(self, robot: Any) -> Any:
        scene = robot.scene
        target = self.params["target"]
        if target == "box":
            part = self.params["part"]
            if part not in scene.box_parts() or not scene.box_in_storage(part):
                self.feedback_message = f"no box of part '{part}' in storage"
                return None
            pose = scene.storage_box_pose(part)
            point = (pose.x, pose.y, pose.z + 0.05)
        else:
            table = scene.world.table(target)
            point = (table.pose.x, table.pose.y, table.height)
        return robot.look_at(point)


class FindBox(AgrLeaf):
    """Checks with the robot camera that the box in front holds the wanted part."""

    def update(self) -> Status:
        part = self.param("part")
        perception = self.ctx.service("perception", self.name)
        camera = self.ctx.service("robot_camera", self.name)
        frame, truth = camera(part)
        reading = perception.classify_box(frame, truth=truth)
        ok = reading.part == part and reading.confidence >= self.spec.params.min_confidence
        self.publish(
            events.OBSERVATION,
            action="find_box",
            part=part,
            seen=reading.part,
            confidence=reading.confidence,
            ok=ok,
            camera="robot",
        )
        if not ok:
            self.write("failure", "target_missing")
            self.feedback_message = f"saw {reading.part or 'nothing'} ({reading.confidence:.2f})"
            return Status.FAILURE
        self.feedback_message = f"found {part} ({reading.confidence:.2f})"
        return Status.SUCCESS


def _builder(cls: type[AgrLeaf]) -> Any:
    def build(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
        return cls(ctx, node)

    return build


NODES = [
    NodeType(
        "navigate",
        "leaf",
        "drive the base to the storage box, the inventory table or home",
        _builder(Navigate),
        NavigateParams,
        writes=("failure",),
        skill=True,
    ),
    NodeType(
        "look_at",
        "leaf",
        "point the robot camera at a box or a table",
        _builder(LookAt),
        LookParams,
        writes=("failure",),
        skill=True,
    ),
    NodeType(
        "find_box",
        "leaf",
        "recognise the box in front with the robot camera",
        _builder(FindBox),
        FindParams,
        writes=("failure",),
    ),
    NodeType(
        "pick_box",
        "leaf",
        "grasp and lift the part's box",
        _builder(PickBox),
        PartParams,
        writes=("failure",),
        skill=True,
    ),
    NodeType(
        "place_box",
        "leaf",
        "put the held box on the inventory table",
        _builder(PlaceBox),
        PartParams,
        writes=("failure",),
        skill=True,
    ),
]
