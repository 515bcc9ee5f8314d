"""The exact belief follows Bayes: checked against an independent enumeration.

The reference below is a plain Python forward filter written from the spec's worker
chain (§5, and the timed chain of the README): every branch of the worker's decision
enumerated (the draw of the next part by explicit draws with replacement, not by the
closed form the native code uses), weighed with the spec's observation model (§4).
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterable
from functools import cache

import pytest

from agr import _native
from agr.plugins.pomdp import Problem, load_problem
from agr.worlds.hotel import HotelSpec

# (type, assembled, available, needed, activity, object, result, complete)
World = tuple[int, int, int, int, str, int, str, bool]
Dist = dict[World, float]


@cache
def _tries(assembled: int, parts: tuple[int, ...], left: int) -> tuple[tuple[int, float], ...]:
    """The part ``left`` draws with replacement end on (-1: every draw hit a mounted one)."""
    if left == 0:
        return ((-1, 1.0),)
    res: dict[int, float] = defaultdict(float)
    for q in parts:
        if assembled >> q & 1:
            for r, pr in _tries(assembled, parts, left - 1):
                res[r] += pr / len(parts)
        else:
            res[q] += 1 / len(parts)
    return tuple(res.items())


class Reference:
    """The spec's model, enumerated: the hidden world's distribution after each step."""

    def __init__(self, hotel: HotelSpec, accuracy: float) -> None:
        self.hotel = hotel
        self.n = len(hotel.parts)
        self.types = [hotel.type_parts(t) for t in hotel.type_names]
        self.masks = [sum(1 << p for p in parts) for parts in self.types]
        self.k = len(self.types)
        self.every = self.masks[0]
        for m in self.masks:
            self.every &= m
        self.alpha = accuracy
        self.e = hotel.model.expertise
        self.pause = hotel.model.pause
        timing = hotel.model.timing
        self.pace = timing.pace if timing else 0.0
        self.seconds = (
            [timing.perceive, timing.inspect_type, timing.inspect_inventory, timing.bring]
            if timing
            else [0.0] * 4
        )

    def initial(self) -> Dist:
        p = 1.0 / (self.k * 2**self.n)
        worlds = [
            (t, 0, a, 0, "none", -1, "ok", False) for t in range(self.k) for a in range(2**self.n)
        ]
        return dict.fromkeys(worlds, p)

    # --- observation model (spec §4) ---
    def encode(self, mask: int) -> int:
        return sum(1 << (self.n - 1 - p) for p in range(self.n) if mask >> p & 1)

    def bits_likelihood(self, truth: int, obs: int) -> float:
        wrong = bin(self.encode(truth) ^ obs).count("1")
        if wrong == 0:
            return self.alpha
        return (1 - self.alpha) / self.n if wrong == 1 else 0.0

    def type_likelihood(self, w: World, obs: int) -> float:
        assembled = w[1]
        # the published rule: informative iff exactly one type owns an assembled
        # type-specific part (one not in every type)
        owners = [t for t in range(self.k) if assembled & self.masks[t] & ~self.every]
        if len(owners) != 1:
            return 1.0 if obs == 0 else 0.0
        if obs == 0:
            return 0.0
        return self.alpha if obs - 1 == w[0] else (1 - self.alpha) / (self.k - 1)

    def likelihood(self, w: World, action: int, obs: int) -> float:
        if action == _native.PERCEIVE:
            return self.bits_likelihood(w[1], obs)
        if action == _native.INSPECT_INVENTORY:
            return self.bits_likelihood(w[2], obs)
        if action == _native.INSPECT_TYPE:
            return self.type_likelihood(w, obs)
        return 1.0

    # --- the worker's next part: up to len(type) + 1 draws with replacement ---
    def draws(self, w: World, p: float) -> Iterable[tuple[int, float]]:
        """(part or -1, probability) of an idle worker's draw, type mistakes included."""
        out: dict[int, float] = defaultdict(float)
        for t in range(self.k):
            pt = p * (self.e if t == w[0] else (1 - self.e) / (self.k - 1))
            parts = tuple(self.types[t])
            for part, pr in _tries(w[1], parts, len(parts) + 1):
                out[part] += pt * pr
        return out.items()

    # --- the timed chain: one decision of the worker ---
    def decision(self, w: World) -> Dist:
        t, asm, av, need, act, obj, _res, _done = w
        req = self.masks[t]
        wrong = asm & ~req
        out: Dist = defaultdict(float)
        arrived = act == "wait" and av >> obj & 1
        if not arrived and asm & req == req and not wrong:
            out[(t, asm, av, need, "none", -1, "done", True)] = 1.0
            return out
        if arrived:
            b = 1 << obj
            out[(t, asm | b, av & ~b, need, "none", -1, "ok", False)] = 1.0
            return out
        p = 1.0
        if wrong:
            low = (wrong & -wrong).bit_length() - 1
            b = 1 << low
            out[(t, asm & ~b, av | b, need, "none", -1, "ok", False)] += self.e
            p = 1 - self.e
        out[(t, asm, av, need, "none", -1, "ok", False)] += p * self.pause
        for part, pr in self.draws(w, p * (1 - self.pause)):
            if part < 0:
                out[(t, asm, av, need, "none", -1, "ok", False)] += pr
                continue
            b = 1 << part
            if av & b:
                out[(t, asm | b, av & ~b, need, "none", -1, "ok", False)] += pr
            else:
                out[(t, asm, av, need | b, "wait", part, "fail", False)] += pr
        return out

    # --- the published chain: one worker step and the step's `needed` flag ---
    def worker_step(self, w: World) -> Dist:
        t, asm, av, need, act, obj, res, done = w
        req = self.masks[t]
        wrong = asm & ~req
        moves: Dist = defaultdict(float)
        if asm & req == req and not wrong:
            moves[(t, asm, av, need, "none", -1, res, True)] = 1.0
        elif act == "none":
            p = 1.0
            if wrong:
                low = (wrong & -wrong).bit_length() - 1
                moves[(t, asm, av, need, "remove", low, res, done)] += self.e
                p = 1 - self.e
            moves[(t, asm, av, need, "none", -1, res, done)] += p * self.pause
            for part, pr in self.draws(w, p * (1 - self.pause)):
                if part < 0:
                    moves[(t, asm, av, need, "none", -1, res, done)] += pr
                else:
                    moves[(t, asm, av, need, "assemble", part, res, done)] += pr
        elif act == "assemble":
            moves[(t, asm, av, need, "none" if res == "ok" else "wait", obj, res, done)] = 1.0
        else:
            moves[(t, asm, av, need, "none", obj, res, done)] = 1.0
        out: Dist = defaultdict(float)
        for (t2, a2, v2, n2, act2, o2, _r, d2), p in moves.items():
            r = "ok"
            if act2 == "none" and d2:
                r = "done"
            elif act2 == "assemble":
                b = 1 << o2
                if v2 & b:
                    v2, a2 = v2 & ~b, a2 | b
                else:
                    r, n2 = "fail", n2 | b
            elif act2 == "remove":
                b = 1 << o2
                if a2 & b:
                    a2, v2 = a2 & ~b, v2 | b
                else:
                    r = "fail"
            out[(t2, a2, v2, n2, act2, o2, r, d2)] += p
        return out

    def step(self, belief: Dist, action: int, obs: int) -> Dist:
        """Bayes' rule after a non-terminal step of ``action`` observed as ``obs``."""
        part = action - _native.FIRST_BRING
        cur: Dist = defaultdict(float)
        for w, p in belief.items():
            if w[7]:
                continue  # complete: that step would have been terminal
            q = p * (self.likelihood(w, action, obs) if part < 0 else 1.0)
            if q > 0:
                cur[w] += q
        if self.pace > 0:
            x = self.seconds[min(action, 3)] / self.pace
            whole, frac = int(x), x - int(x)
            for _ in range(whole):
                cur = self._decide(cur)
            more = self._decide(cur)
            mixed: Dist = defaultdict(float)
            for w, p in cur.items():
                mixed[w] += p * (1 - frac)
            for w, p in more.items():
                mixed[w] += p * frac
            cur = self._deliver(mixed, part)
        else:
            nxt: Dist = defaultdict(float)
            for w, p in self._deliver(cur, part).items():
                for w2, p2 in self.worker_step(w).items():
                    nxt[w2] += p * p2
            cur = nxt
        total = sum(cur.values())
        return {w: p / total for w, p in cur.items()}

    def _decide(self, belief: Dist) -> Dist:
        out: Dist = defaultdict(float)
        for w, p in belief.items():
            if w[7]:
                out[w] += p
                continue
            for w2, p2 in self.decision(w).items():
                out[w2] += p * p2
        return out

    @staticmethod
    def _deliver(belief: Dist, part: int) -> Dist:
        if part < 0:
            return belief
        b = 1 << part
        out: Dist = defaultdict(float)
        for (t, a, v, n, act, o, r, d), p in belief.items():
            out[(t, a, v | b, n & ~b, act, o, r, d)] += p
        return out

    def p_type(self, belief: Dist) -> list[float]:
        out = [0.0] * self.k
        for w, p in belief.items():
            out[w[0]] += p
        return out

    def marginal(self, belief: Dist, field: int) -> list[float]:
        return [sum(p for w, p in belief.items() if w[field] >> i & 1) for i in range(self.n)]


