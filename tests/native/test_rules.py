"""The model's rule switches: each one, turned off or on alone, changes what it names.

A profile is a preset of the switches (``agr._native.Rules.preset``); a world file may
set single rules under ``hotel.model.rules``. Every test builds its model the way a
world file does (a ``RulesSpec`` on the hotel's model, through ``make_problem``).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from agr import _native
from agr.plugins.pomdp import Problem, make_problem, rules_of
from agr.worlds.hotel import RulesSpec, load_hotel
from agr.worlds.yamlio import ConfigError

GREEN, BLUE, RED = 0, 1, 4  # small hotel: common, A-only, B-only


def with_rules(problem: Problem, accuracy: float | None = None, **rules: bool) -> Problem:
    """``problem``'s hotel with single rules switched as a world file would."""
    model = dataclasses.replace(problem.hotel.model, rules=RulesSpec(**rules))
    return make_problem(dataclasses.replace(problem.hotel, model=model), accuracy)


def test_rule_names_are_the_cores() -> None:
    spec_names = [f.name for f in dataclasses.fields(RulesSpec)]
    assert spec_names == list(_native.RULES)
    assert set(_native.Rules().as_dict()) == set(_native.RULES)


def test_profiles_are_presets_of_rules() -> None:
    published = _native.Rules.preset(_native.Profile.ecmr2025).as_dict()
    assist = _native.Rules.preset(_native.Profile.assist).as_dict()
    changed = {name for name in published if published[name] != assist[name]}
    assert changed == {
        "published_delta",
        "reward_aware_rollouts",
        "own_effect_rollouts",
        "dead_end_rollouts",
        "stalled_rollouts",
        "recent_assembled_evidence",
        "evidence_moves",
        "explain_last_observation",
        "timed_steps",
        "finite_storage",
    }
    description = _native.HotelDescription()
    description.profile = _native.Profile.assist
    assert description.rules.as_dict() == assist


def test_certain_unreliable(small: Problem) -> None:
    assert not small.model.entropy_reliable(0.0) and not small.model.entropy_reliable(1.0)
    off = with_rules(small, certain_unreliable=False)
    assert off.model.entropy_reliable(0.0) and off.model.entropy_reliable(1.0)
    assert not off.model.entropy_reliable(0.5)
    # With a perfect sensor one INSPECT_TYPE answer makes P(type) exactly 1.
    for problem, assumed in (
        (with_rules(small, 1.0), False),
        (with_rules(small, 1.0, certain_unreliable=False), True),
    ):
        state = problem.model.sample_initial(_native.Rng(1))
        problem.model.observe(state, _native.INSPECT_TYPE, 1)
        assert state.type_assumed is assumed


def test_clamp_assembled(small: Problem) -> None:
    """Ten 'assembled' answers, then three 'not assembled': the clamp forgets the ten."""
    p = {}
    for clamp in (True, False):
        problem = with_rules(small, clamp_assembled=clamp)
        state = problem.model.sample_initial(_native.Rng(1))
        for _ in range(10):
            problem.model.observe(state, _native.PERCEIVE, problem.model.encode(1 << GREEN))
        for _ in range(3):
            problem.model.observe(state, _native.PERCEIVE, problem.model.encode(0))
        p[clamp] = problem.model.estimates(state)["p_assembled"][GREEN]
    assert p[True] == pytest.approx(0.5)
    assert p[False] > 0.999


def _p_mounted(problem: Problem, readings: str) -> float:
    """P(GREEN mounted) after PERCEIVE readings: 'y' sees it mounted, 'n' not."""
    state = problem.model.sample_initial(_native.Rng(1))
    for r in readings:
        seen = problem.model.encode(1 << GREEN if r == "y" else 0)
        problem.model.observe(state, _native.PERCEIVE, seen)
    return float(problem.model.estimates(state)["p_assembled"][GREEN])


