"""Update time, support and memory of the exact belief along native episodes (README,
"Decision quality"): a true world sampled and stepped by the model, the robot's
actions drawn as in tests/native/test_lazy_inventory.py (looks mostly, a delivery of
any part one step in five).

    .venv/bin/python tests/native/measure_exact_belief.py workshop --seeds 5 --eager
    .venv/bin/python tests/native/measure_exact_belief.py tests/data/hotel_16parts.yaml \\
        --seeds 4 --max-states 65536

--spread prints after each update how many worlds the belief holds and how many of
them (the most probable) hold 1 − 10⁻⁴ of its mass.
"""

from __future__ import annotations

import argparse
import statistics
import time

from model_walks import random_look_or_delivery

from agr import _native
from agr.plugins.pomdp import load_problem


def spread(belief: _native.ExactBelief, left: float = 1e-4) -> int:
    """The fewest worlds that hold 1 − left of the belief's mass."""
    total = 0.0
    for i, p in enumerate(sorted((p for _w, p in belief.support()), reverse=True)):
        total += p
        if total >= 1.0 - left:
            return i + 1
    return len(belief)


def episode(
    model: _native.AgrModel,
    seed: int,
    steps: int,
    beliefs: list[_native.ExactBelief],
    show_spread: bool = False,
) -> None:
    rng = _native.Rng(seed)
    pick = _native.Rng(seed + 1000)
    truth = model.sample_initial(rng)
    times: list[list[float]] = [[] for _ in beliefs]
    for _ in range(steps):
        action = random_look_or_delivery(model, pick)
        obs, _reward, terminal = model.step(truth, action, rng)
        if terminal:
            break
        for i, belief in enumerate(beliefs):
            start = time.perf_counter()
            belief.update(action, obs)
            times[i].append(time.perf_counter() - start)
            if show_spread:
                print(f"  action {action}: {len(belief)} worlds, {spread(belief)} hold 1 - 1e-4")
    for belief, ts in zip(beliefs, times, strict=True):
        st = belief.stats
        print(
            f"seed {seed} {'lazy ' if belief.lazy_inventory else 'eager'}: {len(ts)} updates, "
            f"median {statistics.median(ts) * 1e3:.2f} ms, max {max(ts) * 1e3:.0f} ms, "
            f"peak {st['peak_states']} states, peak {st['peak_bytes'] / 2**20:.1f} MB "
            f"(support now {st['bytes'] / 2**20:.1f} MB), pruned {st['pruned_mass']:.1e}, "
            f"P(true type) {belief.p_type[truth.type]:.3f}",
            flush=True,
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("world")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--max-states", type=int, default=2**20)
    parser.add_argument("--eager", action="store_true", help="also the eager enumeration")
    parser.add_argument("--spread", action="store_true", help="the support after each update")
    args = parser.parse_args()
    model = load_problem(args.world).model
    for seed in range(args.seeds):
        beliefs = [_native.ExactBelief(model, max_states=args.max_states)]
        if args.eager:
            beliefs.append(
                _native.ExactBelief(model, max_states=args.max_states, lazy_inventory=False)
            )
        episode(model, seed, args.steps, beliefs, args.spread)


if __name__ == "__main__":
    main()
