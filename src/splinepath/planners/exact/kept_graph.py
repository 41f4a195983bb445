"""The tangent graph's free bitangents, kept per checker, and the compiled A* that searches them.

A bitangent segment from circle ``c`` in winding ``w`` to circle ``c2`` in winding ``s`` is
fixed by the two circles and windings: its tangent points, its length and whether it is free do
not depend on the query. So the first time a search expands a state on the *node* ``(c, w)``
(id ``c``, or ``c + n`` clockwise), the node's free successors are found once (every circle in
both windings, or where the world has the fans' ray field those its fans leave,
:func:`~splinepath.planners.exact.candidate_kernels.sector_picks`: the arrival inside the other
circle's sector, the departure inside ``c``'s whole sector, the lattice's blocked cells dropping
most, the checker's exact test on the rest) and
kept (:class:`KeptSuccessors`, per checker); every later expansion of that node, by any query,
reads them. What a query adds is its two ends: the start's tangents to every circle (found and
checked at once), and each node's tangent to the goal (found and walked over the lattice's
blocked cells when the node is first expanded, and checked inside the kernel when the goal is
first popped from it: most nodes are never expanded), :class:`KeptSide`.

The search (:func:`run`, compiled and resumable) is the A* of
:class:`~splinepath.planners.exact.search_sides.Side` over the kept successors: a state is an
arrival on a node at an angle; an expansion turns along the node's circle from the arrival to
each successor's departure (inside the sector left, the arc free by the circle's samples) and
takes its segment; ``f`` adds the heuristic at the arrival point (the straight line to the
goal, or the lattice's bound); an arrival that an arrival settled earlier on the node reaches
along a free arc at no more cost is dominated (not expanded). The first goal popped is the
shortest path. The kernel finds a node's successors itself when it first expands the node
(:func:`node_rows`: the fans' broad phase, the tangents, the lattice's walk and the checker's
exact test in one compiled call) and keeps them in place (:func:`_store`); it returns to Python
when their buffers or the arcs' table have no room (Python grows them), when its own buffers are
full, or after a number of expansions; it then resumes where it stopped.

Memory: a kept successor is 64 bytes (its target id and seven floats); a checker keeps at most
:data:`KEPT_MAX_EDGES` of them (64 MiB), and starts over (drops them all) past it. A change of
the world (:meth:`~splinepath.world.collision.PreparedWorld.update`) drops them (its circles
are new), as it drops the arcs' samples.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...curves.arcs import Arc, Segment
from ...world.collision import CHANGE_HOOKS, CollisionChecker, WorldChange, segment_free
from ..._jit import jit, jit_inline
from ..._types import FloatArray, IntArray
from .candidate_kernels import TWO_PI, arc_delta_one, arc_free_at, item_data, sector_picks
from .lattice_bound import DistanceBound, bound_one
from .lattice_walk import crosses_blocked_traced, free_reach
from .search_kernel import _ensure_arcs, ensure_arcs
from .search_sides import TangentGraph

#: a checker keeps at most this many free successors (64 bytes each), and starts over past it
KEPT_MAX_EDGES = 1 << 20
#: in a world of more circles than the kept search serves outright, it serves only where a spread
#: sample of PROBE_NODES nodes checks at most SPARSE_CHECKS candidates a node on average when their
#: successors are found (warehouse map: 9, where the shells pay per expansion; Nav2's 100by100_20:
#: 111, where long sight lines leave a node scores of candidates the lattice cannot drop)
PROBE_NODES, SPARSE_CHECKS = 32, 32
#: the search returns to Python after this many expansions (the budget's and connectivity's checks)
RUN_CHUNK = 256
#: a search still going after this many expansions with the straight line as its heuristic starts
#: again with the lattice's bound, where the world has one (its Dijkstra costs more than thousands
#: of these expansions: on the navigation mesh scene_mp_2p_01 it saved none)
KEPT_BOUND_AFTER = 4096

# the columns of a successor's row (and of a search entry's floats)
_DEP, _ARR, _P1X, _P1Y, _P2X, _P2Y, _LEN = range(7)
# a search entry: floats g, arrival angle, departure point, arrival point, arc turned, f;
# ints node (2 n: the goal), parent entry (-1: the root), next settled entry on the node
_G, _EARR, _EP1X, _EP1Y, _EP2X, _EP2Y, _EARC, _EF = range(8)
_NODE, _PARENT, _NEXT = range(3)
# meta: entries used, heap size, expansions, what is needed (a node, or the entry found)
_M_USED, _M_HEAP, _M_EXP, _M_NEED = range(4)
#: :func:`run`'s outcomes
EXHAUSTED, FOUND, NEED_NODE, GROW, PAUSED = range(5)
#: a node's segment to the goal: none, found (not walked over the lattice), walked (not checked), free, not,
#: not looked for yet (found when the node is first expanded)
NO_GOAL, GOAL_FOUND, GOAL_WALKED, GOAL_FREE, GOAL_BLOCKED, GOAL_UNSEEN = range(6)


@jit
def tangents_from(
    c1x: float, c1y: float, r1: float, wind: float, circle_in: int, a0_in: float, sweep_in: float,
    centers: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray, ang_tol: float,
    blocked: NDArray[np.bool_], box: float, boy: float, bside: float, reach: FloatArray, picks: IntArray,
) -> tuple[IntArray, FloatArray]:
    """The tangent segments from the circle ``(c1, r1)`` (``circle_in``; -1: a point, ``r1`` 0)
    leaving in ``wind`` to the other circles ``picks`` (ascending: every circle, or those of
    :func:`~.candidate_kernels.sector_picks`) in both windings (ids ``c`` and ``c + n``), arriving
    inside that circle's sector and (a circle) departing inside the sector ``[a0_in, a0_in +
    sweep_in]``, none with a point in a ``blocked`` cell (when not empty): their ids and rows
    ``(departure angle, arrival angle, departure x, y, arrival x, y, length)``. The geometry is
    :func:`~splinepath.planners.exact.candidate_kernels.shell`'s, to the bit."""
    n = centers.shape[0]
    half = 0.5 * math.pi
    full_in = circle_in < 0 or sweep_in >= TWO_PI - 1e-12
    filtered = blocked.size > 0
    ids = np.empty(2 * picks.shape[0], dtype=np.int64)
    rows = np.empty((2 * picks.shape[0], 7))
    k = 0
    for w in range(2):
        s2 = 1.0 if w == 0 else -1.0
        for j in range(picks.shape[0]):
            c = picks[j]
            if c == circle_in:
                continue
            cx, cy, r2 = centers[c, 0], centers[c, 1], radii[c]
            dx, dy = cx - c1x, cy - c1y
            dist2 = dx * dx + dy * dy
            delta = wind * r1 - s2 * r2
            l2 = dist2 - delta * delta
            if not l2 > 1e-24 * max(dist2, 1e-300):
                continue
            length = math.sqrt(l2)
            cph = (dx * length - dy * delta) / dist2
            sph = (dy * length + dx * delta) / dist2
            phi = math.atan2(sph, cph)
            dep = phi - wind * half
            arr = phi - s2 * half
            if sweeps[c] < TWO_PI - 1e-12:
                u = (arr - a0s[c]) % TWO_PI
                if not (u <= sweeps[c] + ang_tol or u >= TWO_PI - ang_tol):
                    continue
            if not full_in:  # (arc_delta_one's test for every arrival: outside the sector, never)
                u_out = (dep - a0_in) % TWO_PI
                if u_out > TWO_PI - ang_tol:
                    u_out -= TWO_PI
                if u_out > sweep_in + ang_tol:
                    continue
            p1x, p1y = c1x + r1 * wind * sph, c1y - r1 * wind * cph
            p2x, p2y = cx + r2 * s2 * sph, cy - r2 * s2 * cph
            if filtered and crosses_blocked_traced(p1x, p1y, p2x, p2y, box, boy, bside, blocked, reach):
                continue
            ids[k] = c if w == 0 else c + n
            rows[k, _DEP], rows[k, _ARR], rows[k, _LEN] = dep, arr, length
            rows[k, _P1X], rows[k, _P1Y], rows[k, _P2X], rows[k, _P2Y] = p1x, p1y, p2x, p2y
            k += 1
    return ids[:k].copy(), rows[:k].copy()