def test_recent_assembled_evidence(small: Problem) -> None:
    """Stray readings and a late mounting: the windowed count follows, the clamp forgets.

    At α = 0.95 one net reading passes the entropy test (P ≤ 0.11 or ≥ 0.89), so the
    window is two readings.
    """
    recent = with_rules(small, 0.95, recent_assembled_evidence=True)
    published = with_rules(small, 0.95, recent_assembled_evidence=False)
    stray = "nnnnnynnnnnnynnnnnnn"  # two stray "mounted" among 18 "not mounted"
    assert _p_mounted(recent, stray) < 0.11
    assert _p_mounted(published, stray) == pytest.approx(0.5)
    # The worker mounts the part: three readings make the estimate say so.
    assert _p_mounted(recent, stray + "yyy") > 0.89
    assert _p_mounted(published, stray + "yyy") == pytest.approx(0.5)
    # One stray reading after fifty does not unsettle it; the window caps the evidence,
    # so it is exactly what two net readings give.
    settled = _p_mounted(recent, "n" * 50)
    assert settled == pytest.approx(_p_mounted(recent, "nn"))
    assert _p_mounted(recent, "n" * 50 + "y") < 0.11
    assert _p_mounted(recent, "n" * 50 + "yy") == pytest.approx(0.5)


def test_delivery_zeroes_empty(small: Problem) -> None:
    for rule, expected in ((True, 0.0), (False, 0.5)):
        problem = with_rules(small, delivery_zeroes_empty=rule)
        state = problem.model.sample_initial(_native.Rng(2))
        problem.model.step(state, _native.FIRST_BRING + GREEN, _native.Rng(3))
        assert problem.model.estimates(state)["p_empty"][GREEN] == expected


def completion_rewards(problem: Problem) -> tuple[float, float]:
    """Rewards of the completion step and of the terminal step after it (PERCEIVE both)."""
    model = problem.model
    state = model.sample_initial(_native.Rng(4))
    state.type = 0
    state.assembled = model.type_mask(0)
    rng = _native.Rng(5)
    _, first, terminal = model.step(state, _native.PERCEIVE, rng)
    assert not terminal
    _, second, terminal = model.step(state, _native.PERCEIVE, rng)
    assert terminal
    return first, second


def test_completion_paid_twice(small: Problem) -> None:
    assert completion_rewards(small) == (pytest.approx(4.5), pytest.approx(4.5))
    once = with_rules(small, completion_paid_twice=False)
    assert completion_rewards(once) == (pytest.approx(4.5), pytest.approx(-0.5))


def test_published_delta(small: Problem) -> None:
    """A delivery of a needed part: the published Δ pays its bonus, the exact one does not."""
    for rule in (True, False):
        problem = with_rules(small, published_delta=rule)
        model = problem.model
        before = model.sample_initial(_native.Rng(6))
        before.needed = 1 << GREEN
        before.available = 0
        after = before.copy()
        action = _native.FIRST_BRING + GREEN
        model.step(after, action, _native.Rng(7))
        delta = model.shaping_delta(before, after, action)
        exact = model.potential(after) - model.potential(before)
        assert (delta == pytest.approx(exact)) is not rule


def test_reward_aware_rollouts(small: Problem) -> None:
    model = small.model
    before = model.sample_initial(_native.Rng(8))
    after = before.copy()
    model.step(after, _native.PERCEIVE, _native.Rng(9))
    delta = model.shaping_delta(before, after, _native.PERCEIVE)
    assert model.rollout_score(before, after, _native.PERCEIVE, -7.0) == pytest.approx(delta)
    aware = with_rules(small, reward_aware_rollouts=True).model
    score = aware.rollout_score(before, after, _native.PERCEIVE, -7.0)
    assert score == pytest.approx(-7.0 + 10.0 * delta)


