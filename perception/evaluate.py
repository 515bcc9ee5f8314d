"""Held-out evaluation and calibration of perception plugins.

:func:`evaluate` renders scenes the detectors never saw (other seeds than any
training run, and the held-out randomisation: more clutter, shadows and occlusion)
plus named stress conditions (``nominal``, ``dim``, ``coloured``, ``clutter``), runs
each plugin's PERCEIVE, INSPECT_INVENTORY, INSPECT_TYPE and box classification on
them, and compares with the ground truth. Reported: per-part precision and recall,
per-observation accuracy (exact bit vector; a failed observation counts as wrong),
failure rates, and the α to give the POMDP.

Calibrated α: the POMDP's sensor model (spec §4) says an observation is exactly
right with probability α. The estimate is the share of exactly right observations
over all three perception actions on the held-out split, and the α written for the
planner is its 95 % Wilson lower bound, kept inside [0.5, 0.999]: a perfect score on
a few hundred scenes does not prove a perfect sensor, and α = 1 would drive the
planner's estimates to exactly 0 or 1, which spec §4 treats as "not reliable".
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from agr.worlds.hotel import HotelSpec
from agr.worlds.world import World

from .checkpoint import WEIGHTS_DIR
from .observations import BoxReading, Observation, indicated_type, type_value
from .settings import EVAL_SEED
from .synth import CONDITIONS, Randomisation, open_workshop
from .views import SampleView

CALIBRATION_FILE = WEIGHTS_DIR / "calibration.json"
"""Default evaluation seed; training uses its own seed stream (see train.py)."""
SPLITS = ("heldout", *CONDITIONS)


class Plugin(Protocol):
    """The part of a perception plugin that evaluation calls."""

    def perceive(self, view: Any) -> Observation: ...
    def inspect_inventory(self, view: Any) -> Observation: ...
    def inspect_type(self, view: Any) -> Observation: ...
    def classify_box(self, image: Any, *, truth: str | None = None) -> BoxReading: ...


@dataclass
class Tally:
    """Counts for one plugin on one split."""

    right: dict[str, int] = field(default_factory=dict)
    total: dict[str, int] = field(default_factory=dict)
    failed: dict[str, int] = field(default_factory=dict)
    tp: dict[str, int] = field(default_factory=dict)
    fp: dict[str, int] = field(default_factory=dict)
    fn: dict[str, int] = field(default_factory=dict)
    reasons: dict[str, int] = field(default_factory=dict)

    def count(self, kind: str, ok: bool, right: bool) -> None:
        self.total[kind] = self.total.get(kind, 0) + 1
        self.right[kind] = self.right.get(kind, 0) + int(ok and right)
        self.failed[kind] = self.failed.get(kind, 0) + int(not ok)

    def bits(self, seen: frozenset[str], truth: frozenset[str], parts: Sequence[str]) -> None:
        for name in parts:
            s, t = name in seen, name in truth
            if s and t:
                self.tp[name] = self.tp.get(name, 0) + 1
            elif s:
                self.fp[name] = self.fp.get(name, 0) + 1
            elif t:
                self.fn[name] = self.fn.get(name, 0) + 1

    def report(self, parts: Sequence[str]) -> dict[str, Any]:
        acc = {k: self.right[k] / self.total[k] for k in self.total}
        fails = {k: self.failed[k] / self.total[k] for k in self.total}
        per_part = {}
        for name in parts:
            tp, fp, fn = self.tp.get(name, 0), self.fp.get(name, 0), self.fn.get(name, 0)
            per_part[name] = {
                "precision": tp / (tp + fp) if tp + fp else 1.0,
                "recall": tp / (tp + fn) if tp + fn else 1.0,
                "support": tp + fn,
            }
        obs = ("perceive", "inspect_inventory", "inspect_type")
        right = sum(self.right.get(k, 0) for k in obs)
        total = sum(self.total.get(k, 0) for k in obs)
        return {
            "accuracy": acc,
            "failure_rate": fails,
            "observation_accuracy": right / total if total else 0.0,
            "observations": total,
            "parts": per_part,
            "failure_reasons": dict(sorted(self.reasons.items(), key=lambda kv: -kv[1])[:5]),
        }


def wilson_lower(right: int, total: int, z: float = 1.96) -> float:
    """Lower end of the Wilson score interval of a proportion."""
    if total == 0:
        return 0.0
    phat = right / total
    denom = 1 + z * z / total
    centre = phat + z * z / (2 * total)
    margin = z * math.sqrt(phat * (1 - phat) / total + z * z / (4 * total * total))
    return (centre - margin) / denom


def calibrated_alpha(accuracy: float, n: int) -> float:
    """The α for the planner from an observed accuracy over ``n`` observations."""
    return float(min(0.999, max(0.5, wilson_lower(round(accuracy * n), n))))


def _judge(tally: Tally, plugin: Plugin, view: SampleView, hotel: HotelSpec) -> None:
    truth = view.sample.truth
    parts = hotel.part_names
    for kind, want in (("perceive", truth.assembled), ("inspect_inventory", truth.available)):
        obs = plugin.perceive(view) if kind == "perceive" else plugin.inspect_inventory(view)
        tally.count(kind, obs.ok, obs.ok and obs.present() == want)
        if obs.ok:
            tally.bits(obs.present(), want, parts)
        else:
            tally.reasons[obs.reason] = tally.reasons.get(obs.reason, 0) + 1
    obs = plugin.inspect_type(view)
    informative = indicated_type(hotel, truth.assembled)
    # spec §4: an informative answer names the worker's true type
    true_type = hotel.type_names.index(truth.hotel_type)
    expected = 0 if informative is None else type_value(true_type)
    if not getattr(plugin, "judges_true_type", False):
        expected = type_value(informative)  # a camera can only judge the parts it sees
    tally.count("inspect_type", obs.ok, obs.value == expected)
    box = plugin.classify_box(view.sample.frames.get("robot"), truth=truth.box_content)
    if truth.box_content is not None or box.ok:
        tally.count("box", box.ok, box.part == truth.box_content)


def evaluate(
    hotel: HotelSpec,
    plugins: Mapping[str, Plugin],
    scenes: int = 300,
    condition_scenes: int = 100,
    seed: int = EVAL_SEED,
    splits: Sequence[str] = SPLITS,
    log: Callable[[str], None] | None = None,
    world: World | None = None,
) -> dict[str, Any]:
    """Render the held-out splits once (in ``world``'s scene if given); judge every plugin."""
    tallies = {name: {s: Tally() for s in splits} for name in plugins}
    with open_workshop(hotel, world) as workshop:
        for k, split in enumerate(splits):
            cfg = Randomisation.heldout() if split == "heldout" else Randomisation.condition(split)
            rng = np.random.default_rng([seed, 1 + k])
            n = scenes if split == "heldout" else condition_scenes
            for _ in range(n):
                view = SampleView(workshop.sample(rng, cfg), workshop.layout)
                for name, plugin in plugins.items():
                    _judge(tallies[name][split], plugin, view, hotel)
            if log is not None:
                log(f"evaluated split '{split}' ({n} scenes)")
    out: dict[str, Any] = {
        "seed": seed,
        "scenes": scenes,
        "condition_scenes": condition_scenes,
        "plugins": {},
    }
    for name in plugins:
        splits_out = {s: t.report(hotel.part_names) for s, t in tallies[name].items()}
        main = splits_out.get("heldout") or next(iter(splits_out.values()))
        out["plugins"][name] = {
            # a simulated sensor's α is its setting, not something to measure and record
            "calibrate": not getattr(plugins[name], "simulated", False),
            "splits": splits_out,
            "observation_accuracy": main["observation_accuracy"],
            "alpha": calibrated_alpha(main["observation_accuracy"], main["observations"]),
        }
    return out


def write_calibration(world: str, result: Mapping[str, Any], path: Path = CALIBRATION_FILE) -> Path:
    """Record each camera plugin's calibrated α for ``world`` (merging with what is there).

    Simulated sensors (the oracle) are skipped: their α is whatever they were set to.
    """
    data: dict[str, Any] = {}
    if path.is_file():
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError):
            data = {}
    entry = data.setdefault(world, {})
    for name, res in result["plugins"].items():
        if not res.get("calibrate", True):
            continue
        entry[name] = {
            "alpha": round(float(res["alpha"]), 4),
            "observation_accuracy": round(float(res["observation_accuracy"]), 4),
            "scenes": result["scenes"],
            "seed": result["seed"],
        }
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return path


def load_alpha(plugin: str, world: str, path: Path = CALIBRATION_FILE) -> float | None:
    """The calibrated α of ``plugin`` on ``world`` (None when never calibrated).

    This is what a scenario reads to set ``model.accuracy`` for a perception plugin.
    """
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
        return float(data[world][plugin]["alpha"])
    except (OSError, KeyError, TypeError, ValueError):
        return None
