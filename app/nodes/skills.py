"""Tree leaves that drive the robot: navigate, look_at, find_box, pick_box, place_box.

And the leaves of the recovery of a dropped box: ``locate_box`` (look for it with the
robot's camera), ``navigate: {to: found_box}``, ``holding`` and ``box_lost``.

Each wraps one robot skill (``agr.robot``): the skill starts when the node starts, is
stepped with every physics step by the run's clock, and its typed outcome decides the
node's status. Nothing slow happens inside a tick: a skill's first step (where it plans
its path or arm motion) and every camera render and classification are handed to the
runner's off-tick queue (:mod:`.offtick`) and done between ticks, at the same
simulated instant. A failure writes its reason (``no_path``, ``grasp_slipped``, ...) to
``failure`` so recovery branches and the delivery report can use it. A node stopped
from above (a timeout, a hot reload) cancels its skill.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from agr.app import events
from agr.app.tree.context import BuildContext
from agr.app.tree.registry import NodeSpec, NodeType
from agr.robot.destination import Destination
from agr.robot.outcome import FailureReason, Outcome
from agr.worlds.geometry import Obstacle2D, Pose2D
from agr.worlds.schema import spec

from .base import AgrLeaf
from .offtick import Job, off_tick


@dataclass(frozen=True)
class NavigateParams:
    """Parameters of navigate."""

    to: Literal["storage", "inventory", "home", "found_box"] = spec(
        "storage: in front of the part's box (of its place, while the hand holds the box); "
        "inventory: at the inventory table; home: start; "
        "found_box: within reach of where locate_box saw the box (no move if on the deck)"
    )
    part: str = spec("the part whose box is fetched or delivered ({task.part})", default="")


@dataclass(frozen=True)
class PartParams:
    """Parameters of the box skills."""

    part: str = spec("the part whose box is meant ({task.part})")


@dataclass(frozen=True)
class PlaceParams:
    """Parameters of place_box."""

    part: str = spec("the part whose box is put down ({task.part})")
    to: Destination = spec(
        "inventory: the part's drop spot on the inventory table (a delivery); storage: the "
        "box's own place in storage (putting back a box that could not be delivered)",
        default="inventory",
    )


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


@dataclass(frozen=True)
class LocateParams:
    """Parameters of locate_box."""

    part: str = spec("the part whose box is looked for ({task.part})")


ALREADY_THERE = object()
"""What :meth:`SkillNode.make` returns when there is nothing to do (the node succeeds)."""

DECK_SEEN_Z = 0.35  # metres: a box seen above this, over the base, lies on the deck (top 0.4)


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
        self.first_step: Job[Any] | None = None
        """The skill's first step, where it plans (a path, an arm motion): off the tick."""

    def make(self, robot: Any) -> Any:
        raise NotImplementedError

    def initialise(self) -> None:
        robot = self.ctx.service("robot", self.name)
        clock = self.ctx.service("clock", self.name)
        self.params = {k: self.param(k) for k in vars(self.spec.params)}
        self.skill = self.make(robot)
        self.emit(events.SkillStarted(self.now(), self.skill_name, self.name, dict(self.params)))
        self.first_step = None
        if self.skill is None or self.skill is ALREADY_THERE:
            return
        skill = self.skill
        skill.start()
        # The first step plans (OMPL, IK: up to the planner's timeout): the runner does it
        # after this tick, at this simulated instant, before the clock steps the skill on.
        self.first_step = off_tick(self.ctx).submit(
            f"{self.name}: start {self.skill_name}", lambda: skill.step(clock.now)
        )
        self.adapter = _StepWithClock(skill)
        clock.add(self.adapter)

    def update(self) -> Status:
        if self.skill is None:
            return self._finish(False, "target_missing", self.feedback_message)
        if self.skill is ALREADY_THERE:
            return self._finish(True, None, self.feedback_message)
        if self.first_step is not None:
            if not self.first_step.done:
                return Status.RUNNING
            self.first_step.result()  # what the skill raised, raised in the tick as before
        self.report_progress()
        outcome = self.skill.outcome
        if outcome is None:
            return Status.RUNNING
        warning = self.warning(outcome)
        if warning is not None:
            self.emit(events.LogMessage(self.now(), "warning", warning, source=self.name))
        reason = outcome.reason.value if outcome.reason is not None else None
        return self._finish(outcome.succeeded, reason, outcome.detail, outcome.duration_s)

    def report_progress(self) -> None:
        """Hook for skills with something to show while they run (a planned path)."""

    def warning(self, outcome: Outcome) -> str | None:
        """Hook: a warning for the run's log when ``outcome`` is worth one (None: none)."""
        return None

    def _finish(self, ok: bool, reason: str | None, detail: str, duration: float = 0.0) -> Status:
        self._detach()
        if not ok:
            self.write("failure", reason)
        self.feedback_message = "succeeded" if ok else f"{reason}: {detail}"
        self.emit(
            events.SkillFinished(
                self.now(),
                self.skill_name,
                self.name,
                outcome="succeeded" if ok else "failed",
                reason=reason,
                detail=detail,
                duration=duration,
                params=dict(self.params),
            )
        )
        return Status.SUCCESS if ok else Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if (
            new_status == Status.INVALID
            and self.skill is not None
            and self.skill is not ALREADY_THERE
            and self.skill.outcome is None
        ):
            if self.first_step is not None:
                self.first_step.cancel()  # never started: nothing was planned
            self.skill.cancel()
            self.emit(
                events.SkillFinished(
                    self.now(),
                    self.skill_name,
                    self.name,
                    outcome="failed",
                    reason="canceled",
                    detail="stopped by the tree",
                    params=dict(self.params),
                )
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
        elif to == "found_box":
            seen = self.read("box_seen")
            if not seen or seen.get("part") != part:
                self.feedback_message = f"the box of part '{part}' has not been located"
                return None
            if seen.get("on_robot"):
                self.feedback_message = "the box lies on the robot's deck, within reach"
                return ALREADY_THERE
            goal = robot.approach_pose((seen["x"], seen["y"]), robot.floor_reach)
        else:
            if part not in scene.box_parts():
                self.feedback_message = f"no box of part '{part}'"
                return None
            if to == "storage" and robot.gripper.held_part == part:
                home = scene.storage_home_pose(part)  # to put the held box back
                goal = robot.approach_pose((home.x, home.y))
            elif to == "storage":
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
        self.emit(events.PlanPath(self.now(), points=[(goal.x, goal.y)], goal=self.goal))
        return robot.navigate_to(goal)

    shown = 0
    goal: tuple[float, float, float] | None = None

    def report_progress(self) -> None:
        paths = getattr(self.skill, "paths", [])
        if len(paths) > self.shown:  # a new plan (the first, or a re-plan)
            self.shown = len(paths)
            points = [(p.x, p.y) for p in paths[-1]]
            self.emit(events.PlanPath(self.now(), points=points, goal=self.goal))


class PickBox(SkillNode):
    skill_name = "pick_box"

    def make(self, robot: Any) -> Any:
        part = self.params["part"]
        if part in robot.scene.box_parts():
            grasp = robot.scene.box_grasp_pose(part)
            self.emit(events.PlanPath(self.now(), arm_goal=(grasp.x, grasp.y, grasp.z)))
        return robot.pick_box(part)


class PlaceBox(SkillNode):
    skill_name = "place_box"

    def make(self, robot: Any) -> Any:
        part = self.params["part"]
        skill = robot.place_box(part, self.params["to"])
        if part in robot.scene.box_parts():
            drop = skill.spot()
            self.emit(events.PlanPath(self.now(), arm_goal=(drop.x, drop.y, drop.z)))
        return skill

    def warning(self, outcome: Outcome) -> str | None:
        """A box that arrived without its part: the delivery fails, and the log says why."""
        if outcome.reason is not FailureReason.PART_MISSING:
            return None
        return f"the box of {self.params['part']} was placed without its part: {outcome.detail}"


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
    """Checks with the robot camera that the box in front holds the wanted part.

    The camera frame is rendered and classified off the tick (:mod:`.offtick`): the
    node is RUNNING until the runner has done it, then succeeds or fails on the reading.
    """

    def __init__(self, ctx: BuildContext, node: NodeSpec) -> None:
        super().__init__(ctx, node)
        self.job: Job[Any] | None = None

    def initialise(self) -> None:
        part = self.param("part")
        perception = self.ctx.service("perception", self.name)
        camera = self.ctx.service("robot_camera", self.name)

        def classify() -> Any:
            frame, truth = camera(part)
            return perception.classify_box(frame, truth=truth)

        self.job = off_tick(self.ctx).submit(f"{self.name}: classify the box of {part}", classify)

    def update(self) -> Status:
        if self.job is None or not self.job.done:
            return Status.RUNNING  # the runner renders and classifies after this tick
        reading = self.job.result()
        part = self.param("part")
        ok = reading.part == part and reading.confidence >= self.spec.params.min_confidence
        self.emit(
            events.ObservationMade(
                self.now(),
                "find_box",
                ok=ok,
                camera="robot",
                part=part,
                seen=reading.part,
                confidence=float(reading.confidence),
            )
        )
        if not ok:
            self.write("failure", "target_missing")
            self.feedback_message = f"saw {reading.part or 'nothing'} ({reading.confidence:.2f})"
            return Status.FAILURE
        self.feedback_message = f"found {part} ({reading.confidence:.2f})"
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        if self.job is not None:
            self.job.cancel()  # a frame not rendered yet is never rendered
            self.job = None


class LocateBox(AgrLeaf):
    """Looks for the part's box around the robot with its own (mast) camera.

    The head points at the robot's deck and then at the floor around the robot, one
    spot after another; after each look the camera frame is rendered and searched for
    the box (:func:`agr.perception.locate.locate_body`) off the tick (:mod:`.offtick`).
    The first sighting is written to ``box_seen`` (where, and whether it lies on the
    robot's deck); when no spot shows it the node fails with ``target_missing``.
    """

    BEARINGS_DEG = (0, 35, -35, 70, -70, 110, -110, 150, -150, 180)
    RANGES = (0.75, 1.2)  # metres from the base centre, on the floor

    def __init__(self, ctx: BuildContext, node: NodeSpec) -> None:
        super().__init__(ctx, node)
        self.spots: list[tuple[float, float, float]] = []
        self.look: Any = None
        self.adapter: _StepWithClock | None = None
        self.looks = 0
        self.search: Job[Any] | None = None
        """The search of the last look's frame, done off the tick (:mod:`.offtick`)."""

    def initialise(self) -> None:
        robot = self.ctx.service("robot", self.name)
        base = robot.model.base_pose()
        c, s = math.cos(base.yaw), math.sin(base.yaw)
        dx, dy, z = robot.deck_spot  # base frame: the deck in front of the arm
        self.spots = [(base.x + c * dx - s * dy, base.y + s * dx + c * dy, z)]
        for r in self.RANGES:
            for deg in self.BEARINGS_DEG:
                a = base.yaw + math.radians(deg)
                self.spots.append((base.x + r * math.cos(a), base.y + r * math.sin(a), 0.05))
        self.looks = 0
        self.look = None
        self.search = None
        self.emit(
            events.SkillStarted(
                self.now(), "locate_box", node=self.name, params={"part": self.param("part")}
            )
        )

    def update(self) -> Status:
        robot = self.ctx.service("robot", self.name)
        part = self.param("part")
        if part not in robot.scene.box_parts():
            return self._end(False, f"no box of part '{part}'")
        if self.search is not None:  # the frame of the last look is being searched
            if not self.search.done:
                return Status.RUNNING
            sighting, self.search = self.search.result(), None
            seen = self._seen(robot, part, sighting)
            if seen is not None:
                self.write("box_seen", seen)
                where = "on the robot's deck" if seen["on_robot"] else "on the floor"
                return self._end(True, f"saw it {where} at ({seen['x']:.2f}, {seen['y']:.2f})")
        elif self.look is not None:
            if self.look.outcome is None:
                return Status.RUNNING
            self._detach()  # a look ended: search its frame, off the tick
            self.look = None
            self.search = off_tick(self.ctx).submit(
                f"{self.name}: search the frame for the box of {part}",
                lambda: self._search(robot, part),
            )
            return Status.RUNNING
        while self.spots:
            look = robot.look_at(self.spots.pop(0))
            look.start()
            clock = self.ctx.service("clock", self.name)
            look.step(clock.now)
            if look.outcome is not None and not look.outcome.succeeded:
                continue  # out of the head's range: the next spot
            self.look = look
            self.looks += 1
            self.adapter = _StepWithClock(look)
            clock.add(self.adapter)
            return Status.RUNNING
        return self._end(False, f"not seen in {self.looks} looks around the robot")

    @staticmethod
    def _search(robot: Any, part: str) -> Any:
        """Render the mast camera and find the box's pixels in it (the off-tick part)."""
        from agr.perception.cameras import mounted_camera, render
        from agr.perception.locate import locate_body

        pos, orn = robot.model.camera_pose()
        frame = render(robot.client, mounted_camera("robot", pos, orn), segmentation=True)
        return locate_body(frame, robot.scene.box_body(part))

    def _seen(self, robot: Any, part: str, sighting: Any) -> dict[str, Any] | None:
        """Publish what the search found; where the box is, or None when not in view."""
        self.emit(
            events.ObservationMade(
                self.now(),
                action="locate_box",
                part=part,
                ok=sighting is not None,
                camera="robot",
                position=list(sighting.position) if sighting else None,
                pixels=sighting.pixels if sighting else 0,
            )
        )
        if sighting is None:
            return None
        x, y, z = sighting.position
        base = robot.model.base_pose()
        on_robot = z > DECK_SEEN_Z and not robot.rect_free(
            base, [Obstacle2D("seen", x, y, 0.01, 0.01)]
        )
        return {"part": part, "x": x, "y": y, "z": z, "on_robot": on_robot}

    def _end(self, ok: bool, detail: str) -> Status:
        self._detach()
        if not ok:
            self.write("failure", "target_missing")
        self.feedback_message = detail
        self.emit(
            events.SkillFinished(
                self.now(),
                "locate_box",
                node=self.name,
                outcome="succeeded" if ok else "failed",
                reason=None if ok else "target_missing",
                detail=detail,
                duration=0.0,
                params={"part": self.param("part")},
            )
        )
        return Status.SUCCESS if ok else Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.look is not None and self.look.outcome is None:
            self.look.cancel()
        if self.search is not None:
            self.search.cancel()  # a frame not searched yet is never rendered
            self.search = None
        self._detach()

    def _detach(self) -> None:
        if self.adapter is not None:
            self.ctx.service("clock", self.name).remove(self.adapter)
            self.adapter = None


class Holding(AgrLeaf):
    """Succeeds while the robot's hand holds the part's box (a condition)."""

    def update(self) -> Status:
        robot = self.ctx.service("robot", self.name)
        part = self.param("part")
        ok = robot.gripper.held_part == part and robot.gripper.holding()
        self.feedback_message = f"{'holding' if ok else 'not holding'} the box of {part}"
        return Status.SUCCESS if ok else Status.FAILURE


class BoxLost(AgrLeaf):
    """Succeeds when the part's box left storage and is not in the hand (a condition).

    After the recovery gave up, such a box lies where the robot could not find it or
    pick it up again: the bring task reports it lost and the part unavailable.
    """

    def update(self) -> Status:
        robot = self.ctx.service("robot", self.name)
        part = self.param("part")
        scene = robot.scene
        lost = (
            part in scene.box_parts()
            and not scene.box_in_storage(part)
            and robot.gripper.held_part != part
        )
        self.feedback_message = f"the box of {part} is {'lost' if lost else 'not lost'}"
        return Status.SUCCESS if lost else Status.FAILURE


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
        optional_reads=("box_seen",),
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
        "put the held box on the inventory table, or back in storage",
        _builder(PlaceBox),
        PlaceParams,
        writes=("failure",),
        skill=True,
    ),
    NodeType(
        "locate_box",
        "leaf",
        "look for the part's (dropped) box around the robot with its camera",
        _builder(LocateBox),
        LocateParams,
        writes=("failure", "box_seen"),
        skill=True,
    ),
    NodeType(
        "holding",
        "leaf",
        "succeed while the hand holds the part's box",
        _builder(Holding),
        PartParams,
    ),
    NodeType(
        "box_lost",
        "leaf",
        "succeed when the part's box left storage and is not in the hand",
        _builder(BoxLost),
        PartParams,
    ),
]
