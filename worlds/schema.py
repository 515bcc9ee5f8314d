"""Declarative schemas for hand-written YAML, from plain dataclasses.

A file format is declared once, as frozen dataclasses whose fields carry their
documentation and bounds (:func:`spec`). From that one declaration come both the
loader (:func:`build`, which checks unknown keys, missing fields, types and bounds and
reports file, line, field and a hint) and the JSON Schema that editors use
(:func:`json_schema`). Cross-field rules go in a ``check(self, doc, path)`` method.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import types
import typing
from collections.abc import Iterable
from typing import Any, Literal, TypeVar, Union, get_args, get_origin, get_type_hints

from . import limits
from .yamlio import Collector, ConfigError, Document, Path_, did_you_mean

T = TypeVar("T")

_MISSING = dataclasses.MISSING


def spec(
    doc: str,
    *,
    default: Any = _MISSING,
    default_factory: Any = _MISSING,
    ge: float | None = None,
    le: float | None = None,
    gt: float | None = None,
    lt: float | None = None,
    min_items: int | None = None,
    max_items: int | None = None,
    key: str | None = None,
    limit: str | None = None,
) -> Any:
    """A dataclass field with documentation and bounds (``key`` renames it in YAML).

    ``limit`` names a range of the planning core (:mod:`agr.worlds.limits`): the field is
    checked against the core's own bounds instead of bounds written here.
    """
    meta = {
        "limit": limit,
        "doc": doc,
        "ge": ge,
        "le": le,
        "gt": gt,
        "lt": lt,
        "min_items": min_items,
        "max_items": max_items,
        "key": key,
    }
    if default_factory is not _MISSING:
        return dataclasses.field(default_factory=default_factory, metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def yaml_key(f: dataclasses.Field[Any]) -> str:
    """The key a field has in YAML (its name unless ``spec(key=...)`` renamed it)."""
    key = f.metadata.get("key")
    return key if isinstance(key, str) else f.name


def _type_name(tp: Any) -> str:
    origin = get_origin(tp)
    if tp is float:
        return "a number"
    if tp is int:
        return "an integer"
    if tp is str:
        return "a string"
    if tp is bool:
        return "true or false"
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in get_args(tp))
    if origin in (list, tuple):
        return "a list"
    if origin is dict or dataclasses.is_dataclass(tp):
        return "a mapping"
    if origin in (Union, types.UnionType):
        return " or ".join(_type_name(a) for a in get_args(tp) if a is not type(None))
    return getattr(tp, "__name__", str(tp))


def _describe(value: Any) -> str:
    if isinstance(value, bool):
        return f"the boolean {value!s}".lower()
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    if value is None:
        return "nothing (null)"
    return f"{type(value).__name__} {value!r}"


def bounds_of(meta: Any) -> dict[str, float]:
    """The bounds of a field (``ge``, ``gt``, ``le``, ``lt``), from ``spec`` or its limit."""
    if not meta:
        return {}
    out = {k: meta[k] for k in ("ge", "gt", "le", "lt") if meta.get(k) is not None}
    name = meta.get("limit")
    found = limits.limit(name) if isinstance(name, str) else None
    if found is not None:
        out["gt" if found.lo_open else "ge"] = found.lo
        out["lt" if found.hi_open else "le"] = found.hi
    return out


def _check_bounds(doc: Document, path: Path_, value: float, meta: Any) -> None:
    if meta is None:
        return
    bounds = bounds_of(meta)
    rules = [("ge", "at least"), ("gt", "greater than"), ("le", "at most"), ("lt", "less than")]
    for name, words in rules:
        bound = bounds.get(name)
        if bound is None:
            continue
        bad = {
            "ge": value < bound,
            "gt": value <= bound,
            "le": value > bound,
            "lt": value >= bound,
        }[name]
        if bad:
            raise doc.error(path, f"must be {words} {bound}, got {value}", meta.get("doc"))


def _item_meta(meta: Any) -> Any:
    """The bounds that apply to the items of a list or mapping (not its length)."""
    if not meta:
        return meta
    return {k: v for k, v in meta.items() if k not in ("min_items", "max_items")}


def _convert(doc: Document, path: Path_, value: Any, tp: Any, meta: Any = None) -> Any:
    origin = get_origin(tp)
    hint = meta.get("doc") if meta else None
    if origin in (Union, types.UnionType):
        options = get_args(tp)
        if value is None and type(None) in options:
            return None
        errors: list[ConfigError] = []
        for option in options:
            if option is type(None):
                continue
            try:
                return _convert(doc, path, value, option, meta)
            except ConfigError as exc:
                errors.append(exc)
        if len(errors) == 1:
            raise errors[0]
        raise doc.error(path, f"expected {_type_name(tp)}, got {_describe(value)}", hint)
    if tp is Any:
        return value
    if dataclasses.is_dataclass(tp):
        return _build_dataclass(doc, path, value, typing.cast(type, tp))
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            suggestion = did_you_mean(str(value), [str(c) for c in choices])
            raise doc.error(
                path,
                f"expected one of {', '.join(map(repr, choices))}, got {value!r}",
                suggestion or hint,
            )
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise doc.error(path, f"expected true or false, got {_describe(value)}", hint)
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise doc.error(path, f"expected an integer, got {_describe(value)}", hint)
        _check_bounds(doc, path, value, meta)
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise doc.error(path, f"expected a number, got {_describe(value)}", hint)
        if not math.isfinite(float(value)):
            raise doc.error(path, f"expected a finite number, got {value}", hint)
        _check_bounds(doc, path, float(value), meta)
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise doc.error(path, f"expected a string, got {_describe(value)}", hint)
        return value
    if origin in (list, tuple):
        if not isinstance(value, list):
            raise doc.error(path, f"expected a list, got {_describe(value)}", hint)
        args = get_args(tp)
        if origin is tuple and args and args[-1] is not Ellipsis:
            if len(value) != len(args):
                raise doc.error(
                    path, f"expected a list of {len(args)} items, got {len(value)}", hint
                )
            return tuple(
                _convert(doc, (*path, i), v, a, _item_meta(meta))
                for i, (v, a) in enumerate(zip(value, args, strict=True))
            )
        item_type = args[0] if args else Any
        if meta:
            lo, hi = meta.get("min_items"), meta.get("max_items")
            if lo is not None and len(value) < lo:
                raise doc.error(path, f"needs at least {lo} item(s), got {len(value)}", hint)
            if hi is not None and len(value) > hi:
                raise doc.error(path, f"allows at most {hi} item(s), got {len(value)}", hint)
        inner = _item_meta(meta)
        items: list[Any] = []
        found = Collector()
        for i, v in enumerate(value):
            with found.check():
                items.append(_convert(doc, (*path, i), v, item_type, inner))
        found.raise_any()
        return tuple(items) if origin is tuple else items
    if origin is dict:
        if not isinstance(value, dict):
            raise doc.error(path, f"expected a mapping, got {_describe(value)}", hint)
        _, value_type = get_args(tp) or (str, Any)
        if meta:
            lo = meta.get("min_items")
            if lo is not None and len(value) < lo:
                raise doc.error(path, f"needs at least {lo} entr(ies), got {len(value)}", hint)
        inner = _item_meta(meta)
        out: dict[Any, Any] = {}
        found = Collector()
        for k, v in value.items():
            with found.check():
                out[k] = _convert(doc, (*path, k), v, value_type, inner)
        found.raise_any()
        return out
    raise TypeError(f"schema type {tp!r} is not supported")  # a bug in a declaration


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    """The resolved field types of a schema class (resolving costs ~0.3 ms a call)."""
    return get_type_hints(cls)


def _build_dataclass(doc: Document, path: Path_, value: Any, cls: type) -> Any:
    if not isinstance(value, dict):
        raise doc.error(path, f"expected a mapping, got {_describe(value)}")
    hints = _hints(cls)
    by_key = {yaml_key(f): f for f in dataclasses.fields(cls) if f.init}
    found = Collector()  # every bad field of the mapping, not just the first
    for key in value:
        if key not in by_key:
            found.errors.append(
                doc.error(
                    (*path, key),
                    f"unknown key '{key}'",
                    _unknown_key_hint(key, by_key),
                )
            )
    kwargs: dict[str, Any] = {}
    for key, f in by_key.items():
        required = f.default is _MISSING and f.default_factory is _MISSING
        if key not in value:
            if required:
                found.errors.append(
                    doc.error(
                        path,
                        f"missing required field '{key}'",
                        f.metadata.get("doc") or f"add '{key}: ...'",
                    )
                )
            continue
        with found.check():
            kwargs[f.name] = _convert(doc, (*path, key), value[key], hints[f.name], f.metadata)
    found.raise_any()
    obj = cls(**kwargs)
    check = getattr(obj, "check", None)
    if callable(check):
        check(doc, path)
    return obj


def _unknown_key_hint(key: str, allowed: Iterable[str]) -> str:
    names = list(allowed)
    return did_you_mean(key, names) or f"allowed keys: {', '.join(names)}"


def build(cls: type[T], doc: Document, path: Path_ = ()) -> T:
    """Validate the data at ``path`` of ``doc`` against ``cls`` and build an instance."""
    value: Any = doc.data
    for key in path:
        value = value[key]
    return typing.cast(T, _build_dataclass(doc, path, value, cls))


def _schema_of(tp: Any, meta: Any, defs: dict[str, Any]) -> dict[str, Any]:
    origin = get_origin(tp)
    out: dict[str, Any]
    if origin in (Union, types.UnionType):
        out = {"anyOf": [_schema_of(a, None, defs) for a in get_args(tp)]}
    elif tp is type(None):
        out = {"type": "null"}
    elif tp is Any:
        out = {}
    elif dataclasses.is_dataclass(tp):
        name = typing.cast(type, tp).__name__
        if name not in defs:
            defs[name] = {}  # placeholder against recursion
            defs[name] = _object_schema(typing.cast(type, tp), defs)
        out = {"$ref": f"#/$defs/{name}"}
    elif origin is Literal:
        out = {"enum": list(get_args(tp))}
    elif tp is bool:
        out = {"type": "boolean"}
    elif tp is int:
        out = {"type": "integer"}
    elif tp is float:
        out = {"type": "number"}
    elif tp is str:
        out = {"type": "string"}
    elif origin in (list, tuple):
        args = get_args(tp)
        if origin is tuple and args and args[-1] is not Ellipsis:
            out = {
                "type": "array",
                "prefixItems": [_schema_of(a, None, defs) for a in args],
                "minItems": len(args),
                "maxItems": len(args),
            }
        else:
            out = {"type": "array", "items": _schema_of(args[0] if args else Any, None, defs)}
    elif origin is dict:
        args = get_args(tp)
        out = {
            "type": "object",
            "additionalProperties": _schema_of(args[1] if args else Any, None, defs),
        }
    else:
        raise TypeError(f"schema type {tp!r} is not supported")
    if meta:
        mapping = {
            "ge": "minimum",
            "le": "maximum",
            "gt": "exclusiveMinimum",
            "lt": "exclusiveMaximum",
        }
        for name, bound in bounds_of(meta).items():
            if out.get("type") in ("number", "integer"):
                out[mapping[name]] = bound
        if meta.get("min_items") is not None and out.get("type") == "array":
            out["minItems"] = meta["min_items"]
        if meta.get("doc"):
            out["description"] = meta["doc"]
    return out


def _object_schema(cls: type, defs: dict[str, Any]) -> dict[str, Any]:
    hints = get_type_hints(cls)
    props: dict[str, Any] = {}
    required: list[str] = []
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        key = yaml_key(f)
        props[key] = _schema_of(hints[f.name], f.metadata, defs)
        if f.default is not _MISSING and not callable(f.default):
            default = f.default
            if isinstance(default, tuple):
                default = list(default)
            if default is None or isinstance(default, int | float | str | bool | list):
                props[key]["default"] = default
        if f.default is _MISSING and f.default_factory is _MISSING:
            required.append(key)
    out: dict[str, Any] = {"type": "object", "properties": props, "additionalProperties": False}
    if cls.__doc__:
        out["description"] = cls.__doc__.strip().splitlines()[0]
    if required:
        out["required"] = required
    return out


def json_schema(cls: type, title: str) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of files declared by ``cls``."""
    defs: dict[str, Any] = {}
    root = _object_schema(cls, defs)
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": title,
        **root,
        "$defs": defs,
    }
