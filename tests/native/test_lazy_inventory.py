"""The exact belief's lazy inventory bits: the same posterior as the eager enumeration.

The lazy belief keeps each inventory bit nothing has read as an unresolved fair coin
(native/include/agr/exact_belief.hpp); the eager one holds every inventory set from the
start. Both are exact, so every marginal must agree to rounding along any real history;
the histories below are driven by a true world sampled and stepped by the model itself,
so that every observation is one the model can produce.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import pytest
from model_walks import random_look_or_delivery

from agr import _native
from agr.plugins.pomdp import Problem, load_problem

LARGE = Path(__file__).parent.parent / "data" / "hotel_16parts.yaml"


@pytest.fixture(scope="module")
def large() -> Problem:
    """16 parts, 6 types sharing parts (tests/data/hotel_16parts.yaml)."""
    return load_problem(LARGE)


def history(
    model: _native.AgrModel, seed: int, steps: int
) -> tuple[_native.AgrState, list[tuple[int, int]]]:
    """A true world and the (action, observation) pairs of its non-terminal steps."""
    rng = _native.Rng(seed)
    pick = _native.Rng(seed + 1000)
    truth = model.sample_initial(rng)
    out = []
    for _ in range(steps):
        action = random_look_or_delivery(model, pick)
        obs, _reward, terminal = model.step(truth, action, rng)
        if terminal:
            break
        out.append((action, obs))
    return truth, out


def assert_same_marginals(a: _native.ExactBelief, b: _native.ExactBelief) -> None:
    assert a.p_type == pytest.approx(b.p_type, abs=1e-12)
    assert a.p_assembled == pytest.approx(b.p_assembled, abs=1e-12)
    assert a.p_empty == pytest.approx(b.p_empty, abs=1e-12)
    assert a.p_needed == pytest.approx(b.p_needed, abs=1e-12)
    assert a.p_complete == pytest.approx(b.p_complete, abs=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_lazy_and_eager_agree_on_the_workshop(workshop: Problem, seed: int) -> None:
    """The timed assist model of bayes-rage; no floor, so neither prunes anything."""
    m = workshop.model
    lazy = _native.ExactBelief(m, floor=0.0)
    eager = _native.ExactBelief(m, floor=0.0, lazy_inventory=False)
    assert lazy.lazy_inventory and not eager.lazy_inventory
    assert len(lazy) == m.num_types and len(eager) == m.num_types * 2**m.num_parts
    assert_same_marginals(lazy, eager)
    _truth, steps = history(m, seed, 30)
    assert len(steps) >= 10
    for action, obs in steps:
        assert lazy.update(action, obs) == eager.update(action, obs)
        assert_same_marginals(lazy, eager)
    assert lazy.stats["pruned_mass"] == 0.0 == eager.stats["pruned_mass"]
    assert lazy.stats["peak_states"] < eager.stats["peak_states"]


def test_lazy_and_eager_agree_on_the_published_chain(small: Problem) -> None:
    m = small.model
    lazy = _native.ExactBelief(m, floor=0.0)
    eager = _native.ExactBelief(m, floor=0.0, lazy_inventory=False)
    _truth, steps = history(m, 5, 25)
    for action, obs in steps:
        lazy.update(action, obs)
        eager.update(action, obs)
        assert_same_marginals(lazy, eager)


def test_lazy_and_eager_agree_on_an_unexplained_look(workshop: Problem) -> None:
    """The robust fallback: a look two bits away from every world the belief holds."""
    m = workshop.model
    lazy = _native.ExactBelief(m, floor=0.0)
    eager = _native.ExactBelief(m, floor=0.0, lazy_inventory=False)
    for b in (lazy, eager):
        b.update(_native.INSPECT_INVENTORY, m.encode(0b00001111))
    # four bits changed in one 2 s look: no worker and one flip explains it
    for b in (lazy, eager):
        assert not b.update(_native.INSPECT_INVENTORY, m.encode(0b11110000))
        assert b.stats["unexplained"] == 1
    # every bit was known when the robust look came: the same fallback, exactly
    assert_same_marginals(lazy, eager)


def test_an_unexplained_look_with_unknown_bits_keeps_the_near_completions() -> None:
    """Robust look while some bits are unknown: the completions within one unknown bit
    of the observation are kept, the rest reported as pruned mass (relative weight at
    most C(u, 2)·((1 − α)/N)², u ≤ 4 here)."""
    d = _native.HotelDescription()
    d.part_names = [f"p{i}" for i in range(6)]
    d.types = [[0, 1, 2], [0, 1, 3]]  # no worker ever reads p4 or p5
    m = _native.AgrModel(d)
    lazy = _native.ExactBelief(m, floor=0.0)
    eager = _native.ExactBelief(m, floor=0.0, lazy_inventory=False)
    for b in (lazy, eager):
        b.update(_native.FIRST_BRING + 4, 1)
        b.update(_native.FIRST_BRING + 5, 1)
    assert all(w[8] & 0b110000 == 0b110000 for w, _p in lazy.support())
    assert any(w[8] != 0b111111 for w, _p in lazy.support())
    # a look that sees neither delivered box: two wrong bits in every world
    for b in (lazy, eager):
        assert not b.update(_native.INSPECT_INVENTORY, m.encode(0))
    alpha, n = d.accuracy, m.num_parts
    assert 0.0 < lazy.stats["pruned_mass"] < 6 * ((1 - alpha) / n) ** 2
    assert eager.stats["pruned_mass"] == 0.0
    assert lazy.p_type == pytest.approx(eager.p_type, abs=1e-3)
    assert lazy.p_empty == pytest.approx(eager.p_empty, abs=1e-3)


def test_samples_fill_the_unknown_bits_with_fair_coins(workshop: Problem) -> None:
    m = workshop.model
    lazy = _native.ExactBelief(m)
    assert all(w[8] == 0 for w, _p in lazy.support())  # nothing read an inventory bit yet
    assert lazy.p_empty == pytest.approx([0.5] * m.num_parts)

    def assert_samples_follow_p_empty(seed: int) -> None:
        states = lazy.sample(20_000, _native.Rng(seed))
        empty = lazy.p_empty
        for part in range(m.num_parts):
            at_hand = sum(s.available >> part & 1 for s in states) / len(states)
            assert at_hand == pytest.approx(1 - empty[part], abs=0.02)

    assert_samples_follow_p_empty(1)
    lazy.update(_native.PERCEIVE, m.encode(0))  # a mount attempt may resolve a bit
    assert any(w[8] == 0 for w, _p in lazy.support())
    assert_samples_follow_p_empty(2)
    # a look resolves every bit
    lazy.update(_native.INSPECT_INVENTORY, m.encode(0b101))
    support = lazy.support()
    assert all(w[8] == (1 << m.num_parts) - 1 for w, _p in support)
    assert any(w[9] != 0 for w, _p in support)  # the look's one-bit errors, as flip sets
    assert_samples_follow_p_empty(3)


def test_transition_resolves_the_bit_a_mount_reads(workshop: Problem) -> None:
    """A worker trying a part whose bit is unknown: both outcomes, half each."""
    m = workshop.model
    h = workshop.hotel
    # type A with everything but yellow mounted: the worker's next draw is yellow
    everything = sum(1 << h.index(p) for p in h.types["A"])
    yellow = 1 << h.index("yellow")
    world = (0, everything & ~yellow, 0, 0, "none", -1, "ok", False, 0)
    out = _native.ExactBelief(m).transition(world, _native.FIRST_BRING + h.index("red"))
    got = sum(p for w, p in out if w[1] & yellow)
    missing = sum(p for w, p in out if w[3] & yellow)
    assert got > 0.1 and missing > 0.1
    assert got == pytest.approx(missing, rel=1e-9)  # the coin, not the chain, decides
    assert all(w[8] & yellow for w, _p in out if w[1] & yellow or w[3] & yellow)


def test_a_ten_part_world_against_the_eager_enumeration() -> None:
    """Beyond the old 2^20 joint space (2 × 2^10 × 2^10), where the eager belief still
    fits its cap: lazy == eager along real histories."""
    d = _native.HotelDescription()
    d.part_names = [f"p{i}" for i in range(10)]
    d.types = [[0, 1, 2, 3, 4, 5], [0, 1, 2, 6, 7, 8, 9]]
    m = _native.AgrModel(d)
    for seed in range(3):
        lazy = _native.ExactBelief(m, floor=0.0)
        eager = _native.ExactBelief(m, floor=0.0, lazy_inventory=False)
        _truth, steps = history(m, seed, 20)
        for action, obs in steps:
            lazy.update(action, obs)
            eager.update(action, obs)
            assert_same_marginals(lazy, eager)
        assert eager.stats["pruned_mass"] == 0.0


def test_the_large_world_is_supported_and_stays_small(large: Problem) -> None:
    """40-step episodes on 16 parts and 6 types: bounded support and memory, and the
    type posterior finds the true type."""
    m = large.model
    assert m.num_parts == 16 and m.num_types == 6
    assert _native.ExactBelief.supported(m)
    found = 0
    seeds = range(4)
    for seed in seeds:
        belief = _native.ExactBelief(m, max_states=2**16)
        assert len(belief) == 6
        truth, steps = history(m, seed, 40)
        times = []
        for action, obs in steps:
            start = time.perf_counter()
            belief.update(action, obs)
            times.append(time.perf_counter() - start)
            assert belief.stats["bytes"] < 256 * 2**20
            assert sum(p for _w, p in belief.support()) == pytest.approx(1.0)
        st = belief.stats
        assert st["peak_states"] <= 2**16
        assert st["peak_bytes"] < 256 * 2**20
        found += belief.p_type[truth.type] > 0.9
        print(
            f"seed {seed}: {len(steps)} steps, peak {st['peak_states']} states, "
            f"peak {st['peak_bytes'] / 2**20:.0f} MB, pruned {st['pruned_mass']:.1e}, "
            f"update median {statistics.median(times) * 1e3:.1f} ms, max {max(times) * 1e3:.0f} ms"
        )
    assert found >= len(seeds) - 1
