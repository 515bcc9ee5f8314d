"""Mutants of the shipped configuration files, drawn by hypothesis.

A mutant is a shipped world, tree or scenario file with one to four edits of the kinds
a hurried person (or an attacker) makes: a deleted, duplicated or swapped line, a
value replaced by one of another type, a huge, negative, NaN or infinite number,
null, a broken placeholder, a misspelt name, an alias, a changed indentation, or a
few random bytes. Mutants are bytes: random bytes may make them non-UTF-8.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from hypothesis import strategies as st

from agr.worlds import paths

ROOT = Path(__file__).resolve().parents[2]

SEEDS: dict[str, Path] = {
    **{
        str(p.relative_to(paths.worlds_root())): p
        for p in sorted(paths.worlds_root().rglob("*.yaml"))
    },
    **{
        f"trees/{p.relative_to(paths.trees_root())}": p
        for p in sorted(paths.trees_root().rglob("*.yaml"))
    },
}
"""Every shipped world, tree and scenario file, by a short name."""

SPECIAL_VALUES = [
    "null",
    "~",
    ".nan",
    ".NaN",
    ".inf",
    "-.inf",
    "-1",
    "0",
    "-0.0",
    "1e308",
    "-1e308",
    "1e-320",
    "99999999999999999999999999",
    str(2**63),
    str(-(2**63) - 1),
    str(2**64),
    "true",
    "false",
    "[]",
    "{}",
    "[1, 2]",
    "[[1]]",
    "{a: 1}",
    "''",
    "x",
    "'{task.part'",
    "'{task.prat}'",
    "'{nothing}'",
    "!!str 1",
    "!!python/object:os.system x",
    "&anchor 1",
    "*anchor",
    "'" + "x" * 300 + "'",
    "/etc/passwd",
    "/dev/zero",
    "../../../etc/passwd",
    "2024-01-01",
    "0x10",
    "1_000",
    "+.5",
    "'\\u0000'",
    "|\n  block",
]
"""Values of every type and the edges of each (a mutation may use any of them)."""

_VALUE_LINE = re.compile(r"^(\s*(?:-\s+)?[A-Za-z_][\w ]*:\s+)(\S.*)$")
_NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?(?![\w.])")
_WORD = re.compile(r"[A-Za-z_]{4,}")


@dataclass(frozen=True)
class Edit:
    """One edit: its kind, the line it applies to (modulo the line count) and a payload."""

    kind: str
    line: int
    value: str = ""
    data: bytes = b""


values = st.one_of(
    st.sampled_from(SPECIAL_VALUES),
    st.integers(min_value=-(10**40), max_value=10**40).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(
        lambda f: (
            ".nan"
            if f != f
            else (".inf" if f == float("inf") else "-.inf" if f == float("-inf") else repr(f))
        )
    ),
)

edits = st.builds(
    Edit,
    kind=st.sampled_from(
        [
            "delete",
            "value",
            "value",
            "number",
            "duplicate",
            "swap",
            "indent",
            "dedent",
            "misspell",
            "bytes",
            "alias",
        ]
    ),
    line=st.integers(min_value=0, max_value=10_000),
    value=values,
    data=st.binary(min_size=1, max_size=6),
)


def apply(text: str, edit: Edit) -> bytes:
    """``text`` with one edit applied (as bytes)."""
    lines = text.split("\n")
    i = edit.line % max(1, len(lines))
    line = lines[i]
    if edit.kind == "delete":
        del lines[i]
    elif edit.kind == "value":
        m = _VALUE_LINE.match(line)
        lines[i] = f"{m.group(1)}{edit.value}" if m else f"{line} {edit.value}"
    elif edit.kind == "number":
        numbers = list(_NUMBER.finditer(line))
        if numbers:
            n = numbers[edit.line % len(numbers)]
            lines[i] = line[: n.start()] + edit.value + line[n.end() :]
        else:
            lines[i] = line + f" # {edit.value}"
    elif edit.kind == "duplicate":
        lines.insert(i, line)
    elif edit.kind == "swap":
        j = (i + 1) % len(lines)
        lines[i], lines[j] = lines[j], lines[i]
    elif edit.kind == "indent":
        lines[i] = "  " + line
    elif edit.kind == "dedent":
        lines[i] = line[2:] if line.startswith("  ") else line
    elif edit.kind == "misspell":
        words = list(_WORD.finditer(line))
        if words:
            w = words[edit.line % len(words)]
            k = w.start() + (edit.line // 7) % (w.end() - w.start())
            lines[i] = line[:k] + line[k + 1 :]
    elif edit.kind == "alias":
        lines[i] = line + " &anchor" if edit.line % 2 else line.replace(": ", ": *anchor ", 1)
    elif edit.kind == "bytes":
        raw = "\n".join(lines).encode("utf-8", "surrogateescape")
        k = (edit.line * 31) % max(1, len(raw))
        return raw[:k] + edit.data + raw[k:]
    return "\n".join(lines).encode("utf-8", "surrogateescape")


def mutate(text: str, chosen: list[Edit]) -> bytes:
    """Apply the edits in order (text again after each, bytes only at the end)."""
    out = text.encode("utf-8")
    for edit in chosen:
        out = apply(out.decode("utf-8", errors="surrogateescape"), edit)
    return out


mutations = st.lists(edits, min_size=1, max_size=4)
