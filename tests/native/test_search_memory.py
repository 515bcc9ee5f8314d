"""A search's memory stays flat over an episode.

The depth-1 particle sets are handed to whichever node first takes a particle; each
kept the largest storage it ever held, so over an episode every set grew to the largest
set it had held and the process only grew (bayes-rage: +15 MB a decision at 65 536
simulations, 15 GB over a real run at 262 144). Now a set keeps at most about twice
what the last search put in it.
"""

from __future__ import annotations

from agr import _native
from agr.plugins.planners.bayes_rage import BayesRagePlanner
from agr.plugins.pomdp import Problem

SIMULATIONS = 2048


def test_particle_storage_does_not_grow_over_an_episode(workshop: Problem) -> None:
    bayes = BayesRagePlanner()
    params = bayes.params
    params.threads = 1
    model = bayes.planning_model(workshop.model)
    planner = _native.BeliefPlanner(model, params, 3, True, True)
    planner.doubt = bayes.doubt
    planner.reset(SIMULATIONS)
    rng = _native.Rng(5)
    world = model.sample_initial(rng)
    held = []
    for _ in range(40):
        decision = planner.plan(SIMULATIONS)
        held.append(decision["particle_capacity"])
        observation, _, terminal = model.step(world, decision["action"], rng)
        if terminal:
            break
        planner.update(decision["action"], observation)
    assert len(held) >= 20
    # One search stores at most one depth-1 particle per simulation, and a set's storage
    # at most about twice its particles: the storage stays within a few searches' worth
    # (here up to 2.6 × SIMULATIONS), however long the episode. Before, it only grew:
    # 3 290 at the first decision, 20 803 at the 23rd.
    assert max(held) <= 4 * SIMULATIONS
