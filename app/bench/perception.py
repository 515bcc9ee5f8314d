"""``agr bench perception``: inference time per camera frame of the vision plugins.

Renders a few held-out scenes first (not timed), then times each plugin's
PERCEIVE (one workspace frame) and INSPECT_INVENTORY (one inventory frame) calls
on one CPU core (``torch.set_num_threads(1)``), and the render of one frame for
comparison. The budget for the cnn plugin is 15 ms per 320×240 frame.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import numpy as np

from agr.app.commands import args as arg

NAME = "perception"
HELP = "perception plugins: inference ms per 320x240 frame on one core"
BUDGET_MS = 15.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--plugin",
        action="append",
        type=arg.plugin_name(arg.PERCEPTION),
        default=None,
        help="plugin to time (repeatable; default: cnn and hsv)",
    )
    parser.add_argument("--world", default="workshop", help="built-in world name or world file")
    parser.add_argument("--scenes", type=arg.positive_int, default=10, help="distinct scenes")
    parser.add_argument(
        "--repeat", type=arg.positive_int, default=5, help="timed calls per scene and action"
    )
    parser.add_argument("--seed", type=arg.seed, default=7)


def _ms(samples: list[float]) -> dict[str, float]:
    ordered = sorted(samples)
    return {
        "median_ms": round(statistics.median(ordered), 3),
        "mean_ms": round(statistics.fmean(ordered), 3),
        "p95_ms": round(ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))], 3),
    }


def run(args: argparse.Namespace) -> dict[str, Any]:
    # Imported here: `agr --help` must not load torch and pybullet.
    import torch

    from agr.perception.cameras import render as render_frame
    from agr.perception.synth import Randomisation, SynthWorkshop
    from agr.perception.views import SampleView
    from agr.perception.world_ref import resolve_world
    from agr.plugins.perception.registry import create

    torch.set_num_threads(1)
    world_name, world = resolve_world(args.world)
    hotel = world.hotel
    names = args.plugin or ["cnn", "hsv"]
    rng = np.random.default_rng(args.seed)
    result: dict[str, Any] = {
        "world": world_name,
        "threads": 1,
        "budget_ms": BUDGET_MS,
        "plugins": {},
    }
    with SynthWorkshop.of_world(world) as shop:
        views = [
            SampleView(
                shop.sample(rng, Randomisation.heldout(), cameras=("inventory", "workspace")),
                shop.layout,
            )
            for _ in range(args.scenes)
        ]
        renders = []
        for _ in range(max(3, args.scenes)):
            t0 = time.perf_counter()
            render_frame(shop.client, shop.cameras["workspace"])
            renders.append(1000 * (time.perf_counter() - t0))
        result["render"] = _ms(renders)
    for name in names:
        plugin = create(name)
        plugin.setup(hotel, 0)
        torch.set_num_threads(1)
        timings: dict[str, list[float]] = {"perceive": [], "inspect_inventory": []}
        for view in views:
            plugin.perceive(view)  # warm-up
            for _ in range(args.repeat):
                for action, fn in (
                    ("perceive", plugin.perceive),
                    ("inspect_inventory", plugin.inspect_inventory),
                ):
                    t0 = time.perf_counter()
                    fn(view)
                    timings[action].append(1000 * (time.perf_counter() - t0))
        both = timings["perceive"] + timings["inspect_inventory"]
        result["plugins"][name] = {
            "per_frame": _ms(both),
            **{action: _ms(values) for action, values in timings.items()},
            "frames": len(both),
        }
    return result


def render(result: dict[str, Any]) -> str:
    lines = [
        f"perception inference on one core ({result['world']}, 320x240 frames; "
        f"budget {result['budget_ms']} ms/frame)",
        f"  {'plugin':<8}{'action':<20}{'median':>9}{'mean':>9}{'p95':>9}",
    ]
    for name, res in result["plugins"].items():
        for action in ("per_frame", "perceive", "inspect_inventory"):
            r = res[action]
            lines.append(
                f"  {name:<8}{action:<20}{r['median_ms']:>9.2f}{r['mean_ms']:>9.2f}"
                f"{r['p95_ms']:>9.2f}"
            )
    r = result["render"]
    lines.append(f"  (rendering one frame: median {r['median_ms']:.1f} ms)")
    return "\n".join(lines)
