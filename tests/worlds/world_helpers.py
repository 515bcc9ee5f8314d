"""Helpers of the world tests: the shipped world files and edited copies of them."""

from __future__ import annotations

from pathlib import Path

from agr.worlds.loader import parse_world
from agr.worlds.world import World

WORLDS = Path(__file__).resolve().parents[2] / "worlds"
WORKSHOP = WORLDS / "workshop.yaml"
SMALL = WORLDS / "small_hotel.yaml"


def edited(text: str, edits: list[tuple[str, str]]) -> str:
    """``text`` with each ``old`` (which must occur exactly once) replaced by ``new``."""
    for old, new in edits:
        assert text.count(old) == 1, f"edit target {old!r} occurs {text.count(old)} times"
        text = text.replace(old, new)
    return text


def workshop_variant(*edits: tuple[str, str]) -> World:
    """The shipped workshop world with textual edits applied."""
    return parse_world(edited(WORKSHOP.read_text(), list(edits)), "workshop-variant.yaml")
