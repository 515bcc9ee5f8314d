"""``agr dashboard [SCENARIO]``: run a scenario and watch it live in the browser.

With no SCENARIO it runs the default one (the paper's archetypal scenario, as
``agr demo``). ``agr dashboard --replay RUN_DIR`` replays a finished run's
``events.jsonl`` with a time cursor instead. Every run — the first and each restart
from the page, during a run or after it ended — writes its own run folder, so no log
is ever overwritten.

The server binds to 127.0.0.1 unless ``--host`` says otherwise; on any other address
anyone on the network can open the page, so a warning is printed and the controls
need the token printed at start-up (viewing stays open).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

from agr.app.commands import args as arg
from agr.worlds.hotel import builtin_world
from agr.worlds.loader import load_world
from agr.worlds.world import World

WORLD_WAIT_S = 120.0
"""How long live mode waits for the runner's ``run_started`` to learn the world."""
DEFAULT_SCENARIO = "archetypal"
MAX_PROBLEMS_SHOWN = 5
"""Skipped log lines printed one by one before the rest are counted."""


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "dashboard",
        help="watch a scenario live in the browser (or replay a finished run)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument(
        "scenario", nargs="?", help=f"scenario file to run live (default: {DEFAULT_SCENARIO})"
    )
    parser.add_argument(
        "--replay", metavar="RUN_DIR", type=Path, help="replay RUN_DIR/events.jsonl"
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
    arg.exclusive(parser, "scenario", "replay")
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
    return _live(args)


def _announce(dashboard: Any, host: str, what: str) -> None:
    """Print where the page is (and, off loopback, a warning and the control token)."""
    if not arg.is_loopback(host):
        print(
            f"warning: the dashboard listens on {host}: anyone who can reach it can watch "
            "the run; the controls need the token printed below",
            file=sys.stderr,
        )
    print(f"agr dashboard ({what}): {dashboard.url}", flush=True)
    if dashboard.token is not None:
        print(f"control token: {dashboard.token}", flush=True)


def _serve(dashboard: Any) -> int:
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
        print("  hint: give the folder a run wrote (it holds events.jsonl)", file=sys.stderr)
        return 2
    for problem in replay.problems[:MAX_PROBLEMS_SHOWN]:
        print(f"warning: skipped {problem}", file=sys.stderr)
    if len(replay.problems) > MAX_PROBLEMS_SHOWN:
        more = len(replay.problems) - MAX_PROBLEMS_SHOWN
        print(f"warning: … and {more} more damaged line(s) skipped", file=sys.stderr)
    world = resolve_world(replay.world or args.world)
    dashboard = Dashboard(world, host=args.host, port=args.port, replay=replay, light=args.light)
    _announce(dashboard, args.host, f"replay of {replay.run_dir}, {replay.end_time:.0f} s")
    return _serve(dashboard)


def scenario_of(args: argparse.Namespace) -> Path:
    """The scenario to run live: the one given, else the default (as ``agr demo``)."""
    from agr.app.scenario import builtin_scenario

    return Path(args.scenario) if args.scenario else builtin_scenario(DEFAULT_SCENARIO)


def _live(args: argparse.Namespace) -> int:
    from agr.app.control import RunControl
    from agr.app.dashboard.live import LiveRuns
    from agr.app.dashboard.server import Dashboard
    from agr.app.events import EventBus, LogMessage, RunStarted
    from agr.app.scenario import load_scenario

    scenario = scenario_of(args)
    name = load_scenario(scenario).spec.scenario  # a bad file: one error line, exit 2
    bus, control = EventBus(), RunControl(args.speed)
    runs = LiveRuns(scenario, name, bus, control, out=args.out)
    runs.start()
    world_name = args.world
    deadline = time.monotonic() + WORLD_WAIT_S
    while time.monotonic() < deadline and not runs.failures:
        started = [e for e in list(bus.history) if isinstance(e, RunStarted)]
        if started:
            world_name = started[0].world
            break
        time.sleep(0.05)
    if not any(isinstance(e, RunStarted) for e in list(bus.history)):
        errors = [e.message for e in list(bus.history) if isinstance(e, LogMessage)]
        why = errors[-1] if errors else (runs.failures or ["no run_started in time"])[0]
        print(f"error: the scenario failed to start: {why}", file=sys.stderr)
        runs.stop()
        return 1
    dashboard = Dashboard(
        resolve_world(world_name), host=args.host, port=args.port, control=control, light=args.light
    )
    dashboard.attach(bus)
    if not dashboard.wait_ready(WORLD_WAIT_S):  # the page says "starting…" until then
        print("warning: the page is still being built; it fills in when ready", file=sys.stderr)
    _announce(dashboard, args.host, f"live run of {scenario}")
    try:
        return _serve(dashboard)
    finally:
        runs.stop(timeout=10)