def replay(problem: Problem, steps: list[tuple[int, int]]) -> tuple[_native.ExactBelief, Dist]:
    """Both beliefs after the same real steps."""
    native = _native.ExactBelief(problem.model)
    ref = Reference(problem.hotel, problem.hotel.model.accuracy)
    belief = ref.initial()
    for action, obs in steps:
        assert native.update(action, obs)
        belief = ref.step(belief, action, obs)
    return native, belief


def assert_same(problem: Problem, native: _native.ExactBelief, belief: Dist) -> None:
    ref = Reference(problem.hotel, problem.hotel.model.accuracy)
    assert native.p_type == pytest.approx(ref.p_type(belief), abs=1e-9)
    assert native.p_assembled == pytest.approx(ref.marginal(belief, 1), abs=1e-9)
    assert native.p_empty == pytest.approx([1 - x for x in ref.marginal(belief, 2)], abs=1e-9)
    assert native.p_needed == pytest.approx(ref.marginal(belief, 3), abs=1e-9)


def test_one_contradicting_answer_does_not_flip_the_type(workshop: Problem) -> None:
    """The issue's sequence: red (A only) is mounted and stays, then INSPECT_TYPE says B."""
    m = workshop.model
    h = workshop.hotel
    red = 1 << h.index("red")
    inventory = sum(1 << h.index(p) for p in ("purple", "magenta", "orange", "bright_green"))
    yellow = _native.FIRST_BRING + h.index("yellow")
    seen = [
        (_native.INSPECT_INVENTORY, m.encode(inventory | red)),
        (_native.PERCEIVE, m.encode(0)),
        (_native.PERCEIVE, m.encode(red)),
    ]
    # Just after red appeared, a B worker who mounted it by mistake (1 − e = 0.1) is
    # still plausible: Bayes itself then gives B the edge after a "B" answer.
    native, belief = replay(workshop, [*seen, (_native.INSPECT_TYPE, 2)])
    assert_same(workshop, native, belief)
    # Red stays through a 39 s delivery: a B worker would have taken it off again
    # (probability e at each of ~3 decisions), so one "B" answer (the 5 % event at
    # α = 0.95) must not move P(A) below 0.5.
    stayed = [*seen, (yellow, 1), (_native.PERCEIVE, m.encode(red))]
    native, belief = replay(workshop, [*stayed, (_native.INSPECT_TYPE, 2)])
    assert_same(workshop, native, belief)
    assert native.p_type[0] > 0.5
    # ... and the next correct answer restores certainty
    native.update(_native.INSPECT_TYPE, 1)
    belief = Reference(h, 0.95).step(belief, _native.INSPECT_TYPE, 1)
    assert_same(workshop, native, belief)
    assert native.p_type[0] > 0.95


