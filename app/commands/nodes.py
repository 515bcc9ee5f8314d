"""``agr nodes [NAME]``: the palette of node types a tree file may use."""

from __future__ import annotations

import argparse
from typing import Any

from agr.app.tree.registry import default_registry
from agr.worlds.yamlio import ConfigError, did_you_mean


def register(sub: Any) -> None:
    parser = sub.add_parser("nodes", help="list the behaviour-tree node types and parameters")
    parser.add_argument("name", nargs="?", help="show one node type")
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    registry = default_registry()
    types = registry.types()
    if args.name and args.name not in types:
        raise ConfigError(
            f"unknown node '{args.name}'",
            hint=did_you_mean(args.name, types) or "run `agr nodes` for the list",
        )
    for name in [args.name] if args.name else registry.names():
        t = types[name]
        flags = [t.kind] + (["skill"] if t.skill else []) + [f"from {t.package}"]
        print(f"{name}  ({', '.join(flags)})\n    {t.doc}")
        for key, type_name, default, doc in t.parameter_table():
            print(f"    {key}: {type_name} = {default}  — {doc}")
        if t.reads or t.optional_reads:
            print(f"    reads: {', '.join((*t.reads, *t.optional_reads))}")
        if t.writes:
            print(f"    writes: {', '.join(t.writes)}")
        if t.kind == "composite" and name != "task_switch":
            print("    children: [nodes]")
        elif t.kind == "decorator":
            print("    child: node")
    return 0
