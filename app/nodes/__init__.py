"""agr-assist's own tree nodes: the decision node, task switch, skills, perception, reports.

Registered through the ``agr.nodes`` entry point ``agr`` (see pyproject.toml), the same
way a plugin package registers its nodes.
"""

from __future__ import annotations

from agr.app.tree.registry import NodeType


def node_types() -> list[NodeType]:
    """Every node type of this package."""
    from . import decision, perceive, report, skills, task_switch

    return [decision.NODE, task_switch.NODE, perceive.NODE, report.NODE, *skills.NODES]
