"""The tangent search's circles and the grids over them: the circles grown by the resolution step,
the grid of cells and blocks of cells over their centres that the broad phase of
:func:`~splinepath.planners.exact.candidate_kernels.shell` walks, each circle's cone of arrival
directions, and each circle's arc samples (kept with the checker) that decide whether an arc
along it is free."""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...world.collision import CHANGE_HOOKS, CollisionChecker, WorldChange
from .candidate_kernels import CONE_TOLERANCE, TWO_PI
from ..._types import FloatArray, IntArray


#: :func:`circle_cells`' grid: cells' boxes, radii, starts and items; blocks' boxes, radii and starts
CircleCells = tuple[FloatArray, FloatArray, IntArray, IntArray, FloatArray, FloatArray, IntArray]

#: cells of the circles' grid per side of a block (:func:`circle_cells`)
BLOCK = 4

#: one circle's arc samples: the step between them, prefix sums of the blocked ones, whether the
#: circle is full (its samples then run over two turns)
ArcGrid = tuple[float, IntArray, bool]

#: each checker's arc sample grids (circle -> :data:`ArcGrid`)
ARC_GRIDS: weakref.WeakKeyDictionary[CollisionChecker, dict[int, ArcGrid]] = weakref.WeakKeyDictionary()
#: ... and per circle whether its samples are all free (:attr:`ArcSamples.clear`)
_CLEAR: weakref.WeakKeyDictionary[CollisionChecker, NDArray[np.int8]] = weakref.WeakKeyDictionary()


@dataclass(frozen=True)
class GrownCircles:
    """The checker's tangent circles one resolution step ``eps`` wider than the clearance (see
    "Resolution" in :mod:`splinepath.planners.exact.visibility`), with the grid over their centres
    (:func:`circle_cells`) and their arrival cones (:func:`arrival_cones`).

    The centres are C-contiguous whatever order the world's arrays came in, so that a centre's
    row is contiguous as a root point is: :func:`~splinepath.planners.exact.candidate_kernels.shell`
    then has one signature to load from numba's cache, not one more for strided rows (~8 ms at
    every start-up). The radii and sectors are kept as plain floats too, for the tests made once
    per arrival.
    """

    centers: FloatArray
    radii: FloatArray
    a0s: FloatArray
    sweeps: FloatArray
    cells: CircleCells
    cones: FloatArray
    radii_l: list[float]
    a0s_l: list[float]
    sweeps_l: list[float]

    @property
    def n(self) -> int:
        return int(self.centers.shape[0])


#: each checker's grown circles, with the circles and ``eps`` they were grown from
_GROWN: weakref.WeakKeyDictionary[CollisionChecker, tuple[object, float, GrownCircles]] = weakref.WeakKeyDictionary()


def grown_circles(checker: CollisionChecker, eps: float) -> GrownCircles:
    """The checker's tangent circles grown by ``eps``, their grid and their cones (kept while the
    checker's circles are the same object: 10-15 ms a query on the warehouse map)."""
    circ = checker.tangent_circles()
    got = _GROWN.get(checker)
    if got is not None and got[0] is circ and got[1] == eps:
        return got[2]
    centers, a0s, sweeps = np.ascontiguousarray(circ.center), circ.a0, circ.sweep
    radii = circ.radius + eps
    grown = GrownCircles(
        centers, radii, a0s, sweeps, circle_cells(centers, radii), arrival_cones(a0s, sweeps),
        radii.tolist(), a0s.tolist(), sweeps.tolist(),
    )
    _GROWN[checker] = (circ, eps, grown)
    return grown


def arrival_cones(a0s: FloatArray, sweeps: FloatArray) -> FloatArray:
    """Per circle: its sector's mid direction (cos, sin) and the cosine and sine of its half-width
    widened by CONE_TOLERANCE; zeros where no cone applies (full circles, half-widths over 90
    degrees)."""
    out = np.zeros((a0s.shape[0], 4))
    a = 0.5 * sweeps + CONE_TOLERANCE
    use = (sweeps < TWO_PI - 1e-12) & (a <= 0.5 * math.pi)
    mid = a0s + 0.5 * sweeps
    out[use, 0], out[use, 1] = np.cos(mid[use]), np.sin(mid[use])
    out[use, 2], out[use, 3] = np.cos(a[use]), np.sin(a[use])
    out[use, 2] = np.maximum(out[use, 2], 1e-300)  # > 0 marks a cone
    return out