def test_deliveries_and_worker_failures_follow_bayes(workshop: Problem) -> None:
    m = workshop.model
    h = workshop.hotel
    bit = {p: 1 << h.index(p) for p in h.part_names}
    steps = [
        (_native.INSPECT_INVENTORY, m.encode(bit["bright_green"] | bit["red"] | bit["purple"])),
        (_native.FIRST_BRING + h.index("yellow"), 1),
        (_native.PERCEIVE, m.encode(bit["bright_green"])),
        (_native.INSPECT_TYPE, 0),
        (_native.INSPECT_INVENTORY, m.encode(bit["yellow"] | bit["red"])),
        (_native.PERCEIVE, m.encode(bit["bright_green"] | bit["red"])),
    ]
    native, belief = replay(workshop, steps)
    assert_same(workshop, native, belief)
    assert native.stats["pruned_mass"] < 1e-6


def test_published_chain_follows_bayes(small: Problem) -> None:
    """The untimed published model, with observations from a simulated true world."""
    m = small.model
    rng = _native.Rng(7)
    truth = m.sample_initial(rng)
    native = _native.ExactBelief(m)
    ref = Reference(small.hotel, 0.85)
    belief = ref.initial()
    actions = [0, 2, 1, 0, 3, 0, 1, 2, 0, 4, 0, 1]
    for action in actions:
        obs, _reward, terminal = m.step(truth, action, rng)
        if terminal:
            break
        native.update(action, obs)
        belief = ref.step(belief, action, obs)
        assert native.p_type == pytest.approx(ref.p_type(belief), abs=1e-9)
    assert native.p_assembled == pytest.approx(ref.marginal(belief, 1), abs=1e-9)
    assert native.p_needed == pytest.approx(ref.marginal(belief, 3), abs=1e-9)


