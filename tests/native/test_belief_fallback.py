"""bayes-rage's belief planner gives up the exact belief for particles past its cap.

Why: the exact belief holds every world of up to 16 parts, but on a 16-part world an
update at 2^20 worlds took 40–60 s; a robot cannot wait that long between decisions.
Past its real-time cap (an update that drops more than 1e-4 of the mass) the planner
goes on with the particles its last search collected, and a new episode starts exact.
"""

from __future__ import annotations

from agr import _native
from agr.plugins.planners.bayes_rage import BayesRagePlanner
from agr.plugins.pomdp import Problem

SIMULATIONS = 1024


def episode(
    problem: Problem, max_states: int, steps: int
) -> tuple[_native.BeliefPlanner, list[bool]]:
    """`steps` decisions against a world sampled from the model; exact() after each."""
    bayes = BayesRagePlanner()
    params = bayes.params
    params.threads = 1
    model = bayes.planning_model(problem.model)
    planner = _native.BeliefPlanner(model, params, 3, True, True, max_states)
    planner.doubt = bayes.doubt
    planner.reset(SIMULATIONS)
    rng = _native.Rng(11)
    world = model.sample_initial(rng)
    exact = []
    for _ in range(steps):
        decision = planner.plan(SIMULATIONS)
        assert not decision["random_fallback"]
        observation, _, terminal = model.step(world, decision["action"], rng)
        if terminal:
            break
        assert planner.update(decision["action"], observation)
        exact.append(planner.exact)
    return planner, exact


def test_past_its_cap_the_planner_takes_particles(workshop: Problem) -> None:
    planner, exact = episode(workshop, 64, 12)
    assert not exact[-1] and planner.fell_back
    # once given up, the exact belief stays given up within the episode
    first = exact.index(False)
    assert not any(exact[first:])
    assert planner.belief()["particles"] > 0
    planner.reset(SIMULATIONS)  # a new episode starts exact again
    assert planner.exact and not planner.fell_back


def test_the_workshop_stays_exact_at_the_real_time_cap(workshop: Problem) -> None:
    planner, exact = episode(workshop, 1 << 17, 25)
    assert all(exact) and not planner.fell_back