@jit_inline
def tangent_to(c: int, wind: float, tx: float, ty: float, centers: FloatArray, radii: FloatArray, a0s: FloatArray,
               sweeps: FloatArray, ang_tol: float, row: FloatArray) -> bool:
    """The tangent segment from circle ``c`` left in ``wind`` to the point ``(tx, ty)``, departing
    inside the circle's sector, into ``row`` (:func:`tangents_from`'s columns, the arrival angle
    unused): whether there is one."""
    half = 0.5 * math.pi
    c1x, c1y, r1 = centers[c, 0], centers[c, 1], radii[c]
    dx, dy = tx - c1x, ty - c1y
    dist2 = dx * dx + dy * dy
    delta = wind * r1
    l2 = dist2 - delta * delta
    if not l2 > 1e-24 * max(dist2, 1e-300):
        return False
    length = math.sqrt(l2)
    cph = (dx * length - dy * delta) / dist2
    sph = (dy * length + dx * delta) / dist2
    dep = math.atan2(sph, cph) - wind * half
    if sweeps[c] < TWO_PI - 1e-12:
        u_out = (dep - a0s[c]) % TWO_PI
        if u_out > TWO_PI - ang_tol:
            u_out -= TWO_PI
        if u_out > sweeps[c] + ang_tol:
            return False
    row[_DEP], row[_ARR], row[_LEN] = dep, 0.0, length
    row[_P1X], row[_P1Y], row[_P2X], row[_P2Y] = c1x + r1 * wind * sph, c1y - r1 * wind * cph, tx, ty
    return True


