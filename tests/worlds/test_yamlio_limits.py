"""Hostile YAML: every limit of the shared reader answers with file, line and a hint."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from agr.worlds.yamlio import ConfigError, ReadLimits, load_yaml, parse_yaml


def _bomb(levels: int = 10) -> str:
    lines = ["a0: &a0 [" + ", ".join(["x"] * 10) + "]"]
    for i in range(1, levels):
        lines.append(f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 10) + "]")
    return "\n".join(lines) + "\n"


def test_alias_bomb_is_refused_at_the_alias_that_overflows() -> None:
    with pytest.raises(ConfigError, match="expands to more than 20000 values") as info:
        parse_yaml(_bomb(), "bomb.yaml")
    loc = info.value.location
    assert loc is not None and loc.file == "bomb.yaml" and loc.line == 5
    assert info.value.hint and "alias" in info.value.hint


def test_billion_laughs_is_refused() -> None:
    text = 'a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]\n'
    for prev, name in zip("abcdefgh", "bcdefghi", strict=True):
        text += f"{name}: &{name} [" + ",".join([f"*{prev}"] * 9) + "]\n"
    assert len(text.encode()) < 700
    with pytest.raises(ConfigError, match="expands to more than"):
        parse_yaml(text, "lol.yaml")


def test_small_alias_use_still_works() -> None:
    doc = parse_yaml("base: &b {x: 1}\nother: *b\n", "f.yaml")
    assert doc.data == {"base": {"x": 1}, "other": {"x": 1}}


@pytest.mark.parametrize("text", ["a: &a\n  - *a\n", "a: &a [*a]\n", "a: &a {b: *a}\n"])
def test_recursive_anchor_is_an_error_not_a_recursion(text: str) -> None:
    with pytest.raises(ConfigError, match="refers to the value that contains it") as info:
        parse_yaml(text, "rec.yaml")
    assert info.value.location is not None and info.value.location.file == "rec.yaml"


def test_unknown_alias() -> None:
    with pytest.raises(ConfigError, match="alias"):
        parse_yaml("a: *nothing\n", "f.yaml")


def test_alias_count_limit() -> None:
    text = "a: &a 1\nb: [" + ", ".join(["*a"] * 20) + "]\n"
    with pytest.raises(ConfigError, match="more than 10 aliases") as info:
        parse_yaml(text, "f.yaml", ReadLimits(max_aliases=10))
    assert info.value.location is not None and info.value.location.line == 2


def test_nesting_depth_limit() -> None:
    with pytest.raises(ConfigError, match="nesting deeper than 64") as info:
        parse_yaml("a: " + "[" * 100 + "]" * 100 + "\n", "deep.yaml")
    assert info.value.location is not None and info.value.location.line == 1


def test_long_scalar_limit() -> None:
    with pytest.raises(ConfigError, match="characters"):
        parse_yaml("a: " + "x" * 70_000 + "\n", "f.yaml")


def test_huge_integer_is_a_config_error() -> None:
    # Python refuses to convert ints of more than 4300 digits: that must not escape.
    with pytest.raises(ConfigError, match="bad value"):
        parse_yaml("seed: " + "9" * 5000 + "\n", "f.yaml")


@pytest.mark.parametrize(
    "tag", ["!!python/object:os.system", "!!python/name:os.system", "!!binary", "!custom", "!!set"]
)
def test_only_safe_tags(tag: str) -> None:
    with pytest.raises(ConfigError, match="is not allowed") as info:
        parse_yaml(f"a: {tag} x\n", "f.yaml")
    assert info.value.location is not None and info.value.location.line == 1


def test_explicit_plain_tags_are_fine() -> None:
    assert parse_yaml("a: !!str 1\nb: !!int '2'\n").data == {"a": "1", "b": 2}


def test_two_documents_are_refused() -> None:
    with pytest.raises(ConfigError, match="more than one YAML document"):
        parse_yaml("a: 1\n---\nb: 2\n", "f.yaml")


def test_directory_device_and_fifo_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="is a folder"):
        load_yaml(tmp_path)
    with pytest.raises(ConfigError, match="not a regular file"):
        load_yaml("/dev/zero")
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    with pytest.raises(ConfigError, match="not a regular file"):  # and no hang on open
        load_yaml(fifo)


def test_over_size_file_is_refused_before_reading(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    with big.open("wb") as f:
        f.truncate(50 * (1 << 20))  # sparse: 50 MB long, nothing written
    with pytest.raises(ConfigError, match="larger than the limit") as info:
        load_yaml(big)
    assert info.value.location is not None and info.value.location.file == str(big)


def test_binary_and_non_utf8_files(tmp_path: Path) -> None:
    nul = tmp_path / "nul.yaml"
    nul.write_bytes(b"a: 1\nb: \x00\x01\n")
    with pytest.raises(ConfigError, match="binary file") as info:
        load_yaml(nul)
    assert info.value.location is not None and info.value.location.line == 2
    latin = tmp_path / "latin.yaml"
    latin.write_bytes(b"a: caf\xe9\n")
    with pytest.raises(ConfigError, match="not UTF-8"):
        load_yaml(latin)


def test_proc_file_of_unknown_size_is_bounded() -> None:
    # /proc files report size 0; the reader still reads at most the limit.
    with pytest.raises(ConfigError):
        load_yaml("/proc/self/environ", ReadLimits(max_bytes=8))


def test_too_long_name_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read file"):
        load_yaml(tmp_path / ("x" * 300 + ".yaml"))


def test_exponent_numbers_are_numbers() -> None:
    # YAML 1.2 reads 1e-3 as a number; PyYAML (YAML 1.1) made it the string '1e-3'.
    doc = parse_yaml("a: 1e-3\nb: -2E5\nc: '1e3'\nd: 1e999\n")
    assert doc.data == {"a": 0.001, "b": -200000.0, "c": "1e3", "d": float("inf")}
