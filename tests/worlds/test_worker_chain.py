"""One worker chain: the simulated person decides exactly as the planning core's model.

``worlds.worker.decide`` (the simulated worker's decision) and the core's
``AgrModel.worker_choice`` (used by both of the core's chains, published and timed) are
fed one random stream; step by step they must choose the same move and the same part.
"""

from __future__ import annotations

from typing import Any

from agr import _native
from agr.plugins.pomdp import Problem, load_problem
from agr.worlds.worker import decide


class CoreStream:
    """The core's generator seen through the numpy calls ``decide`` makes."""

    def __init__(self, seed: int) -> None:
        self.rng = _native.Rng(seed)

    def random(self) -> float:
        return self.rng.uniform()

    def integers(self, high: int, /) -> Any:
        return self.rng.below(high)


def cross_check(problem: Problem, decisions: int, seed: int) -> dict[str, int]:
    model, hotel = problem.model, problem.hotel
    m = hotel.model
    states = _native.Rng(seed)
    moves: dict[str, int] = {}
    for i in range(decisions):
        state = model.sample_initial(states)
        state.assembled = int(states.below(1 << len(hotel.parts)))
        if i % 5 == 0:  # a complete hotel now and then
            state.assembled = model.type_mask(state.type)
        core_move, core_part = model.worker_choice(state, _native.Rng(seed + i))
        mounted = problem.parts_of(state.assembled)
        sim = decide(
            hotel, hotel.type_names[state.type], mounted, CoreStream(seed + i), m.expertise, m.pause
        )
        part = hotel.part_names[core_part] if core_part >= 0 else None
        assert (sim.move, sim.part) == (core_move, part), (i, mounted)
        moves[sim.move] = moves.get(sim.move, 0) + 1
    return moves


def test_the_simulated_worker_is_the_cores_worker() -> None:
    for world in ("workshop", "small_hotel"):
        moves = cross_check(load_problem(world), 3000, seed=11)
        assert set(moves) == {"complete", "remove", "pause", "idle", "fetch"}, moves


def test_three_types_too() -> None:
    # The shipped three-type world (its types share parts; the K-type rule is on).
    moves = cross_check(load_problem("workshop_3types"), 2000, seed=5)
    assert moves["fetch"] > 0
