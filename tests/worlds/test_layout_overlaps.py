"""The vectorised overlap test agrees with the pairwise one it speeds up."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from agr.worlds.geometry import Obstacle2D
from agr.worlds.layout import overlap, overlaps_any

coordinate = st.floats(-2.0, 2.0)
size = st.floats(0.05, 1.5)
yaw = st.floats(-math.pi, math.pi)
rect = st.tuples(coordinate, coordinate, size, size, yaw)


@settings(max_examples=200, deadline=None)
@given(st.lists(rect, min_size=1, max_size=12), st.lists(rect, min_size=1, max_size=6))
def test_each_row_overlaps_exactly_when_some_pairwise_test_says_so(
    rows: list[tuple[float, ...]], others: list[tuple[float, ...]]
) -> None:
    obstacles = [Obstacle2D(f"o{i}", *o) for i, o in enumerate(others)]
    got = overlaps_any(np.array(rows), obstacles)
    want = [any(overlap(Obstacle2D("r", *r), o) for o in obstacles) for r in rows]
    assert got.tolist() == want


def test_touching_rectangles_do_not_overlap_and_nothing_overlaps_no_obstacle() -> None:
    wall = Obstacle2D("wall", 1.0, 0.0, 1.0, 1.0)
    rows = np.array([(0.0, 0.0, 1.0, 1.0, 0.0), (0.1, 0.0, 1.0, 1.0, 0.0)])
    assert overlaps_any(rows, [wall]).tolist() == [False, True]
    assert overlaps_any(rows, []).tolist() == [False, False]