@jit_inline
def arc_free(c: int, theta: float, wind: float, delta: float, a0s: FloatArray, radii: FloatArray,
             arc_clear: NDArray[np.int8], arc_step: FloatArray, arc_full: NDArray[np.bool_], arc_off: IntArray,
             arc_sizes: IntArray, arc_prefix: IntArray, ang_tol: float) -> bool:
    """Is the arc of circle ``c`` from ``theta`` turning ``delta`` in ``wind`` free? (:func:`arc_free_at`
    on the checker's :class:`~splinepath.planners.exact.circle_grids.ArcStore`, whose circle ``c``
    is sampled: a node's circle and its successors' are sampled when they are kept, :func:`_store`
    or :meth:`KeptSuccessors.fill`, before a search reads them; a circle of radius 0 has no arc.)"""
    if arc_clear[c] == 1 or radii[c] == 0.0:
        return True
    return arc_free_at(theta, wind, delta, a0s[c], arc_full[c], arc_step[c], arc_off[c], arc_sizes[c], arc_prefix,
                       ang_tol)


@jit
def node_rows(
    c: int, wind: float, centers: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray, ang_tol: float,
    blocked: NDArray[np.bool_], box: float, boy: float, bside: float, reach: FloatArray, cell_box: FloatArray,
    cell_rmax: FloatArray, cell_start: IntArray, cell_items: IntArray, block_box: FloatArray, block_rmax: FloatArray,
    block_start: IntArray, item_d: FloatArray, ray_rho: FloatArray, ray_ox: float, ray_oy: float, ray_side: float,
    every: IntArray, w: Any,
) -> tuple[IntArray, FloatArray, int]:
    """Node ``(c, wind)``'s free successors: :func:`tangents_from` to the circles its fans leave
    (:func:`~.candidate_kernels.sector_picks`, where there is a ray field ``ray_rho``; else
    ``every`` circle), each checked by the checker's exact test (``w``: its compiled world). Their
    ids and rows, and how many candidates were checked."""
    cx, cy, r1, a0, sweep = centers[c, 0], centers[c, 1], radii[c], a0s[c], sweeps[c]
    picks = every
    if ray_rho.size:
        picks = sector_picks(cx, cy, r1, wind, c, a0, sweep, cell_box, cell_rmax, cell_start, cell_items, block_box,
                             block_rmax, block_start, item_d, ray_rho, ray_ox, ray_oy, ray_side)
    ids, rows = tangents_from(cx, cy, r1, wind, c, a0, sweep, centers, radii, a0s, sweeps, ang_tol, blocked, box, boy,
                              bside, reach, picks)
    scratch = np.empty((1, 3), dtype=np.int64)
    m = 0
    for q in range(ids.shape[0]):
        if segment_free(rows[q, _P1X], rows[q, _P1Y], rows[q, _P2X], rows[q, _P2Y], w, scratch):
            ids[m] = ids[q]
            rows[m] = rows[q]
            m += 1
    return ids[:m], rows[:m], ids.shape[0]


@jit_inline
def _store(u: int, ids: IntArray, rows: FloatArray, n_checked: int, s_start: IntArray, s_count: IntArray,
           s_to: IntArray, s_rows: FloatArray, checked: Any, kept_meta: IntArray, centers: FloatArray,
           radii: FloatArray, a0s: FloatArray, arc_clear: Any, arc_full: Any, arc_steps: FloatArray,
           arc_counts: IntArray, arc_offs: IntArray, arc_sizes: IntArray, arc_prefix: IntArray, arc_meta: IntArray,
           w: Any) -> bool:
    """Keep node ``u``'s successors (``ids``, ``rows``) in place and sample the arcs of its circle and
    theirs, as :meth:`KeptSuccessors.fill` does, when the buffers have room (else False: nothing
    changed, Python grows them). ``kept_meta``: successors kept, candidates checked, the most kept
    (:data:`KEPT_MAX_EDGES`); ``arc_meta``: the arc table's size in use."""
    n = radii.shape[0]
    m = ids.shape[0]
    size = kept_meta[0]
    if size + m > s_to.shape[0] or size + m > kept_meta[2]:
        return False
    c = u % n
    need = arc_sizes[c] if arc_clear[c] < 0 and radii[c] > 0.0 else 0
    for q in range(m):
        c2 = ids[q] % n
        if arc_clear[c2] < 0 and radii[c2] > 0.0:
            need += arc_sizes[c2]
    if arc_meta[0] + need > arc_prefix.shape[0]:
        return False
    used = arc_meta[0]
    for q in range(-1, m):
        c2 = c if q < 0 else ids[q] % n
        arc_prefix, used = _ensure_arcs(c2, centers, radii, a0s, arc_clear, arc_full, arc_steps, arc_counts, arc_offs,
                                        arc_sizes, arc_prefix, used, w)
    arc_meta[0] = used
    s_to[size:size + m] = ids
    s_rows[size:size + m] = rows
    s_start[u], s_count[u] = size, m
    kept_meta[0] = size + m
    kept_meta[1] += n_checked
    checked[u] = n_checked
    return True


def sample_arcs(graph: TangentGraph, circles_of: IntArray) -> None:
    """The arc samples of the circles ``circles_of`` (ids) in the graph's store, where not taken yet."""
    st, circles = graph.arcs, graph.circles
    st.prefix, st.used = ensure_arcs(np.ascontiguousarray(circles_of, dtype=np.int64), circles.centers, circles.radii,
                                     circles.a0s, st.clear, st.full, st.steps, st.counts, st.offs, st.sizes, st.prefix,
                                     st.used, graph.strict.compiled())


