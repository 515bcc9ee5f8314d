"""The ``agr`` command line.

Each subcommand lives in its own module under :mod:`agr.app.commands` and each
benchmark under :mod:`agr.app.bench`; this module only discovers and dispatches them.
A :class:`~agr.worlds.yamlio.ConfigError` from any command is printed as the
one located message it is (file, line, field, hint) and exits with status 2.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence
from types import ModuleType

from agr.worlds.yamlio import ConfigError, each_error

from . import commands


def _command_modules() -> list[ModuleType]:
    found = []
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if not info.name.startswith("_"):
            found.append(importlib.import_module(f"{commands.__name__}.{info.name}"))
    return found


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser (also used by the tests and ``--help``)."""
    parser = argparse.ArgumentParser(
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
    """Entry point of the ``agr`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code = args.handler(args)
    except ConfigError as exc:
        print_errors(exc)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    return int(code or 0)


if __name__ == "__main__":
    sys.exit(main())
