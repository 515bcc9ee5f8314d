"""A scripted, plausible run for the dashboard's tests and demo: NOT the scenario runner.

It publishes the same events the runner will (tree, ticks, decisions, tasks and skills,
beliefs, worker events, camera frames, poses) from a fixed script computed from the
world file and a seed, paced through :meth:`RunControl.wait_turn` exactly as the
runner is, so pause, step, speed and restart can be exercised without the simulator.
Nothing is simulated: the robot slides along straight lines and the belief follows a
made-up curve.
"""

from __future__ import annotations

import itertools
import math
import random
import struct
import time
import zlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Final, Literal

from agr.app import events as ev
from agr.app.control import RunControl
from agr.app.events import EventBus
from agr.worlds import layout
from agr.worlds.world import World

DT: Final = 0.1
"""Simulated seconds per step of the script."""
READY: Final = (0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785)
ARM: Final = tuple(f"panda_joint{i}" for i in range(1, 8))
PACE: Final = 7.0
CARRY: Final = 2.0


@dataclass(frozen=True)
class Move:
    """The base slides from ``a`` to ``b`` (x, y, yaw) between ``t0`` and ``t1``."""

    t0: float
    t1: float
    a: tuple[float, float, float]
    b: tuple[float, float, float]


@dataclass
class Script:
    """Timed events plus the motions that poses are computed from."""

    events: list[tuple[float, str, dict[str, Any]]] = field(default_factory=list)
    moves: list[Move] = field(default_factory=list)
    arm: list[tuple[float, float]] = field(default_factory=list)
    """Intervals in which the arm moves (picking, placing)."""
    bodies: list[tuple[float, str, tuple[float, float, float] | None]] = field(default_factory=list)
    """(time, body, position or None = riding on the robot) from that time on."""
    end: float = 0.0

    def add(self, t: float, kind: str, **data: Any) -> None:
        self.events.append((t, kind, data))
        self.end = max(self.end, t)


TREE: Final = [
    ("assist", "assist", "Parallel", None),
    ("assist/decide", "decide and act", "Sequence", "assist"),
    ("assist/decide/agr", "AGR decision", "AGRDecision", "assist/decide"),
    ("assist/decide/task", "run task", "Selector", "assist/decide"),
    ("perceive", "perceive", "Sequence", "assist/decide/task"),
    ("perceive/look", "look at workspace", "Action", "perceive"),
    ("perceive/detect", "detect parts", "Action", "perceive"),
    ("inspect_inventory", "inspect inventory", "Sequence", "assist/decide/task"),
    ("inspect_inventory/look", "look at inventory", "Action", "inspect_inventory"),
    ("inspect_inventory/detect", "detect parts", "Action", "inspect_inventory"),
    ("bring", "bring", "Sequence", "assist/decide/task"),
    ("bring/navigate_storage", "navigate to storage", "Action", "bring"),
    ("bring/pick", "pick box", "Action", "bring"),
    ("bring/navigate_back", "navigate to inventory", "Action", "bring"),
    ("bring/place", "place box", "Action", "bring"),
    ("assist/worker_ok", "worker safe?", "Condition", "assist"),
]


_PARAMS: Final[dict[str, dict[str, Any]]] = {
    "assist/decide/agr": {"planner": "synthetic", "simulations": 4096},
    "perceive/look": {"camera": "workspace"},
    "inspect_inventory/look": {"camera": "inventory"},
    "bring/place": {"target": "inventory"},
}


def tree_nodes() -> list[dict[str, Any]]:
    return [
        {
            "id": i,
            "name": n,
            "type": t,
            "parent": p,
            "params": _PARAMS.get(i, {}),
        }
        for i, n, t, p in TREE
    ]


