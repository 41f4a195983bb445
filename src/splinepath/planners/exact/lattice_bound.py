"""A lower bound on the free-space distance to a goal, from a lattice: the exact search's heuristic
in large worlds, where the straight line to the goal ignores the walls between.

The bound
---------
Cover the domain with square cells of side ``h`` and drop the cells the
checker proves wholly invalid (:meth:`~splinepath.world.collision.CollisionChecker.blocked_cells`).
The kept closed cells form a region ``F'`` that contains the free space
``F``, so a shortest path in ``F`` is no shorter than one in ``F'``; and a
shortest path in ``F'`` is a polyline bending at lattice points (the reflex
corners of a union of cells).

On the lattice points, take the 48-connected graph whose moves stay in ``F'``:
a move along a cell side when a cell on either side is kept, any other move
``(a, b)`` (``(1, 1)``, ``(k, 1)`` for ``k`` up to 5, ``(3, 2)``, and their
turns and mirror images) when every cell its segment crosses is kept. A
segment of ``F'`` of slope ``m`` in ``[0, 1]``, say, is followed by the
lattice path just below it: from a point ``delta`` (in ``[0, 1)``) below the
segment, the segment crosses ``k = ceil((1 - delta) / m)`` cells of the row
above the point; the path takes the move ``(k, 1)`` through exactly those
cells when ``k <= 5``, and a side move (under a crossed cell) otherwise; for
``m`` over 1/2, a move ``(2, 1)`` that a ``(1, 1)`` follows (``delta`` in
``[2 - 3 m, 1 - m)``) is taken together with it as ``(3, 2)``, whose four
cells the segment crosses too. Between lattice points (``delta`` 0 at both
ends) the path's moves are the two of ``(1, 0), (5, 1), (4, 1), (3, 1),
(2, 1), (3, 2), (1, 1)`` whose directions bracket the segment's, so it is at
most ``ALPHA = 1 / cos(atan(1/5) / 2)`` (1.0049: the widest gaps, from
``(1, 0)`` to ``(5, 1)`` and from ``(3, 2)`` to ``(1, 1)``, are both
``atan(1/5)``) times the segment's length.

The ends. A shortest path in ``F'`` from a point ``x`` bends only at lattice
points. Its first segment meets the next lattice line across its direction
(a side of ``x``'s cell) at a point ``delta < 1`` above a corner ``c`` of
that cell, and the path from ``c`` follows it: its first moves may lie off
the bracket (one ``(k, 1)`` with ``k`` too small, or for ``m`` in ``(1/2,
2/3)`` one or two ``(1, 1)``: two only when ``delta >= 2 - 2 m > 2/3``), then
it keeps to it, so it is at most ``ALPHA delta + 0.42`` cells longer than
the segment (an off-bracket move costs at most ``sqrt 2 - 1`` more than its
share; two diagonal ones under 0.75, less than ``ALPHA delta`` there). At the
goal ``g`` the path along the last segment, from its last lattice point
``P``, stops at the last point ``q`` before a move would pass ``g``: within 6
cells of it, ``delta < 1`` below the segment's point ``S`` above it. Its
length is at most ``ALPHA |P q|``, ``|P q| <= |P S|`` (``delta`` is at most
the segment's rise over the same run), and ``|q - g| <= delta + |S g|``. So
the Dijkstra starts from every corner ``q`` of a kept cell within
``SEED_CELLS`` cells of ``g``'s, each at ``|q - g|``, and with ``D(v)`` its
distance,

    d_F(x, goal) >= (min over the corners v of x's cell of D(v) - SLACK h) / ALPHA,

``SLACK`` 2.5 cells (``ALPHA + 1.42`` for the two ends, and rounding; a
first segment that reaches ``g`` before the next lattice line starts in a
cell of seeds, whose nearest corner adds at most ``sqrt 2 / 2``). A review's
search for the worst case (random lattices against their exact geodesics,
corridors of one segment hill-climbed over position and angle) found at most
0.71 cells: ``x`` at the goal near a cell's centre. Cells
unreachable from the seeds have ``D = inf``: the bound proves them cut off.
Paths along axes get ``1 / ALPHA`` (99.5 %) of their length at least; the
straight line to the goal gets a corridor's length only when the corridor is
straight. The heuristic is the larger of the two.

Fans
----
:func:`ray_field` holds, per cell, how deep inside the blocked cells its
centre lies (or how far a kept cell is from them), from distance transforms;
:func:`ray_blocked_at` walks a ray on it and proves a whole fan of rays (each
within a known distance of the walked one) invalid at a distance. The exact
search skips circles its departures cannot reach (:mod:`splinepath.planners.exact.visibility`).
"""

from __future__ import annotations

import dataclasses
import math
import weakref
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..._jit import jit, jit_inline
from .lattice_dijkstra import _dijkstra as _dijkstra
from .lattice_dijkstra import _Settling
from ...world.collision import CHANGE_HOOKS, CollisionChecker, WorldChange
from ..._types import BoolArray, FloatArray


