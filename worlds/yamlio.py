"""Load YAML files that people edit by hand, keeping where every value came from.

Every configuration file of agr-assist (worlds, trees, scenarios) is read through
:func:`load_yaml`. The result, a :class:`Document`, holds plain Python data plus the
file, line and column of every mapping key and sequence item, so that a validator
deep inside a loader can still say *where* a bad value is and how to fix it.

The reader is hardened against hostile files (:class:`ReadLimits`): only regular
files of at most 1 MiB of UTF-8 text are read (a folder, ``/dev/zero``, a FIFO or a
binary file is refused before or while reading, never waited on); the document is
composed from the parser's events with bounded nesting, alias uses and alias
expansion (an alias bomb is refused at the alias that overflows, in milliseconds,
without expanding it), recursive anchors are refused, values are bounded in length,
and only the plain-data tags are accepted. Each refusal is a :class:`ConfigError`
naming the file and line.
"""

from __future__ import annotations

import contextlib
import difflib
import os
import re
import stat
from collections.abc import Iterable, Iterator, Sequence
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


class CombinedConfigError(ConfigError):
    """Several problems found in one pass (every error of a file, or of several files).

    It is a :class:`ConfigError` (the first problem), so code that catches one still
    works; :attr:`errors` holds all of them, flattened, in the order they were found.
    """

    def __init__(self, errors: Sequence[ConfigError]) -> None:
        flat: list[ConfigError] = []
        for error in errors:
            flat.extend(each_error(error))
        if not flat:
            raise ValueError("CombinedConfigError needs at least one error")
        self.errors: list[ConfigError] = flat
        first = flat[0]
        super().__init__(first.message, location=first.location, field=first.field, hint=first.hint)

    def __str__(self) -> str:
        return "\n".join(ConfigError.__str__(e) for e in self.errors)


def each_error(error: ConfigError) -> list[ConfigError]:
    """The single problems a ConfigError stands for (itself, or those it combines)."""
    return list(error.errors) if isinstance(error, CombinedConfigError) else [error]


class Collector:
    """Gathers the CombinedConfigError of independent checks so a user sees all of them at once.

    ::

        found = Collector()
        for item in items:
            with found.check():
                validate(item)
        found.raise_any()      # nothing, the one error, or a CombinedConfigError
    """

    def __init__(self) -> None:
        self.errors: list[ConfigError] = []

    @contextlib.contextmanager
    def check(self) -> Iterator[None]:
        """Run the body; a ConfigError it raises is kept instead of propagated."""
        try:
            yield
        except ConfigError as exc:
            self.errors.append(exc)

    def raise_any(self) -> None:
        """Raise what was gathered: nothing, the one error, or a :class:`CombinedConfigError`."""
        if len(self.errors) == 1:
            raise self.errors[0]
        if self.errors:
            raise CombinedConfigError(self.errors)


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


def _event_location(file: str, mark: Any) -> Location:
    return (
        Location(file, mark.line + 1, mark.column + 1) if mark is not None else Location(file, 1, 1)
    )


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
                        f"duplicate key '{_clip(key)}'",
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
        except (yaml.YAMLError, ValueError, OverflowError) as exc:
            # ValueError: e.g. an integer of more digits than Python converts.
            raise ConfigError(
                f"bad value: {_clip(str(exc), 200)}",
                location=_mark(file, node),
                field=format_path(path),
            ) from None


def _clip(text: str, n: int = 60) -> str:
    """``text`` cut to ``n`` characters for an error message (a key may be huge)."""
    return text if len(text) <= n else text[: n - 1] + "…"


@dataclass(frozen=True)
class ReadLimits:
    """What one configuration file may hold; every reader of the project applies them.

    Shipped files are a few kB with no aliases; the limits are orders of magnitude
    above that and far below what would cost noticeable time or memory, so a hostile
    file (an alias bomb, a device, a huge scalar) is refused in milliseconds.
    """

    max_bytes: int = 1 << 20
    """Largest file read (1 MiB)."""
    max_depth: int = 64
    """Deepest nesting of mappings and sequences."""
    max_nodes: int = 20_000
    """Most values in a document, counting every use of an alias in full (the largest
    shipped file has about 1 500)."""
    max_aliases: int = 1_000
    """Most alias uses (``*name``) in a document."""
    max_scalar: int = 65_536
    """Longest single value, in characters."""


LIMITS = ReadLimits()

SAFE_TAGS = frozenset(
    f"tag:yaml.org,2002:{name}"
    for name in ("str", "int", "float", "bool", "null", "seq", "map", "timestamp", "merge")
)
"""Tags a file may name: plain data only (no Python objects, sets or binary blobs)."""

_SEQ_TAG = "tag:yaml.org,2002:seq"
_STR_TAG = "tag:yaml.org,2002:str"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_EXPONENT = re.compile(r"^[-+]?(?:\d+(?:\.\d*)?|\.\d+)[eE][-+]?\d+$")
_MAP_TAG = "tag:yaml.org,2002:map"