def build_script(world: World, seed: int, hotel_type: str | None = None) -> Script:
    """The whole run, decided up front from the world and the seed."""
    rng = random.Random(seed)
    hotel = world.hotel
    truth = hotel_type if hotel_type in hotel.type_names else rng.choice(hotel.type_names)
    needed = [hotel.parts[i].name for i in hotel.type_parts(truth)]
    inventory = [p for p in world.inventory.parts]
    missing = [p for p in needed if p not in inventory]
    s = Script()
    s.add(
        0.0,
        ev.RUN_STARTED,
        scenario="synthetic",
        world="",
        seed=seed,
        planner="synthetic",
        perception="synthetic",
        parts=[{"name": p.name, "colour": list(p.colour)} for p in hotel.parts],
        types=list(hotel.type_names),
        inventory=inventory,
    )
    s.add(0.0, ev.TREE, nodes=tree_nodes())
    start = world.robot.start
    pose = (start.x, start.y, start.yaw)
    home = pose
    t = 0.5
    tick = 0
    p_true = 1.0 / len(hotel.type_names)
    assumed: str | None = None
    delivered: dict[str, float] = {}
    first: tuple[str, str | None] = ("perceive", None)
    plan = [first, first, first, ("inspect_inventory", None)]
    for gap in missing:
        plan += [("bring", gap), ("perceive", None)]
    for task, part in plan:
        tick += 1
        names = ["perceive", "inspect_inventory"] + [f"bring {p}" for p in hotel.part_names]
        chosen = "perceive" if task == "perceive" else task if part is None else f"bring {part}"
        visits = {n: rng.randint(5, 60) for n in names}
        visits[chosen] = 400 + rng.randint(0, 200)
        s.add(
            t,
            ev.DECISION,
            action=names.index(chosen),
            name=chosen,
            simulations=4096,
            seconds=0.05 + rng.random() * 0.05,
            particles=4096,
            actions=[
                {
                    "action": i,
                    "name": n,
                    "visits": visits[n],
                    "value": round(rng.uniform(-5, 5) + (8 if n == chosen else 0), 2),
                }
                for i, n in enumerate(names)
            ],
            fallback=False,
        )
        s.add(
            t,
            ev.NODE_STATUS,
            changes={
                "assist": "RUNNING",
                "assist/decide": "RUNNING",
                "assist/decide/agr": "SUCCESS",
                "assist/worker_ok": "SUCCESS",
            },
            running=["assist", "assist/decide"],
            tick=tick,
        )
        t += 0.3
        params = {"part": part} if part else {}
        s.add(t, ev.TASK_STARTED, task=task, params=params)
        skills = [i for i, _n, ty, p in TREE if p == task]
        durations = [1.0, 1.5] if task != "bring" else [0.0, 1.5, 0.0, 1.5]
        for node, dur in zip(skills, durations, strict=True):
            tick += 1
            skill = node.split("/")[-1]
            if skill.startswith("navigate"):
                if skill == "navigate_storage":
                    box = layout.box_home(world, world.box(str(part)))
                    goal = (box.x, box.y - 0.75, math.pi / 2)
                else:
                    drop = layout.drop_spot(world, str(part))
                    goal = (drop.x, drop.y + 0.65, -math.pi / 2)
                via = [(pose[0], 0.0), (goal[0], 0.0)]
                points = [(pose[0], pose[1]), *via, (goal[0], goal[1])]
                length = sum(math.dist(a, b) for a, b in itertools.pairwise(points))
                dur = max(2.0, length / 0.5)
                s.add(t, ev.PLAN_PATH, points=[list(p) for p in points], arm_goal=None)
                seg_t = t
                for a, b in itertools.pairwise(points):
                    d = math.dist(a, b) / 0.5
                    yaw = math.atan2(b[1] - a[1], b[0] - a[0]) if d > 0 else pose[2]
                    s.moves.append(Move(seg_t, seg_t + d, (a[0], a[1], yaw), (b[0], b[1], yaw)))
                    seg_t += d
                s.moves.append(Move(seg_t, seg_t + 0.5, (goal[0], goal[1], yaw), goal))
                dur = seg_t + 0.5 - t
                pose = goal
            if skill in ("pick", "place"):
                s.arm.append((t, t + dur))
                if skill == "pick":
                    box = layout.box_home(world, world.box(str(part)))
                    s.add(
                        t,
                        ev.PLAN_PATH,
                        points=[],
                        arm_goal=[box.x, box.y, world.storage.height + 0.15],
                    )
                    s.bodies.append((t + dur, f"box/{part}", None))
                    s.bodies.append((t + dur, f"part/{part}/0", None))
                else:
                    drop = layout.drop_spot(world, str(part))
                    top = world.tables.inventory.height
                    s.bodies.append((t + dur, f"box/{part}", (drop.x, drop.y, top)))
                    s.bodies.append((t + dur, f"part/{part}/0", (drop.x, drop.y, top + 0.02)))
            s.add(t, ev.SKILL_STARTED, skill=skill, params=params)
            s.add(
                t,
                ev.NODE_STATUS,
                changes={task: "RUNNING", node: "RUNNING", "assist/decide/task": "RUNNING"},
                running=[node],
                tick=tick,
            )
            t += dur
            s.add(t, ev.SKILL_FINISHED, skill=skill, outcome="succeeded", reason=None, duration=dur)
            s.add(t, ev.NODE_STATUS, changes={node: "SUCCESS"}, running=[], tick=tick)
        if task == "bring":
            delivered[str(part)] = t
        s.add(
            t,
            ev.TASK_FINISHED,
            task=task,
            outcome="succeeded",
            reason=None,
            duration=sum(durations),
        )
        reset = {n: "INVALID" for n, _a, _b, p in TREE if p == task}
        s.add(
            t,
            ev.NODE_STATUS,
            changes={task: "SUCCESS", "assist/decide/task": "SUCCESS", **reset},
            running=["assist"],
            tick=tick,
        )
        if task == "perceive":
            p_true = min(0.99, p_true + (1 - p_true) * 0.55)
            s.add(
                t,
                ev.OBSERVATION,
                action=0,
                value=rng.randint(1, 60),
                bits=[],
                ok=True,
                reason=None,
                confidences={},
                camera="workspace",
            )
            s.add(t, ev.CAMERA, name="workspace", path="", detections=_detections(world, rng))
        if task == "inspect_inventory":
            s.add(t, ev.CAMERA, name="inventory", path="", detections=_detections(world, rng))
        others = (1 - p_true) / max(1, len(hotel.type_names) - 1)
        p_type = {n: (p_true if n == truth else others) for n in hotel.type_names}
        entropy = -sum(p * math.log2(p) for p in p_type.values() if p > 0)
        if assumed is None and p_true > 0.9:
            assumed = truth
        s.add(
            t,
            ev.BELIEF,
            p_type={k: round(v, 4) for k, v in p_type.items()},
            p_assembled={
                p: round(rng.uniform(0.0, 0.3) if p not in needed else min(1.0, t / 40), 3)
                for p in hotel.part_names
            },
            p_empty={
                p: (0.0 if p in delivered else round(0.9 if p in missing else 0.1, 2))
                for p in hotel.part_names
            },
            entropy=round(entropy, 4),
            type_assumed=assumed,
            particles=4096,
        )
        t += 0.2
    s.add(t, ev.PLAN_PATH, points=[[pose[0], pose[1]], [home[0], home[1]]], arm_goal=None)
    _worker(s, world, needed, inventory, delivered, rng)
    s.end = max(s.end, t) + 1.0
    s.add(s.end, ev.RUN_FINISHED, summary={"delivered": sorted(delivered), "type": truth})
    s.events.sort(key=lambda e: e[0])
    s.bodies.sort(key=lambda b: b[0])
    return s