#: the moves of the lattice: (di, dj) with 0 <= dj <= di (the others by symmetry)
MOVES = ((1, 0), (5, 1), (4, 1), (3, 1), (2, 1), (3, 2), (1, 1))
#: the largest ratio of the lattice length to the Euclidean one: between two moves ``gamma`` apart
#: it is ``1 / cos(gamma / 2)``, and the widest gaps are ``atan(1/5)`` (1.0049)
ALPHA = 1.0 / math.cos(0.5 * max(math.atan2(b1, a1) - math.atan2(b0, a0)
                                  for (a0, b0), (a1, b1) in zip(MOVES, MOVES[1:])))
#: cells of slack, for a path's two ends (see the module's notes)
SLACK = 2.5
#: the Dijkstra starts from the corners of kept cells this many cells about the goal's, or fewer
SEED_CELLS = 7
#: the lattice's number of cells, at most
MAX_CELLS = 1 << 17


@dataclass(frozen=True)
class Lattice:
    """The cells of side ``side`` from ``origin`` over the domain, ``blocked[i, j]`` when proven
    wholly invalid (shape (nx, ny))."""

    origin: tuple[float, float]
    side: float
    blocked: BoolArray

    @property
    def shape(self) -> tuple[int, int]:
        nx, ny = self.blocked.shape
        return int(nx), int(ny)


def lattice_grid(domain: tuple[float, float, float, float], max_cells: int
                 ) -> tuple[tuple[float, float], float, tuple[int, int]]:
    """About ``max_cells`` square cells over ``domain``: their origin, side and shape (nx, ny)."""
    x0, y0, x1, y1 = domain
    w, h = x1 - x0, y1 - y0
    side = math.sqrt(w * h / max_cells)
    return (x0, y0), side, (max(int(math.ceil(w / side)), 1), max(int(math.ceil(h / side)), 1))


def box_windows(boxes: FloatArray, origin: tuple[float, float], side: float, shape: tuple[int, int],
                grow: float) -> list[tuple[int, int, int, int]]:
    """The cells ``[i0, i1) x [j0, j1)`` of a lattice (``origin``, ``side``, ``shape``) that each box
    ``(x0, y0, x1, y1)`` grown by ``grow`` reaches, clipped to the lattice; empty ones left out."""
    nx, ny = shape
    (ox, oy) = origin
    out = []
    for x0, y0, x1, y1 in np.asarray(boxes, dtype=float).reshape(-1, 4):
        i0 = min(max(int(math.floor((x0 - grow - ox) / side)), 0), nx)
        i1 = min(max(int(math.ceil((x1 + grow - ox) / side)), 0), nx)
        j0 = min(max(int(math.floor((y0 - grow - oy) / side)), 0), ny)
        j1 = min(max(int(math.ceil((y1 + grow - oy) / side)), 0), ny)
        if i1 > i0 and j1 > j0:
            out.append((i0, i1, j0, j1))
    return out


_LATTICES: weakref.WeakKeyDictionary[CollisionChecker, dict[int, Lattice]] = weakref.WeakKeyDictionary()


def lattice(checker: CollisionChecker, max_cells: int = MAX_CELLS) -> Lattice:
    """The lattice of about ``max_cells`` square cells over ``checker``'s domain, and its blocked
    cells (computed once per checker: a prepared world's queries share it)."""
    _patch_lattices(checker)
    cached = _LATTICES.setdefault(checker, {})
    if max_cells not in cached:
        origin, side, shape = lattice_grid(checker.domain, max_cells)
        finer = [(lat.side, k) for k, lat in cached.items() if lat.origin == origin and _coarser_by(side, lat.side)]
        if finer:  # the finest's cells, 2^k x 2^k to a cell
            fine = min(finer)[1]
            cached[max_cells] = Lattice(origin, side, coarsened(cached[fine], side, shape))
            _DERIVED.setdefault(checker, {})[max_cells] = fine
        else:
            cached[max_cells] = Lattice(origin, side, checker.blocked_cells(origin, side, shape))
    return cached[max_cells]


def _coarser_by(side: float, fine_side: float) -> bool:
    """Is ``side`` exactly ``2^k`` (k >= 1) times ``fine_side``?"""
    f = round(side / fine_side)
    return f >= 2 and f & (f - 1) == 0 and fine_side * f == side


#: per checker, the lattices whose blocked cells come from a finer one's (its max_cells), which a
#: change patches from the finer one's, so that they stay those a fresh world derives
_DERIVED: weakref.WeakKeyDictionary[CollisionChecker, dict[int, int]] = weakref.WeakKeyDictionary()


def coarsened(fine: Lattice, side: float, shape: tuple[int, int],
              window: tuple[int, int, int, int] | None = None) -> BoolArray:
    """The blocked cells of a lattice of the same origin and ``side`` (``2^k`` times ``fine``'s), shape
    ``shape``: a cell is blocked when each of the fine cells it holds is (each wholly invalid, so is
    their union; the fine cells' lattice covers the domain, so a part of a cell beyond it lies off
    the domain, invalid too). A cell proven blocked directly (its centre deeper than its half
    diagonal) is blocked here as well: each fine centre in it lies within the fine half diagonal
    of its centre, so deeper than the fine half diagonal (depth is 1-Lipschitz). With ``window``
    ``(i0, i1, j0, j1)``, those cells only."""
    f = int(round(side / fine.side))
    i0, i1, j0, j1 = window if window is not None else (0, shape[0], 0, shape[1])
    nx, ny = i1 - i0, j1 - j0
    padded = np.ones((nx * f, ny * f), dtype=bool)
    part = fine.blocked[f * i0: f * i1, f * j0: f * j1]
    padded[:part.shape[0], :part.shape[1]] = part
    out: BoolArray = np.asarray(padded.reshape(nx, f, ny, f).all(axis=(1, 3)), dtype=bool)
    return out