class KeptSuccessors:
    """The free successors of a checker's nodes, found when a search first needs them and kept.

    Node ``u``'s are rows ``start[u]`` to ``start[u] + count[u]`` of ``to`` (the successor's node
    id) and ``rows`` (:func:`tangents_from`'s columns); ``start[u]`` is -1 while not found.
    """

    def __init__(self, graph: TangentGraph) -> None:
        circles = graph.circles
        self.n = circles.n
        self.start = np.full(2 * self.n, -1, dtype=np.int64)
        self.count = np.zeros(2 * self.n, dtype=np.int64)
        self.to = np.zeros(1024, dtype=np.int64)
        self.rows = np.zeros((1024, 7))
        self.meta = np.zeros(3, dtype=np.int64)  # successors kept; candidates checked by the search's kernel; the bound
        self._blocked: NDArray[np.bool_] | None = None
        self._reach = np.zeros((0, 0))
        self._item_d: FloatArray | None = None
        self._every = np.arange(self.n, dtype=np.int64)
        self.checked = np.zeros(2 * self.n, dtype=np.int32)  # candidates checked exactly when each was found
        self._sparse: bool | None = None

    @property
    def size(self) -> int:
        """Successors kept (rows of ``to`` and ``rows`` in use)."""
        return int(self.meta[0])

    def reach(self, graph: TangentGraph) -> FloatArray:
        """:func:`~.lattice_walk.free_reach` of ``graph``'s filtering lattice (kept while it is the same)."""
        blocked, _, _, side = graph.filtered
        if blocked is not self._blocked:
            self._blocked, self._reach = blocked, (free_reach(blocked, side) if blocked.size else np.zeros((0, 0)))
        return self._reach

    def _items(self, graph: TangentGraph) -> FloatArray:
        """The circles' rows for the fans' broad phase (:func:`~.candidate_kernels.item_data`, made once)."""
        if self._item_d is None:
            circles = graph.circles
            self._item_d = item_data(circles.centers, circles.radii, np.zeros(circles.n), circles.cells[3])
        return self._item_d

    def node_args(self, graph: TangentGraph) -> tuple[Any, ...]:
        """:func:`node_rows`' arguments after the node's circle and winding."""
        circles = graph.circles
        return (circles.centers, circles.radii, circles.a0s, circles.sweeps, graph.ang_tol, *graph.filtered,
                self.reach(graph), *self.broad_args(graph))

    def broad_args(self, graph: TangentGraph) -> tuple[Any, ...]:
        """The last of :func:`node_rows`' arguments, which :func:`run` passes on: the circles' cells,
        the fans' rows and ray field, every circle, the checker's world."""
        ray_rho = graph.rays[0]
        return (*graph.circles.cells, self._items(graph) if ray_rho.size else np.zeros((0, 3)), *graph.rays,
                self._every, graph.strict.compiled())

    def picks(self, graph: TangentGraph, cx: float, cy: float, r1: float, wind: float, circle_in: int, a0: float,
              sweep: float) -> IntArray:
        """The circles a node's (or a root point's) successors may reach (ascending), by the broad
        phase of the fans (:func:`~.candidate_kernels.sector_picks`), where the graph has their ray
        field; else every circle."""
        ray_rho, ray_ox, ray_oy, ray_side = graph.rays
        if not ray_rho.size:
            return self._every
        picks: IntArray = sector_picks(cx, cy, r1, wind, circle_in, a0, sweep, *graph.circles.cells,
                                       self._items(graph), ray_rho, ray_ox, ray_oy, ray_side)
        return picks

    def fill(self, graph: TangentGraph, u: int) -> None:
        """Find node ``u``'s free successors and keep them (:func:`node_rows`; the search's kernel keeps
        them itself while its buffers have room, :func:`run`)."""
        c = u % self.n
        ids, rows, n_checked = node_rows(c, 1.0 if u < self.n else -1.0, *self.node_args(graph))
        self.checked[u] = n_checked
        graph.checks += n_checked
        m = ids.size
        sample_arcs(graph, np.concatenate([[c], ids % self.n]))  # (the arcs a search then turns along)
        size = self.size
        if size + m > KEPT_MAX_EDGES:  # the bound: start over (a search holds copies of what it took)
            self.start[:] = -1
            self.count[:] = 0
            size = 0
        if size + m > self.to.size:
            cap = max(2 * self.to.size, size + m)
            self.to = np.concatenate([self.to[:size], np.zeros(cap - size, dtype=np.int64)])
            self.rows = np.concatenate([self.rows[:size], np.zeros((cap - size, 7))])
        self.to[size: size + m] = ids
        self.rows[size: size + m] = rows
        self.start[u], self.count[u] = size, m
        self.meta[0] = size + m

    def sparse(self, graph: TangentGraph) -> bool:
        """Do the nodes check few candidates when their successors are found (at most
        :data:`SPARSE_CHECKS` on average over :data:`PROBE_NODES` nodes spread over the ids, found
        now and kept), so that the kept search pays in a large world? Decided once."""
        if self._sparse is None:
            nodes = np.unique(np.linspace(0, 2 * self.n - 1, PROBE_NODES).astype(np.int64))
            for u in nodes.tolist():
                if self.start[u] < 0:
                    self.fill(graph, u)
            self._sparse = bool(self.checked[nodes].mean() <= SPARSE_CHECKS)
        return self._sparse

    def fill_all(self, graph: TangentGraph) -> None:
        """Find every node's free successors not found yet (a prepared world's warm-up)."""
        for u in np.flatnonzero(self.start < 0).tolist():
            self.fill(graph, u)