def _worker(
    s: Script,
    world: World,
    needed: list[str],
    inventory: list[str],
    delivered: dict[str, float],
    rng: random.Random,
) -> None:
    """The worker's steps: assemble what is there, wait for what is missing."""
    order = list(needed)
    rng.shuffle(order)
    t = 1.0
    for part in order:
        s.add(t, ev.WORKER, event="step_started", action="assemble", part=part)
        ready = 0.0 if part in inventory else delivered.get(part, math.inf)
        if ready > t:
            s.add(t + 0.5, ev.WORKER, event="failed", part=part, reason="missing")
            s.add(t + 0.5, ev.WORKER, event="waiting_started", part=part)
            resume = ready if math.isfinite(ready) else t + PACE
            s.add(resume, ev.WORKER, event="waiting_ended", part=part, reason="appeared")
            t = resume
            s.add(t, ev.WORKER, event="step_started", action="assemble", part=part)
        role = world.hotel.parts[world.hotel.index(part)].role
        slot = layout.slot_spot(world, role)
        height = world.hotel.parts[world.hotel.index(part)].size[2]
        s.add(t + CARRY, ev.WORKER, event="assembled", part=part)
        s.bodies.append(
            (
                t + CARRY,
                f"part/{part}/0",
                (slot.x, slot.y, world.tables.workspace.height + height / 2),
            )
        )
        t += CARRY
        if rng.random() < 0.3:
            s.add(t, ev.WORKER, event="step_started", action="pause")
            t += PACE - CARRY
        else:
            t += 1.0
    s.add(t, ev.WORKER, event="hotel_complete")
    s.end = max(s.end, t)


