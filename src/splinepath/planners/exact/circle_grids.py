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


def arc_layout(circles: GrownCircles, step: float) -> tuple[NDArray[np.bool_], FloatArray, IntArray, IntArray]:
    """How each circle's sector is sampled, every ``step`` radians at most: whether the circle is
    full, the step between its samples, their count, and the size of its prefix sums of blocked
    samples (``count + 1``; a full circle's over two turns, ``2 count + 1``, for arcs across its
    start angle)."""
    full = np.ascontiguousarray(circles.sweeps >= TWO_PI - 1e-12)
    k = np.maximum(np.ceil(circles.sweeps / step), 1).astype(np.int64)
    counts = np.where(full, k, k + 1)
    return full, np.ascontiguousarray(circles.sweeps / k, dtype=float), counts, np.where(full, 2 * counts, counts) + 1


class ArcStore:
    """One checker's arc samples (:func:`arc_layout`), every circle's in one flat table, filled as
    the search first needs a circle's (:func:`~.search_kernel.side_run`; an arc is free when no
    sample inside it is blocked, :func:`~.candidate_kernels.arc_free_at`): circle ``c``'s prefix
    sums of blocked samples are ``prefix[offs[c]:offs[c] + sizes[c]]`` (``offs[c]`` -1 while not
    sampled). ``clear[c]`` is 1 when no sample is blocked (every arc free), 0 when one is, -1 not
    sampled yet (the compiled kernels read it; a circle of radius 0 is never sampled: its arcs are
    points). The samples do not depend on the ends: they are kept with the checker
    (:func:`arc_store`)."""

    def __init__(self, circles: GrownCircles, step: float) -> None:
        self.circles = circles  # (a checker's grown circles are one object while they hold)
        self.full, self.steps, self.counts, self.sizes = arc_layout(circles, step)
        self.offs = np.full(circles.n, -1, dtype=np.int64)
        self.clear = np.full(circles.n, -1, dtype=np.int8)
        self.prefix = np.zeros(1 << 14, dtype=np.int64)
        self.used = 0


#: each checker's arc samples (:class:`ArcStore`)
ARC_STORES: weakref.WeakKeyDictionary[CollisionChecker, ArcStore] = weakref.WeakKeyDictionary()


def arc_store(checker: CollisionChecker, circles: GrownCircles, step: float) -> ArcStore:
    """``checker``'s arc samples of ``circles`` (kept while its grown circles are the same object)."""
    store = ARC_STORES.get(checker)
    if store is None or store.circles is not circles:
        store = ARC_STORES[checker] = ArcStore(circles, step)
    return store


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    """A prepared world's obstacles changed: its circles are new, so are their arcs' samples."""
    for cache in (ARC_STORES, _GROWN):
        cache.pop(checker, None)


CHANGE_HOOKS.append(_world_changed)

