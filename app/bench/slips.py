"""``agr bench slips``: where a box that slips from the hand lands, and whether it is re-picked.

For each seed and part, a lone ``bring`` in the workshop with ``grasp_slip: 1`` (every
carried box slips, 0.5–3 s after the pick), then the scene is left to settle. Where
the box came to rest is classified (on the robot's deck or on the floor, upright or
tilted; anywhere else, e.g. wedged at the rack, is "other"). Then the fault is turned
off and the recovery the shipped tree runs is tried with the robot's skills: a box on
the deck is picked up where it lies, one elsewhere is driven to and picked up from
there; a picked box is delivered to the inventory table (delivered: placed on its
spot with its part in it). The table counts landings and, per landing, re-picks and
deliveries. With ``--floor`` the box is instead stood
upright on the floor near the robot (a seeded spot and heading), which measures the
re-pick from the floor on its own. Everything is seeded (the fault injector's seed,
the spot's), so the figures do not depend on the machine.
"""

from __future__ import annotations

import argparse
import math
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from agr.app.bench._table import render_table
from agr.app.commands import args as arg

NAME = "slips"
HELP = "grasp slips of a lone bring: where the box lands, re-picks and deliveries"
DEFAULT_WORLD = Path(__file__).resolve().parents[2] / "worlds" / "workshop.yaml"
UPRIGHT_DEG = 5.0  # a box tilted less than this stands upright
SETTLE_S = 3.0  # simulated seconds for a dropped box to come to rest
FLOOR_Z = 0.05  # metres: a box whose bottom is below this lies on the floor


@dataclass(frozen=True)
class Slip:
    """One slipped box: where it landed and what recovery made of it."""

    seed: int
    part: str
    slipped: bool
    landing: str  # "deck", "floor", "other" (or "none" when nothing slipped)
    tilt_deg: float
    repicked: bool
    delivered: bool
    detail: str


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--world", type=arg.existing_file, default=str(DEFAULT_WORLD), help="world file"
    )
    parser.add_argument("--seeds", type=arg.positive_int, default=16, help="seeds per part")
    parser.add_argument("--seed", type=arg.seed, default=0, help="first seed")
    parser.add_argument(
        "--floor",
        action="store_true",
        help="instead of slipping it, stand the box upright on the floor near the robot "
        "(a seeded spot and heading) and measure the re-pick from there",
    )
    parser.add_argument(
        "--part",
        action="append",
        default=None,
        help="part to bring (repeatable; default: yellow and dark_green)",
    )


def run(args: argparse.Namespace) -> dict[str, Any]:
    parts = args.part or ["yellow", "dark_green"]
    one = one_floor_box if args.floor else one_slip
    slips = [
        asdict(one(Path(args.world), seed, part))
        for part in parts
        for seed in range(args.seed, args.seed + args.seeds)
    ]
    return {
        "world": str(args.world),
        "floor": bool(args.floor),
        "slips": slips,
        "table": _table(slips),
    }


def one_slip(world: Path, seed: int, part: str) -> Slip:
    """A lone bring of ``part`` whose grasp slips, then the recovery, on seed ``seed``."""
    # Imported here: `agr --help` must not load pybullet and OMPL.
    import pybullet as p

    from agr.robot.faults import FaultInjector, SkillFaults
    from agr.robot.grasp import box_up
    from agr.robot.robot import Robot
    from agr.robot.skills import run_skill
    from agr.worlds.clock import SimClock
    from agr.worlds.scene import Scene

    scene = Scene.from_file(world)
    try:
        clock = SimClock.for_scene(scene, real_time_factor=None)
        clock.real_time_factor = None
        faults = FaultInjector(seed, {"pick": SkillFaults(grasp_slip=1.0)})
        robot = Robot(scene, faults=faults)
        outcome = run_skill(robot.bring(part), clock)
        if outcome.succeeded or robot.gripper.held is not None:
            return Slip(seed, part, False, "none", 0.0, False, False, outcome.detail)
        clock.run_for(SETTLE_S)
        c = scene.client
        body = scene.box_body(part)
        up = box_up(c, body)
        tilt = math.degrees(math.acos(max(-1.0, min(1.0, up[2]))))
        on_deck = any(
            q[2] == robot.model.body for q in p.getContactPoints(bodyA=body, physicsClientId=c)
        )
        lo, _ = p.getAABB(body, physicsClientId=c)
        landing = "deck" if on_deck else "floor" if lo[2] < FLOOR_Z else "other"
        faults.faults = {}  # the re-pick and the delivery run without the fault
        slip = Slip(seed, part, True, landing, tilt, False, False, "")
        return _recover(scene, robot, clock, slip)
    finally:
        scene.close()


