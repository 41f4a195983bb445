"""The exact shortest path keeping a clearance: A* on the tangent-visibility graph.

Grown by a Euclidean clearance ``R``, every convex obstacle corner becomes an
arc of radius ``R`` (radius 0 with no clearance, or for rectangles under the
``"square"`` model) and every disc a circle of its radius plus ``R``; the
shortest path of a disc robot is a chain of straight segments tangent to
these circles and arcs along them (the free space's boundary elsewhere is
straight or concave, where a shortest path never bends). The checker lists
the circles (:meth:`~splinepath.collision.CollisionChecker.tangent_circles`).

Search
------
A state is a point where the path arrives on a circle, with the winding it
keeps around it (counter-clockwise: the obstacle on the left). From a state
the candidates are the tangent segments to every other circle, in both
windings, and to the goal; a candidate's cost adds the arc from the arrival
point to the segment's departure point (it must stay inside the corner's
outward sector) and the segment's length. Candidates are ranked by cost plus
the straight-line distance to the goal (A*, admissible and consistent) and
checked only when they come first (lazily), several at a time: the
segments' exact clearance from the checker, and the arcs' at samples of each
circle taken once. A state dominated by an earlier arrival on the same
circle (cheaper once the free arc between them is added) is not expanded.

Broad phase: an expansion's candidates are generated in shells of cost
(compiled, :func:`_shell`): the first holds those with ``f`` up to 2 % of
the diagonal above the state's own, each next one twice as wide, and a
shell is generated only when the search's frontier reaches it. A grid of
the circles' centres skips whole cells whose lower bound on ``f`` (segment
at least the gap between the circles, heuristic at least the gap to the
goal) lies beyond the shell, so a state sees the circles inside an ellipse
about it and the goal, not the whole world. A batch is done only when no
candidate was left beyond its last shell (neither a circle by that bound nor
a candidate by its own ``f``). A popped candidate that a validation of
several found invalid, or that its circle's first arrival dominates by now,
is passed over with the others like it in one compiled scan
(:func:`_first_live`), not popped one by one.

Walls: a lattice
----------------
In worlds of more than ``LATTICE_MIN_CIRCLES`` circles, the lattice of
:mod:`splinepath.lattice_bound` serves twice: where obstacles block at least
``FILTER_MIN_BLOCKED`` of its cells, its cells proven blocked drop every
candidate segment with a point inside one before it is generated (most
candidates in a cluttered map); where walls block ``BOUND_MIN_BLOCKED``
(maps, mazes), its Dijkstra from the goal bounds the distance through the
free space from below, and the heuristic is the larger of that bound and the
straight line (still admissible: the search stays exact). The bound's lattice
has ``BOUND_CELLS_PER_CIRCLE`` cells per circle (between ``BOUND_CELLS_MIN``
and ``BOUND_CELLS_MAX``): the finer it is, the closer the bound, and its
Dijkstra (once per goal) stays a fraction of the search. On the warehouse
map (17 813 circles, the forward query), 2^19 cells leave 1 283 expansions,
2^20 866 and 2^21 843 (its Dijkstra twice as long); on the depot map the
bound cuts them from 844 (straight line) to 186.

Fans: in worlds of more than ``RAY_MIN_CIRCLES`` circles, the departures
of a state (rays tangent to its circle, in its winding) are binned by
direction; a bin's fan is proven blocked at a ``t`` where a sample of its
middle ray lies deep enough inside the blocked cells (by the distance
transforms of :func:`~splinepath.lattice_bound.ray_field`) that every ray of
the bin is invalid there: first where a neighbouring bin's is, if one sample
proves it (on the warehouse map the walks had taken a third of the shells'
time), else the first such ``t`` a walk along the ray finds. A circle whose two candidates (a state's winding
fixes their directions) leave in fans blocked before their lengths is
skipped before any tangent is computed: on the warehouse map that is all but
2 % of the circles a state's shell reaches.

Cones: a candidate segment's direction differs from its circles' centre line
by at most ``asin(|delta| / dist)``, so circles (and whole far cells of them)
outside the directions the state's remaining sector allows for departure, or
the other circle's sector for arrival, are skipped before their tangents are
computed; the candidates are the same.

Complete, and proven
--------------------
In worlds of more than ``SHELL_MIN_CIRCLES`` circles, connectivity is decided
first (:meth:`CollisionChecker.separation`, from the components of the
grown obstacles, see :mod:`splinepath.geometry.regions`):
ends that a component separates are answered "no path" before any
expansion, with the obstacles that bound the sealed region as the witness.
Otherwise the graph contains a shortest path whenever one exists, so a
search that runs out of states proves that none does. When connectivity is
undecided (a gap within the polygonization's error) a search from the goal
runs beside the one from the start, so a sealed goal (or start) is still
proven in the few expansions its pocket holds, the witness then being the
obstacles that stop rays cast from it.

Resolution: the circles are grown by ``eps = 1e-9 x diagonal`` beyond the
clearance and a segment or arc is free when its clearance is at least
``R + eps / 2``. So touching obstacles, and passages whose free width after
growing is under about ``eps``, are closed (the coordinates cannot resolve
them), and the length is that of the true shortest path to within ``eps``
times the total turning angle (about 1e-8 relative).
"""

from __future__ import annotations