def test_own_effect_rollouts() -> None:
    """The workshop's worker holds every part still missing and will finish alone. Scored
    with the worker's moves during each action, a 39 s delivery of a part already mounted
    outscored every 2 s look (the worker assembles and completes during the trip); scored
    by its own effect, the rollout policy only looks."""
    from agr.plugins.pomdp import deployed_problem

    deployed = deployed_problem("workshop")
    mounted = sum(1 << deployed.hotel.index(p) for p in ("bright_green", "magenta", "red"))
    at_hand = sum(1 << deployed.hotel.index(p) for p in ("dark_green", "yellow", "purple"))

    def mounted_parts_brought(problem: Problem) -> int:
        model = problem.model
        state = model.sample_initial(_native.Rng(3))
        state.type, state.assembled, state.available = 0, mounted, at_hand
        for _ in range(24):  # estimates that are sure of this world
            model.observe(state, _native.PERCEIVE, model.encode(mounted))
            model.observe(state, _native.INSPECT_INVENTORY, model.encode(at_hand))
            model.observe(state, _native.INSPECT_TYPE, 1)
        rng = _native.Rng(4)
        chosen = [model.rollout_action(state, rng) for _ in range(2000)]
        first = _native.FIRST_BRING
        return sum(1 for a in chosen if a >= first and mounted >> (a - first) & 1)

    assert mounted_parts_brought(deployed) == 0
    assert mounted_parts_brought(with_rules(deployed, own_effect_rollouts=False)) > 50


def flips_of_an_evidenced_part(problem: Problem) -> int:
    """How often 3000 local moves make GREEN missing after ten 'present' answers."""
    model = problem.model
    base = model.sample_initial(_native.Rng(10))
    base.available = 1 << GREEN
    for _ in range(10):
        model.observe(base, _native.INSPECT_INVENTORY, model.encode(1 << GREEN))
    rng = _native.Rng(11)
    flips = 0
    for _ in range(3000):
        state = base.copy()
        moved = model.local_move(state, _native.PERCEIVE, 0, rng)
        if moved and not (state.available | state.assembled) & 1:
            flips += 1
    return flips


def test_evidence_moves(small: Problem) -> None:
    published = flips_of_an_evidenced_part(small)
    weighed = flips_of_an_evidenced_part(with_rules(small, evidence_moves=True))
    assert published > 120  # 1/3 of moves flip an inventory fact, 1/5 of those GREEN's
    assert weighed == 0  # its ten answers make the flip ~(0.15/0.85)^10 likely


def explained_moves(problem: Problem) -> int:
    """Moves accepted after a PERCEIVE that no state near this one can produce."""
    model = problem.model
    state = model.sample_initial(_native.Rng(12))
    state.assembled = 0
    impossible = model.encode((1 << GREEN) | (1 << RED))  # two bits: α = 1 flips none
    rng = _native.Rng(13)
    return sum(
        model.local_move(state.copy(), _native.PERCEIVE, impossible, rng) for _ in range(300)
    )


def test_explain_last_observation(small: Problem) -> None:
    assert explained_moves(with_rules(small, 1.0)) > 100  # inventory and type moves pass
    strict = with_rules(small, 1.0, explain_last_observation=True)
    assert explained_moves(strict) == 0


def test_timed_steps(small: Problem) -> None:
    timing = _native.Timing()
    timing.pace, timing.bring = 10.0, 30.0
    description = _native.HotelDescription()
    description.part_names = small.hotel.part_names
    description.types = [small.hotel.type_parts(t) for t in small.hotel.type_names]
    description.timing = timing
    with pytest.raises(ValueError, match="timed_steps"):
        _native.AgrModel(description)
    description.rules.timed_steps = True
    model = _native.AgrModel(description)
    assert model.discount(_native.FIRST_BRING) == pytest.approx(0.99**3)


def test_finite_storage(small: Problem) -> None:
    with pytest.raises(ValueError, match="finite_storage"):
        make_problem(small.hotel, storage=["green"])
    finite = with_rules(small, finite_storage=True)
    problem = make_problem(finite.hotel, storage=["green"])
    assert rules_of(problem.hotel.model).finite_storage
    model = problem.model
    state = model.sample_initial(_native.Rng(14))
    assert state.stocked == 1 << GREEN
    model.step(state, _native.FIRST_BRING + GREEN, _native.Rng(15))
    assert state.stocked == 0