def one_floor_box(world: Path, seed: int, part: str) -> Slip:
    """The box of ``part`` stood upright on the floor near the robot, then the recovery.

    The spot (0.9–1.3 m from the robot, any bearing) and the box's heading are drawn
    from ``seed``; spots in an obstacle are redrawn.
    """
    import random

    import pybullet as p

    from agr.robot.robot import Robot
    from agr.worlds.clock import SimClock
    from agr.worlds.scene import Scene

    scene = Scene.from_file(world)
    try:
        clock = SimClock.for_scene(scene, real_time_factor=None)
        clock.real_time_factor = None
        robot = Robot(scene)
        rng = random.Random(seed)
        c = scene.client
        base = robot.model.base_pose()
        for _ in range(100):
            a, r = rng.uniform(-math.pi, math.pi), rng.uniform(0.9, 1.3)
            x, y = base.x + r * math.cos(a), base.y + r * math.sin(a)
            others = [o for o in scene.footprints() if o.name != f"box_{part}"]
            if not any(o.contains(x, y, 0.25) for o in others):
                break
        box = scene.box_body(part)
        old = p.getBasePositionAndOrientation(box, physicsClientId=c)
        new = ((x, y, 0.001), p.getQuaternionFromEuler((0.0, 0.0, rng.uniform(-math.pi, math.pi))))
        inv = p.invertTransform(*old)
        for body in (box, *scene.part_bodies(part)):
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
            moved = p.multiplyTransforms(*new, *p.multiplyTransforms(*inv, pos, orn))
            p.resetBasePositionAndOrientation(body, *moved, physicsClientId=c)
            p.resetBaseVelocity(body, (0, 0, 0), (0, 0, 0), physicsClientId=c)
        clock.run_for(SETTLE_S)
        slip = Slip(seed, part, True, "floor", 0.0, False, False, "")
        return _recover(scene, robot, clock, slip)
    finally:
        scene.close()


def _recover(scene: Any, robot: Any, clock: Any, slip: Slip) -> Slip:
    """Pick the box up where it lies (driving to it unless it is on the deck), deliver it."""
    import dataclasses

    import pybullet as p

    from agr.robot.skills import run_skill

    def ended(detail: str, repicked: bool = False, delivered: bool = False) -> Slip:
        return dataclasses.replace(slip, detail=detail, repicked=repicked, delivered=delivered)

    part = slip.part
    body = scene.box_body(part)
    if slip.landing != "deck":
        pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=scene.client)
        goal = robot.approach_pose((pos[0], pos[1]), robot.floor_reach)
        if goal is None:
            return ended("no pose reaches it")
        drive = run_skill(robot.navigate_to(goal), clock)
        if not drive.succeeded:
            return ended(f"navigate: {drive.detail}")
    pick = run_skill(robot.pick_box(part), clock)
    if not pick.succeeded:
        return ended(f"pick: {pick.detail}")
    drop = scene.inventory_drop_pose(part)
    goal = robot.approach_pose((drop.x, drop.y))
    if goal is None:
        return ended("no pose reaches the drop", repicked=True)
    for skill in (robot.navigate_to(goal), robot.place_box(part)):
        done = run_skill(skill, clock)
        if not done.succeeded:
            return ended(f"{done.skill}: {done.detail}", repicked=True)
    clock.run_for(1.0)
    if part not in scene.available_parts():  # the box, but not the part in it
        return ended("placed, but its part is not on the inventory table", repicked=True)
    return ended("delivered", repicked=True, delivered=True)


def _table(slips: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Counts per landing (where, upright or tilted): boxes, re-picks, deliveries."""
    rows: Counter[str] = Counter()
    picked: Counter[str] = Counter()
    delivered: Counter[str] = Counter()
    for s in slips:
        if not s["slipped"]:
            continue
        key = f"{s['landing']}, {'upright' if s['tilt_deg'] < UPRIGHT_DEG else 'tilted'}"
        rows[key] += 1
        picked[key] += int(s["repicked"])
        delivered[key] += int(s["delivered"])
    return [
        {"landing": k, "boxes": rows[k], "repicked": picked[k], "delivered": delivered[k]}
        for k in sorted(rows)
    ]


def render(result: dict[str, Any]) -> str:
    rows = result["table"]
    table = render_table(
        ["landed", "boxes", "re-picked", "delivered"],
        [[r["landing"], r["boxes"], r["repicked"], r["delivered"]] for r in rows],
    )
    total = sum(r["boxes"] for r in rows)
    done = sum(r["delivered"] for r in rows)
    runs = len(result["slips"])
    what = "boxes stood on the floor" if result.get("floor") else "brings slipped"
    return f"{table}\n\n{total} of {runs} {what}; {done} of {total} delivered after all"
