"""The ``agr`` command line.

Each subcommand lives in its own module under :mod:`agr.app.commands` and each
benchmark under :mod:`agr.app.bench`; this module only discovers and dispatches them.
A :class:`~agr.worlds.yamlio.ConfigError` from any command is printed as the
one located message it is (file, line, field, hint) and exits with status 2.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import pkgutil
import sys
import threading
from collections.abc import Sequence
from types import ModuleType

from agr.worlds import paths
from agr.worlds.yamlio import ConfigError, each_error

from . import commands
from .commands.args import ArgumentParser


def _command_modules() -> list[ModuleType]:
    found = []
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if not info.name.startswith("_"):
            module = importlib.import_module(f"{commands.__name__}.{info.name}")
            if hasattr(module, "register"):  # args.py is the argument layer, not a command
                found.append(module)
    return found


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser (also used by the tests and ``--help``)."""
    parser = ArgumentParser(
        prog="agr",
        description="agr-assist: active intention recognition for a robotic assistant.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in _command_modules():
        module.register(sub)
    return parser


MAX_ERRORS = 20
"""Most configuration errors printed at once; the rest are counted."""


def print_errors(exc: ConfigError, limit: int = MAX_ERRORS) -> None:
    """Each problem as one ``error: …`` entry (with its hint), at most ``limit`` of them."""
    errors = each_error(exc)
    for error in errors[:limit]:
        print(f"error: {error}", file=sys.stderr)
    if len(errors) > limit:
        print(f"error: … and {len(errors) - limit} more", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``agr`` console script (exit statuses: ``args.EXIT_CODES``).

    No traceback reaches the user: bad input is one ``error:`` line per problem (status
    2), a closed output pipe ends quietly (141), and anything unexpected is one line
    naming the exception (status 1; ``AGR_TRACEBACK=1`` shows the traceback).
    """
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a bad argument (2), already printed
        return exc.code if isinstance(exc.code, int) else 2
    try:
        paths.declare_folders(getattr(args, "path", None) or [])
        code = args.handler(args)
        sys.stdout.flush()
    except ConfigError as exc:
        print_errors(exc)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        _silence_stdout()
        return 141
    except Exception as exc:  # the last resort: a bug, reported in one line
        if os.environ.get("AGR_TRACEBACK"):
            raise
        first = (str(exc).strip().splitlines() or [""])[0][:200]
        print(f"error: internal error: {type(exc).__name__}: {first}", file=sys.stderr)
        print("  hint: this is a bug; AGR_TRACEBACK=1 shows the traceback", file=sys.stderr)
        return 1
    return int(code or 0)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's last flush cannot fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


PLUGIN_THREADS = ("planner",)
"""Name prefixes of the threads that run plugin code (the decision node's planner threads)."""


def entry() -> None:
    """The ``agr`` console script: :func:`main`, then leave even if plugin code is stuck.

    A planner that never returned must not keep the process alive at interpreter
    shutdown; the run folder is complete by then. Only the console script leaves this
    way — ``main()`` called in-process (tests, a notebook) returns its status.
    """
    code = main()
    stuck = [
        t
        for t in threading.enumerate()
        if t.name.startswith(PLUGIN_THREADS) and not t.daemon and t.is_alive()
    ]
    if stuck:
        names = ", ".join(t.name for t in stuck)
        print(f"warning: leaving {len(stuck)} stuck thread(s) behind ({names})", file=sys.stderr)
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()
        os._exit(code)
    sys.exit(code)


if __name__ == "__main__":
    entry()