@dataclass(frozen=True)
class DistanceBound:
    """:func:`distance_bound`'s result: ``D`` on the lattice points, shape (nx + 1, ny + 1) (inf:
    cut off from the goal), to evaluate the bound anywhere."""

    origin: tuple[float, float]
    side: float
    dist: FloatArray
    #: the key ``D + |v - aim|`` the search stopped at (inf: it went everywhere); a point ``v``
    #: beyond holds ``max(reach - |v - aim|, 0)``
    reach: float = math.inf
    #: the start the search was aimed at (its points nearer it were settled first)
    aim: tuple[float, float] = (math.nan, math.nan)
    #: the search, to go on (:meth:`extend`); None once complete or let go
    run: _Settling | None = field(default=None, compare=False, repr=False)

    def at(self, points: FloatArray) -> FloatArray:
        """The lower bound on the free-space distance from each point to the goal, shape (N,)
        (the lattice part only; the heuristic adds the straight line)."""
        out: FloatArray = _bound_at(np.ascontiguousarray(points, dtype=float).reshape(-1, 2), self.origin[0],
                                    self.origin[1], self.side, self.dist)
        return out

    def horizon(self, start: FloatArray) -> float:
        """A search from ``start`` whose states all cost less than this never meets a point beyond
        the reach: there ``g + bound >= |v - start| + (reach - |v - aim| - SLACK h) / ALPHA`` is at
        least this (inf: complete)."""
        if not math.isfinite(self.reach):
            return math.inf
        moved = math.hypot(float(start[0]) - self.aim[0], float(start[1]) - self.aim[1])
        return (self.reach - SLACK * self.side) / ALPHA - moved

    def extend(self, reach: float) -> DistanceBound:
        """The same bound gone on to a reach of at least ``reach`` (its key), its distances
        written into the same array (so a search reading ``dist`` sees them: each value only
        grows, and stays a lower bound); itself when complete."""
        if self.run is None or not math.isfinite(self.reach) or not math.isfinite(self.run.first):
            return self
        far = self.run.settle(max(reach, self.reach) / self.run.first, self.dist.reshape(-1))
        return dataclasses.replace(self, reach=far, run=self.run if math.isfinite(far) else None)


def distance_bound(lat: Lattice, goal: FloatArray, masks: NDArray[np.int64] | None = None,
                   start: FloatArray | None = None) -> DistanceBound:
    """Dijkstra's distances on ``lat``'s lattice points from the corners of the kept cells about the
    goal, each at its distance to it (``masks``: ``lat``'s :func:`move_masks`, computed here when not given).

    With ``start``, an A* toward it (the straight line to the start as its consistent heuristic),
    only until its keys ``D(v) + |v - start|`` pass :data:`BOUND_REACH` times the distance of the
    start's cell from the goal: every point ``v`` with ``D(v) + |v - start|`` below that is settled,
    and the others get ``max(reach - |v - start|, 0)``, a lower bound still (A* settles the points
    in order of their keys). A search from the start that finds a path of up to that length never
    expands a state outside the settled region (its ``g >= |v - start|``): it needs no more. The
    region is an ellipse about the two ends, not a disc about the goal."""
    if masks is None:
        masks = _move_masks(lat.blocked, _MOVE_TABLE, _MOVE_CELLS)
    seeds, keys = goal_seeds(lat, goal)
    stops = np.zeros(0, dtype=np.int64)
    aim = (math.nan, math.nan)
    if start is not None:
        i, j = goal_cell(lat, start)
        ny = lat.shape[1]
        stops = np.array([(i + a) * (ny + 1) + (j + b) for a in (0, 1) for b in (0, 1)], dtype=np.int64)
        aim = (float(start[0]), float(start[1]))
    nx, ny = lat.shape
    run = _Settling(nx, ny, seeds, keys, lat.side, _MOVE_TABLE, _MOVE_LENGTH, masks, stops, lat.origin[0],
                    lat.origin[1], aim[0], aim[1], start is not None)
    out = np.empty((nx + 1) * (ny + 1))
    reach = run.settle(BOUND_REACH, out)
    return DistanceBound(lat.origin, lat.side, out.reshape(nx + 1, ny + 1), reach=reach, aim=aim,
                         run=run if math.isfinite(reach) else None)


