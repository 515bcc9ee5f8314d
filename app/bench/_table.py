"""Plain-text tables for benchmark output."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any


def render_table(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """Left-aligned first column, right-aligned numbers, one space of padding."""
    cells = [[str(c) for c in header], *[[str(c) for c in row] for row in rows]]
    widths = [max(len(row[i]) for row in cells) for i in range(len(header))]

    def line(row: Sequence[str]) -> str:
        parts = [row[0].ljust(widths[0])]
        parts += [c.rjust(w) for c, w in zip(row[1:], widths[1:], strict=True)]
        return "  ".join(parts)

    rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(cells[0]), rule, *(line(r) for r in cells[1:])])


def render_failures(sweep: Mapping[str, Any]) -> str:
    """The failed items of a sweep (its ``--json`` ``sweep`` object), one line each."""
    rows = []
    for f in sweep["failed"]:
        params = ", ".join(f"{k}={v}" for k, v in sorted(f["params"].items()))
        rows.append(f"  {f['key']}: {f['error']} ({params})")
    return "\n".join([f"{len(rows)} item(s) FAILED (the table leaves them out):", *rows])
