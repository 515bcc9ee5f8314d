"""A base class for agr-assist's own leaves: declared blackboard keys and parameters.

A leaf gets a blackboard client with the keys its :class:`NodeType` declares (after
the include's remapping), and :meth:`AgrLeaf.param` resolves ``{key.attr}``
references in string parameters against the blackboard when the node starts.
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Access

from agr.app import events
from agr.app.tree.context import BuildContext
from agr.app.tree.loader import PLACEHOLDER, runtime_references
from agr.app.tree.registry import NodeSpec


class AgrLeaf(py_trees.behaviour.Behaviour):
    """A leaf built from a NodeSpec with its blackboard keys registered."""

    def __init__(self, ctx: BuildContext, node: NodeSpec) -> None:
        super().__init__(node.name)
        self.ctx = ctx
        self.spec = node
        self.bb = self.attach_blackboard_client(node.name)
        reads = {node.key(k) for k in (*node.type.reads, *node.type.optional_reads)}
        for value in vars(node.params).values():
            reads.update(node.key(k) for k in runtime_references(value))
        for key in reads:
            self.bb.register_key(key, access=Access.READ)
        for key in node.type.writes:
            self.bb.register_key(node.key(key), access=Access.WRITE)

    def read(self, key: str) -> Any:
        """A declared blackboard key (None when unset)."""
        key = self.spec.key(key)
        return self.bb.get(key) if self.bb.exists(key) else None

    def write(self, key: str, value: Any) -> None:
        self.bb.set(self.spec.key(key), value)

    def param(self, name: str) -> Any:
        """A parameter with ``{key.attr}`` blackboard references filled in."""
        value = getattr(self.spec.params, name)
        if not isinstance(value, str):
            return value

        def lookup(match: Any) -> str:
            root, _, path = match.group(1).partition(".")
            current = self.read(root)
            for attribute in path.split(".") if path else ():
                current = (
                    current.get(attribute)
                    if isinstance(current, dict)
                    else getattr(current, attribute, None)
                )
            return "" if current is None else str(current)

        return PLACEHOLDER.sub(lookup, value)

    def emit(self, event: events.Event) -> None:
        """Publish a typed event (built with :meth:`now`; the bus checks its values)."""
        bus: events.EventBus | None = self.ctx.services.get("bus")
        if bus is not None:
            bus.publish(event)

    def now(self) -> float:
        return self.ctx.now()