def goal_seeds(lat: Lattice, goal: FloatArray) -> tuple[NDArray[np.int64], FloatArray]:
    """The Dijkstra's sources (see the module's notes): the corners of the kept cells within
    :data:`SEED_CELLS` cells of the goal's (flat indices of the lattice points), and their distances
    to the goal (rounded down)."""
    nx, ny = lat.shape
    gi, gj = goal_cell(lat, goal)
    i0, i1 = max(gi - SEED_CELLS, 0), min(gi + SEED_CELLS + 1, nx)
    j0, j1 = max(gj - SEED_CELLS, 0), min(gj + SEED_CELLS + 1, ny)
    kept = ~lat.blocked[i0:i1, j0:j1]
    corner = np.zeros((i1 - i0 + 1, j1 - j0 + 1), dtype=bool)
    for di in (0, 1):
        for dj in (0, 1):
            corner[di:di + kept.shape[0], dj:dj + kept.shape[1]] |= kept
    ci, cj = np.nonzero(corner)
    ci, cj = ci + i0, cj + j0
    keys = np.hypot(lat.origin[0] + ci * lat.side - goal[0], lat.origin[1] + cj * lat.side - goal[1])
    keys = np.maximum(keys * (1.0 - 1e-12) - 1e-12 * lat.side, 0.0)
    return (ci * (ny + 1) + cj).astype(np.int64), keys


_MASKS: weakref.WeakKeyDictionary[CollisionChecker, dict[int, NDArray[np.int64]]] = weakref.WeakKeyDictionary()


def move_masks(checker: CollisionChecker, max_cells: int) -> NDArray[np.int64]:
    """Per lattice point of ``lattice(checker, max_cells)``, the moves that stay in kept cells (bit
    ``m`` for move ``m`` of the table), once per checker: every goal's Dijkstra reads them."""
    cached = _MASKS.setdefault(checker, {})
    if max_cells not in cached:
        cached[max_cells] = _move_masks(lattice(checker, max_cells).blocked, _MOVE_TABLE, _MOVE_CELLS)
    return cached[max_cells]


def goal_cell(lat: Lattice, goal: FloatArray) -> tuple[int, int]:
    """The cell of ``lat`` holding ``goal`` (the bound depends on nothing else of it)."""
    nx, ny = lat.shape
    i = min(max(int(math.floor((goal[0] - lat.origin[0]) / lat.side)), 0), nx - 1)
    j = min(max(int(math.floor((goal[1] - lat.origin[1]) / lat.side)), 0), ny - 1)
    return i, j


_BOUNDS: weakref.WeakKeyDictionary[CollisionChecker, dict[tuple[int, float, float], DistanceBound]] = (
    weakref.WeakKeyDictionary()
)
#: goals whose bounds each checker keeps (a robot replanning to its goal as it moves reuses one)
KEPT_GOALS = 4
#: a goal's Dijkstra for a query from a start stops this many times the start's key out, at first
#: (the optimum is most often within 1.05 times it on the warehouse map); the search goes on
#: (:func:`widened_bound`) by :data:`BOUND_GROW` at a time while the search's frontier nears its
#: horizon (a search's states beyond the reach, whose bound is capped there, cost more than it).
#: 1.03 rather than 1.05: front-end CPU, 3 rounds A/B at load 3.5-4, warehouse median 96 -> 90 ms
#: (25 queries; sums equal), 100by100_20 sum -2.5 % (30 queries); 1.01 slowed the warehouse
BOUND_REACH, BOUND_GROW = 1.03, 1.2
#: ... once the frontier is this close to the horizon, relatively (the shells' candidates ahead of
#: it were ranked with the bound as it was)
BOUND_EARLY = 0.01


def goal_bound(checker: CollisionChecker, max_cells: int, goal: FloatArray,
               start: FloatArray | None = None) -> DistanceBound:
    """:func:`distance_bound` on ``lattice(checker, max_cells)`` (as far as ``start`` needs, when
    given), kept for the last :data:`KEPT_GOALS` goals of the checker: a kept bound serves a later
    start that lies well within its reach, else it is computed again. Only the latest keeps its
    search to go on (:func:`widened_bound`): each holds about 20 bytes a lattice point."""
    lat = lattice(checker, max_cells)
    kept = _BOUNDS.setdefault(checker, {})
    key = (max_cells, float(goal[0]), float(goal[1]))
    bound = kept.pop(key, None)
    if bound is not None and start is not None and math.isfinite(bound.reach):
        s = np.asarray(start, dtype=float)
        moved = math.hypot(float(s[0]) - bound.aim[0], float(s[1]) - bound.aim[1])
        if not (float(bound.at(s[None])[0]) * ALPHA + moved) * BOUND_REACH < bound.reach:
            bound = None  # the start lies too far out for it
    if bound is None:
        bound = distance_bound(lat, goal, move_masks(checker, max_cells), start=start)
    for k, other in kept.items():  # their searches let go
        if other.run is not None:
            kept[k] = dataclasses.replace(other, run=None)
    kept[key] = bound  # the most recent last
    while len(kept) > KEPT_GOALS:
        kept.pop(next(iter(kept)))
    return bound


def detour_ratio(checker: CollisionChecker, max_cells: int, goal: FloatArray, start: FloatArray) -> float:
    """The lower bound on the free-space distance from ``start`` to ``goal`` by the lattice of about
    ``max_cells`` cells (a coarse one: 1-2 ms), over the straight line: above 1 when walls between
    the ends lengthen every path by more than the coarse lattice's slack."""
    straight = math.hypot(float(goal[0]) - float(start[0]), float(goal[1]) - float(start[1]))
    if straight <= 0.0:
        return 0.0
    bound = distance_bound(lattice(checker, max_cells), goal, move_masks(checker, max_cells), start=start)
    return float(bound.at(np.asarray(start, dtype=float)[None])[0]) / straight