def test_a_world_file_sets_one_rule(tmp_path: Path) -> None:
    source = Path(__file__).parents[2] / "worlds" / "workshop.yaml"
    text = source.read_text()
    marker = "    profile: assist\n"
    assert marker in text
    world = tmp_path / "workshop.yaml"
    world.write_text(text.replace(marker, marker + "    rules: {reward_aware_rollouts: false}\n"))
    rules = make_problem(load_hotel(world)).model.rules.as_dict()
    assert rules == {
        **_native.Rules.preset(_native.Profile.assist).as_dict(),
        "reward_aware_rollouts": False,
    }
    world.write_text(text.replace(marker, marker + "    rules: {reward_aware_rolouts: false}\n"))
    with pytest.raises(ConfigError, match="reward_aware_rollouts"):
        load_hotel(world)


def _waiting_for_dark_green(problem: Problem, hotel_type: str) -> _native.AgrState:
    """The workshop with three shared parts mounted and every other part but dark green on
    the table; dark green is missing and needed, the estimates are sure of all that, and
    no INSPECT_TYPE answer has come yet."""
    hotel, model = problem.hotel, problem.model
    mask = lambda *names: sum(1 << hotel.index(n) for n in names)  # noqa: E731
    state = model.sample_initial(_native.Rng(2))
    state.type = hotel.type_names.index(hotel_type)
    state.assembled = mask("bright_green", "magenta", "purple")
    state.available = mask("black", "red", "yellow", "orange")
    state.needed = mask("dark_green")
    for _ in range(12):
        model.observe(state, _native.PERCEIVE, model.encode(state.assembled))
        model.observe(state, _native.INSPECT_INVENTORY, model.encode(state.available))
    return state


def test_type_guesses_by_world() -> None:
    """Off, a delivery of a type-specific part is a guess (−10) until the running type
    estimate passes the entropy test, right or wrong; on, the sampled world's type
    judges it: right, what a sure delivery earns; wrong, the guess and bring_unused."""
    from agr.plugins.pomdp import deployed_problem

    deployed = deployed_problem("workshop")
    dark_green = deployed.hotel.index("dark_green")
    rewards = deployed.hotel.model.rewards
    on = with_rules(deployed, type_guesses_by_world=True)
    in_a, in_b = (_waiting_for_dark_green(deployed, t) for t in ("A", "B"))
    assert not in_a.type_assumed
    assert deployed.model.bring_reward(in_a, dark_green) == rewards.bring_uninformed
    assert on.model.bring_reward(in_a, dark_green) == rewards.bring_needed
    wrong = rewards.bring_uninformed + rewards.bring_unused
    assert deployed.model.bring_reward(in_b, dark_green) == wrong
    assert on.model.bring_reward(in_b, dark_green) == wrong


def test_blind_guided_rollouts() -> None:
    """The worker waits for dark green (A only), black (B only) lies on the table, the
    type is not known yet. The guided rollout brought dark green in the worlds of type A
    only, reading the type off the hidden world; blind, it watches in both."""
    from agr.plugins.pomdp import deployed_problem

    deployed = deployed_problem("workshop")
    bring_dark_green = _native.FIRST_BRING + deployed.hotel.index("dark_green")
    blind = with_rules(deployed, blind_guided_rollouts=True)
    rng = _native.Rng(3)
    seen = _waiting_for_dark_green(deployed, "A")
    assert {deployed.model.guided_action(seen, rng) for _ in range(50)} == {bring_dark_green}
    for hotel_type in ("A", "B"):
        state = _waiting_for_dark_green(blind, hotel_type)
        actions = {blind.model.guided_action(state, rng) for _ in range(50)}
        assert actions <= {_native.PERCEIVE, _native.INSPECT_TYPE}
