"""Node types that tree files may use, each declared once.

A :class:`NodeType` names a YAML key (``sequence``, ``navigate``, ...), says what kind
of node it is (composite, decorator or leaf), declares its parameters as a frozen
dataclass (the same declarations as world files: :func:`agr.worlds.schema.spec`) and
the blackboard keys it reads and writes, and knows how to build the py_trees
behaviour. From these declarations come the loader's checks, the JSON Schema for
editors (:func:`tree_schema`) and the palette that ``agr nodes`` prints.

Plugin packages add node types through the ``agr.nodes`` entry-point group: the entry
point names a :class:`NodeType` (or a function returning a list of them).
"""

from __future__ import annotations

import dataclasses
import functools
import typing
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from typing import TYPE_CHECKING, Any, Literal

import py_trees

from agr.worlds.schema import json_schema, yaml_key

if TYPE_CHECKING:
    from .context import BuildContext

Kind = Literal["composite", "decorator", "leaf"]
Builder = Callable[
    ["BuildContext", "NodeSpec", list[py_trees.behaviour.Behaviour]], py_trees.behaviour.Behaviour
]


@dataclass(frozen=True)
class NoParams:
    """A node without parameters."""


@dataclass(frozen=True)
class NodeType:
    """One kind of node a tree file may name."""

    name: str
    kind: Kind
    doc: str
    build: Builder
    params: type = NoParams
    reads: tuple[str, ...] = ()
    """Blackboard keys the node needs: some node must write each."""
    writes: tuple[str, ...] = ()
    optional_reads: tuple[str, ...] = ()
    """Keys the node reads when present (no writer required)."""
    key_params: tuple[str, ...] = ()
    """Parameters whose value is a blackboard key (read), e.g. a condition's ``key``."""
    key_writes: tuple[str, ...] = ()
    """Parameters whose value is a blackboard key (written), e.g. set's ``key``."""
    skill: bool = False
    """True for nodes that drive the robot: a tree is only swapped while none runs."""
    plugins: tuple[tuple[str, str], ...] = ()
    """(parameter, entry-point group) pairs: the parameter names an installed plugin."""
    tasks: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    """For a node that writes ``task``: each task name it can produce and its fields
    (what a ``task_switch`` branch may be labelled and ``{task.x}`` may name)."""
    package: str = "agr-assist"

    def parameter_table(self) -> list[tuple[str, str, str, str]]:
        """(name, type, default, doc) of each parameter, for the palette."""
        rows = []
        hints = typing_hints(self.params)
        for f in dataclasses.fields(self.params):
            if not f.init:
                continue
            if f.default is not dataclasses.MISSING:
                default = repr(f.default)
            elif f.default_factory is not dataclasses.MISSING:
                default = repr(f.default_factory())
            else:
                default = "required"
            hint = hints[f.name]
            if typing.get_origin(hint) is typing.Literal:
                type_name = "|".join(map(str, typing.get_args(hint)))
            else:
                type_name = getattr(hint, "__name__", str(hint)).replace("typing.", "")
            rows.append((yaml_key(f), type_name, default, f.metadata.get("doc", "")))
        return rows


def typing_hints(cls: type) -> dict[str, Any]:
    import typing

    return typing.get_type_hints(cls)


@dataclass
class NodeSpec:
    """A node of a loaded tree file, validated, before it becomes a behaviour."""

    type: NodeType
    params: Any
    name: str
    location: Any
    children: list[NodeSpec] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    """For task_switch: the task name of each child."""
    remap: dict[str, str] = field(default_factory=dict)
    """Blackboard key renames in force at this node (from includes)."""
    source: str = ""
    """The tree file this node was written in."""

    def key(self, name: str) -> str:
        """A blackboard key as this node sees it, after remapping."""
        return self.remap.get(name, name)

    def walk(self) -> Iterable[NodeSpec]:
        yield self
        for child in self.children:
            yield from child.walk()


class NodeRegistry:
    """The node types by name: the built-ins plus the ``agr.nodes`` plugins."""

    def __init__(self, types: Iterable[NodeType] = ()) -> None:
        self._types: dict[str, NodeType] = {}
        for t in types:
            self.add(t)

    def add(self, node_type: NodeType) -> None:
        if node_type.name in self._types:
            raise ValueError(f"node type '{node_type.name}' is registered twice")
        self._types[node_type.name] = node_type

    def get(self, name: str) -> NodeType | None:
        return self._types.get(name)

    def names(self) -> list[str]:
        return sorted(self._types)

    def types(self) -> Mapping[str, NodeType]:
        return dict(self._types)


def plugin_node_types() -> list[NodeType]:
    """Node types from installed ``agr.nodes`` entry points (read once per process)."""
    return list(_plugin_node_types())


@functools.lru_cache(maxsize=1)
def _plugin_node_types() -> tuple[NodeType, ...]:
    # Scanning the installed distributions costs ~20 ms; every tree load (hot reload,
    # validation of many files, the fuzz tests) needs the same answer.
    found: list[NodeType] = []
    for ep in metadata.entry_points(group="agr.nodes"):
        loaded = ep.load()
        items = loaded() if callable(loaded) and not isinstance(loaded, NodeType) else loaded
        if isinstance(items, NodeType):
            items = [items]
        for item in items:
            package = ep.dist.name if ep.dist is not None else "unknown"
            found.append(dataclasses.replace(item, package=package))
    return tuple(found)


def default_registry() -> NodeRegistry:
    """Every node type installed: the built-ins register as plugins do (``agr.nodes``)."""
    return NodeRegistry(plugin_node_types())


def tree_schema(registry: NodeRegistry) -> dict[str, Any]:
    """The JSON Schema of tree files, generated from the node declarations."""
    defs: dict[str, Any] = {}
    node_refs = []
    for name, t in sorted(registry.types().items()):
        params = json_schema(t.params, name)
        params_defs = params.pop("$defs", {})
        defs.update(params_defs)
        props = dict(params.get("properties", {}))
        props["name"] = {"type": "string", "description": "a name shown in logs and renders"}
        if t.kind == "composite":
            if name == "task_switch":
                body: dict[str, Any] = {
                    "type": "object",
                    "additionalProperties": {"$ref": "#/$defs/node"},
                }
            else:
                props["children"] = {"type": "array", "items": {"$ref": "#/$defs/node"}}
                body = {"type": "object", "properties": props, "additionalProperties": False}
        elif t.kind == "decorator":
            props["child"] = {"$ref": "#/$defs/node"}
            body = {"type": "object", "properties": props, "additionalProperties": False}
        else:
            body = {"type": "object", "properties": props, "additionalProperties": False}
        defs[f"node_{name}"] = {
            "type": "object",
            "description": t.doc,
            "properties": {name: body},
            "required": [name],
            "additionalProperties": False,
        }
        node_refs.append({"$ref": f"#/$defs/node_{name}"})
    include = {
        "type": "object",
        "properties": {
            "include": {"type": "string"},
            "with": {"type": "object"},
            "remap": {"type": "object", "additionalProperties": {"type": "string"}},
        },
        "required": ["include"],
        "additionalProperties": False,
    }
    defs["node"] = {"oneOf": [*node_refs, include]}
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "agr-assist behaviour tree",
        "type": "object",
        "properties": {
            "tree": {"type": "string"},
            "doc": {"type": "string"},
            "params": {"type": "object", "additionalProperties": {"type": "string"}},
            "inputs": {"type": "array", "items": {"type": "string"}},
            "root": {"$ref": "#/$defs/node"},
        },
        "required": ["tree", "root"],
        "additionalProperties": False,
        "$defs": defs,
    }
