"""Discs, rows ``cx, cy, r``: scalar kernels."""

from __future__ import annotations

import math


from .._jit import jit
from .edge import point_segment_distance
from .._types import FloatArray



@jit
def point_distance(x: float, y: float, discs: FloatArray, i: int) -> float:
    """Distance from (x, y) to closed disc ``i`` (0 inside)."""
    d: float = max(math.hypot(x - discs[i, 0], y - discs[i, 1]) - discs[i, 2], 0.0)
    return d


@jit
def signed_distance(x: float, y: float, discs: FloatArray, i: int) -> tuple[float, float, float]:
    """Signed distance to disc ``i`` (negative inside) and its gradient (any unit vector at the centre)."""
    dx = x - discs[i, 0]
    dy = y - discs[i, 1]
    r = math.hypot(dx, dy)
    if r == 0.0:
        return -discs[i, 2], 1.0, 0.0
    return r - discs[i, 2], dx / r, dy / r


@jit
def segment_distance(ax: float, ay: float, bx: float, by: float, discs: FloatArray, i: int) -> float:
    """Exact distance between segment ``ab`` and disc ``i`` (0 when they meet)."""
    d: float = max(point_segment_distance(discs[i, 0], discs[i, 1], ax, ay, bx, by) - discs[i, 2], 0.0)
    return d


@jit
def segment_hits(ax: float, ay: float, bx: float, by: float, discs: FloatArray, i: int) -> bool:
    """Does segment ``ab`` meet closed disc ``i``?"""
    hit: bool = point_segment_distance(discs[i, 0], discs[i, 1], ax, ay, bx, by) <= discs[i, 2]
    return hit
