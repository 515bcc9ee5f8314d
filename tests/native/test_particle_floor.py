"""SearchParams.min_particles: a live run's particle belief is refilled to a floor.

At small budgets the depth-1 particles of an observation can be a handful, and the
published S/16 transforms add few: a RAGE run at 256 simulations ran out of particles
after about 500 decisions and acted at random from then on.
"""

from __future__ import annotations

from agr import _native
from agr.plugins.planners.native import MIN_PARTICLES, RagePlanner
from agr.plugins.pomdp import Problem


def particles_after_a_look(problem: Problem, floor: int) -> int:
    params = _native.SearchParams()
    params.shaping = params.pgs_rollouts = True
    params.min_particles = floor
    planner = _native.AgrPlanner(problem.model, params, 5)
    planner.reset(64)
    planner.plan(64, 0.0)
    planner.update(_native.PERCEIVE, problem.model.encode(0))  # nothing mounted yet
    return int(planner.particle_count)


def test_the_floor_refills_a_thin_belief(workshop: Problem) -> None:
    thin = particles_after_a_look(workshop, 0)
    assert thin < 100  # the depth-1 particles of the answer and S/16 = 4 transforms
    assert particles_after_a_look(workshop, 300) >= 300


def test_the_robots_planners_keep_a_floor() -> None:
    assert RagePlanner().params.min_particles == MIN_PARTICLES > 0
    assert _native.SearchParams().min_particles == 0  # the published loop keeps S/16
