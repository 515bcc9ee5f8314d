"""The event protocol's contract, generated from the declared event types.

Every kind in ``EVENT_TYPES`` gets an example built from its type hints (so a new kind
or field cannot be forgotten): it round-trips through its log line, the line fits the
generated JSON Schema, the dashboard state has a handler for it and accepts it. Every
line a real run wrote fits the schema too, and a publisher that sends an undeclared
field or a wrong type is stopped at the publisher.
"""

from __future__ import annotations

import dataclasses
import json
import types
import typing
from typing import Any, Literal, Union, get_args, get_origin, get_type_hints

import jsonschema
import pytest
from recorded_run import RecordedRun

from agr.app import events as ev
from agr.app.dashboard.state import _HANDLERS, DashboardState


def example(tp: Any, name: str = "x") -> Any:
    """A value of type ``tp`` (the first option of unions and literals, one item of lists)."""
    origin = get_origin(tp)
    if origin in (Union, types.UnionType):
        options = [a for a in get_args(tp) if a is not type(None)]
        return example(options[0], name)
    if origin is Literal:
        return get_args(tp)[0]
    if dataclasses.is_dataclass(tp):
        cls = typing.cast(type, tp)
        hints = get_type_hints(cls)
        return cls(**{f.name: example(hints[f.name], f.name) for f in dataclasses.fields(cls)})
    if tp is bool:
        return True
    if tp is int:
        return 3
    if tp is float:
        return 1.5
    if tp is str:
        return f"{name}-text"
    if tp is Any:
        return {"any": 1}
    if origin is list:
        return [example(get_args(tp)[0], name)]
    if origin is tuple:
        args = get_args(tp)
        if args and args[-1] is Ellipsis:
            return (example(args[0], name),)
        return tuple(example(a, name) for a in args)
    if origin is dict:
        return {"key": example(get_args(tp)[1], name)}
    raise TypeError(f"no example for {tp!r}")


KINDS = sorted(ev.EVENT_TYPES)


@pytest.fixture(scope="module")
def schema() -> dict[str, Any]:
    built = ev.events_schema()
    jsonschema.Draft202012Validator.check_schema(built)
    return built


@pytest.mark.parametrize("kind", KINDS)
def test_every_kind_round_trips_fits_the_schema_and_is_handled(
    kind: str, schema: dict[str, Any]
) -> None:
    cls = ev.EVENT_TYPES[kind]
    event = example(cls)
    assert event.kind == kind
    line = event.to_json()
    jsonschema.validate(json.loads(line), schema)
    assert ev.decode(line) == event
    assert ev.check(event) is event
    assert cls in _HANDLERS, f"the dashboard state has no handler for '{kind}'"
    state = DashboardState()
    state.apply(example(ev.RunStarted))
    state.apply(event)  # accepted: no exception


def test_the_schema_names_every_kind_and_nothing_else(schema: dict[str, Any]) -> None:
    refs = [branch["$ref"].removeprefix("#/$defs/") for branch in schema["oneOf"]]
    consts = {schema["$defs"][name]["properties"]["kind"]["const"] for name in refs}
    assert consts == set(ev.EVENT_TYPES) and len(refs) == len(ev.EVENT_TYPES)


def test_every_line_of_a_real_run_fits_the_schema(
    recorded: RecordedRun, schema: dict[str, Any]
) -> None:
    validator = jsonschema.Draft202012Validator(schema)
    lines = (recorded.run_dir / "events.jsonl").read_text().splitlines()
    assert len(lines) == len(recorded.events)
    kinds = set()
    for line in lines:
        data = json.loads(line)
        kinds.add(data["kind"])
        errors = list(validator.iter_errors(data))
        assert not errors, (data["kind"], errors[0].message)
    assert {"run_started", "tree", "decision", "belief", "poses", "run_finished"} <= kinds


def test_a_publisher_cannot_drift_from_the_declaration() -> None:
    bus = ev.EventBus()
    with pytest.raises(TypeError, match="colour"):
        ev.PlanPath(1.0, points=[], colour="red")  # type: ignore[call-arg]
    bad_goal = ev.PlanPath(1.0, points=[(1.0, 2.0)], goal=(1.0, 2.0))  # type: ignore[arg-type]
    with pytest.raises(ev.EventError, match="expected a list of 3 items"):
        bus.publish(bad_goal)
    bad_status = ev.NodeStatus(1.0, changes={"3": "DONE"})  # type: ignore[dict-item]
    with pytest.raises(ev.EventError, match="node_status"):
        bus.publish(bad_status)

    @dataclasses.dataclass(frozen=True)
    class Undeclared(ev.Event):
        kind: typing.ClassVar[str] = "plan_pth"

    with pytest.raises(ev.EventError, match="not a declared event type"):
        bus.publish(Undeclared(1.0))
    assert bus.history == []
    event = bus.publish(ev.LogMessage(2.0, "info", "typed"))
    assert bus.history == [event]


def test_a_line_that_does_not_fit_names_file_and_line() -> None:
    with pytest.raises(ev.EventError, match=r"^run/events.jsonl:7:1: t: expected a number"):
        ev.decode(
            '{"kind": "log", "t": "abc", "level": "info", "message": "x"}', "run/events.jsonl", 7
        )
    with pytest.raises(ev.EventError, match=r"events.jsonl:2:1: not a JSON object"):
        ev.decode('{"kind": "log", "t"', "events.jsonl", 2)


def test_agr_validate_prints_the_schema_of_the_log(capsys: pytest.CaptureFixture[str]) -> None:
    from agr.app.cli import main

    assert main(["validate", "--schema", "events"]) == 0
    assert json.loads(capsys.readouterr().out) == ev.events_schema()