def _detections(world: World, rng: random.Random) -> list[dict[str, Any]]:
    out = []
    for i, part in enumerate(world.hotel.part_names[:6]):
        x0 = 20 + (i % 3) * 95
        y0 = 30 + (i // 3) * 100
        seen = rng.random() < 0.7
        out.append(
            {
                "region": part,
                "part": part if seen else None,
                "confidence": round(rng.uniform(0.6, 0.99), 2),
                "box": [x0, y0, x0 + 80, y0 + 70],
                "camera": "",
            }
        )
    return out


def png(width: int, height: int, pixels: bytes) -> bytes:
    """An 8-bit RGB PNG of ``pixels`` (row-major, 3 bytes per pixel)."""
    raw = b"".join(b"\x00" + pixels[y * width * 3 : (y + 1) * width * 3] for y in range(height))

    def chunk(tag: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + tag + body + struct.pack(">I", zlib.crc32(tag + body))

    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw))
        + chunk(b"IEND", b"")
    )


def camera_image(
    world: World, detections: list[dict[str, Any]], width: int = 320, height: int = 240
) -> bytes:
    """A flat drawing of coloured parts where the detections say, as a PNG."""
    table = bytes((158, 115, 71))
    buf = bytearray(table * (width * height))
    colours = {p.name: bytes(round(c * 255) for c in p.colour) for p in world.hotel.parts}
    for det in detections:
        if not det.get("part"):
            continue
        x0, y0, x1, y1 = det["box"]
        c = colours.get(str(det["part"]), b"\x80\x80\x80")
        for y in range(max(0, y0 + 8), min(height, y1 - 8)):
            start = (y * width + max(0, x0 + 8)) * 3
            stop = (y * width + min(width, x1 - 8)) * 3
            buf[start:stop] = c * ((stop - start) // 3)
    return png(width, height, bytes(buf))


class SyntheticRun:
    """Plays :func:`build_script` onto a bus, one :data:`DT` step per ``wait_turn``.

    ``run()`` blocks until the script's end (``then="stop"``), or until ``control.stop()``
    while it waits for a restart at the end (``"wait"``) or plays run after run
    (``"loop"``). A restart starts the script again with ``control.next_run``'s seed
    and hotel type.
    """

    def __init__(
        self,
        world: World,
        bus: EventBus,
        control: RunControl,
        seed: int = 0,
        out_dir: Path | None = None,
        then: Literal["stop", "wait", "loop"] = "stop",
        world_name: str = "",
    ) -> None:
        self.world = world
        self.world_name = world_name
        """What ``run_started`` names as the world (a replay rebuilds the scene from it)."""
        self.bus = bus
        self.control = control
        self.seed = seed
        self.out_dir = out_dir
        self.then = then
        """After the script's end: return, wait for a restart, or start the next run."""
        self.t = 0.0
        """The script's simulation clock (seconds)."""
        self.steps = 0
        self.runs = 0
        self._frames = 0

    def run(self) -> None:
        hotel_type: str | None = None
        while not self.control.stopping:
            self.runs += 1
            finished = self._play(build_script(self.world, self.seed, hotel_type))
            if self.control.stopping:
                break
            if finished and self.then == "stop":
                break
            if finished and self.then == "wait" and not self._wait_for_restart():
                break
            if finished or self.control.take_restart():
                nxt = self.control.next_run
                self.seed = nxt.seed if nxt.seed is not None else self.seed + 1
                hotel_type = nxt.hotel_type
        self.bus.close()

    def _wait_for_restart(self, poll: float = 0.1) -> bool:
        """After the last step: wait for a restart (True) or a stop (False)."""
        while not self.control.stopping:
            if self.control.take_restart():
                return True
            time.sleep(poll)
        return False

    def _play(self, script: Script) -> bool:
        """Publish the script step by step; True when it reached its end."""
        pending: Iterator[tuple[float, str, dict[str, Any]]] = iter(script.events)
        upcoming = next(pending, None)
        self.t = 0.0
        while True:
            if not self.control.wait_turn(self.t):
                return False
            self.steps += 1
            while upcoming is not None and upcoming[0] <= self.t + 1e-9:
                when, kind, data = upcoming
                if kind == ev.RUN_STARTED:
                    data = {**data, "seed": self.seed, "world": self.world_name}
                if kind == ev.CAMERA:
                    data = self._camera(data)
                self.bus.publish(kind, when, **data)
                upcoming = next(pending, None)
            self.bus.publish(ev.POSES, self.t, **self._poses(script, self.t))
            if upcoming is None and self.t >= script.end:
                return True
            self.t = round(self.t + DT, 6)

    def _camera(self, data: dict[str, Any]) -> dict[str, Any]:
        if self.out_dir is None:
            return data
        self._frames += 1
        path = self.out_dir / "cameras" / f"{data['name']}_{self._frames:04d}.png"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(camera_image(self.world, list(data["detections"])))
        return {**data, "path": str(path.relative_to(self.out_dir))}

    def _poses(self, script: Script, t: float) -> dict[str, Any]:
        start = self.world.robot.start
        x, y, yaw = start.x, start.y, start.yaw
        for move in script.moves:
            if t >= move.t1:
                x, y, yaw = move.b
            elif t >= move.t0:
                f = (t - move.t0) / max(1e-9, move.t1 - move.t0)
                x = move.a[0] + f * (move.b[0] - move.a[0])
                y = move.a[1] + f * (move.b[1] - move.a[1])
                yaw = move.a[2] + f * (move.b[2] - move.a[2])
                break
        q = [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]
        bodies: dict[str, list[float]] = {"robot": [x, y, 0.0, *q]}
        for when, name, where in script.bodies:
            if when > t:
                continue
            if where is None:
                bodies[name] = [x + 0.45 * math.cos(yaw), y + 0.45 * math.sin(yaw), 0.75, *q]
            else:
                bodies[name] = [*where, 0.0, 0.0, 0.0, 1.0]
        phase = 0.0
        for t0, t1 in script.arm:
            if t0 <= t <= t1:
                phase = math.sin(math.pi * (t - t0) / (t1 - t0))
        joints = {n: READY[i] + (0.6 * phase if i in (1, 3) else 0.0) for i, n in enumerate(ARM)}
        joints["head_pan"] = 0.4 * math.sin(t / 3)
        return {"bodies": bodies, "joints": joints}
