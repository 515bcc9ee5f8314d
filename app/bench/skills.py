"""``agr bench skills``: how fast the robot's skills simulate, and how long they take.

Builds the workshop, lets it settle (not timed), then runs whole ``bring`` tasks (drive
to the storage rack, pick a box, drive to the inventory table, place it) one after the
other on one CPU core. Reports the real-time factor (simulated seconds per wall
second; the target is 20x), each skill's duration in simulated seconds and the
wall-clock time spent planning.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path
from typing import Any

from agr.app.bench._table import render_table
from agr.app.commands import args as arg
from agr.worlds.yamlio import did_you_mean

NAME = "skills"
HELP = "robot skills: real-time factor of bring tasks, skill durations, planning time"
TARGET_RTF = 20.0
DEFAULT_WORLD = Path(__file__).resolve().parents[2] / "worlds" / "workshop.yaml"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--world", type=arg.existing_file, default=str(DEFAULT_WORLD), help="world file"
    )
    parser.add_argument(
        "--part",
        action="append",
        default=None,
        help="part to bring (repeatable; default: every part not on the inventory table)",
    )
    parser.add_argument("--seed", type=arg.seed, default=None, help="default: the world's seed")
    parser.add_argument(
        "--settle",
        type=arg.non_negative_float,
        default=3.0,
        help="simulated seconds to let the scene come to rest first (untimed)",
    )


def _one_core() -> set[int] | None:
    """Pin this process to one CPU (returns the previous set, to restore)."""
    if not hasattr(os, "sched_setaffinity"):
        return None
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(before)})
    return before


def run(args: argparse.Namespace) -> dict[str, Any]:
    # Imported here: `agr --help` must not load pybullet and OMPL.
    from agr.robot.faults import FaultInjector
    from agr.robot.robot import Robot
    from agr.robot.skills import run_skill
    from agr.worlds.clock import SimClock
    from agr.worlds.scene import Scene

    scene = Scene.from_file(args.world)
    for part in args.part or []:
        if part not in scene.world.hotel.part_names:
            scene.close()
            names = scene.world.hotel.part_names
            raise arg.bad_argument(
                "--part",
                f"unknown part '{part}'",
                did_you_mean(part, names) or f"parts of this world: {', '.join(names)}",
            )
    before = _one_core()
    try:
        clock = SimClock.for_scene(scene, real_time_factor=None)
        clock.real_time_factor = None  # as fast as possible, whatever the world says
        seed = args.seed if args.seed is not None else scene.world.simulation.seed
        robot = Robot(scene, faults=FaultInjector.from_world(scene.world, seed))
        clock.run_for(args.settle)
        stocked = set(scene.world.inventory.parts)
        parts = args.part or [n for n in scene.box_parts() if n not in stocked]
        tasks: list[dict[str, Any]] = []
        for part in parts:
            sim0, wall0, cpu0 = clock.now, time.perf_counter(), time.process_time()
            outcome = run_skill(robot.bring(part), clock)
            wall = time.perf_counter() - wall0
            cpu = time.process_time() - cpu0
            sim = clock.now - sim0
            tasks.append(
                {
                    "part": part,
                    "succeeded": outcome.succeeded,
                    "reason": outcome.reason.value if outcome.reason else None,
                    "detail": outcome.detail,
                    "sim_s": round(sim, 3),
                    "wall_s": round(wall, 3),
                    "cpu_s": round(cpu, 3),
                    "real_time_factor": round(sim / wall, 2),
                    "planning_ms": round(1000 * outcome.planning_wall_s, 1),
                    "skills": [
                        {
                            "skill": c.skill,
                            "status": c.status.value,
                            "duration_s": round(c.duration_s, 3),
                            "planning_ms": round(1000 * c.planning_wall_s, 2),
                        }
                        for c in outcome.children
                    ],
                }
            )
    finally:
        if before is not None:
            os.sched_setaffinity(0, before)
        scene.close()
    sim = sum(t["sim_s"] for t in tasks)
    wall = sum(t["wall_s"] for t in tasks)
    cpu = sum(t["cpu_s"] for t in tasks)
    return {
        "world": str(args.world),
        "seed": seed,
        "cores": 1,
        "time_step_s": scene.world.simulation.time_step,
        "target_real_time_factor": TARGET_RTF,
        "tasks": tasks,
        "succeeded": sum(t["succeeded"] for t in tasks),
        "sim_s": round(sim, 3),
        "wall_s": round(wall, 3),
        "cpu_s": round(cpu, 3),
        "real_time_factor": round(sim / wall, 2) if wall > 0 else None,
        "real_time_factor_cpu": round(sim / cpu, 2) if cpu > 0 else None,
    }


def render(result: dict[str, Any]) -> str:
    rows: list[list[object]] = []
    for task in result["tasks"]:
        status = "ok" if task["succeeded"] else f"FAILED ({task['reason']})"
        rows.append(
            [
                f"bring {task['part']}",
                status,
                f"{task['sim_s']:.2f}",
                f"{task['planning_ms']:.1f}",
                f"{task['real_time_factor']:.1f}x",
            ]
        )
        for skill in task["skills"]:
            rows.append(
                [
                    f"  {skill['skill']}",
                    skill["status"],
                    f"{skill['duration_s']:.2f}",
                    f"{skill['planning_ms']:.1f}",
                    "",
                ]
            )
    table = render_table(["task / skill", "status", "sim s", "planning ms", "RTF"], rows)
    rtf = result["real_time_factor"]
    verdict = "meets" if rtf is not None and rtf >= result["target_real_time_factor"] else "misses"
    return (
        f"{table}\n\n{result['succeeded']}/{len(result['tasks'])} tasks succeeded; "
        f"{result['sim_s']:.1f} simulated s in {result['wall_s']:.2f} wall s on one core: "
        f"real-time factor {rtf}x (CPU time: {result['real_time_factor_cpu']}x), "
        f"{verdict} the {result['target_real_time_factor']:.0f}x target"
    )
