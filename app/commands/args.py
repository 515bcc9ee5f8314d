"""The one argument-checking layer of the ``agr`` command line.

Every subcommand declares its options with the typed helpers below, so a bad value
never reaches the code (no ``ValueError`` from numpy for ``--seed -3``, no
``ZeroDivisionError`` for ``--episodes -1``): argparse calls the helper, the helper
raises :class:`argparse.ArgumentTypeError`, and :class:`ArgumentParser` prints one
line and a hint and exits with status 2::

    error: argument --sims: must be at least 1, got -4
      hint: see 'agr bench speed --help'

How to use it in a command module (``register(sub)`` gets parsers of this class)::

    from agr.app.commands import args as arg

    parser.add_argument("--runs", type=arg.positive_int, default=20)
    parser.add_argument("--accuracy", type=arg.accuracy, default=0.85)
    parser.add_argument("--sims", type=arg.csv(arg.positive_int), default="1024,4096")
    parser.add_argument("--planner", type=arg.plugin_name(arg.PLANNERS), default="rage")
    parser.add_argument("--port", type=arg.port, default=8080)
    parser.add_argument("--out", type=arg.existing_dir_for_output)
    arg.exclusive(parser, "scenario", "replay")   # at most one of them

Helpers: :func:`int_range` / :func:`float_range` (and :data:`positive_int`,
:data:`non_negative_int`, :data:`seed`, :data:`probability`, :data:`accuracy`,
:data:`non_negative_float`, :data:`positive_float`), :func:`csv` for comma-separated
lists, :func:`one_of` for a fixed set of names, :data:`port`, :data:`host`,
:func:`plugin_name` (checked against the installed entry points, with a did-you-mean),
:data:`existing_file`, :data:`existing_dir` and
:data:`existing_dir_for_output` (the folder a file will be written to must exist),
:func:`exclusive` for options that exclude each other. A check that needs more than
the value (``--part`` against the world's parts) raises :func:`bad_argument` from the
command; the command line prints it the same way and exits 2.

Exit statuses of every command (listed by ``agr --help`` and each subcommand's help)
are in :data:`EXIT_CODES`.
"""

from __future__ import annotations

import argparse
import ipaddress
import math
import re
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, NoReturn, TypeVar

from agr.worlds.yamlio import ConfigError, did_you_mean

T = TypeVar("T")

PLANNERS = "agr.planners"
PERCEPTION = "agr.perception"

EXIT_CODES = """exit status:
  0    success
  1    the command ran but failed (a run that did not complete, a failed benchmark,
       an internal error)
  2    bad input: an argument, a configuration file or a plugin name (one 'error:'
       line per problem, with a hint)
  130  interrupted (Ctrl-C)
  141  the output was closed early (e.g. piped into head); nothing is printed"""

MAX_SEED = 2**63 - 1


class ArgumentParser(argparse.ArgumentParser):
    """argparse with one ``error: …`` line plus a hint, exit status 2, and exit codes in help.

    Subparsers made with ``add_subparsers().add_parser`` are of this class too.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("epilog", EXIT_CODES)
        kwargs.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
        super().__init__(*args, **kwargs)
        self._exclusive: list[tuple[str, ...]] = []

    def error(self, message: str) -> NoReturn:
        sys.stderr.write(f"error: {message}\n  hint: see '{self.prog} --help'\n")
        raise SystemExit(2)

    def parse_known_args(  # type: ignore[override]
        self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        parsed, rest = super().parse_known_args(args, namespace)
        for dests in self._exclusive:
            given = [d for d in dests if getattr(parsed, d, None) not in (None, False, [])]
            if len(given) > 1:
                names = " and ".join(self._option_name(d) for d in given)
                self.error(f"{names} exclude each other")
        return parsed, rest

    def _option_name(self, dest: str) -> str:
        for action in self._actions:
            if action.dest == dest:
                if action.option_strings:
                    return action.option_strings[-1]
                return action.metavar if isinstance(action.metavar, str) else dest
        return dest


def exclusive(parser: argparse.ArgumentParser, *dests: str) -> None:
    """At most one of the options (or optional positionals) ``dests`` may be given."""
    if not isinstance(parser, ArgumentParser):
        raise TypeError("exclusive() needs an agr ArgumentParser")
    parser._exclusive.append(dests)


def bad_argument(option: str, message: str, hint: str | None = None) -> ConfigError:
    """An error about an argument found by a command after parsing (raise it)."""
    return ConfigError(message, field=f"argument {option}", hint=hint)


def _named(func: Callable[[str], T], name: str) -> Callable[[str], T]:
    func.__name__ = name  # argparse names the type in "invalid <name> value"
    return func


def _bounds(lo: float | None, hi: float | None) -> str:
    if hi == MAX_SEED:
        return f"at least {lo} and below 2^63"
    if lo is not None and hi is not None:
        return f"between {lo} and {hi}"
    if lo is not None:
        return f"at least {lo}"
    return f"at most {hi}"


def int_range(lo: int | None = None, hi: int | None = None) -> Callable[[str], int]:
    """An integer in ``[lo, hi]`` (either bound may be open)."""

    def parse(text: str) -> int:
        try:
            value = int(text.strip(), 10)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected an integer, got '{text}'") from None
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise argparse.ArgumentTypeError(f"must be {_bounds(lo, hi)}, got {value}")
        return value

    return _named(parse, "integer")


def float_range(
    lo: float | None = None, hi: float | None = None, *, open_lo: bool = False
) -> Callable[[str], float]:
    """A finite number in ``[lo, hi]`` (``(lo, hi]`` with ``open_lo``)."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got '{text}'") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"expected a finite number, got '{text}'")
        low_bad = lo is not None and (value <= lo if open_lo else value < lo)
        if low_bad or (hi is not None and value > hi):
            words = f"greater than {lo}" if open_lo and hi is None else _bounds(lo, hi)
            raise argparse.ArgumentTypeError(f"must be {words}, got {text}")
        return value

    return _named(parse, "number")


