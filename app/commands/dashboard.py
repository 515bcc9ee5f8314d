"""``agr dashboard [SCENARIO]``: run a scenario and watch it live in the browser.

``agr dashboard --replay RUN_DIR`` replays a finished run's ``events.jsonl`` with a
time slider instead; ``agr dashboard --synthetic`` plays a scripted demo run (for
trying the page without the simulator). The server binds to 127.0.0.1 unless
``--host`` says otherwise, and the address is printed once it listens.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import threading
import time
from pathlib import Path
from typing import Any

from agr.app.commands import args as arg
from agr.worlds.hotel import builtin_world
from agr.worlds.loader import load_world
from agr.worlds.world import World

WORLD_WAIT_S = 60.0
"""How long live mode waits for the runner's ``run_started`` to learn the world."""


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "dashboard",
        help="watch a scenario live in the browser (or replay a finished run)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("scenario", nargs="?", help="scenario file to run live")
    parser.add_argument(
        "--replay", metavar="RUN_DIR", type=Path, help="replay RUN_DIR/events.jsonl"
    )
    parser.add_argument(
        "--synthetic", action="store_true", help="play a scripted demo run (not the simulator)"
    )
    parser.add_argument("--world", default="workshop", help="world file or built-in name")
    parser.add_argument(
        "--host", type=arg.host, default="127.0.0.1", help="address to bind (default 127.0.0.1)"
    )
    parser.add_argument(
        "--port", type=arg.port, default=8080, help="port to listen on (default 8080)"
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="run folder (default: runs/NAME-DATE-TIME)"
    )
    parser.add_argument(
        "--speed",
        type=arg.non_negative_float,
        default=1.0,
        help="real-time factor; 0 runs as fast as possible",
    )
    parser.add_argument(
        "--light",
        action="store_true",
        help="coarse robot meshes and no shadows, for browsers without a GPU",
    )
    arg.exclusive(parser, "scenario", "replay", "synthetic")
    arg.add_path_option(parser)
    parser.set_defaults(handler=run)


def resolve_world(name: str) -> World:
    """A world file path, or the name of a built-in world (``workshop``, ``small_hotel``)."""
    path = Path(name)
    if not path.is_file():
        builtin = builtin_world(name)
        if builtin.is_file():
            path = builtin
    return load_world(path)


def run(args: argparse.Namespace) -> int:
    if args.replay is not None:
        return _replay(args)
    if args.synthetic:
        return _synthetic(args)
    if args.scenario is None:
        print("error: give a SCENARIO to run, --replay RUN_DIR or --synthetic", file=sys.stderr)
        return 2
    return _live(args)


def _serve(dashboard: Any, what: str) -> int:
    print(f"agr dashboard ({what}): {dashboard.url}", flush=True)
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        print("stopping", file=sys.stderr)
    finally:
        dashboard.close()
    return 0


def _replay(args: argparse.Namespace) -> int:
    from agr.app.dashboard.replay import ReplayError, load_replay
    from agr.app.dashboard.server import Dashboard

    try:
        replay = load_replay(args.replay)
    except ReplayError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    world = resolve_world(replay.world or args.world)
    dashboard = Dashboard(world, host=args.host, port=args.port, replay=replay, light=args.light)
    return _serve(dashboard, f"replay of {replay.run_dir}, {replay.end_time:.0f} s")


def _synthetic(args: argparse.Namespace) -> int:
    from agr.app.control import RunControl
    from agr.app.dashboard.server import Dashboard
    from agr.app.dashboard.synthetic import SyntheticRun
    from agr.app.events import EventBus, JsonlLog

    world = resolve_world(args.world)
    bus, control = EventBus(), RunControl(args.speed)
    out_dir = args.out or Path("runs") / time.strftime("synthetic-%Y%m%d-%H%M%S")
    log = JsonlLog(out_dir / "events.jsonl")  # so the demo can be replayed with --replay
    bus.listen(log)
    producer = SyntheticRun(
        world, bus, control, world.simulation.seed, out_dir, then="wait", world_name=args.world
    )
    dashboard = Dashboard(
        world, host=args.host, port=args.port, control=control, base_dir=out_dir, light=args.light
    )
    dashboard.attach(bus)
    threading.Thread(target=producer.run, name="agr-synthetic", daemon=True).start()
    try:
        return _serve(dashboard, "synthetic demo run, not the simulator")
    finally:
        control.stop()
        log.close()


def _live(args: argparse.Namespace) -> int:
    try:
        runner = importlib.import_module("agr.app.runner")
        run_scenario = runner.run_scenario
    except (ImportError, AttributeError) as exc:
        print(
            "error: live mode needs the scenario runner (agr.app.runner.run_scenario), which "
            f"this installation does not have yet ({exc}).\n"
            "  replay a finished run:  agr dashboard --replay RUN_DIR\n"
            "  try the page:           agr dashboard --synthetic",
            file=sys.stderr,
        )
        return 2
    from agr.app.control import RunControl
    from agr.app.dashboard.server import Dashboard
    from agr.app.events import RUN_STARTED, EventBus

    bus, control = EventBus(), RunControl(args.speed)
    out_dir = args.out or Path("runs") / time.strftime(f"{Path(args.scenario).stem}-%Y%m%d-%H%M%S")
    failure: list[BaseException] = []

    def runs() -> None:
        """Run the scenario, and again after each restart from the page."""
        while not control.stopping:
            try:
                run_scenario(Path(args.scenario), bus=bus, control=control, out_dir=out_dir)
            except BaseException as exc:  # reported on the main thread / in the page's log
                failure.append(exc)
                return
            if not control.take_restart():
                return

    threading.Thread(target=runs, name="agr-runner", daemon=True).start()
    world_name = args.world
    deadline = time.monotonic() + WORLD_WAIT_S
    while time.monotonic() < deadline and not failure:
        started = [e for e in list(bus.history) if e.kind == RUN_STARTED]
        if started:
            world_name = str(started[0].data.get("world") or world_name)
            break
        time.sleep(0.05)
    if failure:
        print(f"error: the scenario failed to start: {failure[0]}", file=sys.stderr)
        return 1
    dashboard = Dashboard(
        resolve_world(world_name),
        host=args.host,
        port=args.port,
        control=control,
        base_dir=out_dir,
        light=args.light,
    )
    dashboard.attach(bus)
    try:
        return _serve(dashboard, f"live run of {args.scenario}")
    finally:
        control.stop()
