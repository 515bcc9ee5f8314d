"""Numeric ranges: every number of a world, tree or scenario file has one, and the core
takes exactly the core's fields' ranges (one table, ``native/include/agr/limits.hpp``).

Each core field is walked at its limits (the schema accepts it, the model builds and a
planner plans) and past them (the schema rejects it with its location, and the native
core raises ValueError naming the field instead of crashing).
"""

from __future__ import annotations

import copy
import dataclasses
import math
import typing
from collections.abc import Iterator
from typing import Any

import pytest

from agr import _native
from agr.app.scenario import ScenarioSpec
from agr.app.tree.registry import default_registry
from agr.plugins.pomdp import describe
from agr.worlds import limits
from agr.worlds.hotel import builtin_world
from agr.worlds.loader import world_from_document
from agr.worlds.schema import bounds_of, yaml_key
from agr.worlds.world import World
from agr.worlds.yamlio import ConfigError, Document, load_yaml

WORKSHOP = load_yaml(builtin_world("workshop"))


def _numeric(tp: Any) -> bool:
    args = typing.get_args(tp)
    return tp in (int, float) or any(_numeric(a) for a in args)


def numeric_fields(cls: type, path: tuple[str, ...] = ()) -> Iterator[tuple[tuple[str, ...], Any]]:
    """(path, field metadata) of every numeric field under the dataclass ``cls``."""
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        tp, here = hints[f.name], (*path, yaml_key(f))
        inner = [tp, *typing.get_args(tp)]
        for arg in inner:
            for sub in [arg, *typing.get_args(arg)]:
                if dataclasses.is_dataclass(sub):
                    yield from numeric_fields(typing.cast(type, sub), here)
        if _numeric(tp) and not any(dataclasses.is_dataclass(a) for a in inner):
            yield here, f.metadata


def all_schemas() -> Iterator[tuple[str, tuple[str, ...], Any]]:
    yield from (("world", p, m) for p, m in numeric_fields(World))
    yield from (("scenario", p, m) for p, m in numeric_fields(ScenarioSpec))
    for node in default_registry().types().values():
        yield from (("tree", (node.name, *p), m) for p, m in numeric_fields(node.params))


def test_every_numeric_field_of_every_schema_has_a_finite_range() -> None:
    unbounded = []
    for kind, path, meta in all_schemas():
        b = bounds_of(meta)
        lo = b.get("ge", b.get("gt"))
        hi = b.get("le", b.get("lt"))
        if lo is None or hi is None or not (math.isfinite(lo) and math.isfinite(hi)):
            unbounded.append(f"{kind}: {'.'.join(path)}")
    assert not unbounded, unbounded


def test_the_schemas_take_their_core_ranges_from_the_core() -> None:
    table = _native.limits()
    assert set(limits.registered()) == set(table)
    names = {meta["limit"] for _, _, meta in all_schemas() if meta.get("limit")}
    # every range of the core is used by a schema field, and every one used exists
    assert names <= set(table)
    assert set(table) - names == {"hotel.model.timing.decisions"}  # a cross-field rule


# --- the core's fields, walked at and past their limits -------------------------------

CORE_FIELDS = [(p, m["limit"]) for p, m in numeric_fields(World) if m.get("limit")]


def _set(data: dict[str, Any], path: tuple[str, ...], value: float) -> None:
    for key in path[:-1]:
        data = data.setdefault(key, {})
    data[path[-1]] = value


def _world_with(path: tuple[str, ...], value: float, *more: tuple[tuple[str, ...], float]) -> World:
    data = copy.deepcopy(WORKSHOP.data)
    for where, v in ((path, value), *more):
        _set(data, where, v)
    return world_from_document(Document(data, WORKSHOP.file, WORKSHOP.marks))


def _native_field(d: _native.HotelDescription, path: tuple[str, ...], value: float) -> None:
    target: Any = d
    attrs = path[2:]  # hotel.model.<attrs>
    parents = [target]
    for a in attrs[:-1]:
        parents.append(getattr(parents[-1], a))
    setattr(parents[-1], attrs[-1], value)
    for i in range(len(attrs) - 1, 0, -1):  # pybind11 returns copies of nested structs
        setattr(parents[i - 1], attrs[i - 1], parents[i])


def _inside(r: limits.Range) -> tuple[float, float]:
    lo = math.nextafter(r.lo, math.inf) if r.lo_open else r.lo
    hi = math.nextafter(r.hi, -math.inf) if r.hi_open else r.hi
    return (math.ceil(lo), math.floor(hi)) if r.integer else (lo, hi)