#: each checker's kept successors, per resolution step
KEPT: weakref.WeakKeyDictionary[CollisionChecker, dict[float, KeptSuccessors]] = weakref.WeakKeyDictionary()


def kept_successors(checker: CollisionChecker, graph: TangentGraph) -> KeptSuccessors:
    """``checker``'s kept successors at ``graph``'s resolution step (new, empty, the first time; the
    arcs they turn along are sampled in the graph's store, ``graph.arcs``)."""
    per = KEPT.setdefault(checker, {})
    got = per.get(graph.eps)
    if got is None or got.n != graph.circles.n:
        got = per[graph.eps] = KeptSuccessors(graph)
    return got


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    """A prepared world's obstacles changed: its circles are new, so are their successors."""
    KEPT.pop(checker, None)


CHANGE_HOOKS.append(_world_changed)


@jit_inline
def _sift_up(heap: IntArray, ef: FloatArray, i: int) -> None:
    item = heap[i]
    key = ef[item, _EF]
    while i > 0:
        p = (i - 1) >> 1
        if ef[heap[p], _EF] <= key:
            break
        heap[i] = heap[p]
        i = p
    heap[i] = item


@jit_inline
def _pop(heap: IntArray, ef: FloatArray, size: int) -> None:
    """Remove the heap's head (``size`` entries before)."""
    size -= 1
    item = heap[size]
    key = ef[item, _EF]
    i = 0
    while True:
        a = 2 * i + 1
        if a >= size:
            break
        b = a + 1
        if b < size and ef[heap[b], _EF] < ef[heap[a], _EF]:
            a = b
        if ef[heap[a], _EF] >= key:
            break
        heap[i] = heap[a]
        i = a
    if size > 0:
        heap[i] = item


@jit
def seed(ef: FloatArray, ei: IntArray, heap: IntArray, meta: IntArray, ids: IntArray, rows: FloatArray,
         goal_id: int, tx: float, ty: float, use_bound: bool, bound_dist: FloatArray, bound_ox: float, bound_oy: float,
         bound_side: float) -> None:
    """Push the root's successors (``ids``, ``rows`` of :func:`tangents_from`, checked free; the
    goal's id ``2 n`` for the segment to it)."""
    for q in range(ids.size):
        e = meta[_M_USED]
        meta[_M_USED] += 1
        p2x, p2y = rows[q, _P2X], rows[q, _P2Y]
        g = rows[q, _LEN]
        h = math.hypot(tx - p2x, ty - p2y)
        if use_bound and ids[q] != goal_id:
            h = max(h, bound_one(p2x, p2y, bound_ox, bound_oy, bound_side, bound_dist))
        ef[e, _G], ef[e, _EARR], ef[e, _EARC], ef[e, _EF] = g, rows[q, _ARR], 0.0, g + h
        ef[e, _EP1X], ef[e, _EP1Y], ef[e, _EP2X], ef[e, _EP2Y] = rows[q, _P1X], rows[q, _P1Y], p2x, p2y
        ei[e, _NODE], ei[e, _PARENT], ei[e, _NEXT] = ids[q], -1, -1
        heap[meta[_M_HEAP]] = e
        _sift_up(heap, ef, meta[_M_HEAP])
        meta[_M_HEAP] += 1