def widen_frontier(bound: DistanceBound, start: FloatArray) -> float:
    """The least frontier (a search's least ``f``) from ``start`` at which :func:`widened_bound` goes
    on (inf: never)."""
    if bound.run is None:
        return math.inf
    return bound.horizon(start) * (1.0 - BOUND_EARLY)


def widened_bound(checker: CollisionChecker, max_cells: int, goal: FloatArray, bound: DistanceBound,
                  start: FloatArray, frontier: float) -> DistanceBound | None:
    """``bound`` gone on (:meth:`DistanceBound.extend`, the same ``dist`` array) when a search from
    ``start`` has reached ``frontier`` (its least ``f``) within :data:`BOUND_EARLY` of its horizon
    (:meth:`DistanceBound.horizon`), by :data:`BOUND_GROW`, kept in its place; None when it need not or cannot go on (its values are lower
    bounds either way: the search stays exact, only slower beyond the reach)."""
    if bound.run is None or frontier < widen_frontier(bound, start):
        return None
    wider = bound.extend(BOUND_GROW * max(bound.reach, ALPHA * frontier + SLACK * bound.side))
    kept = _BOUNDS.get(checker)
    key = (max_cells, float(goal[0]), float(goal[1]))
    if kept is not None and kept.get(key) is bound:
        kept[key] = wider
    return wider


@jit
def _free(blocked: BoolArray, i: int, j: int) -> bool:
    return 0 <= i < blocked.shape[0] and 0 <= j < blocked.shape[1] and not blocked[i, j]


def _move_table() -> tuple[NDArray[np.int64], FloatArray, NDArray[np.int64]]:
    """Every move (di, dj) of :data:`MOVES` with its turns and mirror images, its length in cells,
    and the cells its segment crosses (shape (moves, most cells, 2): offsets of their lower-left
    corners from the move's first point, padded with :data:`_NO_CELL`; none for side moves)."""
    moves: list[tuple[int, int]] = []
    for a0, b0 in MOVES:
        for sa in (1, -1):
            for sb in (1, -1):
                for da, db in ((a0, b0), (b0, a0)):
                    if (sa * da, sb * db) not in moves:
                        moves.append((sa * da, sb * db))
    table = np.array(moves, dtype=np.int64)
    cells = np.full((len(moves), max(a + b for a, b in MOVES), 2), _NO_CELL, dtype=np.int64)
    for m, (di, dj) in enumerate(moves):
        if di == 0 or dj == 0:
            continue
        k = 0
        sign = 1 if di > 0 else -1
        for ci in range(min(0, di), max(0, di)):
            # over the column [ci, ci + 1] the segment's y spans (dj ci / di, dj (ci + 1) / di), times
            # |di| in integers; it crosses the cell of row cj when that meets (cj, cj + 1)
            lo, hi = sorted((sign * dj * ci, sign * dj * (ci + 1)))
            for cj in range(min(0, dj), max(0, dj)):
                if lo < (cj + 1) * abs(di) and hi > cj * abs(di):
                    cells[m, k] = (ci, cj)
                    k += 1
    return table, np.hypot(table[:, 0], table[:, 1]).astype(float), cells


#: padding of the move table's cells
_NO_CELL = -(1 << 40)
_MOVE_TABLE, _MOVE_LENGTH, _MOVE_CELLS = _move_table()


