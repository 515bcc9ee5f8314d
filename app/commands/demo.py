"""``agr demo``: the paper's archetypal scenario in the simulated workshop.

The worker builds type A with yellow, dark green and black missing from the inventory;
the assistant (RAGE, oracle perception) runs until the hotel is complete, then the
summary and the paths of the run folder (events, timeline) are printed.

``agr demo --planning`` is the planning-only demo: a few episodes of a planner against
the AGR-POMDP itself, printing every decision, observation, reward and belief.
"""

from __future__ import annotations

import argparse
from typing import Any

from agr import _native
from agr.app.commands import args as arg
from agr.plugins.api import Budget, load_planner
from agr.plugins.pomdp import Problem, load_problem


def register(sub: Any) -> None:
    parser = sub.add_parser("demo", help="run the paper's archetypal assistance scenario")
    parser.add_argument(
        "--planning",
        action="store_true",
        help="planning only: episodes against the POMDP, decision by decision",
    )
    parser.add_argument("--out", help="run folder (default: runs/archetypal-DATE)")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.add_argument("--world", default="small_hotel", help="--planning: world file or name")
    parser.add_argument(
        "--planner",
        type=arg.plugin_name(arg.PLANNERS),
        help="planner plugin (default: the scenario's; with --planning: rage)",
    )
    parser.add_argument("--simulations", type=arg.positive_int, default=4096, help="per decision")
    parser.add_argument("--episodes", type=arg.positive_int, default=3)
    parser.add_argument("--seed", type=arg.seed, default=1, help="--planning: first episode seed")
    parser.set_defaults(handler=run)


def describe_observation(problem: Problem, action: int, observation: int) -> str:
    """A readable observation: the parts a bit vector names, a type, or a delivery."""
    hotel = problem.hotel
    if action in (_native.PERCEIVE, _native.INSPECT_INVENTORY):
        mask = problem.model.decode(observation)
        parts = [p.name for i, p in enumerate(hotel.parts) if (mask >> i) & 1]
        return "{" + ", ".join(parts) + "}"
    if action == _native.INSPECT_TYPE:
        return "ambiguous" if observation == 0 else f"type {hotel.type_names[observation - 1]}"
    return "delivered" if observation == 1 else "delivery failed"


def run(args: argparse.Namespace) -> int:
    if not args.planning:
        from agr.app.commands.run import execute, print_summary
        from agr.app.scenario import builtin_scenario, load_scenario

        args.perception = None
        result = execute(load_scenario(builtin_scenario("archetypal")), args)
        print_summary(result)
        return 0 if result.summary["completed"] else 1
    problem = load_problem(args.world)
    budget = Budget(simulations=args.simulations)
    hotel = problem.hotel
    returns = []
    for episode in range(args.episodes):
        seed = args.seed + episode
        planner = load_planner(args.planner or "rage")
        planner.reset(problem, seed, particles=args.simulations)
        env_rng = _native.Rng(seed * 7919 + 1)
        world = problem.model.sample_initial(env_rng)
        truth = hotel.type_names[world.type]
        print(
            f"episode {episode + 1}: the worker builds type {truth} ({args.planner}, "
            f"{args.simulations} simulations per decision, α = {hotel.model.accuracy})"
        )
        total, discount = 0.0, 1.0
        for t in range(hotel.model.horizon):
            decision = planner.plan(budget)
            observation, reward, terminal = problem.model.step(world, decision.action, env_rng)
            total += discount * reward
            discount *= problem.model.discount(decision.action)
            typed = problem.observation(decision.action, observation)  # typed for the plugin
            planner.update(typed.action, typed, terminal)
            belief = "" if terminal else _belief_text(planner.belief().p_type)
            seen = describe_observation(problem, decision.action, observation)
            print(f"  t={t:3d}  {decision.name:22s} -> {seen:34s} r={reward:+6.1f}  {belief}")
            if terminal:
                print(f"  hotel complete after {t + 1} steps")
                break
        returns.append(total)
        print(f"  discounted return {total:.2f}\n")
    print(f"mean discounted return over {len(returns)} episodes: {sum(returns) / len(returns):.2f}")
    return 0


def _belief_text(p_type: dict[str, float]) -> str:
    return "P(type) " + " ".join(f"{k}={v:.2f}" for k, v in p_type.items())