@jit
def run(
    ef: FloatArray, ei: IntArray, heap: IntArray, meta: IntArray, limit: int,
    s_start: IntArray, s_count: IntArray, s_to: IntArray, s_rows: FloatArray,
    goal_state: NDArray[np.int8], goal_rows: FloatArray, blocked: NDArray[np.bool_], box: float, boy: float,
    bside: float, reach: FloatArray, centers: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray,
    arc_clear: NDArray[np.int8], arc_step: FloatArray, arc_full: NDArray[np.bool_], arc_off: IntArray,
    arc_sizes: IntArray, arc_prefix: IntArray, settled: IntArray, dom_g: FloatArray, dom_angle: FloatArray,
    tx: float, ty: float, use_bound: bool, bound_dist: FloatArray, bound_ox: float, bound_oy: float,
    bound_side: float, eps: float, ang_tol: float, checked: Any, kept_meta: IntArray, arc_counts: IntArray,
    arc_meta: IntArray, cell_box: FloatArray, cell_rmax: FloatArray, cell_start: IntArray, cell_items: IntArray,
    block_box: FloatArray, block_rmax: FloatArray, block_start: IntArray, item_d: FloatArray, ray_rho: FloatArray,
    ray_ox: float, ray_oy: float, ray_side: float, every: IntArray, w: Any,
) -> int:
    """Run the A* (see the module's notes) until the goal is popped (:data:`FOUND`, its entry in
    ``meta[3]``), no entry is left (:data:`EXHAUSTED`), a node's successors are needed and the
    buffers have no room to keep them (:data:`NEED_NODE`, the node in ``meta[3]``; else they are
    found here, :func:`node_rows`, and kept, :func:`_store`), an expansion may not fit the buffers
    (:data:`GROW`) or ``limit`` more expansions were made (:data:`PAUSED`). Resumable: call again
    with the same buffers (grown, the node's successors found) to go on.

    A node's segment to the goal (``goal_rows``; :data:`GOAL_UNSEEN` in ``goal_state`` until then)
    is found (:func:`tangent_to`) and walked over the lattice's ``blocked`` cells when a state on
    the node is first expanded, and checked (the checker's exact test, ``w``) when the goal is first
    popped from it: most nodes are never expanded."""
    n = radii.shape[0]
    filtered = blocked.size > 0
    scratch = np.empty((1, 3), dtype=np.int64)
    done = 0
    while meta[_M_HEAP] > 0:
        e = heap[0]
        u = ei[e, _NODE]
        if u == 2 * n:  # the goal: the first popped is the shortest path (once its segment is free)
            p = ei[e, _PARENT]
            state = GOAL_FREE if p < 0 else goal_state[ei[p, _NODE]]
            if state == GOAL_WALKED:  # its segment checked now, by the checker's exact test
                v = ei[p, _NODE]
                free = segment_free(goal_rows[v, _P1X], goal_rows[v, _P1Y], goal_rows[v, _P2X], goal_rows[v, _P2Y], w,
                                    scratch)
                kept_meta[1] += 1
                state = goal_state[v] = GOAL_FREE if free else GOAL_BLOCKED
            if state == GOAL_BLOCKED:
                _pop(heap, ef, meta[_M_HEAP])
                meta[_M_HEAP] -= 1
                continue
            meta[_M_NEED] = e
            return FOUND
        c = u % n
        wind = 1.0 if u < n else -1.0
        arr, g0 = ef[e, _EARR], ef[e, _G]
        # dominated by an arrival settled earlier on the node, along a free arc?
        k = settled[u]
        dominated = False
        while k >= 0:
            d = arc_delta_one(ef[k, _EARR], arr, wind, a0s[c], sweeps[c], ang_tol)
            if d == d and ef[k, _G] + radii[c] * d <= g0 + eps and arc_free(
                    c, ef[k, _EARR], wind, d, a0s, radii, arc_clear, arc_step, arc_full, arc_off, arc_sizes, arc_prefix,
                    ang_tol):
                dominated = True
                break
            k = ei[k, _NEXT]
        if dominated:
            _pop(heap, ef, meta[_M_HEAP])
            meta[_M_HEAP] -= 1
            continue
        if s_start[u] < 0:
            ids, rows, n_checked = node_rows(c, wind, centers, radii, a0s, sweeps, ang_tol, blocked, box, boy, bside,
                                             reach, cell_box, cell_rmax, cell_start, cell_items, block_box, block_rmax,
                                             block_start, item_d, ray_rho, ray_ox, ray_oy, ray_side, every, w)
            if not _store(u, ids, rows, n_checked, s_start, s_count, s_to, s_rows, checked, kept_meta, centers, radii,
                          a0s, arc_clear, arc_full, arc_step, arc_counts, arc_off, arc_sizes, arc_prefix, arc_meta, w):
                meta[_M_NEED] = u
                return NEED_NODE
        if meta[_M_USED] + s_count[u] + 1 > ef.shape[0]:
            return GROW
        if done >= limit:
            return PAUSED
        _pop(heap, ef, meta[_M_HEAP])
        meta[_M_HEAP] -= 1
        # settle and expand
        ei[e, _NEXT] = settled[u]
        settled[u] = e
        if dom_g[u] == math.inf:
            dom_g[u], dom_angle[u] = g0, arr
        meta[_M_EXP] += 1
        done += 1
        r1, a0, sweep = radii[c], a0s[c], sweeps[c]
        for q in range(s_start[u], s_start[u] + s_count[u] + 1):
            if q == s_start[u] + s_count[u]:  # the segment to the goal, last
                if goal_state[u] == GOAL_UNSEEN:
                    found = tangent_to(c, wind, tx, ty, centers, radii, a0s, sweeps, ang_tol, goal_rows[u])
                    goal_state[u] = GOAL_FOUND if found else NO_GOAL
                if goal_state[u] == GOAL_FOUND:
                    blocked_cell = filtered and crosses_blocked_traced(
                        tx, ty, goal_rows[u, _P1X], goal_rows[u, _P1Y], box, boy, bside, blocked, reach)
                    goal_state[u] = GOAL_BLOCKED if blocked_cell else GOAL_WALKED
                if goal_state[u] == NO_GOAL or goal_state[u] == GOAL_BLOCKED:
                    break
                v = 2 * n
                dep, length = goal_rows[u, _DEP], goal_rows[u, _LEN]
                p1x, p1y, p2x, p2y = goal_rows[u, _P1X], goal_rows[u, _P1Y], tx, ty
                arr2 = 0.0
            else:
                v = s_to[q]
                dep, arr2, length = s_rows[q, _DEP], s_rows[q, _ARR], s_rows[q, _LEN]
                p1x, p1y, p2x, p2y = s_rows[q, _P1X], s_rows[q, _P1Y], s_rows[q, _P2X], s_rows[q, _P2Y]
            d_arc = arc_delta_one(arr, dep, wind, a0, sweep, ang_tol)
            if d_arc != d_arc:
                continue
            if not arc_free(c, arr, wind, d_arc, a0s, radii, arc_clear, arc_step, arc_full, arc_off, arc_sizes,
                            arc_prefix, ang_tol):
                continue
            g = g0 + r1 * d_arc + length
            h = 0.0
            if v < 2 * n:
                c2 = v % n
                if dom_g[v] < math.inf and (arc_clear[c2] == 1 or radii[c2] == 0.0):
                    s2 = 1.0 if v < n else -1.0
                    d_dom = arc_delta_one(dom_angle[v], arr2, s2, a0s[c2], sweeps[c2], ang_tol)
                    if d_dom == d_dom and dom_g[v] + radii[c2] * d_dom <= g + eps:
                        continue
                h = math.hypot(tx - p2x, ty - p2y)
                if use_bound:
                    h = max(h, bound_one(p2x, p2y, bound_ox, bound_oy, bound_side, bound_dist))
            e2 = meta[_M_USED]
            meta[_M_USED] += 1
            ef[e2, _G], ef[e2, _EARR], ef[e2, _EARC], ef[e2, _EF] = g, arr2, d_arc, g + h
            ef[e2, _EP1X], ef[e2, _EP1Y], ef[e2, _EP2X], ef[e2, _EP2Y] = p1x, p1y, p2x, p2y
            ei[e2, _NODE], ei[e2, _PARENT], ei[e2, _NEXT] = v, e, -1
            heap[meta[_M_HEAP]] = e2
            _sift_up(heap, ef, meta[_M_HEAP])
            meta[_M_HEAP] += 1
    return EXHAUSTED


