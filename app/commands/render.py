"""``agr render FILE [--format text|dot|svg]``: draw a tree file."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from agr.app.commands import args as arg
from agr.app.tree.loader import load_tree
from agr.app.tree.render import render_dot, render_svg, render_text

RENDERERS = {"text": render_text, "dot": render_dot, "svg": render_svg}


def register(sub: Any) -> None:
    parser = sub.add_parser("render", help="draw a behaviour tree file (text, dot or svg)")
    parser.add_argument("file", help="tree file")
    parser.add_argument("--format", choices=sorted(RENDERERS), default="text")
    parser.add_argument(
        "--out",
        type=arg.existing_dir_for_output,
        help="write to this file instead of standard output",
    )
    arg.add_path_option(parser)
    parser.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    tree = load_tree(args.file)
    text = RENDERERS[args.format](tree.root)
    if args.out:
        Path(args.out).write_text(text + "\n")
    else:
        print(text)
    return 0
