"""Walking a segment over a lattice's blocked cells, stepping over the free cells by their distance
to the nearest blocked one: the kept search's filter of candidate segments
(:mod:`splinepath.planners.exact.kept_graph`) before the checker's exact test.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..._jit import jit, jit_inline
from ..._types import FloatArray


@jit_inline
def crosses_blocked_traced(ax: float, ay: float, bx: float, by: float, ox: float, oy: float, side: float,
                           blocked: NDArray[np.bool_], reach: FloatArray) -> bool:
    """:func:`~splinepath.planners.exact.lattice_bound.crosses_blocked`'s test (a point inside a
    blocked cell by 1e-6 of the side: the segment is invalid), its points every half cell except
    where ``reach`` (:func:`free_reach`) proves the next ones far from every blocked cell: it
    steps over those. (A blocked segment it misses is checked exactly, as one the lattice's test
    misses.)"""
    nx, ny = blocked.shape
    length = math.hypot(bx - ax, by - ay)
    ux, uy = (bx - ax) / max(length, 1e-300), (by - ay) / max(length, 1e-300)
    half = 0.5 * side
    t = 0.0
    while True:
        u = (ax + t * ux - ox) / side
        v = (ay + t * uy - oy) / side
        fi = math.floor(u)
        fj = math.floor(v)
        step = half
        if 0 <= fi < nx and 0 <= fj < ny:
            i, j = int(fi), int(fj)
            if blocked[i, j]:
                if min(u - fi, fi + 1.0 - u, v - fj, fj + 1.0 - v) >= 1e-6:
                    return True
            else:
                step = max(reach[i, j], half)
        if t >= length:
            return False
        t = min(t + step, length)


def free_reach(blocked: NDArray[np.bool_], side: float) -> FloatArray:
    """Per free cell of a lattice (cell side ``side``), a distance within which no point of a
    blocked cell lies from any point of the cell (0 in blocked cells): its centre's chessboard
    distance to the nearest blocked cell's centre (at most the Euclidean one) less 1.5 cells (more
    than the two half-diagonals)."""
    if not blocked.any():
        return np.full(blocked.shape, math.inf)
    return np.maximum(_chessboard(blocked) - 1.5, 0.0) * side


@jit
def _chessboard(blocked: NDArray[np.bool_]) -> FloatArray:
    """Each cell's chessboard distance (in cells) to the nearest blocked cell (two passes)."""
    nx, ny = blocked.shape
    big = float(nx + ny + 2)
    d = np.empty((nx, ny))
    for i in range(nx):
        for j in range(ny):
            v = 0.0 if blocked[i, j] else big
            if v > 0.0:
                if i > 0:
                    v = min(v, d[i - 1, j] + 1.0)
                    if j > 0:
                        v = min(v, d[i - 1, j - 1] + 1.0)
                    if j + 1 < ny:
                        v = min(v, d[i - 1, j + 1] + 1.0)
                if j > 0:
                    v = min(v, d[i, j - 1] + 1.0)
            d[i, j] = v
    for i in range(nx - 1, -1, -1):
        for j in range(ny - 1, -1, -1):
            v = d[i, j]
            if v > 0.0:
                if i + 1 < nx:
                    v = min(v, d[i + 1, j] + 1.0)
                    if j > 0:
                        v = min(v, d[i + 1, j - 1] + 1.0)
                    if j + 1 < ny:
                        v = min(v, d[i + 1, j + 1] + 1.0)
                if j + 1 < ny:
                    v = min(v, d[i, j + 1] + 1.0)
            d[i, j] = v
    return d