@dataclass
class _Open:
    """A mapping or sequence being composed."""

    start: Any
    tag: str
    flow: bool | None
    anchor: str | None
    mapping: bool
    items: list[yaml.Node] = field(default_factory=list)
    size: int = 1


class _Composer:
    """Builds the node graph from parser events, checking :class:`ReadLimits` as it goes.

    PyYAML's own composer expands nothing but lets aliases point anywhere, including
    into the node being built (a cycle the converter would recurse on forever), and it
    counts nothing: a 12-line file can stand for 10^10 values. Here every node knows
    its expanded size, so an alias that would push the document past the limit is
    refused at once, naming its line, without expanding anything.
    """

    def __init__(self, file: str, limits: ReadLimits) -> None:
        self.file = file
        self.limits = limits
        self.resolver = yaml.resolver.Resolver()
        self.anchors: dict[str, tuple[yaml.Node, int]] = {}
        self.aliases = 0
        self.stack: list[_Open] = []

    def fail(self, mark: Any, message: str, hint: str) -> ConfigError:
        return ConfigError(message, location=_event_location(self.file, mark), hint=hint)

    def _tag(self, event: Any, default: str) -> str:
        tag = event.tag
        if tag is None or tag == "!":
            return default
        if tag not in SAFE_TAGS:
            raise self.fail(
                event.start_mark,
                f"tag '{_clip(tag)}' is not allowed",
                "configuration files hold plain values, lists and mappings; remove the tag",
            )
        return str(tag)

    def _add(self, node: yaml.Node, size: int, mark: Any) -> yaml.Node | None:
        """Attach a finished node to its parent; return it when it is the document."""
        if not self.stack:
            return node
        self.stack[-1].items.append(node)
        self.stack[-1].size += size
        total = sum(frame.size for frame in self.stack)
        if total > self.limits.max_nodes:
            raise self.fail(
                mark,
                f"the document expands to more than {self.limits.max_nodes} values",
                "aliases (*name) repeat whole subtrees; write the values out or use fewer",
            )
        return None

    def _anchor(self, name: str | None, node: yaml.Node, size: int) -> None:
        if name is not None:
            self.anchors[name] = (node, size)

    def compose(self, events: Iterable[Any]) -> yaml.Node | None:
        root: yaml.Node | None = None
        documents = 0
        for event in events:
            if isinstance(event, yaml.DocumentStartEvent):
                documents += 1
                if documents > 1:
                    raise self.fail(
                        event.start_mark,
                        "more than one YAML document in the file",
                        "a configuration file is one document: remove the '---' line",
                    )
                continue
            done = self._event(event)
            if done is not None:
                root = done
        return root

    def _event(self, event: Any) -> yaml.Node | None:
        if isinstance(event, yaml.ScalarEvent):
            return self._scalar(event)
        if isinstance(event, yaml.SequenceStartEvent | yaml.MappingStartEvent):
            self._start(event, isinstance(event, yaml.MappingStartEvent))
            return None
        if isinstance(event, yaml.SequenceEndEvent | yaml.MappingEndEvent):
            return self._end(event)
        if isinstance(event, yaml.AliasEvent):
            return self._alias(event)
        return None

    def _scalar(self, event: Any) -> yaml.Node | None:
        limits = self.limits
        if len(event.value) > limits.max_scalar:
            raise self.fail(
                event.start_mark,
                f"a value of {len(event.value)} characters (the limit is {limits.max_scalar})",
                "keep single values short; long data belongs in its own file",
            )
        if event.tag is None or event.tag == "!":
            tag = self.resolver.resolve(  # type: ignore[no-untyped-call]
                yaml.ScalarNode, event.value, event.implicit
            )
            if tag == _STR_TAG and not event.style and _EXPONENT.match(event.value):
                tag = _FLOAT_TAG  # YAML 1.2 reads 1e-3 as a number; PyYAML's 1.1 did not
        else:
            tag = self._tag(event, "")
        node = yaml.ScalarNode(tag, event.value, event.start_mark, event.end_mark, event.style)
        self._anchor(event.anchor, node, 1)
        return self._add(node, 1, event.start_mark)

    def _start(self, event: Any, mapping: bool) -> None:
        limits = self.limits
        if len(self.stack) >= limits.max_depth:
            raise self.fail(
                event.start_mark,
                f"nesting deeper than {limits.max_depth} levels",
                "flatten the structure",
            )
        tag = self._tag(event, _MAP_TAG if mapping else _SEQ_TAG)
        self.stack.append(_Open(event.start_mark, tag, event.flow_style, event.anchor, mapping))
        if event.anchor is not None:
            self.anchors.pop(event.anchor, None)  # in progress: an alias to it is a cycle

    def _end(self, event: Any) -> yaml.Node | None:
        frame = self.stack.pop()
        if frame.mapping:
            pairs = list(zip(frame.items[0::2], frame.items[1::2], strict=True))
            node: yaml.Node = yaml.MappingNode(
                frame.tag, pairs, frame.start, event.end_mark, frame.flow
            )
        else:
            node = yaml.SequenceNode(
                frame.tag, frame.items, frame.start, event.end_mark, frame.flow
            )
        self._anchor(frame.anchor, node, frame.size)
        return self._add(node, frame.size, frame.start)

    def _alias(self, event: Any) -> yaml.Node | None:
        limits = self.limits
        name = str(event.anchor)
        self.aliases += 1
        if self.aliases > limits.max_aliases:
            raise self.fail(
                event.start_mark,
                f"more than {limits.max_aliases} aliases",
                "write the values out instead of repeating them with *name",
            )
        if name not in self.anchors:
            if any(frame.anchor == name for frame in self.stack):
                raise self.fail(
                    event.start_mark,
                    f"alias '*{_clip(name)}' refers to the value that contains it",
                    "a recursive structure cannot be configuration; remove the alias",
                )
            raise self.fail(
                event.start_mark,
                f"unknown alias '*{_clip(name)}'",
                "define the anchor '&name' before using '*name'",
            )
        target, size = self.anchors[name]
        return self._add(target, size, event.start_mark)


