"""Which closed polygons hold a point of an obstacle: the test a footprint needs beside its edges.

A body's outline can be clear of every obstacle while an obstacle lies wholly inside it (a small
box under a large robot). Every obstacle primitive has a point of its own (a box's or a disc's
centre, a polygon edge's first vertex): a primitive inside a polygon without meeting its outline
has all its points inside, that one too. So "an obstacle meets the closed polygon" is "an
outline edge meets it (the checker's exact segment clearance) or one of these points lies in
it" (this module).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .world import World
from .._types import BoolArray, FloatArray


def piece_points(world: World) -> FloatArray:
    """One point of every primitive of ``world`` (boxes' and discs' centres, edges' first
    vertices), shape (P, 2)."""
    boxes = np.asarray(world.boxes, dtype=float).reshape(-1, 4)
    discs = np.asarray(world.discs, dtype=float).reshape(-1, 3)
    edges = np.asarray(world.edges, dtype=float).reshape(-1, 4)
    return np.vstack([0.5 * (boxes[:, :2] + boxes[:, 2:]), discs[:, :2], edges[:, :2]])


def polygons_hold_points(polygons: FloatArray, points: FloatArray, tree: Any) -> BoolArray:
    """Does each closed polygon ``polygons[k]`` (shape (K, m, 2), any orientation, simple or
    not: the even-odd rule) hold one of ``points``? ``tree`` is a ``scipy.spatial.cKDTree`` of
    ``points`` (the broad phase: each polygon's bounding circle). Points on an edge count as
    inside only through the edges' own test (the caller's segment clearance), so the rule here
    may take them either way."""
    polys = np.asarray(polygons, dtype=float)
    k_n = polys.shape[0]
    out = np.zeros(k_n, dtype=bool)
    if k_n == 0 or points.shape[0] == 0:
        return out
    lo, hi = polys.min(axis=1), polys.max(axis=1)
    centre, radius = 0.5 * (lo + hi), 0.5 * np.hypot(*(hi - lo).T) * (1.0 + 1e-12) + 1e-300
    near = tree.query_ball_point(centre, radius)
    sizes = np.fromiter((len(n) for n in near), dtype=np.int64, count=k_n)
    if not sizes.any():
        return out
    which = np.repeat(np.arange(k_n), sizes)
    pts = points[np.concatenate([np.asarray(n, dtype=np.int64) for n in near if n])]
    a = polys[which]  # (Q, m, 2): each candidate pair's polygon
    b = np.roll(a, -1, axis=1)
    x, y = pts[:, None, 0], pts[:, None, 1]
    crosses = (a[..., 1] > y) != (b[..., 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        at = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    odd = (crosses & (x < at)).sum(axis=1) % 2 == 1
    np.logical_or.at(out, which, odd)
    return out