class KeptSide:
    """The search from the start over the kept successors: what
    :func:`~splinepath.planners.exact.visibility._bidirectional` asks of a
    :class:`~splinepath.planners.exact.search_sides.Side` with a heuristic (expand the root, step,
    the best arrival, the pieces of the path)."""

    def __init__(self, checker: CollisionChecker, graph: TangentGraph, root: FloatArray, target: FloatArray,
                 bound: DistanceBound | None, max_expansions: int,
                 later: Callable[[], DistanceBound] | None = None, bound_after: int = KEPT_BOUND_AFTER) -> None:
        self.graph = graph
        self.kept = kept_successors(checker, graph)
        self.root = root
        self.target = target
        self.bound = bound
        self.later = later  # the bound, computed once the search has run bound_after expansions
        self.bound_after = bound_after
        self.max_expansions = max_expansions
        self._spent = 0  # expansions before a restart with the bound
        n = graph.circles.n
        cap = 4096
        self.ef = np.zeros((cap, 8))
        self.ei = np.zeros((cap, 3), dtype=np.int64)
        self.heap_ = np.zeros(cap, dtype=np.int64)
        self.meta = np.zeros(4, dtype=np.int64)
        self.settled = np.full(2 * n, -1, dtype=np.int64)
        self.dom_g = np.full(2 * n, np.inf)
        self.dom_angle = np.zeros(2 * n)
        self.exhausted = False
        self.best: tuple[float, int] | None = None
        self._no_grid = np.zeros((1, 1))
        # every node's segment to the goal, its departure in the node's sector (found, walked over the
        # lattice and checked only for the nodes expanded, see run)
        self.goal_state = np.full(2 * n, GOAL_UNSEEN, dtype=np.int8)
        self.goal_rows = np.zeros((2 * n, 7))

    @property
    def expansions(self) -> int:
        return self._spent + int(self.meta[_M_EXP])

    @property
    def heap(self) -> int:
        """Entries waiting (0: none)."""
        return int(self.meta[_M_HEAP])

    def expand(self, k: int) -> None:
        """Expand the root (``k`` 0): its free tangents to every circle, and the segment to the goal."""
        assert k == 0
        graph, circles = self.graph, self.graph.circles
        blocked, box, boy, bside = graph.filtered
        rx, ry = float(self.root[0]), float(self.root[1])
        picks = self.kept.picks(graph, rx, ry, 0.0, 1.0, -1, 0.0, TWO_PI)
        ids, rows = tangents_from(rx, ry, 0.0, 1.0, -1, 0.0, 0.0, circles.centers, circles.radii, circles.a0s,
                                  circles.sweeps, graph.ang_tol, blocked, box, boy, bside, self.kept.reach(graph), picks)
        direct = np.array([[0.0, 0.0, self.root[0], self.root[1], self.target[0], self.target[1],
                            float(np.hypot(*(self.target - self.root)))]])
        ids = np.concatenate([ids, [2 * circles.n]])
        rows = np.vstack([rows, direct])
        ok = graph.segments_ok(np.ascontiguousarray(rows[:, 2:4]), np.ascontiguousarray(rows[:, 4:6]))
        self._root = ids[ok], rows[ok]
        sample_arcs(graph, self._root[0][self._root[0] < 2 * circles.n] % circles.n)
        self._seed()

    def _seed(self) -> None:
        """The root's successors on the heap (a new search)."""
        ids, rows = self._root
        circles = self.graph.circles
        self._grow(ids.size)
        b = self.bound
        seed(self.ef, self.ei, self.heap_, self.meta, ids, rows, 2 * circles.n, float(self.target[0]), float(self.target[1]),
             b is not None, b.dist if b is not None else self._no_grid, *(b.origin if b is not None else (0.0, 0.0)),
             b.side if b is not None else 1.0)
        self.meta[_M_EXP] += 1

    def _grow(self, more: int) -> None:
        used = int(self.meta[_M_USED])
        if used + more <= self.ef.shape[0]:
            return
        cap = max(2 * self.ef.shape[0], used + more)
        self.ef = np.concatenate([self.ef, np.zeros((cap - self.ef.shape[0], 8))])
        self.ei = np.concatenate([self.ei, np.zeros((cap - self.ei.shape[0], 3), dtype=np.int64)])
        self.heap_ = np.concatenate([self.heap_, np.zeros(cap - self.heap_.size, dtype=np.int64)])

    def step(self, chunk: int = RUN_CHUNK) -> int | None:
        """Run up to ``chunk`` expansions (fewer near the budget); the goal's entry when the goal was
        popped (its arrival: the shortest path), else None (``exhausted`` when none is left)."""
        graph, circles, kept = self.graph, self.graph.circles, self.kept
        if self.later is not None and self.meta[_M_EXP] >= self.bound_after:
            # a long search: start again with the lattice's bound (the kept successors stay)
            self.bound, self.later = self.later(), None
            self._spent += int(self.meta[_M_EXP])
            self.meta[:] = 0
            self.settled[:] = -1
            self.dom_g[:] = np.inf
            self._seed()
        b = self.bound
        stop = self.expansions + max(min(chunk, self.max_expansions + 1 - self.expansions), 1)
        st = graph.arcs
        broad_args = kept.broad_args(graph)
        checks = int(kept.meta[1])
        kept.meta[2] = KEPT_MAX_EDGES
        while True:
            arc_meta = np.array([st.used], dtype=np.int64)
            code = run(
                self.ef, self.ei, self.heap_, self.meta, stop - self.expansions, kept.start, kept.count, kept.to, kept.rows,
                self.goal_state, self.goal_rows, *graph.filtered, kept.reach(graph), circles.centers, circles.radii,
                circles.a0s, circles.sweeps, st.clear, st.steps, st.full, st.offs, st.sizes, st.prefix, self.settled,
                self.dom_g, self.dom_angle, float(self.target[0]), float(self.target[1]),
                b is not None, b.dist if b is not None else self._no_grid, *(b.origin if b is not None else (0.0, 0.0)),
                b.side if b is not None else 1.0, graph.eps, graph.ang_tol, kept.checked, kept.meta, st.counts, arc_meta,
                *broad_args,
            )
            st.used = int(arc_meta[0])
            if code == NEED_NODE:
                kept.fill(graph, int(self.meta[_M_NEED]))
                continue
            if code == GROW:
                self._grow(int(kept.count[int(self.ei[int(self.heap_[0]), _NODE])]) + 1)
                continue
            if code == FOUND or code == EXHAUSTED or code == PAUSED:
                break
        graph.checks += int(kept.meta[1]) - checks
        if code == FOUND:
            return int(self.meta[_M_NEED])
        if code == EXHAUSTED:
            self.exhausted = True
        return None

    def g_of(self, k: int) -> float:
        """The cost of entry ``k``'s arrival."""
        return float(self.ef[k, _G])

    def pieces_to(self, k: int) -> list[Arc | Segment]:
        """The path from the root to entry ``k``: arcs (on the circles it leaves) and segments."""
        circles, n = self.graph.circles, self.graph.circles.n
        chain = []
        while k >= 0:
            chain.append(k)
            k = int(self.ei[k, _PARENT])
        chain.reverse()
        pieces: list[Arc | Segment] = []
        for k in chain:
            parent = int(self.ei[k, _PARENT])
            if parent >= 0:
                u = int(self.ei[parent, _NODE])
                c, wind = u % n, (1.0 if u < n else -1.0)
                pieces.append(Arc((float(circles.centers[c, 0]), float(circles.centers[c, 1])), float(circles.radii[c]),
                                  float(self.ef[parent, _EARR]), wind * float(self.ef[k, _EARC])))
            row = self.ef[k]
            pieces.append(((float(row[_EP1X]), float(row[_EP1Y])), (float(row[_EP2X]), float(row[_EP2Y]))))
        return pieces
