"""Axis-aligned boxes, rows ``x0, y0, x1, y1``: scalar kernels and their numpy references.

The numpy functions answer all (point, box) pairs at once and are the
reference the compiled kernels are tested against (same formulas).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit
from .edge import point_segment_distance as _point_segment_distance
from .._types import BoolArray, FloatArray



# -- numpy references --------------------------------------------------------
def point_rect_distance(points: FloatArray, rects: FloatArray) -> FloatArray:
    """Euclidean distance from each point to each closed rectangle (0 inside), shape (N, M).

    Examples
    --------
    >>> point_rect_distance(np.array([[2.0, 0.5]]), np.array([[0, 0, 1, 1.0]]))
    array([[1.]])
    """
    x = points[:, 0:1]
    y = points[:, 1:2]
    dx = np.maximum(np.maximum(rects[None, :, 0] - x, x - rects[None, :, 2]), 0.0)
    dy = np.maximum(np.maximum(rects[None, :, 1] - y, y - rects[None, :, 3]), 0.0)
    return np.hypot(dx, dy)


def point_rect_penetration(points: FloatArray, rects: FloatArray) -> FloatArray:
    """Depth of each point inside each rectangle: distance to its nearest edge, 0 outside, (N, M).

    The per-point term of the paper's eq. (7).
    """
    x = points[:, 0:1]
    y = points[:, 1:2]
    depth = np.minimum(
        np.minimum(x - rects[None, :, 0], rects[None, :, 2] - x),
        np.minimum(y - rects[None, :, 1], rects[None, :, 3] - y),
    )
    return np.maximum(depth, 0.0)


def segment_rect_intersects(a: FloatArray, b: FloatArray, rects: FloatArray) -> BoolArray:
    """Does segment ``a[i] b[i]`` meet closed rectangle ``rects[j]``? Exact (Liang-Barsky), (N, M)."""
    d = b - a
    t0 = np.zeros((a.shape[0], rects.shape[0]))
    t1 = np.ones_like(t0)
    ok = np.ones(t0.shape, dtype=bool)
    for axis in (0, 1):
        p = d[:, axis : axis + 1]
        lo = rects[None, :, axis] - a[:, axis : axis + 1]
        hi = rects[None, :, axis + 2] - a[:, axis : axis + 1]
        parallel = p == 0.0
        ok &= ~parallel | ((lo <= 0.0) & (hi >= 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            ta = np.where(parallel, -np.inf, lo / p)
            tb = np.where(parallel, np.inf, hi / p)
        t0 = np.maximum(t0, np.minimum(ta, tb))
        t1 = np.minimum(t1, np.maximum(ta, tb))
    return ok & (t0 <= t1)


# -- compiled scalar kernels -------------------------------------------------
@jit
def point_distance(x: float, y: float, boxes: FloatArray, i: int) -> float:
    """Distance from (x, y) to closed box ``i`` (0 inside)."""
    dx = max(max(boxes[i, 0] - x, x - boxes[i, 2]), 0.0)
    dy = max(max(boxes[i, 1] - y, y - boxes[i, 3]), 0.0)
    return math.hypot(dx, dy)


@jit
def signed_distance(x: float, y: float, boxes: FloatArray, i: int) -> tuple[float, float, float]:
    """Signed distance to box ``i`` (negative inside: minus the distance to the nearest side) and its gradient."""
    lo_x = boxes[i, 0] - x
    hi_x = x - boxes[i, 2]
    lo_y = boxes[i, 1] - y
    hi_y = y - boxes[i, 3]
    ex = max(lo_x, hi_x)
    ey = max(lo_y, hi_y)
    sx = -1.0 if lo_x > hi_x else 1.0
    sy = -1.0 if lo_y > hi_y else 1.0
    if ex > 0.0 or ey > 0.0:
        ox = max(ex, 0.0)
        oy = max(ey, 0.0)
        d = math.hypot(ox, oy)
        return d, sx * ox / d, sy * oy / d
    if ex >= ey:
        return ex, sx, 0.0
    return ey, 0.0, sy


@jit
def _clip_slab(p: float, lo: float, hi: float, t0: float, t1: float) -> tuple[float, float]:
    """One axis of Liang-Barsky: narrow ``[t0, t1]`` to where ``lo <= p t <= hi``; empty as (1, 0)."""
    if p == 0.0:
        if lo <= 0.0 and hi >= 0.0:
            return t0, t1
        return 1.0, 0.0
    ta = lo / p
    tb = hi / p
    return max(t0, min(ta, tb)), min(t1, max(ta, tb))


@jit
def segment_hits(ax: float, ay: float, bx: float, by: float, boxes: FloatArray, i: int) -> bool:
    """Does segment ``ab`` meet closed box ``i``? Exact (Liang-Barsky)."""
    t0, t1 = _clip_slab(bx - ax, boxes[i, 0] - ax, boxes[i, 2] - ax, 0.0, 1.0)
    t0, t1 = _clip_slab(by - ay, boxes[i, 1] - ay, boxes[i, 3] - ay, t0, t1)
    return t0 <= t1


@jit
def segment_distance(ax: float, ay: float, bx: float, by: float, boxes: FloatArray, i: int) -> float:
    """Exact distance between segment ``ab`` and box ``i``: 0 when they meet, else reached at a
    segment end or a box corner (two disjoint convex sets)."""
    if segment_hits(ax, ay, bx, by, boxes, i):
        return 0.0
    x0, y0, x1, y1 = boxes[i, 0], boxes[i, 1], boxes[i, 2], boxes[i, 3]
    d = min(point_distance(ax, ay, boxes, i), point_distance(bx, by, boxes, i))
    d = min(d, _point_segment_distance(x0, y0, ax, ay, bx, by))
    d = min(d, _point_segment_distance(x1, y0, ax, ay, bx, by))
    d = min(d, _point_segment_distance(x1, y1, ax, ay, bx, by))
    d = min(d, _point_segment_distance(x0, y1, ax, ay, bx, by))
    return d


def segment_rect_distance(a: FloatArray, b: FloatArray, rects: FloatArray) -> FloatArray:
    """Exact distance between segment ``a[i] b[i]`` and rectangle ``rects[j]``, (N, M) (numpy reference)."""
    from .edge import point_segment_distances

    m = rects.shape[0]
    d_end = np.minimum(point_rect_distance(a, rects), point_rect_distance(b, rects))
    corners = np.stack(
        [rects[:, [0, 1]], rects[:, [2, 1]], rects[:, [2, 3]], rects[:, [0, 3]]], axis=1
    ).reshape(-1, 2)
    d_corner = point_segment_distances(corners, a, b).reshape(a.shape[0], m, 4).min(axis=2)
    return np.where(segment_rect_intersects(a, b, rects), 0.0, np.minimum(d_end, d_corner))