def _move_masks(blocked: BoolArray, moves: NDArray[np.int64], cells: NDArray[np.int64]) -> NDArray[np.int64]:
    """Which moves leave each lattice point through kept cells only (see the module's notes): bit
    ``m`` of entry ``i (ny + 1) + j`` for move ``m``; a side move needs a kept cell on either side,
    any other every cell its segment crosses (``cells``, as :func:`_move_table` gives them).

    Whole-array operations, one per move and cell it crosses, the bits gathered a byte at a
    time (on 2^20 cells 0.08 -> 0.03 s): the kept cells padded by a ring of blocked ones as wide
    as the longest move, so that a move off the lattice finds none."""
    nx, ny = blocked.shape
    pad = int(np.abs(moves).max()) + 1
    free = np.zeros((nx + 2 * pad, ny + 2 * pad), dtype=bool)
    free[pad:pad + nx, pad:pad + ny] = ~blocked

    def kept(ci: int, cj: int) -> BoolArray:
        """Whether cell (i + ci, j + cj) is kept, for every lattice point (i, j)."""
        view: BoolArray = free[pad + ci:pad + ci + nx + 1, pad + cj:pad + cj + ny + 1]
        return view

    # the bits a byte at a time (eight arrays of bytes, then read as one 64-bit word per point)
    octets = np.zeros((8, nx + 1, ny + 1), dtype=np.uint8)
    shifted = np.empty((nx + 1, ny + 1), dtype=np.uint8)
    for m in range(moves.shape[0]):
        di, dj = int(moves[m, 0]), int(moves[m, 1])
        if dj == 0:
            i0 = min(0, di)
            ok = kept(i0, 0) | kept(i0, -1)
        elif di == 0:
            j0 = min(0, dj)
            ok = kept(0, j0) | kept(-1, j0)
        else:
            ok = kept(int(cells[m, 0, 0]), int(cells[m, 0, 1])).copy()
            for k in range(1, cells.shape[1]):
                if cells[m, k, 0] == _NO_CELL:
                    break
                ok &= kept(int(cells[m, k, 0]), int(cells[m, k, 1]))
        # the move's end on the lattice
        ok[max(nx + 1 - di, 0):] = False
        ok[:max(-di, 0)] = False
        ok[:, max(ny + 1 - dj, 0):] = False
        ok[:, :max(-dj, 0)] = False
        np.left_shift(ok.view(np.uint8), m % 8, out=shifted)
        np.bitwise_or(octets[m // 8], shifted, out=octets[m // 8])
    words = np.ascontiguousarray(np.moveaxis(octets, 0, -1)).view("<i8")
    flat: NDArray[np.int64] = words.reshape(-1).astype(np.int64, copy=False)
    return flat


@jit
def bound_one(x: float, y: float, ox: float, oy: float, side: float, dist: FloatArray) -> float:
    """The lattice bound at one point (see the module's notes); 0 off the lattice."""
    nx, ny = dist.shape[0] - 1, dist.shape[1] - 1
    fi = math.floor((x - ox) / side)
    fj = math.floor((y - oy) / side)
    if not (0 <= fi < nx and 0 <= fj < ny):
        return 0.0
    i, j = int(fi), int(fj)
    d: float = min(min(dist[i, j], dist[i + 1, j]), min(dist[i, j + 1], dist[i + 1, j + 1]))
    return max((d - SLACK * side) / ALPHA, 0.0)


@jit
def _bound_at(points: FloatArray, ox: float, oy: float, side: float, dist: FloatArray) -> FloatArray:
    out = np.empty(points.shape[0])
    for k in range(points.shape[0]):
        out[k] = bound_one(points[k, 0], points[k, 1], ox, oy, side, dist)
    return out


@jit
def bound_in_boxes(boxes: FloatArray, ox: float, oy: float, side: float, dist: FloatArray) -> FloatArray:
    """The smallest lattice bound over each box ``(x0, y0, x1, y1)`` (a lower bound for every point
    in it), shape (N,)."""
    nx, ny = dist.shape[0] - 1, dist.shape[1] - 1
    out = np.empty(boxes.shape[0])
    for k in range(boxes.shape[0]):
        i0 = int(min(max(math.floor((boxes[k, 0] - ox) / side), 0), nx - 1))
        j0 = int(min(max(math.floor((boxes[k, 1] - oy) / side), 0), ny - 1))
        i1 = int(min(max(math.floor((boxes[k, 2] - ox) / side), 0), nx - 1))
        j1 = int(min(max(math.floor((boxes[k, 3] - oy) / side), 0), ny - 1))
        outside = (boxes[k, 0] < ox or boxes[k, 1] < oy or boxes[k, 2] >= ox + nx * side
                   or boxes[k, 3] >= oy + ny * side)
        d = np.inf
        for i in range(i0, i1 + 2):
            for j in range(j0, j1 + 2):
                d = min(d, dist[i, j])
        out[k] = 0.0 if outside else max((d - SLACK * side) / ALPHA, 0.0)
    return out


@jit
def crosses_blocked(ax: float, ay: float, bx: float, by: float, ox: float, oy: float, side: float,
                    blocked: BoolArray) -> bool:
    """Does the segment ``a b`` hold a point inside a blocked cell (so that it is invalid)?

    Points every half cell along it are looked up; a point counts only when it lies inside its
    cell by 1e-6 of the side, so rounding never makes a valid segment look blocked (a blocked
    segment may be missed: the exact check still runs on what passes).
    """
    nx, ny = blocked.shape
    n = int(math.ceil(2.0 * math.hypot(bx - ax, by - ay) / side)) + 1
    for k in range(n + 1):
        t = k / n
        u = (ax + t * (bx - ax) - ox) / side
        v = (ay + t * (by - ay) - oy) / side
        fi = math.floor(u)
        fj = math.floor(v)
        if not (0 <= fi < nx and 0 <= fj < ny):
            continue
        if min(u - fi, fi + 1.0 - u, v - fj, fj + 1.0 - v) < 1e-6:
            continue
        if blocked[int(fi), int(fj)]:
            return True
    return False


_RAY_FIELDS: weakref.WeakKeyDictionary[CollisionChecker, dict[int, FloatArray]] = weakref.WeakKeyDictionary()


def ray_field(checker: CollisionChecker, max_cells: int) -> FloatArray:
    """Per cell of ``lattice(checker, max_cells)``, shape (nx, ny): for a blocked cell, a radius about
    its centre inside which every point lies in blocked cells or off the lattice (both invalid),
    > 0 where there is one; for a kept cell, minus a distance from any of its points to the nearest
    blocked cell (0 when it touches one). For :func:`ray_blocked_at`; computed once per checker.

    From distance transforms of the cells (:func:`chamfer`): a blocked cell whose centre is at least
    ``e`` cells from every kept centre holds every point within ``(e - sqrt 2 / 2) h`` of its
    centre (a kept cell's points are within ``h / sqrt 2`` of its centre); a kept cell at least
    ``e`` cells from every blocked centre is ``(e - sqrt 2) h`` from every blocked point. ``e``:
    the larger of the chessboard distance and the taxicab one over sqrt 2, each at most the
    Euclidean one (and together within 8 % of it, 0.5 % at the median on the warehouse map):
    four chamfer passes, 0.05 s on 2^20 cells where two Euclidean transforms took 0.11 s.
    """
    cached = _RAY_FIELDS.setdefault(checker, {})
    if max_cells not in cached:
        lat = lattice(checker, max_cells)
        blocked = np.pad(lat.blocked, 1, constant_values=True)  # off the lattice: off the domain
        in_board, in_taxi = chamfer(blocked)
        out_board, out_taxi = chamfer(~blocked)
        cached[max_cells] = _ray_rho(blocked, in_board, in_taxi, out_board, out_taxi, lat.side)
    return cached[max_cells]


@jit
def chamfer(cells: BoolArray) -> tuple[NDArray[np.int32], NDArray[np.int32]]:
    """The chessboard and the taxicab distance of every ``cells`` cell to the nearest other one
    (0 at those; -1 everywhere when there is none), as scipy.ndimage.distance_transform_cdt gives
    them: two raster passes, each cell from its neighbours already passed (exact for both metrics),
    both metrics in the same passes."""
    nx, ny = cells.shape
    board = np.zeros((nx, ny), dtype=np.int32)
    taxi = np.zeros((nx, ny), dtype=np.int32)
    far = nx + ny + 2
    any_other = False
    for i in range(nx):
        for j in range(ny):
            if not cells[i, j]:
                any_other = True
                continue
            b = t = far
            if i > 0:
                b = min(b, board[i - 1, j] + 1)
                t = min(t, taxi[i - 1, j] + 1)
                if j > 0:
                    b = min(b, board[i - 1, j - 1] + 1)
                if j < ny - 1:
                    b = min(b, board[i - 1, j + 1] + 1)
            if j > 0:
                b = min(b, board[i, j - 1] + 1)
                t = min(t, taxi[i, j - 1] + 1)
            board[i, j], taxi[i, j] = b, t
    if not any_other:
        board[:, :] = -1
        taxi[:, :] = -1
        return board, taxi
    for i in range(nx - 1, -1, -1):
        for j in range(ny - 1, -1, -1):
            if not cells[i, j]:
                continue
            b, t = board[i, j], taxi[i, j]
            if i < nx - 1:
                b = min(b, board[i + 1, j] + 1)
                t = min(t, taxi[i + 1, j] + 1)
                if j > 0:
                    b = min(b, board[i + 1, j - 1] + 1)
                if j < ny - 1:
                    b = min(b, board[i + 1, j + 1] + 1)
            if j < ny - 1:
                b = min(b, board[i, j + 1] + 1)
                t = min(t, taxi[i, j + 1] + 1)
            board[i, j], taxi[i, j] = b, t
    return board, taxi


@jit
def _ray_rho(blocked: BoolArray, in_board: NDArray[np.int32], in_taxi: NDArray[np.int32],
             out_board: NDArray[np.int32], out_taxi: NDArray[np.int32], h: float) -> FloatArray:
    """:func:`ray_field`'s values, shape (nx, ny), from the padded cells' chessboard and taxicab
    distance transforms (of the blocked cells to the kept ones, and of the kept to the blocked)."""
    nx, ny = blocked.shape[0] - 2, blocked.shape[1] - 2
    inv_root2 = 1.0 / math.sqrt(2.0)
    out = np.empty((nx, ny))
    for i in range(nx):
        for j in range(ny):
            a, b = i + 1, j + 1
            if blocked[a, b]:
                e = max(float(in_board[a, b]), float(in_taxi[a, b]) * inv_root2)
                out[i, j] = max((e - 0.5 * math.sqrt(2.0)) * h * (1.0 - 1e-9) - 1e-9 * h, 0.0)
            else:
                e = max(float(out_board[a, b]), float(out_taxi[a, b]) * inv_root2)
                out[i, j] = -max((e - math.sqrt(2.0)) * h * (1.0 - 1e-9), 0.0)
    return out


@jit_inline
def ray_blocked_at(
    px: float, py: float, ux: float, uy: float, s0: float, s1: float, t0: float, t_max: float,
    rho: FloatArray, ox: float, oy: float, side: float,
) -> tuple[float, float]:
    """The first ``t`` in ``[t0, t_max]`` found at which every ray of a fan is invalid (inf: none, so
    nothing is claimed), and how far the search went: at each ``t``, the point at ``t`` on each ray
    lies within ``s0 + s1 t`` of ``p + t u`` (``p`` and ``u`` the central ray's start and unit
    direction); ``rho`` is :func:`ray_field`'s.

    A sample ``q`` in a blocked cell of centre ``z`` proves the fan blocked at ``t`` when
    ``|q - z| + s0 + s1 t <= rho`` there; kept cells are crossed in steps of their distance to the
    blocked cells, at least half a cell (a step may pass a blocked corner: a proof missed, never a
    false one). Off the lattice, the search ends (reach inf).
    """
    nx, ny = rho.shape
    half = 0.5 * side
    inv = 1.0 / side
    t = t0
    while t <= t_max:
        qx, qy = px + t * ux, py + t * uy
        fi = math.floor((qx - ox) * inv)
        fj = math.floor((qy - oy) * inv)
        if not (0 <= fi < nx and 0 <= fj < ny):
            return math.inf, math.inf
        v = rho[int(fi), int(fj)]
        if v > 0.0:
            if _sample_proves(qx, qy, fi, fj, v - s0 - s1 * t, ox, oy, side):
                return t, t
            t += half
        else:
            t += max(half, -v)
    return math.inf, t


@jit_inline
def ray_proven_at(
    px: float, py: float, ux: float, uy: float, s0: float, s1: float, t: float, rho: FloatArray, ox: float,
    oy: float, side: float,
) -> bool:
    """Is every ray of a fan (as :func:`ray_blocked_at` describes it) proven invalid at ``t``, by the
    one sample there? (A fan next to one proven blocked at ``t`` often is: tried before a cast.)"""
    nx, ny = rho.shape
    qx, qy = px + t * ux, py + t * uy
    fi = math.floor((qx - ox) / side)
    fj = math.floor((qy - oy) / side)
    if not (0 <= fi < nx and 0 <= fj < ny):
        return False
    v = rho[int(fi), int(fj)]
    return v > 0.0 and _sample_proves(qx, qy, fi, fj, v - s0 - s1 * t, ox, oy, side)


@jit_inline
def _sample_proves(qx: float, qy: float, fi: float, fj: float, w: float, ox: float, oy: float, side: float) -> bool:
    """Does the sample ``q`` in blocked cell ``(fi, fj)`` lie within ``w`` of its centre (``w``: the
    cell's :func:`ray_field` radius less the fan's spread there), so that every ray of the fan is
    invalid there? Compared squared: no square root."""
    zx, zy = ox + (fi + 0.5) * side, oy + (fj + 0.5) * side
    return bool(w >= 0.0 and (qx - zx) * (qx - zx) + (qy - zy) * (qy - zy) <= w * w)


@jit_inline
def pseudo_angle(x: float, y: float) -> float:
    """A monotone stand-in for the angle of ``(x, y)`` (not both 0), in ``[0, 4)``: a quarter turn per
    unit, ``y / (|x| + |y|)`` within each quadrant; no trigonometry."""
    if y >= 0.0:
        p = y / (x + y) if x >= 0.0 else 1.0 - x / (y - x)
    else:
        p = 2.0 - y / (-x - y) if x < 0.0 else 3.0 + x / (x - y)
    return p if p < 4.0 else 0.0


@jit_inline
def fan_of_bin(k: int, bins: int) -> tuple[float, float]:
    """Bin ``k`` of ``bins`` of directions by pseudo-angle (:func:`pseudo_angle`): its middle
    direction and half-width (radians, widened for rounding)."""
    e0 = pseudo_angle_inverse(k * (4.0 / bins))
    e1 = pseudo_angle_inverse((k + 1) * (4.0 / bins))
    return 0.5 * (e0 + e1), 0.5 * (e1 - e0) * (1.0 + 1e-9) + 1e-12


@jit_inline
def pseudo_angle_inverse(p: float) -> float:
    """The angle (radians) of the direction of pseudo-angle ``p`` (:func:`pseudo_angle`)."""
    q = math.floor(p)
    r = p - q
    return q * 0.5 * math.pi + math.atan2(r, 1.0 - r)


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    """A prepared world's obstacles changed: the lattices' blocked cells are recomputed where the
    change can reach them (within the clearance and two cells of its boxes), the rest kept, when
    next asked for (:func:`_patch_lattices`); the moves' masks and the ray fields are dropped
    (computed again when asked), and so are the goals' bounds unless obstacles were only added
    (distances then only grow: they stay lower bounds)."""
    if _LATTICES.get(checker):  # patched when next asked (:func:`lattice`): an update stays cheap
        _PENDING.setdefault(checker, []).append(np.asarray(change.boxes, dtype=float).reshape(-1, 4))
    for cache in (_MASKS, _RAY_FIELDS) + ((_BOUNDS,) if change.freed else ()):
        cache.pop(checker, None)


#: the boxes each checker's world changed in since its lattices' blocked cells were patched
_PENDING: weakref.WeakKeyDictionary[CollisionChecker, list[FloatArray]] = weakref.WeakKeyDictionary()


def _patch_lattices(checker: CollisionChecker) -> None:
    """The blocked cells found again where the pending changes can reach them (within the clearance
    and two cells of their boxes), the rest kept."""
    pending = _PENDING.pop(checker, None)
    lats = _LATTICES.get(checker)
    if pending and lats:
        boxes = np.vstack(pending)
        derived = _DERIVED.get(checker, {})
        for max_cells, lat in sorted(lats.items(), key=lambda item: item[1].side):  # (the finer first)
            (ox, oy), side = lat.origin, lat.side
            blocked = lat.blocked.copy()
            fine = lats.get(derived.get(max_cells, -1))
            for i0, i1, j0, j1 in box_windows(boxes, lat.origin, side, lat.shape, checker.clearance + 2.0 * side):
                if fine is not None:
                    blocked[i0:i1, j0:j1] = coarsened(fine, side, lat.shape, (i0, i1, j0, j1))
                else:
                    blocked[i0:i1, j0:j1] = checker.blocked_cells((ox + i0 * side, oy + j0 * side), side,
                                                                  (i1 - i0, j1 - j0))
            lats[max_cells] = Lattice(lat.origin, lat.side, blocked)


CHANGE_HOOKS.append(_world_changed)