@pytest.mark.parametrize("action", [_native.PERCEIVE, _native.FIRST_BRING + 5])
def test_enumerated_step_matches_sampled_steps(workshop: Problem, action: int) -> None:
    """The enumerated transition is the distribution AgrModel.step samples from."""
    m = workshop.model
    h = workshop.hotel
    start = m.sample_initial(_native.Rng(3))
    start.type = 0
    start.assembled = 1 << h.index("bright_green") | 1 << h.index("black")  # one wrong part
    start.available = 1 << h.index("red") | 1 << h.index("purple")
    world: _native.World = (0, start.assembled, start.available, 0, "none", -1, "ok", False)
    exact = dict(_native.ExactBelief(m).transition(world, action))
    counts: dict[tuple[int, int, int, int], int] = defaultdict(int)
    rng = _native.Rng(11)
    n = 40_000
    for _ in range(n):
        s = start.copy()
        m.step(s, action, rng)
        counts[(s.type, s.assembled, s.available, s.needed)] += 1
    projected: dict[tuple[int, int, int, int], float] = defaultdict(float)
    for w, p in exact.items():
        projected[w[:4]] += p
    assert set(counts) <= set(projected)
    distance = 0.5 * sum(abs(projected[k] - counts.get(k, 0) / n) for k in projected)
    assert distance < 0.02
    assert sum(exact.values()) == pytest.approx(1.0)


def test_an_observation_outside_the_model_keeps_the_belief(workshop: Problem) -> None:
    m = workshop.model
    native = _native.ExactBelief(m)
    native.update(_native.PERCEIVE, m.encode(0))
    # four parts "appear" over two looks of 2 s: no worker and single flip explains it
    assert not native.update(_native.PERCEIVE, m.encode(0b1111))
    assert len(native) > 0
    assert sum(native.p_type) == pytest.approx(1.0)
    assert native.stats["unexplained"] == 1


def test_support_and_memory_stay_bounded(workshop: Problem) -> None:
    m = workshop.model
    assert _native.ExactBelief.supported(m)
    native = _native.ExactBelief(m, max_states=500)
    for part in range(8):
        native.update(_native.FIRST_BRING + part, 1)
    assert len(native) <= 500
    assert native.stats["pruned_mass"] > 0
    assert native.stats["bytes"] < 256 * 2**20
    assert sum(p for _w, p in native.support()) == pytest.approx(1.0)


def test_every_valid_world_up_to_16_parts_is_supported() -> None:
    """The lazy inventory bits hold any 16 parts and 8 types; 17 parts do not pack."""
    problem = load_problem("small_hotel")
    assert _native.ExactBelief.supported(problem.model)
    d = _native.HotelDescription()
    d.part_names = [f"p{i}" for i in range(16)]
    d.types = [[0, 1, 2, 3, 4 + 2 * t, 5 + 2 * t] for t in range(6)] + [[0, 1], [2, 3]]
    large = _native.AgrModel(d)
    assert _native.ExactBelief.supported(large)
    assert len(_native.ExactBelief(large)) == 8  # one world per type, no bit known
    d.part_names = [f"p{i}" for i in range(17)]
    d.types = [list(range(9)), list(range(8, 17))]
    assert not _native.ExactBelief.supported(_native.AgrModel(d))