import dataclasses
import heapq
import math
import time
import weakref
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._jit import jit, jit_inline
from ...curves.arcs import Arc, Segment
from ...world.collision import CollisionChecker, Separation
from ..base import PlannerResult, PlannerStatus, as_point, endpoint_failure, finish, positive_budget
from ..registry import PLANNERS
from .lattice_bound import (
    DistanceBound, bound_in_boxes, bound_one, crosses_blocked, fan_of_bin, goal_bound, lattice,
    pseudo_angle, ray_blocked_at, ray_field, ray_proven_at,
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

TWO_PI = 2.0 * math.pi

#: :func:`_circle_cells`' grid: cells' boxes, radii, starts and items; blocks' boxes, radii and starts
CircleCells = tuple[FloatArray, FloatArray, IntArray, IntArray, FloatArray, FloatArray, IntArray]

#: validity tolerance, relative to the domain's diagonal
RELATIVE_TOLERANCE = 1e-9
#: arcs are checked at points this many radians apart
ARC_STEP = math.pi / 90
#: candidates of an expansion checked together at first, and at most (each validation doubles it)
VALIDATE_FIRST, VALIDATE_MAX = 16, 512
#: up to this many circles every expansion takes all its candidates at once
SHELL_MIN_CIRCLES = 512
#: beyond, the first shell of an expansion's candidates spans this much cost past its lower bound,
#: relative to the diagonal (each next shell twice the last)
SHELL_FIRST_SPAN = 0.02
#: beyond this many circles the heuristic adds the lattice's bound (:mod:`splinepath.lattice_bound`)
LATTICE_MIN_CIRCLES = SHELL_MIN_CIRCLES
#: cells of the lattice whose blocked cells filter candidates
FILTER_CELLS = 1 << 17
#: cells of the lattice of the bound: this many per circle, within these limits (its Dijkstra, once
#: per goal, then costs a fraction of the search; the finer it is, the closer the bound: on the
#: warehouse map, 2^19 cells leave 1 283 expansions, 2^20 866, 2^21 843)
BOUND_CELLS_PER_CIRCLE, BOUND_CELLS_MIN, BOUND_CELLS_MAX = 64, 1 << 17, 1 << 20
#: bins of departure directions whose fans :func:`_shell` proves blocked, in worlds of more than
#: RAY_MIN_CIRCLES circles (fewer: the casts cost more than they save; A/B of the search, CPU: the
#: depot map, 1 651 circles, 0.154 s with them, 0.146 s without; the warehouse, 17 813, 0.84 s, 1.30 s)
RAY_BINS, RAY_MIN_CIRCLES = 2048, 4096
#: the filter is used when at least this fraction of the lattice's cells is blocked, the bound
#: when at least that (maps, mazes: walls); in open worlds they cost more than they save
FILTER_MIN_BLOCKED, BOUND_MIN_BLOCKED = 0.05, 0.1


#: the name of earlier versions: the search's outcome is a planner status (FOUND, NO_PATH proven,
#: BUDGET_EXHAUSTED past ``max_expansions``)
SearchStatus = PlannerStatus


@dataclass(frozen=True)
class TangentPath:
    """The outcome of :func:`tangent_search`.

    Attributes
    ----------
    status : PlannerStatus
        ``FOUND``; ``NO_PATH`` (proven); ``BUDGET_EXHAUSTED`` (past ``max_expansions``).
    length : float, metres
        Exact length of the shortest path (inf when none exists).
    points : ndarray, shape (P, 2)
        Start, the tangent points (arcs between them sampled exactly on the
        circles, at most 11.25 degrees apart), goal.
    pieces : tuple
        The path as alternating :class:`Arc` (possibly of zero length) and
        segments ``((x0, y0), (x1, y1))``, start to goal.
    witness : tuple of int
        When ``status`` is NO_PATH: the obstacles (scenario indices; -1 the
        border) that seal the side proven closed.
    sealed : str
        ``"goal"`` or ``"start"``: which end lies in the closed pocket.
    proof : str
        When ``status`` is NO_PATH: ``"components"`` (a component of the grown obstacles
        separates the ends, decided before any search) or ``"search"`` (a side's graph exhausted).
    expansions, checks : int
        States expanded, and candidate segments checked.
    n_circles : int
        Circles of the graph.
    time_s : float
    """

    status: PlannerStatus
    length: float
    points: FloatArray
    pieces: tuple[Arc | Segment, ...]
    witness: tuple[int, ...] = ()
    sealed: str = ""
    proof: str = ""
    expansions: int = 0
    checks: int = 0
    n_circles: int = 0
    time_s: float = field(default=0.0, compare=False)

    @property
    def found(self) -> bool:
        return self.status is PlannerStatus.FOUND


@dataclass
class _State:
    circle: int  # -1: the root point
    wind: float
    angle: float  # arrival angle on the circle
    point: tuple[float, float]
    g: float
    parent: int
    arc: Arc | None  # arc on the parent's circle before the segment
    segment: tuple[tuple[float, float], tuple[float, float]] | None


class _Batch:
    """The candidates of one expansion, generated in shells of cost: shell ``i`` holds, sorted, those
    with ``f`` in ``(lo, hi]``; the next shell is generated when the search's frontier reaches ``hi``."""

    __slots__ = ("parent", "payload", "f", "ids", "target", "valid", "lo", "hi", "span", "final", "block")

    def __init__(self, parent: int, lo: float, span: float) -> None:
        self.parent = parent
        self.payload = np.zeros((0, 8))
        self.f = np.zeros(0)
        self.ids = np.zeros(0, dtype=np.int64)
        self.target: list[int] = []
        self.valid = np.zeros(0, dtype=np.int8)
        self.lo = -math.inf
        self.hi = lo + span
        self.span = span
        self.final = False
        self.block = VALIDATE_FIRST  # candidates the next validation checks together


class _Side:
    """One A* search: from ``root`` toward ``target`` (the other side only proves pockets)."""

    def __init__(
        self, root: FloatArray, target: FloatArray, *, heuristic: bool, centers: FloatArray, radii: FloatArray,
        bound: DistanceBound | None, cells: CircleCells,
    ) -> None:
        self.root = root
        self.target = target
        self.heuristic = heuristic
        self.states: list[_State] = [_State(-1, 1.0, 0.0, (float(root[0]), float(root[1])), 0.0, -1, None, None)]
        self.heap: list[tuple[float, int, int]] = []  # (f, batch, cursor); cursor -1: the next shell
        self.batches: list[_Batch] = []
        self.settled: dict[tuple[int, float], list[tuple[float, float]]] = {}
        # the first arrival settled per candidate id (circle, + n when clockwise): g (inf: none), angle
        self.dom_g = np.full(2 * centers.shape[0], np.inf)
        self.dom_angle = np.zeros(2 * centers.shape[0])
        self.expansions = 0
        self.exhausted = False
        self.bound: DistanceBound | None = None
        # the heuristic's lower bound over each circle (the gap to the target), and over each cell
        # of the circles' grid (the least of its circles')
        self.to_target: FloatArray | None = None
        self.cell_h: FloatArray | None = None
        self.block_h: FloatArray | None = None
        if heuristic:
            self.use_bound(bound, centers, radii, cells)

    def use_bound(
        self, bound: DistanceBound | None, centers: FloatArray, radii: FloatArray, cells: CircleCells,
    ) -> None:
        """The heuristic's lower bounds over each circle, each cell of circles and each block of
        cells, with the lattice's ``bound`` (or the straight line alone when None)."""
        self.bound = bound
        gap = np.maximum(np.hypot(centers[:, 0] - self.target[0], centers[:, 1] - self.target[1]) - radii, 0.0)
        if bound is not None and centers.shape[0]:
            boxes = np.column_stack([centers - radii[:, None], centers + radii[:, None]])
            gap = np.maximum(gap, bound_in_boxes(boxes, bound.origin[0], bound.origin[1], bound.side, bound.dist))
        self.to_target = gap
        _, rmax, start, items, _, _, block_start = cells
        self.cell_h = np.zeros(rmax.shape[0])
        least = np.full(rmax.shape[0], np.inf)  # as cell_h, inf for an empty cell
        if items.size:
            nz = np.flatnonzero(np.diff(start))
            self.cell_h[nz] = least[nz] = np.minimum.reduceat(gap[items], start[nz])
        self.block_h = np.zeros(block_start.shape[0] - 1)
        nzb = np.flatnonzero(np.diff(block_start))
        if nzb.size:
            self.block_h[nzb] = np.minimum.reduceat(least, block_start[nzb])
        self.block_h[~np.isfinite(self.block_h)] = 0.0

    def h(self, point: tuple[float, float] | FloatArray) -> float:
        """The heuristic at ``point``: the straight line to the target, or the lattice's bound."""
        if not self.heuristic:
            return 0.0
        x, y = float(point[0]), float(point[1])
        d = math.hypot(float(self.target[0]) - x, float(self.target[1]) - y)
        if self.bound is not None:
            b = self.bound
            d = max(d, bound_one(x, y, b.origin[0], b.origin[1], b.side, b.dist))
        return d


@jit_inline
def _arc_delta_one(theta_in: float, alpha: float, wind: float, a0: float, sweep: float, tol: float) -> float:
    """The arc angle from the arrival angle ``theta_in`` to the departure angle ``alpha`` turning in
    ``wind``; NaN when the departure leaves the sector ``[a0, a0 + sweep]`` or lies behind the
    arrival (``tol``: angular tolerance)."""
    if sweep >= TWO_PI - 1e-12:
        return (wind * (alpha - theta_in)) % TWO_PI
    u_in = (theta_in - a0) % TWO_PI
    if u_in > TWO_PI - tol:
        u_in -= TWO_PI
    u_out = (alpha - a0) % TWO_PI
    if u_out > TWO_PI - tol:
        u_out -= TWO_PI
    delta = wind * (u_out - u_in)
    if u_out > sweep + tol or delta < -tol:
        return math.nan
    return max(delta, 0.0)


@jit_inline
def _box_f_bound(x0: float, y0: float, x1: float, y1: float, rmax: float, h_least: float, cx: float, cy: float,
                 r1: float, g0: float, use_h: bool, tx: float, ty: float) -> float:
    """A lower bound on ``f`` of the candidates to every circle centred in the box ``(x0, y0, x1, y1)``
    (radii at most ``rmax``) from a state of cost ``g0`` on the circle ``(cx, cy, r1)``: the segment
    is at least the gap, and (``use_h``) the heuristic at least the gap to the target ``(tx, ty)`` or
    ``h_least``, the least of the circles' own bounds."""
    bx = max(x0 - cx, 0.0, cx - x1)
    by = max(y0 - cy, 0.0, cy - y1)
    lb = g0 + max(math.sqrt(bx * bx + by * by) - r1 - rmax, 0.0)
    if use_h:
        dx = max(x0 - tx, 0.0, tx - x1)
        dy = max(y0 - ty, 0.0, ty - y1)
        lb += max(math.sqrt(dx * dx + dy * dy) - rmax, h_least)
    return lb


@jit_inline
def _box_off_cone(x0: float, y0: float, x1: float, y1: float, cx: float, cy: float, far: float, e1x: float,
                  e1y: float, e2x: float, e2y: float) -> bool:
    """Is the box at least ``far`` from ``(cx, cy)`` and wholly outside one side of the cone between
    the directions ``e1`` and ``e2`` (see :func:`_shell`)?"""
    if math.hypot(max(x0 - cx, 0.0, cx - x1), max(y0 - cy, 0.0, cy - y1)) < far:
        return False
    out1 = out2 = True
    for corner in range(4):
        vx = (x0 if corner % 2 == 0 else x1) - cx
        vy = (y0 if corner < 2 else y1) - cy
        out1 = out1 and e1x * vy - e1y * vx < 0.0
        out2 = out2 and vx * e2y - vy * e2x < 0.0
    return out1 or out2


@jit
def _shell(
    c1: FloatArray, r1: float, wind: float, g0: float, circle_in: int, theta_in: float, a0_in: float,
    sweep_in: float, centers: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray,
    to_target: FloatArray, use_h: bool, target: FloatArray, lo: float, hi: float, cap: float, ang_tol: float,
    cell_box: FloatArray, cell_rmax: FloatArray, cell_start: IntArray, cell_items: IntArray,
    block_box: FloatArray, block_rmax: FloatArray, block_start: IntArray, bound_dist: FloatArray, bound_ox: float,
    bound_oy: float, bound_side: float, blocked: NDArray[np.bool_],
    blocked_ox: float, blocked_oy: float, blocked_side: float, cell_h: FloatArray, block_h: FloatArray,
    cones: FloatArray,
    prune: bool, dom_g: FloatArray, dom_angle: FloatArray, arc_clear: NDArray[np.int8], eps: float,
    ray_rho: FloatArray, ray_ox: float, ray_oy: float, ray_side: float,
) -> tuple[FloatArray, FloatArray, IntArray, bool]:
    """The candidates of a state with ``f`` in ``(lo, hi]`` and below ``cap``, sorted by ``f``.

    The state arrived on circle ``circle_in`` (-1: a root point, ``r1`` 0) at ``theta_in`` with
    winding ``wind`` and cost ``g0``. Candidates are the segments tangent to every circle in both
    windings (ids ``k`` and ``k + n``), leaving the state's circle inside its sector in its winding
    and arriving inside the other's sector, and the segment to ``target`` (id ``2 n``). A circle is
    skipped when a lower bound on its candidates' ``f`` exceeds ``hi`` (the segment is at least the
    gap between the circles; the heuristic, when ``use_h``, at least ``to_target`` for the circle),
    and so is a whole cell of circles (``cell_box`` rows ``x0, y0, x1, y1`` bound the centres of
    ``cell_items[cell_start[i]:cell_start[i + 1]]``, ``cell_rmax`` their radii, ``cell_h`` the
    least ``to_target`` of its circles) by the same bound, and a whole block of cells first
    (``block_box``, ``block_rmax``, ``block_h`` alike, over cells ``block_start[b]`` to
    ``block_start[b + 1]``; see :func:`_circle_cells`).

    The heuristic is the straight line to the target, or the lattice's bound
    (:mod:`splinepath.lattice_bound`) when ``bound_dist`` is not empty. A candidate whose segment
    has a point inside a ``blocked`` cell of a lattice (when not empty) is invalid, and dropped.
    With ``prune``, circles outside the cones of directions the departure (the state's sector
    left) and the arrival (the other's sector, see :func:`_arrival_cones`) allow are skipped
    before their tangents are computed: the same candidates, sooner. A candidate already
    dominated by the first arrival settled on its circle and winding (``dom_g``, ``dom_angle``
    per id; inf: none) is dropped where that circle's arcs are all free (``arc_clear`` 1), the
    test the search makes when it pops one (arrivals only accumulate: it stays dominated).

    Returns rows ``(g, departure angle, arrival angle, departure x, y, arrival x, y, arc angle)``,
    their ``f`` and ids, and whether no circle was left out by the bound on ``f`` (so that none
    is left for a later shell).
    """
    n = centers.shape[0]
    half = 0.5 * math.pi
    lattice_h = bound_dist.size > 0
    # The departures left to the state, as a cone of travel directions (mid (mx, my), half-angle
    # dep_a): a segment's direction differs from the centres' by asin(|delta| / dist) at most,
    # so a circle outside the cone widened by that is skipped before any trigonometry.
    dep_cone = prune and circle_in >= 0 and sweep_in < TWO_PI - 1e-12
    mx = my = dep_cos = dep_sin = 0.0
    if dep_cone:
        u_in = (theta_in - a0_in) % TWO_PI
        if u_in > TWO_PI - ang_tol:
            u_in -= TWO_PI
        d_lo, d_hi = (a0_in + u_in, a0_in + sweep_in) if wind > 0 else (a0_in, a0_in + u_in)
        dep_a = 0.5 * max(d_hi - d_lo, 0.0) + CONE_TOLERANCE
        mid = 0.5 * (d_lo + d_hi) + wind * half
        mx, my = math.cos(mid), math.sin(mid)
        dep_cos, dep_sin = math.cos(dep_a), math.sin(dep_a)
        dep_cone = dep_a <= half
    # Whole cells of centres at least 8 (r1 + the largest radius) away are tested against the cone
    # widened by asin(1 / 8): outside one of its two sides, none of their circles is a candidate.
    rmax_all = 0.0
    for i in range(cell_rmax.shape[0]):  # (not .max(): it would load numba's linear algebra, and scipy.linalg)
        rmax_all = max(rmax_all, cell_rmax[i])
    far = 8.0 * (r1 + rmax_all)
    cell_cone = False
    e1x = e1y = e2x = e2y = 0.0
    if dep_cone:
        wide = dep_a + math.asin(0.125)
        if wide <= half:
            cell_cone = True
            mid_a = math.atan2(my, mx)
            e1x, e1y = math.cos(mid_a - wide), math.sin(mid_a - wide)
            e2x, e2y = math.cos(mid_a + wide), math.sin(mid_a + wide)
    filtered = blocked.size > 0
    # Fans of departures: bin k of RAY_BINS holds the departures (rays tangent to the state's circle
    # in its winding) of directions of pseudo-angle in [4 k, 4 (k + 1)) / RAY_BINS; fan_t[k] a t at
    # which all its rays are proven invalid: where a neighbouring fan is, when one sample there
    # proves it (ray_proven_at), else the first found by a cast (ray_blocked_at, as far as a circle
    # needs it, when it first does). A circle whose two candidates' fans are blocked before their
    # lengths is skipped: both segments hold an invalid point.
    cull = ray_rho.size > 0
    nb = RAY_BINS if cull else 0
    fan_t = np.full(nb, math.inf)  # where the fan is proven blocked (inf: not yet)
    fan_reach = np.full(nb, np.nan)  # how far it was searched (NaN: not cast)
    fan_dir = np.zeros(nb)
    fan_half = np.zeros(nb)
    pick = np.empty(n, dtype=np.int64)
    m = 0
    everything = True  # no circle left for a later shell
    for blk in range(block_rmax.shape[0]):
        if cell_start[block_start[blk]] == cell_start[block_start[blk + 1]]:
            continue  # no circle
        x0, y0, x1, y1 = block_box[blk, 0], block_box[blk, 1], block_box[blk, 2], block_box[blk, 3]
        if hi < math.inf and _box_f_bound(x0, y0, x1, y1, block_rmax[blk], block_h[blk], c1[0], c1[1], r1, g0,
                                          use_h, target[0], target[1]) > hi:  # the cells' bound, for the block
            everything = False
            continue
        if cell_cone and _box_off_cone(x0, y0, x1, y1, c1[0], c1[1], far, e1x, e1y, e2x, e2y):
            continue  # the far cells' cone test (below), for the whole block
        for i in range(block_start[blk], block_start[blk + 1]):
            a = cell_start[i]
            b = cell_start[i + 1]
            if a == b:
                continue
            x0, y0, x1, y1 = cell_box[i, 0], cell_box[i, 1], cell_box[i, 2], cell_box[i, 3]
            if hi < math.inf and _box_f_bound(x0, y0, x1, y1, cell_rmax[i], cell_h[i], c1[0], c1[1], r1, g0, use_h,
                                              target[0], target[1]) > hi:
                everything = False
                continue
            # cells of centres at least `far` away, outside one side of the widened cone: none of
            # their circles is a candidate
            if cell_cone and _box_off_cone(x0, y0, x1, y1, c1[0], c1[1], far, e1x, e1y, e2x, e2y):
                continue
            for q in range(a, b):
                c = cell_items[q]
                dx, dy = centers[c, 0] - c1[0], centers[c, 1] - c1[1]
                dist = math.hypot(dx, dy)
                lb = g0 + max(dist - r1 - radii[c], 0.0)
                if use_h:
                    lb += to_target[c]
                if lb > hi:
                    everything = False
                    continue
                if dep_cone and dist > 0.0:
                    sn = min((r1 + radii[c]) / dist, 1.0)
                    if (dx * mx + dy * my) / dist < dep_cos * math.sqrt(1.0 - sn * sn) - dep_sin * sn:
                        continue
                if cull and dist > r1 + radii[c]:
                    # the state's two candidates to this circle (arriving in either winding): lengths
                    # sqrt(dist^2 - delta^2), directions the centre line turned by atan2(delta, length);
                    # skipped when both fans are proven blocked before
                    open_fan = False
                    for s_arr in (1.0, -1.0):
                        dl = wind * r1 - s_arr * radii[c]
                        lc = math.sqrt(dist * dist - dl * dl)
                        kb = min(int(pseudo_angle(dx * lc - dy * dl, dy * lc + dx * dl) * (0.25 * RAY_BINS)),
                                 RAY_BINS - 1)
                        if fan_t[kb] == math.inf and not fan_reach[kb] >= lc:  # (NaN: not cast)
                            fresh = fan_reach[kb] != fan_reach[kb]
                            if fresh:  # not cast yet: the bin's middle ray and half-width
                                fan_dir[kb], fan_half[kb] = fan_of_bin(kb, RAY_BINS)
                                fan_reach[kb] = 0.0
                            ux, uy = math.cos(fan_dir[kb]), math.sin(fan_dir[kb])
                            px, py = c1[0] + r1 * wind * uy, c1[1] - r1 * wind * ux
                            if fresh:  # first where the neighbouring fans are proven blocked
                                for nbk in (kb - 1, kb + 1, kb - 2, kb + 2):
                                    tn = fan_t[nbk % RAY_BINS]
                                    if tn < lc and ray_proven_at(px, py, ux, uy, fan_half[kb] * r1, fan_half[kb], tn,
                                                                 ray_rho, ray_ox, ray_oy, ray_side):
                                        fan_t[kb] = tn
                                        break
                            if fan_t[kb] == math.inf:
                                fan_t[kb], fan_reach[kb] = ray_blocked_at(
                                    px, py, ux, uy, fan_half[kb] * r1, fan_half[kb], fan_reach[kb],
                                    max(lc, 2.0 * fan_reach[kb]), ray_rho, ray_ox, ray_oy, ray_side,
                                )
                        if not fan_t[kb] < lc:
                            open_fan = True
                            break
                    if not open_fan:
                        continue
                pick[m] = c
                m += 1
    rows = np.empty((2 * m + 1, 8))
    fs = np.empty(2 * m + 1)
    ids = np.empty(2 * m + 1, dtype=np.int64)
    k = 0
    half = 0.5 * math.pi
    for w in range(2):
        s2 = 1.0 if w == 0 else -1.0
        for j in range(m + (1 if w == 1 else 0)):
            is_target = w == 1 and j == m
            if is_target:
                cx, cy, r2, s2 = target[0], target[1], 0.0, 1.0
            else:
                c = pick[j]
                if c == circle_in:
                    continue
                cx, cy, r2 = centers[c, 0], centers[c, 1], radii[c]
            dx, dy = cx - c1[0], cy - c1[1]
            dist2 = dx * dx + dy * dy
            delta = wind * r1 - s2 * r2
            l2 = dist2 - delta * delta
            if not l2 > 1e-24 * max(dist2, 1e-300):
                continue
            if not is_target:
                dist = math.sqrt(dist2)
                ux, uy = dx / dist, dy / dist
                if prune and cones[c, 2] > 0.0:  # the arrival's cone: the target circle's sector, turned by the winding
                    sn = min(abs(delta) / dist, 1.0)
                    if s2 * (uy * cones[c, 0] - ux * cones[c, 1]) < cones[c, 2] * math.sqrt(1.0 - sn * sn) - cones[c, 3] * sn:
                        continue
            length = math.sqrt(l2)
            # The segment's direction phi, the centre line turned by atan2(delta, length), as its
            # cosine and sine (no trigonometry yet): the arrival point, at phi - s2 pi / 2, and the
            # heuristic there bound f from below before any angle is computed.
            cph = (dx * length - dy * delta) / dist2
            sph = (dy * length + dx * delta) / dist2
            p2x, p2y = cx + r2 * s2 * sph, cy - r2 * s2 * cph
            hd = 0.0
            if use_h:
                hd = math.hypot(target[0] - p2x, target[1] - p2y)
                if lattice_h and not is_target:
                    hd = max(hd, bound_one(p2x, p2y, bound_ox, bound_oy, bound_side, bound_dist))
            if g0 + length + hd >= cap:
                continue
            if g0 + length + hd > hi:  # left for a later shell
                everything = False
                continue
            phi = math.atan2(sph, cph)
            dep = phi - wind * half
            arr = phi - s2 * half
            if not is_target and sweeps[c] < TWO_PI - 1e-12:
                u = (arr - a0s[c]) % TWO_PI
                if not (u <= sweeps[c] + ang_tol or u >= TWO_PI - ang_tol):
                    continue
            d_arc = 0.0
            if circle_in >= 0:
                d_arc = _arc_delta_one(theta_in, dep, wind, a0_in, sweep_in, ang_tol)
                if d_arc != d_arc:
                    continue
            g = g0 + r1 * d_arc + length
            if not is_target:
                k_id = c if w == 0 else c + n
                if dom_g[k_id] < math.inf and arc_clear[c] == 1:
                    d_dom = _arc_delta_one(dom_angle[k_id], arr, s2, a0s[c], sweeps[c], ang_tol)
                    if d_dom == d_dom and dom_g[k_id] + r2 * d_dom <= g + eps:
                        continue
            f = g + hd
            if not (f > lo and f < cap):
                continue
            if f > hi:  # left for a later shell
                everything = False
                continue
            # the departure point, at phi - wind pi / 2
            p1x, p1y = c1[0] + r1 * wind * sph, c1[1] - r1 * wind * cph
            if filtered and crosses_blocked(p1x, p1y, p2x, p2y, blocked_ox, blocked_oy, blocked_side, blocked):
                continue
            rows[k, 0] = g
            rows[k, 1] = dep
            rows[k, 2] = arr
            rows[k, 3] = p1x
            rows[k, 4] = p1y
            rows[k, 5] = p2x
            rows[k, 6] = p2y
            rows[k, 7] = d_arc
            fs[k] = f
            ids[k] = 2 * n if is_target else (c if w == 0 else c + n)
            k += 1
    order = np.argsort(fs[:k], kind="mergesort")
    return rows[order], fs[order], ids[order], everything


@jit
def _first_live(
    ids: IntArray, payload: FloatArray, valid: NDArray[np.int8], cur: int, n: int, dom_g: FloatArray,
    dom_angle: FloatArray, arc_clear: NDArray[np.int8], a0s: FloatArray, sweeps: FloatArray, radii: FloatArray,
    eps: float, ang_tol: float,
) -> int:
    """The first candidate of a batch from ``cur`` on (``ids``, ``payload`` as :func:`_shell`
    returns them, ``valid`` as validated: 0 invalid) not known to be invalid, nor dominated by
    the first arrival settled on its circle and winding by :func:`_shell`'s test (``ids.size``
    when none): those before it would be popped only to be dropped (arrivals only accumulate,
    so they stay dominated)."""
    k = cur
    while k < ids.size:
        if valid[k] == 0:
            k += 1
            continue
        t = ids[k]
        if t >= 2 * n:
            return k
        c = t % n
        if dom_g[t] == math.inf or arc_clear[c] != 1:
            return k
        wind = 1.0 if t < n else -1.0
        d_dom = _arc_delta_one(dom_angle[t], payload[k, 2], wind, a0s[c], sweeps[c], ang_tol)
        if not (d_dom == d_dom and dom_g[t] + radii[c] * d_dom <= payload[k, 0] + eps):
            return k
        k += 1
    return k


#: radians the cones of :func:`_shell` are widened by (far above rounding: they only skip circles
#: the exact tests would reject)
CONE_TOLERANCE = 1e-6


#: each checker's arc sample grids (circle -> step, prefix sums of blocked samples, full circle)
_ARC_GRIDS: weakref.WeakKeyDictionary[CollisionChecker, dict[int, tuple[float, IntArray, bool]]] = (
    weakref.WeakKeyDictionary()
)


def _arrival_cones(a0s: FloatArray, sweeps: FloatArray) -> FloatArray:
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


#: cells of the circles' grid per side of a block (:func:`_circle_cells`)
BLOCK = 4


def _circle_cells(centers: FloatArray, radii: FloatArray) -> CircleCells:
    """A uniform grid over the circles' centres, about four per cell, for :func:`_shell`'s broad
    phase: each cell's bounding box of centres, largest radius, and its circles (CSR); and blocks
    of ``BLOCK`` x ``BLOCK`` cells (numbered so that each block's cells are consecutive): each
    block's bounding box, largest radius, and its cells (``block_start[b]`` to
    ``block_start[b + 1]``)."""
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
    box, rmax = _group_boxes(cell, centers, centers, radii, side * side)
    n_blocks = blocks_per_side * blocks_per_side
    block_cells = np.bincount(block_of, minlength=n_blocks)
    block_start = np.concatenate([[0], np.cumsum(block_cells)]).astype(np.int64)
    cell_block = np.repeat(np.arange(n_blocks), block_cells)  # per cell, in the new order
    block_box, block_rmax = _group_boxes(cell_block, box[:, :2], box[:, 2:], rmax, n_blocks)
    return box, rmax, start, items, block_box, block_rmax, block_start


def _group_boxes(group: IntArray, lo: FloatArray, hi: FloatArray, radius: FloatArray, n: int) -> tuple[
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


def tangent_search(
    checker: CollisionChecker,
    start: tuple[float, float] | FloatArray,
    goal: tuple[float, float] | FloatArray,
    *,
    max_expansions: int = 1_000_000,
    use_lattice: bool | None = None,
) -> TangentPath:
    """The exact shortest path from ``start`` to ``goal`` keeping ``checker.clearance``, or a proof
    that none exists (see the module's notes).

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
        Both must be valid points of the checker.
    max_expansions : int
        A safety cap on expanded states; past it the search ends with the
        status ``BUDGET_EXHAUSTED`` (no answer is guessed).
    use_lattice : bool or None
        Whether the lattice's filter and bound serve the search (see "Walls:
        a lattice"); None: where they pay. The path is the same either way.

    Returns
    -------
    TangentPath
    """
    t0 = time.perf_counter()
    circ = checker.tangent_circles()
    eps = RELATIVE_TOLERANCE * checker.diagonal
    # Circles one resolution step wider than the clearance; free means clearance >= R + eps / 2:
    # touching obstacles and gaps under eps of free width are closed, tangents clear their own circles.
    # the centres C-contiguous whatever order the world's arrays came in, so that a centre's row is
    # contiguous as a root point is: _shell then has one signature to load from numba's cache, not
    # one more for strided rows (~8 ms at every start-up)
    centers, a0s, sweeps = np.ascontiguousarray(circ.center), circ.a0, circ.sweep
    radii = circ.radius + eps
    n_c = centers.shape[0]
    req = checker.clearance + 0.5 * eps
    ang_tol = 1e-9
    s_arr = np.asarray(start, dtype=float)
    g_arr = np.asarray(goal, dtype=float)
    # Candidates: every circle in both windings (id k: circle k % n_c, winding + for k < n_c), and
    # the target (id 2 n_c).
    # Large worlds: the lattice's bound on the distance to the goal through the free space.
    # Large worlds: cells proven blocked drop candidates before they are checked, and (a coarser
    # lattice) bound the distance to the goal through the free space, for the heuristic.
    wanted = n_c > LATTICE_MIN_CIRCLES if use_lattice is None else use_lattice
    fine = lattice(checker, FILTER_CELLS) if wanted else None
    blocked_share = float(fine.blocked.mean()) if fine is not None else 0.0
    # open worlds: the filter and the bound would cost more than they save
    with_bound = fine is not None and (use_lattice is True or blocked_share >= BOUND_MIN_BLOCKED)
    if use_lattice is None and blocked_share < FILTER_MIN_BLOCKED:
        fine = None
    bound_cells = min(max(BOUND_CELLS_PER_CIRCLE * n_c, BOUND_CELLS_MIN), BOUND_CELLS_MAX)
    bound = goal_bound(checker, bound_cells, g_arr) if with_bound else None
    no_cells = np.zeros((0, 0), dtype=bool)
    # the finer of the lattices in use proves fans of departures blocked (see _shell)
    ray_cells = (bound_cells if with_bound else FILTER_CELLS if fine is not None else 0) if n_c > RAY_MIN_CIRCLES else 0
    if ray_cells:
        ray_lat = lattice(checker, ray_cells)
        ray_rho, ray_ox, ray_oy, ray_side = ray_field(checker, ray_cells), *ray_lat.origin, ray_lat.side
    else:
        ray_rho, ray_ox, ray_oy, ray_side = np.zeros((0, 0)), 0.0, 0.0, 1.0
    cells = _circle_cells(centers, radii)
    sides = [
        _Side(s_arr, g_arr, heuristic=True, centers=centers, radii=radii, bound=bound,
              cells=cells),
        _Side(g_arr, s_arr, heuristic=False, centers=centers, radii=radii, bound=None, cells=cells),
    ]
    checks = 0
    best: tuple[float, int] | None = None  # (length, state) reaching the goal from the start side
    no_bound = np.zeros(0)
    no_grid = np.zeros((0, 0))
    cell_zero, block_zero = np.zeros(cells[1].shape[0]), np.zeros(cells[5].shape[0])
    cones = _arrival_cones(a0s, sweeps)
    # Worlds of few circles take every candidate at once; larger ones in shells of cost.
    first_span = math.inf if n_c <= SHELL_MIN_CIRCLES else SHELL_FIRST_SPAN * checker.diagonal

    # Validity at the threshold: the same world kept at the clearance req (exact tests, early exits).
    strict = checker.with_clearance(req)

    def seg_ok(a: FloatArray, b: FloatArray) -> NDArray[np.bool_]:
        nonlocal checks
        checks += a.shape[0]
        ok: NDArray[np.bool_] = strict.segments_valid(a, b)
        return ok

    # Each circle's sector sampled once, lazily, every ARC_STEP at most: an arc is free when no
    # sample inside it is blocked (prefix sums of the blocked samples; a full circle's over two
    # turns, for arcs across its start angle). Kept with the checker: they do not depend on the ends.
    arc_grids = _ARC_GRIDS.setdefault(checker, {})
    # per circle: 1 when no sample of its sector is blocked (every arc of it free), 0 when one is,
    # -1 not sampled yet
    arc_clear = np.full(n_c, -1, dtype=np.int8)
    for c_known, grid in arc_grids.items():
        arc_clear[c_known] = 1 if grid[1][-1] == 0 else 0

    def arc_grid(c: int) -> tuple[float, IntArray, bool]:
        got = arc_grids.get(c)
        if got is None:
            sweep = float(sweeps[c])
            full = sweep >= TWO_PI - 1e-12
            k = max(int(math.ceil(sweep / ARC_STEP)), 1)
            step_c = sweep / k
            ang = float(a0s[c]) + step_c * np.arange(k if full else k + 1)
            pts = centers[c] + float(radii[c]) * np.column_stack([np.cos(ang), np.sin(ang)])
            blocked = ~strict.points_valid(pts)
            if full:
                blocked = np.concatenate([blocked, blocked])
            got = (step_c, np.concatenate([[0], np.cumsum(blocked)]).astype(np.int64), full)
            arc_grids[c] = got
            arc_clear[c] = 1 if got[1][-1] == 0 else 0
        return got

    radii_l, a0s_l, sweeps_l = radii.tolist(), a0s.tolist(), sweeps.tolist()

    def arc_origin(c: int, theta: float) -> tuple[float, IntArray, bool, float] | None:
        """Circle ``c``'s sample grid and the position of ``theta`` on its sector, or None when
        every arc of it is free (radius 0, or no blocked sample)."""
        if radii_l[c] == 0.0:
            return None
        step_c, prefix, full = arc_grid(c)
        if prefix[-1] == 0:
            return None
        u = (theta - a0s_l[c]) % TWO_PI
        if not full and u > TWO_PI - ang_tol:
            u -= TWO_PI
        return step_c, prefix, full, u

    def arc_free(c: int, theta: float, wind: float, delta: float) -> bool:
        """:func:`arcs_free` of one arc, in plain floats (the dominance test's, once per arrival)."""
        origin = arc_origin(c, theta)
        if origin is None:
            return True
        step_c, prefix, full, u = origin
        lo = u - delta if wind < 0 else u
        if full:
            lo %= TWO_PI
        k1 = max(math.ceil(lo / step_c - 1e-9), 0)
        k2 = min(math.floor((lo + delta) / step_c + 1e-9), prefix.size - 2)
        return k2 < k1 or int(prefix[k2 + 1] - prefix[k1]) == 0

    def arcs_free(c: int, theta: float, wind: float, delta: FloatArray) -> NDArray[np.bool_]:
        """Are the arcs of circle ``c`` from ``theta`` turning ``delta`` (>= 0) in ``wind`` free?
        (No sample inside the arc is blocked.)"""
        origin = arc_origin(c, theta)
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

    def expand(side: _Side, k: int, f_min: float | None = None) -> None:
        """Expand state ``k``, whose ``f`` is ``f_min`` (its candidate's, as _shell computed it), or
        computed here (the root)."""
        st = side.states[k]
        side.expansions += 1
        if f_min is None:
            f_min = st.g + side.h(st.point)
        b = len(side.batches)
        side.batches.append(_Batch(k, f_min, first_span))
        generate(side, b)

    def generate(side: _Side, b: int) -> None:
        """Shell ``(lo, hi]`` of batch ``b``'s candidates: sorted into the batch, its head on the heap."""
        batch = side.batches[b]
        st = side.states[batch.parent]
        c1 = np.asarray(st.point) if st.circle < 0 else centers[st.circle]
        r1 = 0.0 if st.circle < 0 else float(radii[st.circle])
        hi = batch.hi
        if side is sides[0] and best is not None:
            hi = min(hi, best[0] - eps)
        cap = best[0] - eps if side is sides[0] and best is not None else math.inf
        on = st.circle
        sb = side.bound
        rows, f, ids, everything = _shell(
            c1, r1, st.wind, st.g, on, st.angle, float(a0s[on]) if on >= 0 else 0.0,
            float(sweeps[on]) if on >= 0 else 0.0, centers, radii, a0s, sweeps,
            side.to_target if side.to_target is not None else no_bound, side.to_target is not None,
            side.target, batch.lo, hi, cap, ang_tol, *cells,
            sb.dist if sb is not None else no_grid, *(sb.origin if sb is not None else (0.0, 0.0)),
            sb.side if sb is not None else 1.0,
            fine.blocked if fine is not None else no_cells, *(fine.origin if fine is not None else (0.0, 0.0)),
            fine.side if fine is not None else 1.0,
            side.cell_h if side.cell_h is not None else cell_zero,
            side.block_h if side.block_h is not None else block_zero, cones, True,
            side.dom_g, side.dom_angle, arc_clear, eps, ray_rho, ray_ox, ray_oy, ray_side,
        )
        to_goal = st.g + max(float(np.hypot(*(side.target - c1))) - r1, 0.0)
        batch.final = math.isinf(hi) or (everything and to_goal <= hi) or hi < batch.hi
        batch.payload = rows
        batch.f = f
        batch.ids = ids
        batch.target = ids.tolist()
        batch.valid = np.full(ids.size, -1, dtype=np.int8)
        if ids.size:
            heapq.heappush(side.heap, (float(batch.f[0]), b, 0))
        else:
            next_shell(side, b)

    def next_shell(side: _Side, b: int) -> None:
        batch = side.batches[b]
        if not batch.final:
            heapq.heappush(side.heap, (batch.hi, b, -1))

    def dominated(side: _Side, circle: int, wind: float, angle: float, g: float) -> bool:
        settled = side.settled.get((circle, wind))
        if not settled:
            return False
        r, a0, sweep = radii_l[circle], a0s_l[circle], sweeps_l[circle]
        for ang_i, g_i in settled:
            d = _arc_delta_one(ang_i, angle, wind, a0, sweep, ang_tol)
            if d == d and g_i + r * d <= g + eps:
                # Only when the arc between the two arrivals is free: another obstacle
                # overlapping the circle may block it (then both arrivals are needed).
                if arc_free(circle, ang_i, wind, d):
                    return True
        return False

    def validate(side: _Side, b: int, cur: int) -> None:
        """Check the segments and arcs of the next candidates of batch ``b``, from ``cur``, at once.

        They are still taken in order of cost; checking a few ahead only saves calls, and each
        validation of a batch checks twice as many as the last (a pocket's states meet mostly
        blocked candidates, and need them all checked)."""
        batch = side.batches[b]
        payload, valid = batch.payload, batch.valid
        parent = side.states[batch.parent]
        idx = np.arange(cur, min(cur + batch.block, valid.size))
        batch.block = min(2 * batch.block, VALIDATE_MAX)
        idx = idx[valid[idx] < 0]
        rows = payload[idx]
        ok = seg_ok(rows[:, 3:5], rows[:, 5:7])
        if parent.circle >= 0:
            ok &= arcs_free(parent.circle, parent.angle, parent.wind, rows[:, 7])
        valid[idx] = ok.astype(np.int8)

    def step(side: _Side) -> int | None:
        """Pop one candidate; return the state index reaching the target, if this one does."""
        nonlocal best
        while side.heap:
            f, b, cur = heapq.heappop(side.heap)
            if side is sides[0] and best is not None and f >= best[0] - eps:
                side.heap.clear()
                return None
            batch = side.batches[b]
            if cur < 0:  # the frontier reached the end of this batch's shell: generate the next
                batch.lo, batch.span = batch.hi, 2.0 * batch.span
                batch.hi = batch.lo + batch.span
                generate(side, b)
                continue
            # candidates found invalid by a validation of several, or dominated since they were
            # generated, are passed over at once (each would be popped only to be dropped)
            live = _first_live(batch.ids, batch.payload, batch.valid, cur, n_c, side.dom_g, side.dom_angle,
                               arc_clear, a0s, sweeps, radii, eps, ang_tol)
            if live > cur:
                if live < len(batch.target):
                    heapq.heappush(side.heap, (float(batch.f[live]), b, live))
                else:
                    next_shell(side, b)
                continue
            if cur + 1 < len(batch.target):
                heapq.heappush(side.heap, (float(batch.f[cur + 1]), b, cur + 1))
            else:
                next_shell(side, b)
            g, dep, arr, p1x, p1y, p2x, p2y, delta = batch.payload[cur].tolist()
            t = batch.target[cur]
            k = batch.parent
            parent = side.states[k]
            to_target = t == 2 * n_c
            circle = -2 if to_target else t % n_c
            wind = 1.0 if to_target or t < n_c else -1.0
            if not to_target and dominated(side, circle, wind, arr, g):
                continue
            if batch.valid[cur] < 0:
                validate(side, b, cur)
            if not batch.valid[cur]:
                continue
            arc = None
            if parent.circle >= 0:
                arc = Arc(
                    (float(centers[parent.circle, 0]), float(centers[parent.circle, 1])),
                    float(radii[parent.circle]), parent.angle, parent.wind * delta,
                )
            side.states.append(_State(circle, wind, arr, (p2x, p2y), g, k, arc, ((p1x, p1y), (p2x, p2y))))
            j = len(side.states) - 1
            if to_target:
                return j
            side.settled.setdefault((circle, wind), []).append((arr, g))
            k_id = circle if wind > 0 else circle + n_c
            if side.dom_g[k_id] == math.inf:
                side.dom_g[k_id], side.dom_angle[k_id] = g, arr
            expand(side, j, f)
            return None
        side.exhausted = True
        return None

    if not seg_ok(s_arr[None], g_arr[None])[0]:
        # Connectivity first, in worlds large enough for it to pay (it loads shapely and scipy's
        # graphs): the grown obstacles' components decide most of them at once.
        sep = checker.separation(s_arr, g_arr, eps) if n_c > SHELL_MIN_CIRCLES else Separation("undecided")
        if sep.verdict == "separated":
            return TangentPath(
                PlannerStatus.NO_PATH, math.inf, np.zeros((0, 2)), (), witness=sep.witness, sealed=sep.sealed,
                proof="components", checks=checks, n_circles=n_c, time_s=time.perf_counter() - t0,
            )
        # connected: no pocket to prove, the search from the start alone finds the path
        connected = sep.verdict == "connected"
        for side in sides[: 1 if connected else 2]:
            expand(side, 0)
        turn = 0
        while True:
            main = sides[0]
            if main.exhausted:
                return _no_path(checker, "start", s_arr, main, checks, n_c, t0)
            back = sides[1]
            if back.exhausted and not connected:
                return _no_path(checker, "goal", g_arr, back, checks, n_c, t0)
            if main.expansions + back.expansions > max_expansions:
                return TangentPath(PlannerStatus.BUDGET_EXHAUSTED, math.inf, np.zeros((0, 2)), (),
                                   expansions=main.expansions + back.expansions, checks=checks, n_circles=n_c,
                                   time_s=time.perf_counter() - t0)
            if best is not None and not main.heap:
                break
            if turn % 2 == 0 or back.exhausted or connected:
                hit = step(main)
                if hit is not None:
                    best = (main.states[hit].g, hit)
                    break
            else:
                connected = step(back) is not None  # the goal side reached the start
            turn += 1
        assert best is not None
        chain = []
        k = best[1]
        while k > 0:
            chain.append(main.states[k])
            k = main.states[k].parent
        chain.reverse()
        pieces: list[Arc | tuple[tuple[float, float], tuple[float, float]]] = []
        for st in chain:
            if st.arc is not None:
                pieces.append(st.arc)
            assert st.segment is not None
            pieces.append(st.segment)
        length = best[0]
    else:
        pieces = [((float(s_arr[0]), float(s_arr[1])), (float(g_arr[0]), float(g_arr[1])))]
        length = float(np.hypot(*(g_arr - s_arr)))
        sides[0].expansions = 0
    pts = [s_arr]
    for piece in pieces:
        if isinstance(piece, Arc):
            if piece.length > 0.0:
                pts.append(piece.points(max_step=math.pi / 16)[1:])
        else:
            pts.append(np.asarray(piece[1])[None])
    points = np.vstack(pts)
    # Arcs about sharp corners have the resolution's radius: one point each.
    keep = np.r_[True, np.hypot(*np.diff(points, axis=0).T) > 16 * eps]
    keep[-1] = True
    points = points[keep]
    if points.shape[0] >= 3 and np.hypot(*(points[-1] - points[-2])) <= 16 * eps:
        points = np.delete(points, -2, axis=0)
    points[-1] = g_arr
    return TangentPath(
        PlannerStatus.FOUND, float(length), points, tuple(pieces),
        expansions=sides[0].expansions + sides[1].expansions, checks=checks, n_circles=n_c,
        time_s=time.perf_counter() - t0,
    )


def _no_path(
    checker: CollisionChecker, sealed: str, point: FloatArray, side: _Side, checks: int, n_c: int, t0: float
) -> TangentPath:
    """The proof's witness: the obstacles that stop rays cast from the sealed end."""
    rays = 64
    ang = np.arange(rays) * (TWO_PI / rays)
    far = checker.diagonal * 2.0
    direction = np.column_stack([np.cos(ang), np.sin(ang)])
    lo = np.zeros(rays)
    hi = np.full(rays, far)
    for _ in range(40):  # bisection on the free length of each ray
        mid = 0.5 * (lo + hi)
        ok = checker.segments_valid(np.broadcast_to(point, (rays, 2)), point + mid[:, None] * direction)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    stops = point + hi[:, None] * direction
    witness: list[int] = []
    prox = checker.proximity(stops, checker.clearance + 1e-6 * checker.diagonal)
    for o in prox.obstacle[np.argsort(prox.distance, kind="stable")]:
        if int(o) not in witness:
            witness.append(int(o))
    return TangentPath(
        PlannerStatus.NO_PATH, math.inf, np.zeros((0, 2)), (), witness=tuple(sorted(witness)), sealed=sealed,
        proof="search",
        expansions=side.expansions, checks=checks, n_circles=n_c, time_s=time.perf_counter() - t0,
    )


# -- the planners' interface ----------------------------------------------------------
NAME = "visibility"
#: radians between the tangents of an arc's circumscribed polygon
ARC_POLYGON_STEP = math.pi / 32


def circumscribed_polyline(path: TangentPath) -> FloatArray:
    """The path as a polyline whose arcs are polygons circumscribed about them (shape (K, 2))."""
    pts: list[FloatArray] = [np.asarray(path.points[0], dtype=float)[None]]
    for piece in path.pieces:
        if isinstance(piece, Arc):
            n = int(math.ceil(abs(piece.sweep) / ARC_POLYGON_STEP - 1e-12))
            if n == 0 or piece.radius == 0.0:
                continue
            step = piece.sweep / n
            # vertices where consecutive tangents meet: mid-angles, at radius r / cos(step / 2)
            ang = piece.start + step * (np.arange(n) + 0.5)
            r = piece.radius / math.cos(0.5 * abs(step))
            c = piece.center
            pts.append(np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)]))
        else:
            pts.append(np.asarray(piece[1], dtype=float)[None])
    out = np.vstack(pts)
    keep = np.r_[True, np.hypot(*np.diff(out, axis=0).T) > 0.0]
    return np.ascontiguousarray(out[keep])


