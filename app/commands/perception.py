"""``agr perception train|eval``: train the CNN plugin, evaluate and calibrate plugins.

``train`` renders a randomised synthetic data set from a seed and writes the
weights (by default the shipped file of the world, ``perception/weights/cnn-<world>.pt``).
``eval`` renders held-out scenes, reports per-part precision/recall, per-observation
accuracy and the calibrated α, and records α in ``perception/weights/calibration.json``
where scenarios read it (``agr.perception.evaluate.load_alpha``).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from agr.app.commands import args as arg
from agr.perception.settings import EVAL_SEED, TrainConfig
from agr.plugins.perception.registry import available


def register(sub: Any) -> None:
    parser = sub.add_parser("perception", help="train, evaluate and calibrate perception")
    cmds = parser.add_subparsers(dest="perception_command", metavar="COMMAND", required=True)

    d = TrainConfig()
    t = cmds.add_parser(
        "train",
        help="train the cnn plugin on synthetic renders",
        description="Render a randomised data set and train the cnn plugin.",
    )
    t.add_argument("--world", default="workshop", help="built-in world name or world file")
    t.add_argument("--seed", type=arg.seed, default=d.seed, help="seed of data and training")
    t.add_argument("--scenes", type=arg.positive_int, default=d.scenes, help="scenes to render")
    t.add_argument("--epochs", type=arg.positive_int, default=d.epochs)
    t.add_argument("--threads", type=arg.positive_int, default=d.threads, help="torch threads")
    t.add_argument(
        "--out",
        type=arg.existing_dir_for_output,
        default=None,
        help="weights file (default: the shipped perception/weights/cnn-WORLD.pt)",
    )
    t.add_argument(
        "--cache",
        type=arg.existing_dir_for_output,
        default=None,
        help="an .npz file to keep the rendered data set in and reuse",
    )
    t.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    t.set_defaults(handler=_train)

    e = cmds.add_parser(
        "eval",
        help="evaluate plugins on held-out renders and calibrate α",
        description="Evaluate perception plugins on held-out synthetic scenes.",
    )
    e.add_argument(
        "--plugin",
        action="append",
        required=True,
        help=f"plugin to evaluate (repeatable, or 'all'): {', '.join(available())}",
    )
    e.add_argument("--world", default="workshop", help="built-in world name or world file")
    e.add_argument(
        "--scenes", type=arg.positive_int, default=300, help="scenes of the held-out split"
    )
    e.add_argument(
        "--condition-scenes",
        type=arg.non_negative_int,
        default=100,
        help="scenes of each stress condition (nominal, dim, coloured, clutter)",
    )
    e.add_argument("--seed", type=arg.seed, default=EVAL_SEED)
    e.add_argument(
        "--weights", type=arg.existing_file, default=None, help="cnn weights file to evaluate"
    )
    e.add_argument("--no-write", action="store_true", help="do not record the calibrated α")
    e.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    e.set_defaults(handler=_eval)


def _log(args: argparse.Namespace) -> Any:
    return lambda line: print(line, file=sys.stderr, flush=True)


def _train(args: argparse.Namespace) -> int:
    from agr.perception.checkpoint import weights_path
    from agr.perception.train import train
    from agr.perception.world_ref import resolve_world

    name, world = resolve_world(args.world)
    hotel = world.hotel
    out = args.out or weights_path(name)
    cfg = TrainConfig(scenes=args.scenes, epochs=args.epochs, seed=args.seed, threads=args.threads)
    report = train(hotel, out, cfg, log=_log(args), world=world, cache=args.cache)
    report["world"] = name
    if args.json:
        json.dump(report, sys.stdout, sort_keys=True)
        sys.stdout.write("\n")
    else:
        print(
            f"wrote {out} ({report['weights_bytes'] / 1024:.0f} KiB, "
            f"{report['parameters']} parameters)"
        )
        print(
            f"{report['patches']} patches from {cfg.scenes} scenes; validation accuracy "
            f"{report['val_accuracy']:.4f} (train {report['train_accuracy']:.4f}); "
            f"render {report['render_s']} s, train {report['train_s']} s"
        )
    return 0


def _plugins(names: list[str], hotel: Any, weights: Path | None) -> dict[str, Any]:
    from agr.plugins.perception.registry import create

    if "all" in names:
        names = list(available())
    plugins = {}
    for name in dict.fromkeys(names):
        plugin = create(name, weights=weights) if name == "cnn" and weights else create(name)
        plugin.setup(hotel, 0)
        plugins[name] = plugin
    return plugins


def render_eval(result: dict[str, Any]) -> str:
    """The readable report of an evaluation."""
    lines = [
        f"world {result['world']}: {result['scenes']} held-out scenes, "
        f"{result['condition_scenes']} per condition, seed {result['seed']}"
    ]
    for name, res in result["plugins"].items():
        lines.append("")
        lines.append(
            f"{name}: observation accuracy {res['observation_accuracy']:.4f}, "
            f"calibrated α {res['alpha']:.4f}"
        )
        lines.append(
            f"  {'split':<10}{'perceive':>10}{'inventory':>10}{'type':>8}{'box':>8}{'failed':>8}"
        )
        for split, rep in res["splits"].items():
            acc, fail = rep["accuracy"], rep["failure_rate"]
            failed = max(fail.get(k, 0.0) for k in ("perceive", "inspect_inventory"))
            lines.append(
                f"  {split:<10}{acc.get('perceive', 0):>10.3f}"
                f"{acc.get('inspect_inventory', 0):>10.3f}{acc.get('inspect_type', 0):>8.3f}"
                f"{acc.get('box', 0):>8.3f}{failed:>8.3f}"
            )
        parts = res["splits"].get("heldout", next(iter(res["splits"].values())))["parts"]
        lines.append(f"  {'part (held-out)':<16}{'precision':>10}{'recall':>8}{'n':>6}")
        for part, pr in parts.items():
            lines.append(
                f"  {part:<16}{pr['precision']:>10.3f}{pr['recall']:>8.3f}{pr['support']:>6}"
            )
    if result.get("calibration_file"):
        lines.append("")
        lines.append(f"calibrated α written to {result['calibration_file']}")
    return "\n".join(lines)


def _eval(args: argparse.Namespace) -> int:
    from agr.perception.evaluate import evaluate, write_calibration
    from agr.perception.world_ref import resolve_world

    name, world = resolve_world(args.world)
    plugins = _plugins(args.plugin, world.hotel, args.weights)
    result = evaluate(
        world.hotel,
        plugins,
        args.scenes,
        args.condition_scenes,
        args.seed,
        log=_log(args),
        world=world,
    )
    result["world"] = name
    if not args.no_write:
        result["calibration_file"] = str(write_calibration(name, result))
    if args.json:
        json.dump(result, sys.stdout, sort_keys=True)
        sys.stdout.write("\n")
    else:
        print(render_eval(result))
    return 0