def parse_yaml(text: str, file: str = "<string>", limits: ReadLimits = LIMITS) -> Document:
    """Parse YAML text into a :class:`Document`; every problem becomes a :class:`ConfigError`.

    Syntax errors, unsafe tags and every limit of :class:`ReadLimits` (nesting, alias
    use and expansion, value length) are reported with the file and line.
    """
    try:
        node = _Composer(file, limits).compose(yaml.parse(text, Loader=_Loader))
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        location = _event_location(file, mark)
        raise ConfigError(
            f"YAML syntax error: {_clip(str(exc.problem or exc), 200)}",
            location=location,
            hint="check the indentation and that every ':' is followed by a space",
        ) from None
    except yaml.YAMLError as exc:
        raise ConfigError(
            f"YAML error: {_clip(str(exc), 200)}", location=Location(file, 1, 1)
        ) from None
    if node is None:
        return Document({}, file, {(): Location(file, 1, 1)})
    marks: dict[Path_, Location] = {}
    data = _Converter(file)(node, (), marks)
    return Document(data, file, marks)


def read_text(path: str | Path, limits: ReadLimits = LIMITS) -> str:
    """The text of a configuration file, refusing what is not a small UTF-8 text file.

    A folder, a device (``/dev/zero``), a FIFO or a socket is refused before it is
    opened (opening a FIFO would wait for a writer); at most ``limits.max_bytes`` + 1
    bytes are ever read, so a huge file or one whose size the system does not know
    (``/proc``) costs nothing; NUL bytes or invalid UTF-8 mean a binary file.
    """
    p = Path(path)
    where = Location(str(p), 1, 1)
    try:
        info = os.stat(p)
    except FileNotFoundError:
        raise ConfigError("file not found", location=where, hint="check the path") from None
    except OSError as exc:
        raise ConfigError(
            f"cannot read file: {exc.strerror or exc}", location=where, hint="check the path"
        ) from None
    if stat.S_ISDIR(info.st_mode):
        raise ConfigError("is a folder, not a file", location=where, hint="name a YAML file")
    if not stat.S_ISREG(info.st_mode):
        raise ConfigError(
            "is not a regular file (a device, FIFO or socket)",
            location=where,
            hint="name a YAML file",
        )
    too_big = ConfigError(
        f"file is larger than the limit of {limits.max_bytes} bytes",
        location=where,
        hint="configuration files are small text files; check that this is the right file",
    )
    if info.st_size > limits.max_bytes:
        raise too_big
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
        with os.fdopen(fd, "rb") as handle:
            if not stat.S_ISREG(os.fstat(handle.fileno()).st_mode):  # swapped since the stat
                raise ConfigError("is not a regular file", location=where, hint="name a YAML file")
            data = handle.read(limits.max_bytes + 1)
    except OSError as exc:
        raise ConfigError(f"cannot read file: {exc.strerror or exc}", location=where) from None
    if len(data) > limits.max_bytes:
        raise too_big
    nul = data.find(b"\0")
    if nul >= 0:
        raise ConfigError(
            "binary file (it contains NUL bytes)",
            location=Location(str(p), data.count(b"\n", 0, nul) + 1, 1),
            hint="name a YAML text file",
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ConfigError(
            f"not UTF-8 text (byte {data[exc.start]:#04x} at offset {exc.start})",
            location=Location(str(p), line, 1),
            hint="save the file as UTF-8 text",
        ) from None


def load_yaml(path: str | Path, limits: ReadLimits = LIMITS) -> Document:
    """Read and parse a YAML file within ``limits`` (every problem is a :class:`ConfigError`)."""
    return parse_yaml(read_text(path, limits), str(path), limits)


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