positive_int = int_range(1)
non_negative_int = int_range(0)
seed = int_range(0, MAX_SEED)
"""A run seed: 0 ≤ seed < 2^63 (numpy and the native core take it)."""
port = int_range(0, 65535)
"""A TCP port (0: any free port)."""
probability = float_range(0.0, 1.0)
accuracy = float_range(0.5, 1.0)
"""A sensor accuracy α of the model: 0.5 (no information) to 1 (perfect)."""
non_negative_float = float_range(0.0)
positive_float = float_range(0.0, open_lo=True)


def csv(item: Callable[[str], T]) -> Callable[[str], list[T]]:
    """A comma-separated, non-empty list, each item checked by ``item``."""

    def parse(text: str) -> list[T]:
        parts = [p.strip() for p in text.split(",")]
        if not text.strip() or any(not p for p in parts):
            raise argparse.ArgumentTypeError(f"expected a comma-separated list, got '{text}'")
        out: list[T] = []
        for p in parts:
            try:
                out.append(item(p))
            except argparse.ArgumentTypeError as exc:
                raise argparse.ArgumentTypeError(f"'{p}': {exc}") from None
        return out

    return _named(parse, "list")


def one_of(names: Sequence[str], what: str = "value") -> Callable[[str], str]:
    """One of a fixed set of names, with a did-you-mean (argparse ``choices`` lists only)."""

    def parse(text: str) -> str:
        if text not in names:
            hint = did_you_mean(text, names)
            extra = f"; {hint}" if hint else f" (one of: {', '.join(names)})"
            raise argparse.ArgumentTypeError(f"unknown {what} '{text}'{extra}")
        return text

    return _named(parse, what)


def plugin_name(group: str) -> Callable[[str], str]:
    """The name of a plugin installed in the entry-point ``group`` (not imported here)."""

    def parse(text: str) -> str:
        from agr.plugins.api import KINDS, available

        names = available(group)
        if text not in names:
            hint = did_you_mean(text, names)
            extra = f"; {hint}" if hint else f" (installed: {', '.join(names) or 'none'})"
            raise argparse.ArgumentTypeError(f"unknown {KINDS.get(group, group)} '{text}'{extra}")
        return text

    return _named(parse, "plugin")


_HOSTNAME = re.compile(
    r"^(?=.{1,253}$)[A-Za-z0-9]([A-Za-z0-9-]{0,61}[A-Za-z0-9])?(\.[A-Za-z0-9]([A-Za-z0-9-]{0,61}[A-Za-z0-9])?)*$"
)


def _host(text: str) -> str:
    try:
        ipaddress.ip_address(text)
        return text
    except ValueError:
        pass
    if not _HOSTNAME.match(text):
        raise argparse.ArgumentTypeError(f"'{text}' is not an IP address or host name")
    return text


host = _named(_host, "host")
"""An address to bind: an IP address or a host name (see :func:`is_loopback`)."""


def is_loopback(address: str) -> bool:
    """True for addresses only this machine can reach (127.0.0.0/8, ::1, localhost)."""
    if address == "localhost":
        return True
    try:
        return ipaddress.ip_address(address).is_loopback
    except ValueError:
        return False


def _existing_file(text: str) -> Path:
    path = Path(text)
    if not path.is_file():
        raise argparse.ArgumentTypeError(
            f"'{text}' is a folder, not a file" if path.is_dir() else f"no file '{text}'"
        )
    return path


def _existing_dir(text: str) -> Path:
    path = Path(text)
    if not path.is_dir():
        raise argparse.ArgumentTypeError(f"no folder '{text}'")
    return path


def _dir_for_output(text: str) -> Path:
    path = Path(text)
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"'{text}' is a folder; name a file in it")
    parent = path.parent
    if not parent.is_dir():
        raise argparse.ArgumentTypeError(
            f"the folder '{parent}' does not exist (create it first, or write elsewhere)"
        )
    return path


existing_file = _named(_existing_file, "file")
existing_dir = _named(_existing_dir, "folder")
existing_dir_for_output = _named(_dir_for_output, "output file")
"""A file to write whose folder already exists (not itself a folder)."""


def add_path_option(parser: argparse.ArgumentParser) -> None:
    """``--path DIR`` (repeatable): folders that include:, world: and tree: may read from."""
    parser.add_argument(
        "--path",
        action="append",
        type=existing_dir,
        default=[],
        metavar="DIR",
        help="also allow world, tree and include files from DIR (repeatable)",
    )
