"""Polygon outlines as edges (rows ``ax, ay, bx, by``) and interiors as triangles (rows of three
vertices): scalar kernels, and the point-segment distance every family uses.

A polygon (with holes) is its boundary edges plus a triangulation of its
interior: a point is in the closed polygon when it is in one of its closed
triangles; a segment meets it when it meets a boundary edge or an end point
lies inside (a segment cannot enter without crossing the boundary).
"""

from __future__ import annotations

import math

import numpy as np

from .._jit import jit
from .._types import FloatArray



def point_segment_distances(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance from each of K points to each of N segments ``a[i] b[i]``, shape (N, K) (numpy)."""
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)[:, None]
    rel = points[None, :, :] - a[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dd > 0.0, np.einsum("nkj,nj->nk", rel, d) / dd, 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a[:, None, :] + t[..., None] * d[:, None, :]
    return np.hypot(closest[..., 0] - points[None, :, 0], closest[..., 1] - points[None, :, 1])


@jit
def closest_on_segment(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> tuple[float, float]:
    """The point of segment ``ab`` closest to ``p``."""
    dx = bx - ax
    dy = by - ay
    dd = dx * dx + dy * dy
    t = ((px - ax) * dx + (py - ay) * dy) / dd if dd > 0.0 else 0.0
    t = min(max(t, 0.0), 1.0)
    return ax + t * dx, ay + t * dy


@jit
def point_segment_distance(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    qx, qy = closest_on_segment(px, py, ax, ay, bx, by)
    return math.hypot(qx - px, qy - py)


@jit
def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@jit
def _on_segment(ax: float, ay: float, bx: float, by: float, px: float, py: float) -> bool:
    """``p``, known collinear with ``ab``, lies within its bounding box."""
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


@jit
def segments_meet(
    ax: float, ay: float, bx: float, by: float, cx: float, cy: float, dx: float, dy: float
) -> bool:
    """Do closed segments ``ab`` and ``cd`` share a point?"""
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    if ((o1 > 0.0 and o2 < 0.0) or (o1 < 0.0 and o2 > 0.0)) and (
        (o3 > 0.0 and o4 < 0.0) or (o3 < 0.0 and o4 > 0.0)
    ):
        return True
    if o1 == 0.0 and _on_segment(ax, ay, bx, by, cx, cy):
        return True
    if o2 == 0.0 and _on_segment(ax, ay, bx, by, dx, dy):
        return True
    if o3 == 0.0 and _on_segment(cx, cy, dx, dy, ax, ay):
        return True
    if o4 == 0.0 and _on_segment(cx, cy, dx, dy, bx, by):
        return True
    return False


@jit
def edge_point_distance(x: float, y: float, edges: FloatArray, i: int) -> float:
    return point_segment_distance(x, y, edges[i, 0], edges[i, 1], edges[i, 2], edges[i, 3])


@jit
def edge_segment_distance(ax: float, ay: float, bx: float, by: float, edges: FloatArray, i: int) -> float:
    """Exact distance between segment ``ab`` and edge ``i`` (0 when they meet)."""
    cx, cy, dx, dy = edges[i, 0], edges[i, 1], edges[i, 2], edges[i, 3]
    if segments_meet(ax, ay, bx, by, cx, cy, dx, dy):
        return 0.0
    d = min(point_segment_distance(ax, ay, cx, cy, dx, dy), point_segment_distance(bx, by, cx, cy, dx, dy))
    d = min(d, point_segment_distance(cx, cy, ax, ay, bx, by))
    return min(d, point_segment_distance(dx, dy, ax, ay, bx, by))


@jit
def edge_segment_hits(ax: float, ay: float, bx: float, by: float, edges: FloatArray, i: int) -> bool:
    return segments_meet(ax, ay, bx, by, edges[i, 0], edges[i, 1], edges[i, 2], edges[i, 3])


@jit
def triangle_contains(x: float, y: float, tris: FloatArray, i: int) -> bool:
    """Is (x, y) in closed triangle ``i`` (either orientation)?"""
    d1 = _orient(tris[i, 0], tris[i, 1], tris[i, 2], tris[i, 3], x, y)
    d2 = _orient(tris[i, 2], tris[i, 3], tris[i, 4], tris[i, 5], x, y)
    d3 = _orient(tris[i, 4], tris[i, 5], tris[i, 0], tris[i, 1], x, y)
    neg = d1 < 0.0 or d2 < 0.0 or d3 < 0.0
    pos = d1 > 0.0 or d2 > 0.0 or d3 > 0.0
    return not (neg and pos)