def _outside(r: limits.Range) -> list[float]:
    if r.integer:  # the core's int fields: one past each end, and the extremes of an int
        return [int(r.lo) - 1, int(r.hi) + 1, -(2**31), 2**31 - 1]
    below = r.lo if r.lo_open else math.nextafter(r.lo, -math.inf)
    above = r.hi if r.hi_open else math.nextafter(r.hi, math.inf)
    return [below, above, -1e308, 1e308]


def _plans(d: _native.HotelDescription) -> None:
    model = _native.AgrModel(d)
    params = _native.SearchParams()
    params.shaping = params.pgs_rollouts = True  # RAGE: shaping and its rollouts too
    planner = _native.AgrPlanner(model, params, 7)
    planner.reset(64)
    out = planner.plan(64, 0.0)
    assert 0 <= out["action"] < model.num_actions
    assert math.isfinite(out["actions"][out["action"]]["value"])


@pytest.mark.parametrize(("path", "name"), CORE_FIELDS, ids=[".".join(p) for p, _ in CORE_FIELDS])
def test_a_core_field_at_its_limits_is_taken_by_schema_and_core(
    path: tuple[str, ...], name: str
) -> None:
    r = limits.limit(name)
    assert r is not None
    for value in _inside(r):
        world = _world_with(path, value)
        d = describe(world.hotel, storage=[b.part for b in world.storage.boxes])
        _plans(d)


@pytest.mark.parametrize(("path", "name"), CORE_FIELDS, ids=[".".join(p) for p, _ in CORE_FIELDS])
def test_a_core_field_past_its_limits_is_refused_by_schema_and_core(
    path: tuple[str, ...], name: str
) -> None:
    r = limits.limit(name)
    assert r is not None
    good = world_from_document(WORKSHOP)
    for value in _outside(r):
        with pytest.raises(ConfigError) as caught:
            _world_with(path, value)
        assert caught.value.field == ".".join(path)
        d = describe(good.hotel, storage=[b.part for b in good.storage.boxes])
        _native_field(d, path, value)
        with pytest.raises(ValueError, match=r"must lie in"):
            _native.AgrModel(d)
    for value in () if r.integer else (math.inf, -math.inf, math.nan):  # only the core's
        d = describe(good.hotel, storage=[b.part for b in good.storage.boxes])
        _native_field(d, path, value)
        with pytest.raises(ValueError, match=r"must lie in"):
            _native.AgrModel(d)


def test_the_published_segfault_value_is_refused() -> None:
    """rewards: {perceive: -1.0e+308} passed validation and crashed plan() (exit 139)."""
    with pytest.raises(ConfigError, match="at least -1000000"):
        _world_with(("hotel", "model", "rewards", "perceive"), -1.0e308)


def test_a_timed_action_may_not_last_more_worker_decisions_than_the_core_takes() -> None:
    timing = ("hotel", "model", "timing")
    _world_with((*timing, "pace"), 0.1)  # a delivery of 39 s is 390 decisions: taken
    with pytest.raises(ConfigError, match="worker decisions") as caught:
        _world_with((*timing, "pace"), 0.1, ((*timing, "bring"), 3600.0))
    assert caught.value.field == "hotel.model.timing.bring"
    world = world_from_document(WORKSHOP)
    d = describe(world.hotel)
    t = d.timing
    t.pace, t.bring = 0.1, 3600.0
    d.timing = t
    with pytest.raises(ValueError, match=r"bring / pace"):
        _native.AgrModel(d)


def test_budgets_at_and_past_their_limits() -> None:
    world = world_from_document(WORKSHOP)
    model = _native.AgrModel(describe(world.hotel))
    planner = _native.AgrPlanner(model, _native.SearchParams(), 1)
    sims = limits.limit("planner.simulations")
    particles = limits.limit("planner.particles")
    seconds = limits.limit("planner.time_limit")
    assert sims is not None and particles is not None and seconds is not None
    planner.reset(int(particles.hi))  # at the limit: a belief of the largest size
    planner.plan(int(sims.hi), 0.01)  # the largest budget, cut short by the clock
    for bad in (int(particles.hi) + 1, -1):
        with pytest.raises(ValueError, match="particles"):
            planner.reset(bad)
    for simulations, time_limit in ((int(sims.hi) + 1, 0.0), (-5, 0.0), (10, seconds.hi + 1)):
        with pytest.raises(ValueError, match="planner"):
            planner.plan(simulations, time_limit)
    with pytest.raises(ValueError, match=r"planner\.time_limit"):
        planner.plan(10, math.nan)