def circle_cells(centers: FloatArray, radii: FloatArray) -> CircleCells:
    """A uniform grid over the circles' centres, about four per cell, for
    :func:`~splinepath.planners.exact.candidate_kernels.shell`'s broad phase: each cell's bounding
    box of centres, largest radius, and its circles (CSR); and blocks of ``BLOCK`` x ``BLOCK``
    cells (numbered so that each block's cells are consecutive): each block's bounding box,
    largest radius, and its cells (``block_start[b]`` to ``block_start[b + 1]``)."""
    n = centers.shape[0]
    if n == 0:
        return (np.zeros((0, 4)), np.zeros(0), np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64),
                np.zeros((0, 4)), np.zeros(0), np.zeros(1, dtype=np.int64))
    side = max(1, int(math.sqrt(n / 4.0)))
    lo, hi = centers.min(axis=0), centers.max(axis=0)
    ij = np.minimum(((centers - lo) / np.maximum(hi - lo, 1e-300) * side).astype(np.int64), side - 1)
    # cells in block-major order
    gi, gj = np.meshgrid(np.arange(side), np.arange(side), indexing="ij")
    blocks_per_side = -(-side // BLOCK)
    block_of = ((gi // BLOCK) * blocks_per_side + gj // BLOCK).reshape(-1)
    order = np.lexsort((gj.reshape(-1), gi.reshape(-1), block_of))
    number = np.empty(side * side, dtype=np.int64)
    number[order] = np.arange(side * side)
    cell = number[ij[:, 0] * side + ij[:, 1]]
    items = np.argsort(cell, kind="stable").astype(np.int64)
    counts = np.bincount(cell, minlength=side * side)
    start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    box, rmax = group_boxes(cell, centers, centers, radii, side * side)
    n_blocks = blocks_per_side * blocks_per_side
    block_cells = np.bincount(block_of, minlength=n_blocks)
    block_start = np.concatenate([[0], np.cumsum(block_cells)]).astype(np.int64)
    cell_block = np.repeat(np.arange(n_blocks), block_cells)  # per cell, in the new order
    block_box, block_rmax = group_boxes(cell_block, box[:, :2], box[:, 2:], rmax, n_blocks)
    return box, rmax, start, items, block_box, block_rmax, block_start


def group_boxes(group: IntArray, lo: FloatArray, hi: FloatArray, radius: FloatArray, n: int) -> tuple[
        FloatArray, FloatArray]:
    """Per group of ``n``, the bounding box ``(x0, y0, x1, y1)`` of its members' boxes ``lo``-``hi``
    (points: ``lo`` = ``hi``) and their largest ``radius`` (inf / -inf boxes, radius 0 for an empty
    group)."""
    box = np.empty((n, 4))
    box[:, :2], box[:, 2:] = np.inf, -np.inf
    for k in range(2):
        np.minimum.at(box[:, k], group, lo[:, k])
        np.maximum.at(box[:, 2 + k], group, hi[:, k])
    rmax = np.zeros(n)
    np.maximum.at(rmax, group, radius)
    return box, rmax


class ArcSamples:
    """Each circle's sector sampled once, lazily, every ``step`` at most: an arc is free when no
    sample inside it is blocked (prefix sums of the blocked samples; a full circle's over two
    turns, for arcs across its start angle). The samples are kept with the checker
    (:data:`ARC_GRIDS`): they do not depend on the ends.

    ``clear`` holds per circle 1 when no sample of its sector is blocked (every arc of it free),
    0 when one is, -1 not sampled yet (the compiled kernels read it).
    """

    def __init__(self, checker: CollisionChecker, strict: CollisionChecker, circles: GrownCircles, *, step: float,
                 ang_tol: float) -> None:
        self._grids = ARC_GRIDS.setdefault(checker, {})
        self._strict = strict
        self._circles = circles
        self._step = step
        self._ang_tol = ang_tol
        # shared by the checker's queries (what it says does not depend on the ends)
        clear = _CLEAR.get(checker)
        if clear is None or clear.shape[0] != circles.n:
            clear = np.full(circles.n, -1, dtype=np.int8)
            for c_known, grid in self._grids.items():
                clear[c_known] = 1 if grid[1][-1] == 0 else 0
            _CLEAR[checker] = clear
        self.clear = clear

    def grid(self, c: int) -> ArcGrid:
        """Circle ``c``'s samples, taken now if they were not yet."""
        got = self._grids.get(c)
        if got is None:
            circles = self._circles
            sweep = float(circles.sweeps[c])
            full = sweep >= TWO_PI - 1e-12
            k = max(int(math.ceil(sweep / self._step)), 1)
            step_c = sweep / k
            ang = float(circles.a0s[c]) + step_c * np.arange(k if full else k + 1)
            pts = circles.centers[c] + float(circles.radii[c]) * np.column_stack([np.cos(ang), np.sin(ang)])
            blocked = ~self._strict.points_valid(pts)
            if full:
                blocked = np.concatenate([blocked, blocked])
            got = (step_c, np.concatenate([[0], np.cumsum(blocked)]).astype(np.int64), full)
            self._grids[c] = got
            self.clear[c] = 1 if got[1][-1] == 0 else 0
        return got

    def origin(self, c: int, theta: float) -> tuple[float, IntArray, bool, float] | None:
        """Circle ``c``'s sample grid and the position of ``theta`` on its sector, or None when
        every arc of it is free (radius 0, or no blocked sample)."""
        if self._circles.radii_l[c] == 0.0:
            return None
        step_c, prefix, full = self.grid(c)
        if prefix[-1] == 0:
            return None
        u = (theta - self._circles.a0s_l[c]) % TWO_PI
        if not full and u > TWO_PI - self._ang_tol:
            u -= TWO_PI
        return step_c, prefix, full, u

    def free(self, c: int, theta: float, wind: float, delta: float) -> bool:
        """:meth:`all_free` of one arc, in plain floats (the dominance test's, once per arrival)."""
        origin = self.origin(c, theta)
        if origin is None:
            return True
        step_c, prefix, full, u = origin
        lo = u - delta if wind < 0 else u
        if full:
            lo %= TWO_PI
        k1 = max(math.ceil(lo / step_c - 1e-9), 0)
        k2 = min(math.floor((lo + delta) / step_c + 1e-9), prefix.size - 2)
        return k2 < k1 or int(prefix[k2 + 1] - prefix[k1]) == 0

    def all_free(self, c: int, theta: float, wind: float, delta: FloatArray) -> NDArray[np.bool_]:
        """Are the arcs of circle ``c`` from ``theta`` turning ``delta`` (>= 0) in ``wind`` free?
        (No sample inside the arc is blocked.)"""
        origin = self.origin(c, theta)
        if origin is None:
            return np.ones(delta.shape, dtype=bool)
        step_c, prefix, full, u = origin
        lo = u - delta if wind < 0 else np.full(delta.shape, u)
        if full:
            lo = lo % TWO_PI
        k1 = np.maximum(np.ceil(lo / step_c - 1e-9), 0).astype(np.int64)
        k2 = np.minimum(np.floor((lo + delta) / step_c + 1e-9), prefix.size - 2).astype(np.int64)
        n_blocked = np.where(k2 >= k1, prefix[np.maximum(k2, k1 - 1) + 1] - prefix[k1], 0)
        return np.asarray(n_blocked == 0)


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    """A prepared world's obstacles changed: its circles are new, so are their arcs' samples."""
    for cache in (ARC_GRIDS, _CLEAR, _GROWN):
        cache.pop(checker, None)


CHANGE_HOOKS.append(_world_changed)