def visibility(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    **settings: Any,
) -> PlannerResult:
    """The exact tangent search through the planners' one interface.

    Its answer is the shortest path keeping the clearance: tangent segments
    and arcs about the grown corners and discs (``arcs``). As a polyline
    (``path``), each arc becomes the polygon circumscribed about it (its edges
    tangent to the circle every ``ARC_POLYGON_STEP`` at most), so every segment
    keeps the clearance and the checker accepts it; the polyline is longer than
    the exact length by under 0.1 % of the arcs' length. ``FOUND``, or
    ``NO_PATH`` (proven), or ``BUDGET_EXHAUSTED`` past ``budget`` expanded
    states. ``rng`` is not used (the search draws no random numbers).
    """
    t0 = time.perf_counter()
    cap = positive_budget(budget, int(PLANNERS[NAME].default_budget or 0), "expanded states")
    a = as_point(start, "start")
    b = as_point(goal, "goal")
    used = {"budget": cap, **settings}
    bad = endpoint_failure(NAME, checker, a, b, t0, used)
    if bad is not None:
        return bad
    res = tangent_search(checker, a, b, max_expansions=cap)
    if res.status is PlannerStatus.BUDGET_EXHAUSTED:
        return finish(NAME, res.status, f"the tangent search exceeded {cap} expanded states", None, cap, t0, used)
    if res.status is PlannerStatus.NO_PATH:
        what = ", ".join("the border" if i < 0 else str(i) for i in res.witness)
        return finish(NAME, PlannerStatus.NO_PATH,
                      f"proven: the {res.sealed} is sealed by obstacles {what} ({res.proof})",
                      None, res.expansions, t0, used)
    line = circumscribed_polyline(res)
    if not checker.segments_valid(line[:-1], line[1:]).all():  # never expected: said, not passed off
        return finish(NAME, PlannerStatus.DIVERGED, "the circumscribed polyline left the free space",
                      line, res.expansions, t0, used)
    out = finish(NAME, PlannerStatus.FOUND,
                 f"exact shortest length {res.length:.9g} m ({res.expansions} states expanded, "
                 f"{res.checks} segments checked)", line, res.expansions, t0, used)
    return dataclasses.replace(out, arcs=res)
