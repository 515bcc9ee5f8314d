"""The typed POMDP layer: actions, legal actions, observation decoding, belief summaries.

Each test compares the Python view with what the native model itself does, so the two
languages cannot drift apart.
"""

from __future__ import annotations

from dataclasses import fields

import pytest

from agr import _native
from agr.app.tasks import TASK_KINDS, Task, reference_fields
from agr.plugins.pomdp import Problem, load_problem
from agr.worlds.hotel import ModelSpec, RewardSpec, ShapingSpec


@pytest.fixture(scope="module")
def stocked() -> Problem:
    """The workshop with one box of every part in storage (the finite storage)."""
    names = load_problem("workshop").hotel.part_names
    return load_problem("workshop", storage=names)


def test_actions_are_named_and_typed(small: Problem) -> None:
    names = [a.name for a in small.actions]
    assert names[:3] == ["perceive", "inspect_type", "inspect_inventory"]
    assert names[3:] == [f"bring:{p}" for p in small.hotel.part_names]
    assert [a.id for a in small.actions] == list(range(small.num_actions))
    bring = small.bring(small.hotel.part_names[1])
    assert bring.is_bring and bring.part == small.hotel.part_names[1]
    assert small.action_named(bring.name) == bring
    with pytest.raises(ValueError, match="out of range"):
        small.action(small.num_actions)
    with pytest.raises(TypeError):
        small.action(1.0)  # type: ignore[arg-type]


def test_legal_actions_follow_the_storage_of_the_model(stocked: Problem) -> None:
    state = stocked.model.sample_initial(_native.Rng(1))
    assert len(stocked.legal_actions(state)) == stocked.num_actions
    yellow = stocked.bring("yellow")
    stocked.model.step(state, yellow.id, _native.Rng(2))  # the delivery takes the box
    legal = stocked.legal_actions(state)
    assert yellow not in legal and len(legal) == stocked.num_actions - 1
    assert "yellow" not in stocked.true_state(state).in_storage


def test_observations_decode_what_the_model_encodes(small: Problem) -> None:
    perceive = small.action_named("perceive")
    parts = small.hotel.part_names
    for subset in ([], [parts[0]], [parts[1], parts[3]], parts):
        value = small.encode_parts(subset)
        assert small.observation(perceive.id, value).parts == frozenset(subset)
    # The model's own noiseless observation of a state decodes to the state's parts.
    rng = _native.Rng(5)
    for _ in range(50):
        state = small.model.sample_initial(rng)
        value, _, _ = small.model.step(state.copy(), perceive.id, rng)
        seen = small.observation(perceive.id, value).parts or frozenset()
        assert len(seen ^ small.parts_of(state.assembled)) <= 1  # at most one bit flipped
    inspect = small.action_named("inspect_type")
    assert small.observation(inspect.id, 0).ambiguous
    assert small.observation(inspect.id, 1).hotel_type == small.hotel.type_names[0]
    bring = small.bring(parts[0])
    assert small.observation(bring.id, 1).delivered is True
    assert small.observation(bring.id, 0).describe() == f"{bring.name}: not delivered"
    lost = small.observation(bring.id, _native.BRING_LOST)  # the box is gone for good
    assert lost.lost is True and lost.delivered is False
    assert lost.describe() == f"{bring.name}: lost"
    with pytest.raises(ValueError, match="out of range"):
        small.observation(bring.id, _native.BRING_LOST + 1)


def test_the_belief_summary_of_particles_is_the_native_one(small: Problem) -> None:
    rng = _native.Rng(9)
    particles = [small.model.sample_initial(rng) for _ in range(400)]
    summary = small.summarise(particles)
    assert summary.particles == 400
    share_a = sum(s.type == 0 for s in particles) / 400
    assert summary.p_type[small.hotel.type_names[0]] == pytest.approx(share_a)
    empty0 = sum(not (s.available & 1) for s in particles) / 400
    assert summary.p_empty[small.hotel.part_names[0]] == pytest.approx(empty0)
    assert small.summarise([]) == small.prior()


def test_the_native_filter_keeps_particles_that_explain_the_observation(small: Problem) -> None:
    rng = _native.Rng(4)
    particles = [small.model.sample_initial(rng) for _ in range(200)]
    inventory = small.action_named("inspect_inventory")
    value = small.encode_parts(small.hotel.part_names)  # "every part is in the inventory"
    after = _native.filter_particles(small.model, particles, inventory.id, value, 200, 1000, rng)
    assert len(after) == 200
    before = small.summarise(particles).p_empty
    now = small.summarise(after).p_empty
    assert sum(now.values()) < sum(before.values())  # containers now look full


def test_python_defaults_are_the_native_defaults() -> None:
    pairs = [
        (RewardSpec(), _native.Rewards()),
        (ShapingSpec(), _native.Shaping()),
    ]
    for spec, native in pairs:
        for f in fields(spec):
            assert getattr(spec, f.name) == pytest.approx(getattr(native, f.name)), f.name
    model, native_d = ModelSpec(), _native.HotelDescription()
    for name in ("accuracy", "expertise", "pause", "bring_success", "discount", "horizon"):
        assert getattr(model, name) == pytest.approx(getattr(native_d, name)), name


def test_tasks_declare_the_fields_a_tree_may_name(small: Problem) -> None:
    assert reference_fields("task") == ("id", "kind", "label", "action", "part")
    assert reference_fields("task_outcome") == ("task_id", "status", "observation", "reason")
    assert reference_fields("unknown") is None
    kinds = {Task.of(a, 1).kind for a in small.actions}
    assert kinds == set(TASK_KINDS)
    bring = Task.of(small.bring(small.hotel.part_names[0]), 7)
    assert bring.part == small.hotel.part_names[0] and bring.as_dict()["action"] == bring.action.id


def test_perception_encodes_observations_as_the_model_does(small: Problem) -> None:
    """The perception side writes observation values itself; they are the model's."""
    from itertools import combinations

    from agr.perception.observations import (
        bits_of,
        decode_bits,
        encode_bits,
        indicated_type,
        type_value,
    )
    from agr.plugins.pomdp import make_problem

    hotel = small.hotel
    names = hotel.part_names
    exact = make_problem(hotel, accuracy=1.0)  # noiseless: the model's own answer
    inspect = exact.action_named("inspect_type").id
    for k in range(len(names) + 1):
        for subset in combinations(names, k):
            value = encode_bits(bits_of(hotel, subset))
            assert value == small.encode_parts(subset)
            assert decode_bits(value, len(names)) == bits_of(hotel, subset)
            # INSPECT_TYPE reports the true type when the mounted parts tell the types
            # apart (ambiguous: 0); the state's type is the one the parts point to.
            indicated = indicated_type(hotel, subset)
            state = exact.model.sample_initial(_native.Rng(k))
            state.assembled = sum(1 << hotel.index(p) for p in subset)
            state.type = indicated or 0
            answer, _, _ = exact.model.step(state, inspect, _native.Rng(1))
            assert type_value(indicated) == answer, subset
