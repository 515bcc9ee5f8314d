"""``agr validate FILE...`` and ``agr validate --schema KIND``: check hand-written YAML.

A file's kind is recognised by its top-level keys through :data:`VALIDATORS` (``hotel:``
→ a world file). Other file kinds (behaviour trees under ``tree:``, scenarios under
``scenario:``) plug in by adding a :class:`Validator` there; the command itself does
not change. Every file is checked and every problem of every file is reported
(:class:`~agr.worlds.yamlio.CombinedConfigError`; the command line prints the first
ones with file, line, field and hint, says how many more, and exits with status 2).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from agr.app.commands import args as arg
from agr.worlds.loader import world_from_document, world_schema
from agr.worlds.yamlio import CombinedConfigError, ConfigError, Document, each_error, load_yaml


@dataclass(frozen=True)
class Validator:
    """How to check one kind of file: its name, its check and its JSON Schema."""

    kind: str
    check: Callable[[Document], str]
    """Validates a parsed file; returns a short summary such as '8 parts, 2 types'."""
    schema: Callable[[], dict[str, Any]]


def _check_world(doc: Document) -> str:
    from agr.app.checks import check_world

    world = world_from_document(doc)
    check_world(world, doc)
    return f"{len(world.hotel.parts)} parts, {len(world.hotel.types)} types"


def _check_tree(doc: Document) -> str:
    from agr.app.tree.loader import load_tree

    tree = load_tree(doc.file)
    return f"tree '{tree.name}', {len(tree.nodes())} nodes, {len(tree.files)} file(s)"


def _tree_schema() -> dict[str, Any]:
    from agr.app.tree.registry import default_registry, tree_schema

    return tree_schema(default_registry())


def _check_scenario(doc: Document) -> str:
    from agr.app.scenario import scenario_from_document

    scenario = scenario_from_document(doc)  # its world and tree are checked in full too
    s = scenario.spec
    return f"scenario '{s.scenario}', world {scenario.world_path.name}, type {s.hotel_type}"


def _scenario_schema() -> dict[str, Any]:
    from agr.app.scenario import ScenarioSpec
    from agr.worlds.schema import json_schema

    return json_schema(ScenarioSpec, "agr-assist scenario")


VALIDATORS: dict[str, Validator] = {
    "hotel": Validator("world", _check_world, world_schema),
    "tree": Validator("tree", _check_tree, _tree_schema),
    "scenario": Validator("scenario", _check_scenario, _scenario_schema),
}
"""File kinds by the top-level key that identifies them."""


def validator_for(doc: Document) -> Validator:
    """The validator of a parsed file, chosen by its first recognised top-level key."""
    if isinstance(doc.data, dict):
        for key in doc.data:
            if key in VALIDATORS:
                return VALIDATORS[key]
    known = ", ".join(f"'{k}:' ({v.kind})" for k, v in VALIDATORS.items())
    raise doc.error((), "cannot tell what kind of file this is", f"expected a top-level {known}")


def validate_file(path: str) -> str:
    """Validate one file; return the ``ok:`` line, or raise a ConfigError with every problem.

    This is the whole of ``agr validate`` for one file (the fuzz tests drive it): any
    other exception escaping it is a bug.
    """
    doc = load_yaml(path)
    validator = validator_for(doc)
    summary = validator.check(doc)
    return f"ok: {path} ({validator.kind}, {summary})"


def _place(error: ConfigError) -> tuple[str, int, int]:
    """Where an error is, for listing a file's errors top to bottom."""
    where = error.location
    return (where.file, where.line, where.column) if where else ("", 0, 0)


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "validate",
        help="check world (and other) YAML files, or print a JSON Schema",
        description="Check hand-written YAML files; errors give file, line, field and a hint.",
    )
    parser.add_argument("files", nargs="*", metavar="FILE", help="files to check")
    kinds = sorted({v.kind for v in VALIDATORS.values()} | {"events"})
    parser.add_argument(
        "--schema",
        choices=kinds,
        metavar="KIND",
        help=f"print the JSON Schema of a file kind ({', '.join(kinds)}; events: a line of "
        "a run's events.jsonl)",
    )
    arg.add_path_option(parser)
    parser.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    if args.schema:
        if args.schema == "events":
            from agr.app.events import events_schema

            schema = events_schema()
        else:
            schema = next(v for v in VALIDATORS.values() if v.kind == args.schema).schema()
        # One write: a pipe that closes early (``| head``) then costs nothing.
        sys.stdout.write(json.dumps(schema, indent=2, ensure_ascii=False) + "\n")
        return 0
    if not args.files:
        raise ConfigError("nothing to validate", hint="give one or more FILEs, or --schema KIND")
    problems: list[ConfigError] = []
    for path in args.files:
        try:
            print(validate_file(path), flush=True)
        except ConfigError as exc:
            problems.extend(sorted(each_error(exc), key=_place))
    if problems:
        raise CombinedConfigError(problems)  # the command line prints them, capped
    return 0
