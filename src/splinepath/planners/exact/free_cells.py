"""A cheap proof that two points are connected: cells proven wholly free, and their regions.

The exact search proves a sealed end by exhausting the states from it, so
unless the ends are known connected it runs a second search from the goal
beside the one from the start, by turns (half its steps), and in large
worlds computes the obstacles' components (seconds on a map) once that has
cost enough. Most queries of a map need neither: their ends lie in one
open room or one aisle network, and a lattice proves it at once.

A cell of a square lattice is *free* when its centre lies at least
``req + h sqrt(2) / 2`` from every obstacle and inside the domain shrunk by
as much (``req`` the search's validity threshold, ``R + eps / 2``; ``h``
the cell's side): distance is 1-Lipschitz, so every point of the closed
cell then keeps ``req``. Two free cells that share a side form a connected
free set; the connected components of the free cells (4-connected, labelled by a
compiled union-find) are therefore each within one free region of the
search's space. An end *links* to a free cell when the segment from it to
the cell's centre is valid at ``req`` (the checker's exact test), and two
components joined by a valid segment between two of their cells (a passage
too narrow for a free cell) are one. Ends that link to cells of one label
are connected: the verdict is never wrong; when
no such cells are found it is merely undecided, and the search proceeds as
before (the second side, then the components).

The free cells are found once per checker (one batch of the checker's
depth queries at the grown clearance: 0.2 s for 2^19 cells on the
warehouse map) and, when its world changes, again only about the change
(the cells whose centres the changed obstacles' boxes, grown by the
threshold and a cell, can reach); then labelled again, when next asked
(50 ms on the warehouse map: most of it the bridges).
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..._jit import jit
from .lattice_bound import box_windows, lattice_grid
from ...world.collision import CHANGE_HOOKS, CollisionChecker, WorldChange
from ..._types import BoolArray, FloatArray

#: the lattice's cells, at most (their side: the domain's area over this, square-rooted)
FREE_CELLS = 1 << 19
#: an end links to the free cells within this many cells of its own
LINK_CELLS = 4
#: components of free cells within this many cells of each other are joined by a valid segment
#: between two of their cells' centres (the shortest few candidates per pair are tried)
BRIDGE_CELLS, BRIDGES_PER_PAIR = 16, 16


@dataclass
class FreeCells:
    """The free cells of one checker at one threshold (``free[i, j]``) and their components; cell
    ``(i, j)`` is the closed square of side ``side`` from ``origin + side (i, j)``."""

    origin: tuple[float, float]
    side: float
    req: float
    free: BoolArray
    #: the components (4-connected), found when first asked for (a change of the world drops them)
    _raw: NDArray[np.int32] | None = None
    #: ... and with the bridges merged, found when first needed
    _labels: NDArray[np.int32] | None = None

    def components(self) -> NDArray[np.int32]:
        """``components[i, j]`` > 0 for a free cell (its 4-connected component), 0 otherwise."""
        if self._raw is None:
            self._raw = _label4(np.ascontiguousarray(self.free))[0].astype(np.int32)
        return self._raw

    def labels(self, checker: CollisionChecker) -> NDArray[np.int32]:
        """``labels[i, j]`` > 0 for a free cell (its component, bridges merged), 0 otherwise."""
        if self._labels is None:
            self._labels = _labelled(checker, self.req, self.origin, self.side, self.free, self.components())
        return self._labels

    def cell_of(self, checker: CollisionChecker, point: FloatArray) -> tuple[int, int] | None:
        """A free cell near ``point`` that the segment from it to the cell's centre reaches validly at
        the threshold (the nearest such one), or None when none is found."""
        free = self.free
        nx, ny = free.shape
        (ox, oy), side = self.origin, self.side
        i = int(math.floor((float(point[0]) - ox) / side))
        j = int(math.floor((float(point[1]) - oy) / side))
        i0, i1 = max(i - LINK_CELLS, 0), min(i + LINK_CELLS + 1, nx)
        j0, j1 = max(j - LINK_CELLS, 0), min(j + LINK_CELLS + 1, ny)
        if i1 <= i0 or j1 <= j0:
            return None
        ci, cj = np.nonzero(free[i0:i1, j0:j1])
        if ci.size == 0:
            return None
        centres = np.column_stack([ox + (ci + i0 + 0.5) * side, oy + (cj + j0 + 0.5) * side])
        order = np.argsort(np.hypot(centres[:, 0] - point[0], centres[:, 1] - point[1]), kind="stable")
        centres = centres[order]
        ends = np.broadcast_to(np.asarray(point, dtype=float), centres.shape)
        ok = checker.with_clearance(self.req).segments_valid(np.ascontiguousarray(ends), centres)
        hit = np.flatnonzero(ok)
        if not hit.size:
            return None
        k = int(order[hit[0]])
        return int(ci[k]) + i0, int(cj[k]) + j0


_FREE: weakref.WeakKeyDictionary[CollisionChecker, dict[float, FreeCells]] = weakref.WeakKeyDictionary()


def _grown(checker: CollisionChecker, req: float, side: float) -> CollisionChecker:
    """The world kept at ``req`` plus the half diagonal of a cell of ``side`` (and rounding): a cell
    whose centre it finds valid keeps ``req`` at every point.

    A checker of its own, not the prepared world's: it serves only the cells' batches, and the
    world keeps its last few checkers (the queries' own would be dropped for it)."""
    half = 0.5 * math.sqrt(2.0) * side * (1.0 + 1e-9) + 1e-12 * checker.diagonal
    return CollisionChecker(checker.prepared, clearance=req + half, clearance_shape="disc")


def _free_at(grown: CollisionChecker, centres: FloatArray) -> BoolArray:
    """Which cells of centres ``centres`` (N, 2) are free for ``grown`` (:func:`_grown`): centre depth
    0 and domain excess <= 0, a few tens of thousands at a time (the queries' memory stays small)."""
    out: BoolArray = np.empty(centres.shape[0], dtype=bool)
    step = 1 << 16
    for k in range(0, centres.shape[0], step):
        part = centres[k:k + step]
        out[k:k + step] = (grown.obstacle_penetration_max(part) <= 0.0) & (grown.domain_excess(part) <= 0.0)
    return out


#: :func:`_free_flags` decides blocks of this many cells a side at once where it can, then the
#: rest at the next level, down to single cells
FREE_LEVELS = (16, 4, 1)


def _free_flags(checker: CollisionChecker, req: float, origin: tuple[float, float], side: float,
                shape: tuple[int, int]) -> BoolArray:
    """Which cells of the lattice (``origin``, ``side``, ``shape`` (nx, ny)) keep ``req`` at every
    point: centre depth 0 and domain excess <= 0 at the threshold grown by the half diagonal.

    Coarse to fine (:data:`FREE_LEVELS`): a block of cells whose centre's clearance (the real
    obstacles' and the border's, 1-Lipschitz; a cell is free exactly when its centre's is at least
    the grown threshold) exceeds the threshold by the block's reach is free throughout, one below
    it by as much has no free cell; only the others are looked at closer, the last level cell by
    cell as above: the same cells (on the warehouse map 2^19 cells in 3-4 x fewer queries)."""
    nx, ny = shape
    grown = _grown(checker, req, side)
    real = checker.euclidean()
    t = grown.clearance
    out: BoolArray = np.zeros((nx, ny), dtype=bool)
    b0 = FREE_LEVELS[0]
    gi, gj = np.meshgrid(np.arange(0, nx, b0), np.arange(0, ny, b0), indexing="ij")
    todo = np.column_stack([gi.ravel(), gj.ravel()]).astype(np.int64)
    for k, b in enumerate(FREE_LEVELS):
        if not todo.size:
            break
        if k:  # the blocks left at the last level, split
            sub = np.arange(0, FREE_LEVELS[k - 1], b)
            si, sj = np.meshgrid(sub, sub, indexing="ij")
            todo = (todo[:, None, :] + np.column_stack([si.ravel(), sj.ravel()])[None]).reshape(-1, 2)
            todo = todo[(todo[:, 0] < nx) & (todo[:, 1] < ny)]
        if b == 1:
            break
        reach = 0.5 * (b - 1) * math.sqrt(2.0) * side * (1.0 + 1e-9) + 1e-12 * checker.diagonal
        # (a clearance above the cap frees the block whatever it is: not sought past it)
        cap = (t + reach) * (1.0 + 1e-9) + 1e-12 * checker.diagonal
        c = real.clearance_below(np.asarray(origin) + side * (todo + 0.5 * b), cap)
        free, none = c - reach > t, c + reach < t
        if free.any():  # the free blocks' cells, by block (blocks of b cells from the origin)
            grid = np.zeros((-(-nx // b), -(-ny // b)), dtype=bool)
            grid[todo[free, 0] // b, todo[free, 1] // b] = True
            out |= np.repeat(np.repeat(grid, b, axis=0), b, axis=1)[:nx, :ny]
        todo = todo[~(free | none)]
    if todo.size:
        flags = _free_at(grown, np.asarray(origin) + side * (todo + 0.5))
        out[todo[flags, 0], todo[flags, 1]] = True
    return out


@jit
def _bridge_candidates(labels: NDArray[np.int64], ri: NDArray[np.int64], rj: NDArray[np.int64], w: int
                       ) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.int64], NDArray[np.int64],
                                  NDArray[np.int64]]:
    """For each rim cell ``(ri[k], rj[k])``, the free cells of other labels within ``w`` cells:
    the two cells, their labels and their squared distance in cells."""
    nx, ny = labels.shape
    n = 0
    cap = 1024
    a = np.empty((cap, 2), dtype=np.int64)
    b = np.empty((cap, 2), dtype=np.int64)
    la = np.empty(cap, dtype=np.int64)
    lb = np.empty(cap, dtype=np.int64)
    d2 = np.empty(cap, dtype=np.int64)
    for k in range(ri.shape[0]):
        i, j = ri[k], rj[k]
        own = labels[i, j]
        for di in range(-w, w + 1):
            qi = i + di
            if qi < 0 or qi >= nx:
                continue
            for dj in range(-w, w + 1):
                qj = j + dj
                if qj < 0 or qj >= ny or di * di + dj * dj > w * w:
                    continue
                other = labels[qi, qj]
                if other == 0 or other == own:
                    continue
                if n == cap:
                    cap *= 2
                    a2, b2 = np.empty((cap, 2), dtype=np.int64), np.empty((cap, 2), dtype=np.int64)
                    la2, lb2, d22 = np.empty(cap, dtype=np.int64), np.empty(cap, dtype=np.int64), np.empty(cap, dtype=np.int64)
                    a2[:n], b2[:n], la2[:n], lb2[:n], d22[:n] = a[:n], b[:n], la[:n], lb[:n], d2[:n]
                    a, b, la, lb, d2 = a2, b2, la2, lb2, d22
                a[n, 0], a[n, 1], b[n, 0], b[n, 1] = i, j, qi, qj
                la[n], lb[n], d2[n] = own, other, di * di + dj * dj
                n += 1
    return a[:n], b[:n], la[:n], lb[:n], d2[:n]


@jit
def _find(parent: NDArray[np.int64], k: int) -> int:
    """The root of ``k`` in the union-find forest ``parent`` (paths halved on the way)."""
    while parent[k] != k:
        parent[k] = parent[parent[k]]
        k = parent[k]
    return k


@jit
def _label4(free: BoolArray) -> tuple[NDArray[np.int64], int]:
    """The 4-connected components of ``free`` (nx, ny): labels 1..n numbered in the order of each
    component's first cell in row-major order (as scipy.ndimage.label numbers them), 0 elsewhere.

    One pass joining each free cell to its free neighbours above and to the left (union-find),
    one pass numbering the roots: O(cells), no import of scipy.ndimage (0.3 s a process)."""
    nx, ny = free.shape
    parent = np.arange(nx * ny)
    for i in range(nx):
        for j in range(ny):
            if not free[i, j]:
                continue
            k = i * ny + j
            if i > 0 and free[i - 1, j]:
                a, b = _find(parent, k), _find(parent, k - ny)
                if a != b:
                    parent[max(a, b)] = min(a, b)
            if j > 0 and free[i, j - 1]:
                a, b = _find(parent, k), _find(parent, k - 1)
                if a != b:
                    parent[max(a, b)] = min(a, b)
    labels = np.zeros((nx, ny), dtype=np.int64)
    number = np.zeros(nx * ny, dtype=np.int64)
    n = 0
    for i in range(nx):
        for j in range(ny):
            if free[i, j]:
                root = _find(parent, i * ny + j)
                if number[root] == 0:  # the root is a component's first cell: it comes first
                    n += 1
                    number[root] = n
                labels[i, j] = number[root]
    return labels, n


@jit
def _merged(n: int, la: NDArray[np.int64], lb: NDArray[np.int64]) -> NDArray[np.int64]:
    """Labels ``0..n`` with each pair ``la[k]``, ``lb[k]`` joined: the least label of each group
    (0 stays 0)."""
    parent = np.arange(n + 1)
    for k in range(la.shape[0]):
        a, b = _find(parent, la[k]), _find(parent, lb[k])
        if a != b:
            parent[max(a, b)] = min(a, b)
    out = np.empty(n + 1, dtype=np.int64)
    for k in range(n + 1):
        out[k] = _find(parent, k)
    return out


def _labelled(checker: CollisionChecker, req: float, origin: tuple[float, float], side: float,
              free: BoolArray, components: NDArray[np.int32]) -> NDArray[np.int32]:
    """The components of the free cells (``components``, 4-connected: cells that share a side),
    those joined by a bridge merged: a valid segment at ``req`` between the centres of two free
    cells of different components within :data:`BRIDGE_CELLS` of each other (a passage too narrow
    for a free cell, say). Labels > 0, 0 for cells not free."""
    labels = components.astype(np.int64)
    n = int(labels.max(initial=0))
    if n < 2:
        return labels.astype(np.int32)
    # cells on the rim (a side on a cell not free) of every component but the largest: bridges
    # leave from them (one between two others is found from either; the largest's rim, most of
    # the rims of a map, is reached from the others)
    sizes = np.bincount(labels.ravel(), minlength=n + 1)
    sizes[0] = 0
    inner = free.copy()  # free with its four neighbours free (off the lattice counts as free)
    inner[1:, :] &= free[:-1, :]
    inner[:-1, :] &= free[1:, :]
    inner[:, 1:] &= free[:, :-1]
    inner[:, :-1] &= free[:, 1:]
    ri, rj = (np.ascontiguousarray(v, dtype=np.int64)
              for v in np.nonzero(free & ~inner & (labels != int(np.argmax(sizes)))))
    a_cells, b_cells, la, lb, d2 = _bridge_candidates(labels, ri, rj, BRIDGE_CELLS)
    if la.size == 0:
        return labels.astype(np.int32)
    # per pair of components, the shortest few candidates only
    lo, hi = np.minimum(la, lb), np.maximum(la, lb)
    order = np.lexsort((d2, hi, lo))
    key = lo[order] * (n + 1) + hi[order]
    first = np.r_[0, np.flatnonzero(np.diff(key)) + 1]
    rank = np.arange(order.size) - np.repeat(first, np.diff(np.r_[first, order.size]))
    pick = order[rank < BRIDGES_PER_PAIR]
    ox, oy = origin
    pa = np.column_stack([ox + (a_cells[pick, 0] + 0.5) * side, oy + (a_cells[pick, 1] + 0.5) * side])
    pb = np.column_stack([ox + (b_cells[pick, 0] + 0.5) * side, oy + (b_cells[pick, 1] + 0.5) * side])
    ok = checker.with_clearance(req).segments_valid(pa, pb)
    merged = _merged(n, np.ascontiguousarray(la[pick][ok]), np.ascontiguousarray(lb[pick][ok]))
    return np.asarray(merged[labels], dtype=np.int32)  # 0 (not free) stays 0


def free_cells(checker: CollisionChecker, req: float, max_cells: int = FREE_CELLS) -> FreeCells | None:
    """The free cells of ``checker`` at threshold ``req`` (computed once per checker), or None for
    the square clearance model (its grown rectangles reach past the disc's distance)."""
    if checker.clearance_shape != "disc":
        return None
    _bring_up_to_date(checker)
    kept = _FREE.setdefault(checker, {})
    if req not in kept:
        origin, side, shape = lattice_grid(checker.domain, max_cells)
        kept[req] = FreeCells(origin, side, req, _free_flags(checker, req, origin, side, shape))
    return kept[req]


def free_cells_ready(checker: CollisionChecker, req: float) -> bool:
    """Whether ``checker`` has its free cells at ``req`` already (:func:`linked` answers at once)."""
    kept = _FREE.get(checker)
    return kept is not None and req in kept


def linked(checker: CollisionChecker, req: float, start: FloatArray, goal: FloatArray) -> bool:
    """Are ``start`` and ``goal`` proven in one free region at threshold ``req``, by the free cells?
    (False: not proven, which says nothing.)"""
    cells = free_cells(checker, req)
    if cells is None:
        return False
    a, b = cells.cell_of(checker, start), cells.cell_of(checker, goal)
    if a is None or b is None:
        return False
    # one component: linked without the bridges (they only merge components); else with them
    return bool(cells.components()[a] == cells.components()[b] or cells.labels(checker)[a] == cells.labels(checker)[b])


#: the boxes each checker's worlds have changed in since its free cells were last brought up to date
_PENDING: weakref.WeakKeyDictionary[CollisionChecker, list[FloatArray]] = weakref.WeakKeyDictionary()


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    """A prepared world's obstacles changed: the free cells are found again where the change can
    reach them when they are next asked for (an update stays cheap; a replan that needs no
    connectivity proof never pays), and labelled again then."""
    if _FREE.get(checker):
        _PENDING.setdefault(checker, []).append(np.asarray(change.boxes, dtype=float).reshape(-1, 4))


def _bring_up_to_date(checker: CollisionChecker) -> None:
    """Apply the changes pending for ``checker``'s free cells: the cells whose centres lie within
    the threshold, the half diagonal and a cell of the changed boxes are found again (one batch)."""
    pending = _PENDING.pop(checker, None)
    kept = _FREE.get(checker)
    if not pending or not kept:
        return
    boxes = np.vstack(pending)
    for req, cells in list(kept.items()):
        (ox, oy), side = cells.origin, cells.side
        touched = np.zeros(cells.free.shape, dtype=bool)  # the cells found again: one batch for all the boxes
        for i0, i1, j0, j1 in box_windows(boxes, cells.origin, side, cells.free.shape, req + 2.0 * side):
            touched[i0:i1, j0:j1] = True
        free = cells.free.copy()
        ci, cj = np.nonzero(touched)
        if ci.size:
            centres = np.column_stack([ox + (ci + 0.5) * side, oy + (cj + 0.5) * side])
            free[ci, cj] = _free_at(_grown(checker, req, side), centres)
        kept[req] = FreeCells(cells.origin, side, req, free)

CHANGE_HOOKS.append(_world_changed)
