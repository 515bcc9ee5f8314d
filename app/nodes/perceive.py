"""``perceive``: one perception action through the run's perception plugin.

``observe: workspace`` answers PERCEIVE (which parts are on the hotel), ``inventory``
answers INSPECT_INVENTORY (which containers hold their part) and ``type`` answers
INSPECT_TYPE. The observation goes to the blackboard key ``observation``; a failed
observation (black frame, nothing in view, a frame lost to the injected camera
dropout ``faults.perception.dropout``) makes the node fail with its reason.

The observation (the plugin's renders and inference, and the camera image saved for
the log) is made off the tick (:mod:`agr.app.nodes.offtick`): the node starts it when
it starts and holds RUNNING until it is made and the observation's duration is over.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from agr.app import events
from agr.app.tree.context import BuildContext
from agr.app.tree.registry import NodeSpec, NodeType
from agr.perception.observations import Observation
from agr.worlds.schema import spec

from .base import AgrLeaf
from .offtick import Job, off_tick

CAMERA_OF = {"workspace": "workspace", "inventory": "inventory", "type": "workspace"}
"""The overhead camera each observation looks through (the world's camera names)."""


@dataclass(frozen=True)
class PerceiveParams:
    """Parameters of perceive."""

    observe: Literal["workspace", "inventory", "type"] = spec(
        "workspace: PERCEIVE; inventory: INSPECT_INVENTORY; type: INSPECT_TYPE"
    )
    seconds: float = spec("simulation seconds the observation takes", default=1.0, ge=0, le=3600)


class Perceive(AgrLeaf):
    """Runs the perception plugin once and holds RUNNING for the observation's duration."""

    def __init__(self, ctx: BuildContext, node: NodeSpec) -> None:
        super().__init__(ctx, node)
        self.started = 0.0
        self.result: Any = None
        self.job: Job[None] | None = None

    def initialise(self) -> None:
        self.started = self.ctx.now()
        self.result = None
        what = f"{self.name}: observe the {self.spec.params.observe}"
        self.job = off_tick(self.ctx).submit(what, self._observe)

    def _observe(self) -> None:
        """Make the observation, write it, publish it and save the camera image (off the
        tick, at the simulated instant the node started)."""
        perception = self.ctx.service("perception", self.name)
        view = self.ctx.service("perception_view", self.name)
        method = {
            "workspace": perception.perceive,
            "inventory": perception.inspect_inventory,
            "type": perception.inspect_type,
        }[self.spec.params.observe]
        self.result = method(view)
        robot = self.ctx.services.get("robot")
        faults = getattr(robot, "faults", None)
        if faults is not None and faults.frame_lost():  # faults.perception.dropout
            r = self.result
            self.result = Observation.failed(
                r.kind, r.parts, "camera dropout: the frame was lost", r.camera
            )
        self.write("observation", self.result)
        r = self.result
        self.emit(
            events.ObservationMade(
                self.now(),
                action=self.spec.params.observe,
                value=r.value,
                bits=list(r.bits),
                ok=r.ok,
                reason=r.reason,
                detections=[dataclasses.asdict(d) for d in r.detections],
                camera=r.camera,
            )
        )
        sink = self.ctx.services.get("camera_sink")
        if sink is not None:
            camera = r.camera or CAMERA_OF[self.spec.params.observe]
            sink(camera, [dataclasses.asdict(d) for d in r.detections])

    def update(self) -> Status:
        if self.job is None or not self.job.done:
            return Status.RUNNING  # the runner makes the observation after this tick
        self.job.result()  # what the plugin raised, raised in the tick as before
        if self.ctx.now() - self.started < self.spec.params.seconds:
            return Status.RUNNING
        if not self.result.ok:
            self.feedback_message = f"failed: {self.result.reason}"
            return Status.FAILURE
        self.feedback_message = f"observation {self.result.value}"
        return Status.SUCCESS

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID and self.job is not None:
            self.job.cancel()  # stopped from above before the runner made it: never made
            self.job = None


def _build(ctx: BuildContext, node: NodeSpec, children: list[Behaviour]) -> Behaviour:
    return Perceive(ctx, node)


NODE = NodeType(
    "perceive",
    "leaf",
    "observe the workspace, the inventory or the hotel type",
    _build,
    PerceiveParams,
    writes=("observation",),
)
