"""Load YAML files that people edit by hand, keeping where every value came from.

Every configuration file of agr-assist (worlds, trees, scenarios) is read through
:func:`load_yaml`. The result, a :class:`Document`, holds plain Python data plus the
file, line and column of every mapping key and sequence item, so that a validator
deep inside a loader can still say *where* a bad value is and how to fix it.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

Path_ = tuple[str | int, ...]
"""A path into a document: mapping keys and sequence indices, outermost first."""

_Loader: type = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


@dataclass(frozen=True)
class Location:
    """A place in a source file (1-based line and column)."""

    file: str
    line: int
    column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


class ConfigError(Exception):
    """A problem in a file a person wrote: says where, which field, what, and a hint.

    Raised by every loader in the project instead of a traceback from deep inside;
    the command line prints ``str(error)`` and exits non-zero.
    """

    def __init__(
        self,
        message: str,
        *,
        location: Location | None = None,
        field: str | None = None,
        hint: str | None = None,
    ) -> None:
        self.message = message
        self.location = location
        self.field = field
        self.hint = hint
        super().__init__(str(self))

    def __str__(self) -> str:
        where = f"{self.location}: " if self.location else ""
        what = f"{self.field}: " if self.field else ""
        text = f"{where}{what}{self.message}"
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text


def format_path(path: Path_) -> str:
    """``('hotel', 'parts', 2, 'name')`` → ``hotel.parts[2].name``."""
    out = ""
    for item in path:
        if isinstance(item, int):
            out += f"[{item}]"
        else:
            out += f".{item}" if out else str(item)
    return out or "(document)"


def did_you_mean(word: str, choices: Iterable[str]) -> str | None:
    """A 'did you mean' hint for a misspelt name, or None when nothing is close."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


@dataclass
class Document:
    """Plain data loaded from YAML plus the location of each key and item."""

    data: Any
    file: str
    marks: dict[Path_, Location] = field(default_factory=dict)

    def location(self, path: Path_) -> Location | None:
        """The location of ``path``, or of its nearest ancestor that has one."""
        probe = tuple(path)
        while probe:
            if probe in self.marks:
                return self.marks[probe]
            probe = probe[:-1]
        return self.marks.get((), None)

    def error(self, path: Path_, message: str, hint: str | None = None) -> ConfigError:
        """A :class:`ConfigError` located at ``path`` (not raised: ``raise doc.error(...)``)."""
        return ConfigError(
            message, location=self.location(path), field=format_path(path), hint=hint
        )

    def sub(self, path: Path_) -> Document:
        """The document rooted at ``path`` (shares the marks, re-rooted)."""
        value: Any = self.data
        for key in path:
            value = value[key]
        n = len(path)
        marks = {p[n:]: loc for p, loc in self.marks.items() if p[:n] == tuple(path)}
        return Document(value, self.file, marks)


def _mark(file: str, node: yaml.Node) -> Location:
    return Location(file, node.start_mark.line + 1, node.start_mark.column + 1)


class _Converter:
    """Turns a composed YAML node tree into plain data, recording marks on the way."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.scalars = yaml.constructor.SafeConstructor()

    def __call__(self, node: yaml.Node, path: Path_, marks: dict[Path_, Location]) -> Any:
        file = self.file
        marks.setdefault(path, _mark(file, node))
        if isinstance(node, yaml.MappingNode):
            out: dict[Any, Any] = {}
            for key_node, value_node in node.value:
                key = self(key_node, (*path, "<key>"), {})
                if isinstance(key, list | dict):
                    raise ConfigError(
                        "a mapping key must be a plain value",
                        location=_mark(file, key_node),
                        field=format_path(path),
                    )
                key = str(key) if not isinstance(key, str) else key
                if key in out:
                    raise ConfigError(
                        f"duplicate key '{key}'",
                        location=_mark(file, key_node),
                        field=format_path((*path, key)),
                        hint="each key may appear once in a mapping; remove or rename one",
                    )
                marks[(*path, key)] = _mark(file, key_node)
                out[key] = self(value_node, (*path, key), marks)
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self(item, (*path, i), marks) for i, item in enumerate(node.value)]
        try:
            return self.scalars.construct_object(node)
        except yaml.YAMLError as exc:
            raise ConfigError(
                f"bad value: {exc}", location=_mark(file, node), field=format_path(path)
            ) from None


def parse_yaml(text: str, file: str = "<string>") -> Document:
    """Parse YAML text into a :class:`Document`; syntax errors become :class:`ConfigError`."""
    try:
        node = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        location = Location(file, mark.line + 1, mark.column + 1) if mark else None
        raise ConfigError(
            f"YAML syntax error: {exc.problem or exc}",
            location=location,
            hint="check the indentation and that every ':' is followed by a space",
        ) from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"YAML error: {exc}", location=Location(file, 1, 1)) from None
    if node is None:
        return Document({}, file, {(): Location(file, 1, 1)})
    marks: dict[Path_, Location] = {}
    data = _Converter(file)(node, (), marks)
    return Document(data, file, marks)


def load_yaml(path: str | Path) -> Document:
    """Read and parse a YAML file; a missing or unreadable file is a :class:`ConfigError`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(
            "file not found", location=Location(str(p), 1, 1), hint="check the path"
        ) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"cannot read file: {exc}", location=Location(str(p), 1, 1)) from None
    return parse_yaml(text, str(p))


def expect_keys(doc: Document, path: Path_, allowed: Sequence[str]) -> None:
    """Raise for the first key under ``path`` that is not in ``allowed``."""
    value = doc.sub(path).data if path else doc.data
    if not isinstance(value, dict):
        return
    for key in value:
        if key not in allowed:
            raise doc.error(
                (*path, key),
                f"unknown key '{key}'",
                did_you_mean(key, allowed) or f"allowed keys: {', '.join(allowed)}",
            )
