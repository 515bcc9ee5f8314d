"""Drawing a loaded tree: indented text, Graphviz dot, or SVG (the dashboard's drawing).

Node ids follow :func:`agr.app.tree.loader.build_tree` (pre-order), so the ``tree``
event of a run and ``agr render`` name the same nodes alike.
"""

from __future__ import annotations

from typing import Any

from .registry import NodeSpec


def describe_nodes(root: NodeSpec) -> list[dict[str, Any]]:
    """Every node, pre-order: id, name, type, parent id, task label and parameters."""
    out: list[dict[str, Any]] = []

    def visit(node: NodeSpec, parent: int | None, label: str | None) -> None:
        node_id = len(out)
        out.append(
            {
                "id": node_id,
                "name": node.name,
                "type": node.type.name,
                "parent": parent,
                "label": label,
                "params": dict(vars(node.params)),
            }
        )
        labels: list[str | None] = list(node.labels) or [None] * len(node.children)
        for child, child_label in zip(node.children, labels, strict=True):
            visit(child, node_id, child_label)

    visit(root, None, None)
    return out


def _params(params: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in params.items())


def render_text(root: NodeSpec) -> str:
    """The tree as indented lines: ``[type] name (params)``."""
    nodes = describe_nodes(root)
    depth: dict[int, int] = {}
    lines = []
    for n in nodes:
        depth[n["id"]] = 0 if n["parent"] is None else depth[n["parent"]] + 1
        label = f"{n['label']}: " if n["label"] else ""
        params = f" ({_params(n['params'])})" if n["params"] else ""
        name = f" {n['name']}" if n["name"] != n["type"] else ""
        lines.append(f"{'    ' * depth[n['id']]}{label}[{n['type']}]{name}{params}")
    return "\n".join(lines)


def render_dot(root: NodeSpec) -> str:
    """The tree in Graphviz dot (``dot -Tpng``)."""
    lines = ["digraph tree {", '  node [shape=box, style=rounded, fontname="sans-serif"];']
    for n in describe_nodes(root):
        text = n["name"] if n["name"] == n["type"] else f"{n['type']}\\n{n['name']}"
        text = text.replace('"', '\\"')
        lines.append(f'  n{n["id"]} [label="{text}"];')
        if n["parent"] is not None:
            edge = f' [label="{n["label"]}"]' if n["label"] else ""
            lines.append(f"  n{n['parent']} -> n{n['id']}{edge};")
    lines.append("}")
    return "\n".join(lines)


def render_svg(root: NodeSpec) -> str:
    """The tree as the dashboard draws it (every node INVALID: nothing has run)."""
    from agr.app.dashboard.state import TreeNode
    from agr.app.dashboard.tree_svg import render_tree_svg

    nodes = [
        TreeNode(
            str(n["id"]),
            n["name"],
            n["type"],
            None if n["parent"] is None else str(n["parent"]),
            n["params"],
        )
        for n in describe_nodes(root)
    ]
    return render_tree_svg(nodes, {n.id: "INVALID" for n in nodes})
