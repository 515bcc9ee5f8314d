"""Tree files (YAML) → validated :class:`NodeSpec` trees → py_trees behaviours.

A tree file::

    tree: assist                 # its name
    doc: what it does            # optional
    params: {part: "the part"}   # parameters an include must (or may) give
    inputs: [task]               # blackboard keys the caller provides
    root:
      sequence:
        memory: false
        children:
          - agr_decision: {planner: rage, simulations: 4096}
          - task_switch:
              bring: {include: tasks/bring_part.yaml, with: {part: "{task.part}"},
                      remap: {outcome: task_outcome}}

Each node is a one-key mapping ``{type: parameters}``; composites list ``children``,
decorators have one ``child``; every node may have a ``name``. ``{p}`` in a string is
replaced by the include parameter ``p``; a placeholder that names no parameter
(``{task.part}``) is a blackboard reference, resolved when the node starts.

Everything is checked before anything runs, and every error names the file, line,
column and a hint: unknown node types, parameters, missing or mistyped values,
include cycles, and blackboard keys that no node writes.
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import py_trees

from agr.app.checks import check_plugin_name
from agr.worlds import paths
from agr.worlds.schema import build as build_params
from agr.worlds.yamlio import (
    Collector,
    ConfigError,
    Document,
    Location,
    Path_,
    did_you_mean,
    load_yaml,
    parse_yaml,
    read_text,
)

from .context import BuildContext
from .registry import NodeRegistry, NodeSpec, NodeType, default_registry

PLACEHOLDER = re.compile(r"\{([A-Za-z_][A-Za-z0-9_.]*)\}")
TOP_KEYS = ("tree", "doc", "params", "inputs", "root")
INCLUDE_KEYS = ("include", "with", "remap")


def trees_root() -> Path:
    """The folder of the shipped tree files (``trees/`` of the source tree or package)."""
    return paths.trees_root()


@dataclass
class LoadedTree:
    """A validated tree: its root spec and every file it was read from."""

    name: str
    root: NodeSpec
    files: list[Path]
    inputs: list[str] = field(default_factory=list)

    def nodes(self) -> list[NodeSpec]:
        return list(self.root.walk())


@dataclass
class _Frame:
    file: Path
    params: dict[str, Any]
    remap: dict[str, str]
    task: str | None = None
    """The task_switch branch this part of the tree runs in (its ``{task.x}`` fields)."""


class TreeLoader:
    """Reads tree files with includes; one loader per load (it tracks the include stack)."""

    def __init__(self, registry: NodeRegistry | None = None, folders: Sequence[Path] = ()) -> None:
        self.registry = registry or default_registry()
        self.folders = list(folders)
        """Folders includes may come from besides the defaults (a scenario's ``paths:``)."""
        self.files: list[Path] = []
        self._stack: list[Path] = []

    # --- files -------------------------------------------------------------------
    def load(self, path: str | Path, inputs: list[str] | None = None) -> LoadedTree:
        """Load and validate a tree file (and its includes)."""
        file = Path(path).resolve()
        doc = load_yaml(file)
        self.files.append(file)
        self._stack.append(file)
        name, declared, file_inputs = self._header(doc)
        # Parameters of a subtree validated on its own are supplied by its includer.
        file_inputs = [*file_inputs, *declared]
        root = self._node(doc, ("root",), _Frame(file, {p: None for p in declared}, {}))
        self._stack.pop()
        tree = LoadedTree(
            name, root, list(dict.fromkeys(self.files)), [*file_inputs, *(inputs or [])]
        )
        check_blackboard(tree)
        return tree

    def _header(self, doc: Document) -> tuple[str, dict[str, Any], list[str]]:
        data = doc.data
        if not isinstance(data, dict):
            raise doc.error(
                (),
                "a tree file is a mapping with 'tree' and 'root'",
                "start the file with 'tree: NAME' and 'root:'",
            )
        for key in data:
            if key not in TOP_KEYS:
                raise doc.error(
                    (key,),
                    f"unknown key '{key}'",
                    did_you_mean(key, TOP_KEYS) or f"allowed: {', '.join(TOP_KEYS)}",
                )
        for key in ("tree", "root"):
            if key not in data:
                raise doc.error(
                    (),
                    f"missing required key '{key}'",
                    "a tree file needs 'tree: NAME' and a 'root:' node",
                )
        if not isinstance(data["tree"], str):
            raise doc.error(("tree",), "the tree name must be a string")
        params = data.get("params") or {}
        if isinstance(params, list):
            if not all(isinstance(p, str) for p in params):
                raise doc.error(
                    ("params",),
                    "params lists parameter names",
                    "write 'params: {name: description}' or 'params: [name, ...]'",
                )
            params = dict.fromkeys(params, "")
        if not isinstance(params, dict):
            raise doc.error(("params",), "params must map parameter names to descriptions")
        inputs = data.get("inputs") or []
        if not isinstance(inputs, list) or not all(isinstance(i, str) for i in inputs):
            raise doc.error(("inputs",), "inputs must be a list of blackboard keys")
        return data["tree"], params, inputs

    # --- nodes -------------------------------------------------------------------
    def _node(self, doc: Document, path: Path_, frame: _Frame) -> NodeSpec:
        raw = _value(doc, path)
        if not isinstance(raw, dict) or not raw:
            raise doc.error(
                path,
                "a node is a mapping {type: parameters}",
                "e.g. 'sequence: {children: [...]}' or 'include: tasks/x.yaml'",
            )
        if "include" in raw:
            return self._include(doc, path, raw, frame)
        if len(raw) != 1:
            keys = ", ".join(map(str, raw))
            raise doc.error(
                (*path, list(raw)[1]),
                f"a node has exactly one type key, got: {keys}",
                "indent parameters under the node type",
            )
        type_name = next(iter(raw))
        node_type = self.registry.get(type_name)
        if node_type is None:
            raise doc.error(
                (*path, type_name),
                f"unknown node '{type_name}'",
                did_you_mean(type_name, self.registry.names())
                or "see `agr nodes` for the node types",
            )
        body = raw[type_name]
        body_path = (*path, type_name)
        if body is None:
            body = {}
        if not isinstance(body, dict):
            raise doc.error(
                body_path,
                f"the parameters of '{type_name}' must be a mapping",
                f"write '{type_name}: {{...}}'",
            )
        body = dict(body)
        name = _substitute(body.pop("name", None) or type_name, frame.params)
        if not isinstance(name, str):
            raise doc.error((*body_path, "name"), "a node name must be a string")
        children: list[NodeSpec] = []
        labels: list[str] = []
        found = Collector()  # every bad child, not only the first
        if node_type.name == "task_switch":
            if not body:
                raise doc.error(
                    body_path,
                    "task_switch needs at least one task",
                    "map each task name to its subtree",
                )
            for label in list(body):
                with found.check():
                    branch = dataclasses.replace(frame, task=label)
                    child = self._node(doc, (*body_path, label), branch)
                    labels.append(label)
                    children.append(child)
            with found.check():
                self._check_task_switch(doc, body_path, list(body), labels, children)
            body = {}
        elif node_type.kind == "composite":
            kids = body.pop("children", None)
            if not isinstance(kids, list) or not kids:
                raise doc.error(body_path, f"'{type_name}' needs a non-empty 'children' list")
            for i in range(len(kids)):
                with found.check():
                    children.append(self._node(doc, (*body_path, "children", i), frame))
        elif node_type.kind == "decorator":
            if "child" not in body:
                raise doc.error(
                    body_path,
                    f"'{type_name}' needs a 'child'",
                    "decorate exactly one node: 'child: {...}'",
                )
            body.pop("child")
            with found.check():
                children = [self._node(doc, (*body_path, "child"), frame)]
        else:
            for key in ("children", "child"):
                if key in body:
                    raise doc.error((*body_path, key), f"'{type_name}' is a leaf: it has no {key}")
        with found.check():
            self._check_templates(doc, body_path, body, frame)
        with found.check():
            params = self._params(doc, body_path, body, node_type, frame)
        found.raise_any()
        location = doc.location(body_path) or Location(str(frame.file), 1, 1)
        return NodeSpec(
            node_type, params, name, location, children, labels, dict(frame.remap), str(frame.file)
        )

    def _params(
        self, doc: Document, path: Path_, body: dict[str, Any], node_type: NodeType, frame: _Frame
    ) -> Any:
        substituted = {k: _substitute(v, frame.params) for k, v in body.items()}
        view = Document(_replace(doc.data, path, substituted), doc.file, doc.marks)
        params: Any = build_params(node_type.params, view, path)
        for param, group in node_type.plugins:
            name = getattr(params, param)
            where = (*path, param) if param in body else path
            if isinstance(name, str) and not PLACEHOLDER.search(name):
                check_plugin_name(doc, where, group, name)
        return params

    def _check_templates(
        self, doc: Document, path: Path_, values: dict[str, Any], frame: _Frame
    ) -> None:
        """Placeholders are balanced, and ``{task.x}`` names a field of the task type."""
        found = Collector()
        for key, value in values.items():
            for text in _strings(value):
                with found.check():
                    _check_template(doc, (*path, key), text, frame, self.registry)
        found.raise_any()

    def _check_task_switch(
        self,
        doc: Document,
        path: Path_,
        written: list[str],
        labels: list[str],
        children: list[NodeSpec],
    ) -> None:
        """Branches name tasks the decision node can produce, cover all, and report back."""
        tasks = task_types(self.registry)
        if not tasks:
            return  # no installed node produces tasks: nothing to check against
        found = Collector()
        for label in written:
            if label not in tasks:
                found.errors.append(
                    doc.error(
                        (*path, label),
                        f"no decision node produces a task '{label}'",
                        did_you_mean(label, tasks) or f"tasks: {', '.join(tasks)}",
                    )
                )
        missing = [t for t in tasks if t not in written]
        if missing:
            found.errors.append(
                doc.error(
                    path,
                    f"task_switch has no branch for task(s): {', '.join(missing)}",
                    "the decision node may choose any of "
                    f"{', '.join(tasks)}; add a subtree for each",
                )
            )
        for label, child in zip(labels, children, strict=True):
            if not any("task_outcome" in node_writes(n) for n in child.walk()):
                found.errors.append(
                    doc.error(
                        (*path, label),
                        f"the '{label}' subtree never reports an outcome",
                        "end it with 'report_outcome: {result: ...}' so that the decision "
                        "node's belief learns what the task gave",
                    )
                )
        found.raise_any()

    def _include(self, doc: Document, path: Path_, raw: dict[str, Any], frame: _Frame) -> NodeSpec:
        for key in raw:
            if key not in INCLUDE_KEYS:
                raise doc.error(
                    (*path, key),
                    f"unknown include key '{key}'",
                    did_you_mean(key, INCLUDE_KEYS) or "use include, with, remap",
                )
        target = raw["include"]
        if not isinstance(target, str):
            raise doc.error((*path, "include"), "include takes a file path")
        found = paths.resolve_reference(target, frame.file, [trees_root()], self.folders)
        if isinstance(found, paths.Refusal):
            raise doc.error((*path, "include"), f"include: {found.message}", found.hint)
        file = found
        if file in self._stack:
            chain = " -> ".join(p.name for p in [*self._stack, file])
            raise doc.error(
                (*path, "include"),
                f"include cycle: {chain}",
                "a tree may not include itself, directly or indirectly",
            )
        given = raw.get("with") or {}
        if not isinstance(given, dict):
            raise doc.error((*path, "with"), "'with' maps parameter names to values")
        remap = raw.get("remap") or {}
        if not isinstance(remap, dict) or not all(isinstance(v, str) for v in remap.values()):
            raise doc.error((*path, "remap"), "'remap' maps subtree keys to keys of this tree")
        try:
            text = read_text(file)
        except ConfigError as exc:  # too big, binary, unreadable: say so at the include
            message = f"include '{target}': {exc.message}"
            raise doc.error((*path, "include"), message, exc.hint) from None
        sub = parse_yaml(text, str(file))
        self.files.append(file)
        _, declared, _ = self._header(sub)
        for key in given:
            if key not in declared:
                raise doc.error(
                    (*path, "with", key),
                    f"'{target}' has no parameter '{key}'",
                    did_you_mean(key, declared)
                    or f"its parameters: {', '.join(declared) or 'none'}",
                )
        missing = [p for p in declared if p not in given]
        if missing:
            raise doc.error(
                (*path, "include"),
                f"'{target}' needs parameter(s): {', '.join(missing)}",
                "give them with 'with: {name: value}'",
            )
        self._check_templates(doc, (*path, "with"), given, frame)
        values = {k: _substitute(v, frame.params) for k, v in given.items()}
        # Keys renamed here, then by every include above us.
        composed: dict[str, str] = {
            str(k): frame.remap.get(str(v), str(v)) for k, v in remap.items()
        }
        composed.update({k: v for k, v in frame.remap.items() if k not in composed})
        self._stack.append(file)
        try:
            return self._node(sub, ("root",), _Frame(file, values, composed, frame.task))
        finally:
            self._stack.pop()


def _value(doc: Document, path: Path_) -> Any:
    value: Any = doc.data
    for key in path:
        value = value[key]
    return value


def _replace(data: Any, path: Path_, new: Any) -> Any:
    """A shallow copy of ``data`` with the value at ``path`` replaced."""
    if not path:
        return new
    head, rest = path[0], path[1:]
    if isinstance(data, dict):
        out = dict(data)
        out[head] = _replace(data[head], rest, new)
        return out
    out_list = list(data)
    out_list[head] = _replace(data[head], rest, new)  # type: ignore[index]
    return out_list


def _substitute(value: Any, params: dict[str, Any]) -> Any:
    """Replace ``{p}`` placeholders naming include parameters that have values."""
    if isinstance(value, str):
        whole = PLACEHOLDER.fullmatch(value)
        if whole and params.get(whole.group(1)) is not None:
            return params[whole.group(1)]  # keep the value's type
        return PLACEHOLDER.sub(
            lambda m: str(params[m.group(1)]) if params.get(m.group(1)) is not None else m.group(0),
            value,
        )
    if isinstance(value, list):
        return [_substitute(v, params) for v in value]
    if isinstance(value, dict):
        return {k: _substitute(v, params) for k, v in value.items()}
    return value


def runtime_references(value: Any) -> list[str]:
    """Blackboard keys (roots) a parameter value refers to with ``{key.attr}``."""
    if isinstance(value, str):
        return [m.group(1).split(".")[0] for m in PLACEHOLDER.finditer(value)]
    if isinstance(value, list | tuple):
        return [k for v in value for k in runtime_references(v)]
    if isinstance(value, dict):
        return [k for v in value.values() for k in runtime_references(v)]
    return []


def node_reads(node: NodeSpec) -> list[str]:
    keys = [node.key(k) for k in node.type.reads]
    keys += [node.key(getattr(node.params, p).split(".")[0]) for p in node.type.key_params]
    for value in vars(node.params).values():
        keys += [node.key(k) for k in runtime_references(value)]
    return keys


def node_writes(node: NodeSpec) -> list[str]:
    keys = [node.key(k) for k in node.type.writes]
    keys += [node.key(getattr(node.params, p).split(".")[0]) for p in node.type.key_writes]
    return keys


def check_blackboard(tree: LoadedTree) -> None:
    """Every key a node reads is written before it, in tick order, or is a tree input.

    Nodes tick in pre-order (a sequence's children left to right), so a reader placed
    before its writer (a ``task_switch`` before ``agr_decision``) would find nothing
    on the first tick of every cycle; that, and a key nothing writes, are errors.
    """
    nodes = tree.nodes()
    writers: dict[str, NodeSpec] = {}
    for node in nodes:
        for key in node_writes(node):
            writers.setdefault(key, node)
    written = set(tree.inputs)
    found = Collector()
    for node in nodes:
        for key in dict.fromkeys(node_reads(node)):
            if key in written:
                continue
            writer = writers.get(key)
            if writer is not None:
                found.errors.append(
                    ConfigError(
                        f"node '{node.name}' reads blackboard key '{key}' before any node "
                        "writes it",
                        location=node.location,
                        field=node.type.name,
                        hint=f"'{writer.name}' ({writer.type.name}, {writer.location}) writes "
                        f"it later: move it before '{node.name}'",
                    )
                )
            else:
                known = written | set(writers)
                found.errors.append(
                    ConfigError(
                        f"node '{node.name}' reads blackboard key '{key}', which no node writes",
                        location=node.location,
                        field=node.type.name,
                        hint=did_you_mean(key, known)
                        or f"keys written in this tree: {', '.join(sorted(known)) or 'none'}",
                    )
                )
        written.update(node_writes(node))
    found.raise_any()


def task_types(registry: NodeRegistry) -> dict[str, tuple[str, ...]]:
    """The tasks that installed nodes may write to ``task``, with each one's fields."""
    tasks: dict[str, tuple[str, ...]] = {}
    for node_type in registry.types().values():
        for name, fields in node_type.tasks.items():
            tasks[name] = tuple(dict.fromkeys([*tasks.get(name, ()), *fields]))
    return tasks


def _strings(value: Any) -> list[str]:
    if isinstance(value, str):
        return [value]
    if isinstance(value, list):
        return [s for v in value for s in _strings(v)]
    if isinstance(value, dict):
        return [s for v in value.values() for s in _strings(v)]
    return []


def _check_template(
    doc: Document, path: Path_, text: str, frame: _Frame, registry: NodeRegistry
) -> None:
    rest = PLACEHOLDER.sub("", text)
    if "{" in rest or "}" in rest:
        raise doc.error(
            path,
            f"unbalanced or malformed placeholder in '{text[:80]}'",
            "a placeholder is '{name}' or '{key.attr}': letters, digits, '_' and '.'",
        )
    from agr.app.tasks import reference_fields

    tasks = task_types(registry)
    for match in PLACEHOLDER.finditer(text):
        root, *attrs = match.group(1).split(".")
        if not attrs or root in frame.params:
            continue
        if root == "task" and tasks:  # the fields of this branch's task kind
            fields = tasks.get(frame.task or "") or tuple(
                dict.fromkeys(f for fs in tasks.values() for f in fs)
            )
        else:
            typed = reference_fields(root)  # another typed key (task_outcome), if any
            if typed is None:
                continue
            fields = typed
        if attrs[0] not in fields:
            which = (
                f"a '{frame.task}' task" if root == "task" and frame.task in tasks else f"'{root}'"
            )
            raise doc.error(
                path,
                f"{which} has no field '{attrs[0]}' ({{{match.group(1)}}})",
                did_you_mean(attrs[0], fields) or f"its fields: {', '.join(fields)}",
            )


def build_tree(tree: LoadedTree, ctx: BuildContext) -> py_trees.behaviour.Behaviour:
    """Turn a validated tree into py_trees behaviours (each keeps its spec as ``agr_spec``)."""
    counter = iter(range(1_000_000))

    def make(node: NodeSpec) -> py_trees.behaviour.Behaviour:
        node_id = next(counter)  # pre-order: a parent's id is below its children's
        children = [make(child) for child in node.children]
        behaviour = node.type.build(ctx, node, children)
        behaviour.agr_spec = node  # type: ignore[attr-defined]
        behaviour.agr_id = node_id  # type: ignore[attr-defined]
        return behaviour

    return make(tree.root)


def load_tree(
    path: str | Path,
    registry: NodeRegistry | None = None,
    inputs: list[str] | None = None,
    folders: Sequence[Path] = (),
) -> LoadedTree:
    """Load and validate a tree file (includes may also come from ``folders``)."""
    return TreeLoader(registry, folders).load(path, inputs)
