"""``agr bench NAME [--json]``: run a benchmark and print its figures."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from agr.app.bench import benchmark_modules
from agr.app.bench.sweep import UsageError
from agr.app.bench.sweep.cluster import RayMissingError


def register(sub: Any) -> None:
    parser = sub.add_parser("bench", help="run a benchmark and print figures")
    names = parser.add_subparsers(dest="benchmark", metavar="NAME", required=True)
    for name, module in benchmark_modules().items():
        p = names.add_parser(name, help=module.HELP, description=module.HELP)
        p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
        module.add_arguments(p)
        p.set_defaults(handler=_run, bench_module=module)


def _run(args: argparse.Namespace) -> int:
    module = args.bench_module
    try:
        result = module.run(args)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        if exc.hint:
            print(f"  hint: {exc.hint}", file=sys.stderr)
        return 2
    except RayMissingError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        json.dump(result, sys.stdout, sort_keys=True)
        sys.stdout.write("\n")
    else:
        print(module.render(result))
    return 0
