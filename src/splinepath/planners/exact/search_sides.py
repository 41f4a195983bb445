"""One side of the tangent search, an A* from one end over the tangent-visibility graph: its
states, the batches of candidates its expansions generate in shells of cost, and its step (pop
a candidate, validate it lazily, settle its arrival and expand it).

:class:`TangentGraph` holds what both sides of a query share: the grown circles and their grids,
the lattice's blocked cells and the field of the fans' rays, the arcs' samples, the checker at
the validity threshold and the count of segments checked. The search itself, which prepares the
graph and runs the two sides, is :func:`splinepath.planners.exact.visibility.tangent_search`.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ...curves.arcs import Arc, Segment
from ...world.collision import CollisionChecker, scratch_for
from .candidate_kernels import (
    ADVANCE_END, ADVANCE_SAMPLE, ADVANCE_STOP, ADVANCE_TAKE, ADVANCE_WAIT, advance, item_data, shell_cheapest,
)
from .circle_grids import ArcSamples, GrownCircles
from .lattice_bound import DistanceBound, bound_in_boxes, bound_one
from .occluders import Occluders, no_occluders
from ..._types import FloatArray


#: a lattice's arguments to :func:`~splinepath.planners.exact.candidate_kernels.shell`: its blocked
#: cells, origin x, y and cell side (no cells: none used)
FilterArgs = tuple[NDArray[np.bool_], float, float, float]
#: the fans' distance field (:func:`~splinepath.planners.exact.lattice_bound.ray_field`) as
#: :func:`~splinepath.planners.exact.candidate_kernels.shell` takes it: the field, origin x, y and
#: cell side (no cells: none used)
RayArgs = tuple[FloatArray, float, float, float]


@dataclass
class TangentGraph:
    """The graph of one query, shared by both sides of the search.

    Attributes
    ----------
    circles : GrownCircles
    strict : CollisionChecker
        The world kept at the validity threshold ``R + eps / 2`` (exact tests, early exits).
    arcs : ArcSamples
        The circles' arc samples (which arcs are free).
    eps, ang_tol : float
        The resolution step (metres) and the angular tolerance (radians).
    first_span : float
        The cost the first shell of an expansion spans (inf: every candidate at once).
    validate_first, validate_max : int
        Candidates of a batch checked together at first, and at most.
    filtered : FilterArgs
        The lattice whose blocked cells drop candidates (empty: none).
    rays : RayArgs
        The distance transforms that prove fans of rays blocked (empty: none).
    checks : int
        Candidate segments checked so far.
    occluders : Occluders
        The obstacles' pieces that prove candidates invalid in bulk (:mod:`.occluders`; none: empty).
    """

    circles: GrownCircles
    strict: CollisionChecker
    arcs: ArcSamples
    eps: float
    ang_tol: float
    first_span: float
    validate_first: int
    validate_max: int
    filtered: FilterArgs
    rays: RayArgs
    checks: int = 0
    occluders: Occluders = field(default_factory=no_occluders)

    def segments_ok(self, a: FloatArray, b: FloatArray) -> NDArray[np.bool_]:
        """Are the segments ``a[i] b[i]`` free at the threshold? (Counted in ``checks``.)"""
        self.checks += a.shape[0]
        ok: NDArray[np.bool_] = self.strict.segments_valid(a, b)
        return ok


@dataclass
class State:
    """A point where the path arrives on a circle, with the winding it keeps about it."""

    circle: int  # -1: the root point
    wind: float
    angle: float  # arrival angle on the circle
    point: tuple[float, float]
    g: float
    parent: int
    arc: Arc | None  # arc on the parent's circle before the segment
    segment: Segment | None


#: a shell keeps at most about this many candidates (its cheapest, found without computing the
#: rest: :func:`~splinepath.planners.exact.candidate_kernels.shell_cheapest`); the rest wait for the next
SHELL_MAX_CANDIDATES = 1024


class Batch:
    """The candidates of one expansion, generated in shells of cost: shell ``i`` holds, sorted, those
    with ``f`` in ``(lo, hi]``; the next shell is generated when the search's frontier reaches ``hi``."""

    __slots__ = ("parent", "payload", "f", "ids", "valid", "lo", "hi", "span", "final", "block")

    def __init__(self, parent: int, lo: float, span: float, block: int) -> None:
        self.parent = parent
        self.payload = np.zeros((0, 8))
        self.f = np.zeros(0)
        self.ids = np.zeros(0, dtype=np.int64)
        self.valid = np.zeros(0, dtype=np.int8)
        self.lo = -math.inf
        self.hi = lo + span
        self.span = span
        self.final = False
        self.block = block  # candidates the next validation checks together


class Side:
    """One A* search: from ``root`` toward ``target`` (the other side only proves pockets)."""

    def __init__(
        self, graph: TangentGraph, root: FloatArray, target: FloatArray, *, heuristic: bool,
        bound: DistanceBound | None,
    ) -> None:
        self.graph = graph
        self.root = root
        self.target = target
        self.heuristic = heuristic
        n_c = graph.circles.n
        self.states: list[State] = [State(-1, 1.0, 0.0, (float(root[0]), float(root[1])), 0.0, -1, None, None)]
        self.heap: list[tuple[float, int, int]] = []  # (f, batch, cursor); cursor -1: the next shell
        self.batches: list[Batch] = []
        # the arrivals settled per candidate id (circle, + n when clockwise), as linked lists: the
        # latest's entry set_head[id], each entry's next set_next, its angle and cost
        self.set_head = np.full(2 * n_c, -1, dtype=np.int64)
        self.set_next = np.zeros(64, dtype=np.int64)
        self.set_angle = np.zeros(64)
        self.set_g = np.zeros(64)
        self.n_set = 0
        self._world = graph.strict.compiled()
        self._scratch = scratch_for(self._world)
        # the first arrival settled per candidate id (circle, + n when clockwise): g (inf: none), angle
        self.dom_g = np.full(2 * n_c, np.inf)
        self.dom_angle = np.zeros(2 * n_c)
        self.expansions = 0
        self.exhausted = False
        #: the best arrival at the target so far (length, state), which caps the shells
        self.best: tuple[float, int] | None = None
        self.bound: DistanceBound | None = None
        # the heuristic's lower bound over each circle (the gap to the target), and over each cell
        # of the circles' grid (the least of its circles')
        self.to_target: FloatArray | None = None
        self.cell_h: FloatArray | None = None
        self.block_h: FloatArray | None = None
        # what the kernels get for what this side does not use
        cells = graph.circles.cells
        self._no_bound, self._no_grid = np.zeros(0), np.zeros((0, 0))
        self._cell_zero, self._block_zero = np.zeros(cells[1].shape[0]), np.zeros(cells[5].shape[0])
        #: the circles' centres, radii and heuristic bounds in the cells' order, for the shells
        self.item_d = item_data(graph.circles.centers, graph.circles.radii, self._no_bound, cells[3])
        if heuristic:
            self.use_bound(bound)

    def use_bound(self, bound: DistanceBound | None) -> None:
        """The heuristic's lower bounds over each circle, each cell of circles and each block of
        cells, with the lattice's ``bound`` (or the straight line alone when None)."""
        circles = self.graph.circles
        centers, radii = circles.centers, circles.radii
        self.bound = bound
        gap = np.maximum(np.hypot(centers[:, 0] - self.target[0], centers[:, 1] - self.target[1]) - radii, 0.0)
        if bound is not None and centers.shape[0]:
            boxes = np.column_stack([centers - radii[:, None], centers + radii[:, None]])
            gap = np.maximum(gap, bound_in_boxes(boxes, bound.origin[0], bound.origin[1], bound.side, bound.dist))
        self.to_target = gap
        self.item_d = item_data(centers, radii, gap, circles.cells[3])
        _, rmax, start, items, _, _, block_start = circles.cells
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

    def expand(self, k: int, f_min: float | None = None) -> None:
        """Expand state ``k``, whose ``f`` is ``f_min`` (its candidate's, as the shell computed it), or
        computed here (the root)."""
        st = self.states[k]
        self.expansions += 1
        if f_min is None:
            f_min = st.g + self.h(st.point)
        b = len(self.batches)
        self.batches.append(Batch(k, f_min, self.graph.first_span, self.graph.validate_first))
        self.generate(b)

    def generate(self, b: int) -> None:
        """Shell ``(lo, hi]`` of batch ``b``'s candidates: sorted into the batch, its head on the heap."""
        graph = self.graph
        circles = graph.circles
        centers, radii, a0s, sweeps = circles.centers, circles.radii, circles.a0s, circles.sweeps
        batch = self.batches[b]
        st = self.states[batch.parent]
        c1 = np.asarray(st.point) if st.circle < 0 else centers[st.circle]
        r1 = 0.0 if st.circle < 0 else float(radii[st.circle])
        hi = batch.hi
        if self.best is not None:
            hi = min(hi, self.best[0] - graph.eps)
        cap = self.best[0] - graph.eps if self.best is not None else math.inf
        on = st.circle
        sb = self.bound
        blocked, blocked_ox, blocked_oy, blocked_side = graph.filtered
        ray_rho, ray_ox, ray_oy, ray_side = graph.rays
        occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems = graph.occluders
        rows, f, ids, everything, hi_used = shell_cheapest(
            c1, r1, st.wind, st.g, on, st.angle, float(a0s[on]) if on >= 0 else 0.0,
            float(sweeps[on]) if on >= 0 else 0.0, centers, radii, a0s, sweeps,
            self.to_target if self.to_target is not None else self._no_bound, self.to_target is not None,
            self.target, batch.lo, hi, cap, graph.ang_tol, *circles.cells,
            sb.dist if sb is not None else self._no_grid, *(sb.origin if sb is not None else (0.0, 0.0)),
            sb.side if sb is not None else 1.0, blocked, blocked_ox, blocked_oy, blocked_side,
            self.cell_h if self.cell_h is not None else self._cell_zero,
            self.block_h if self.block_h is not None else self._block_zero, circles.cones, True,
            self.dom_g, self.dom_angle, graph.arcs.clear, graph.eps, ray_rho, ray_ox, ray_oy, ray_side,
            SHELL_MAX_CANDIDATES, self.item_d, occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems,
        )
        to_goal = st.g + max(float(np.hypot(*(self.target - c1))) - r1, 0.0)
        batch.final = math.isinf(hi) or (everything and to_goal <= hi) or hi < batch.hi
        if hi_used < hi:
            # a dense world: the shell kept its cheapest only (ties kept together), so that what the
            # search holds stays bounded; it ends at the last kept, the next starts there
            batch.hi, batch.final = hi_used, False
        batch.payload = rows
        batch.f = f
        batch.ids = ids
        batch.valid = np.full(ids.size, -1, dtype=np.int8)
        if ids.size:
            heapq.heappush(self.heap, (float(batch.f[0]), b, 0))
        else:
            self.next_shell(b)

    def next_shell(self, b: int) -> None:
        """Batch ``b``'s next shell on the heap, at the cost its frontier must reach (none when final)."""
        batch = self.batches[b]
        if not batch.final:
            heapq.heappush(self.heap, (batch.hi, b, -1))

    def step(self) -> int | None:
        """Pop one candidate; return the state index reaching the target, if this one does.

        The candidates of the popped batch are taken in order (:func:`~splinepath.planners.exact.
        candidate_kernels.advance`, compiled) while they come before the heap's next entry: those
        invalid or dominated are passed over, the first valid one is settled and expanded."""
        graph = self.graph
        circles = graph.circles
        centers, radii, n_c = circles.centers, circles.radii, circles.n
        arcs = graph.arcs
        while self.heap:
            f, b, cur = heapq.heappop(self.heap)
            if self.best is not None and f >= self.best[0] - graph.eps:
                self.heap.clear()
                return None
            batch = self.batches[b]
            if cur < 0:  # the frontier reached the end of this batch's shell: generate the next
                batch.lo, batch.span = batch.hi, 2.0 * batch.span
                batch.hi = batch.lo + batch.span
                self.generate(b)
                continue
            k = batch.parent
            parent = self.states[k]
            if parent.circle >= 0:
                arcs.ensure(parent.circle)
            top_f, top_b, top_cur = self.heap[0] if self.heap else (math.inf, -1, -1)
            stop_f = self.best[0] - graph.eps if self.best is not None else math.inf
            popped = cur
            while True:
                st = arcs.store
                outcome, cur, batch.block, checks, sample = advance(
                    batch.ids, batch.payload, batch.f, batch.valid, cur, popped, b, top_f, top_b, top_cur, stop_f, n_c,
                    self.set_head, self.set_next, self.set_angle, self.set_g, self.dom_g, self.dom_angle, radii,
                    circles.a0s, circles.sweeps, graph.eps, graph.ang_tol, st.clear, st.full, st.steps, st.offs,
                    st.sizes, st.prefix, parent.circle, parent.angle, parent.wind, batch.block, graph.validate_max,
                    self._world, self._scratch,
                )
                graph.checks += checks
                if outcome != ADVANCE_SAMPLE:
                    break
                arcs.ensure(sample)
            if outcome == ADVANCE_STOP:
                self.heap.clear()
                return None
            if outcome == ADVANCE_WAIT:
                heapq.heappush(self.heap, (float(batch.f[cur]), b, cur))
                continue
            if outcome == ADVANCE_END:
                self.next_shell(b)
                continue
            assert outcome == ADVANCE_TAKE
            f = float(batch.f[cur])
            if cur + 1 < batch.ids.size:
                heapq.heappush(self.heap, (float(batch.f[cur + 1]), b, cur + 1))
            else:
                self.next_shell(b)
            g, dep, arr, p1x, p1y, p2x, p2y, delta = batch.payload[cur].tolist()
            t = int(batch.ids[cur])
            to_target = t == 2 * n_c
            circle = -2 if to_target else t % n_c
            wind = 1.0 if to_target or t < n_c else -1.0
            arc = None
            if parent.circle >= 0:
                arc = Arc(
                    (float(centers[parent.circle, 0]), float(centers[parent.circle, 1])),
                    float(radii[parent.circle]), parent.angle, parent.wind * delta,
                )
            self.states.append(State(circle, wind, arr, (p2x, p2y), g, k, arc, ((p1x, p1y), (p2x, p2y))))
            j = len(self.states) - 1
            if to_target:
                return j
            self._settle(t, arr, g)
            if self.dom_g[t] == math.inf:
                self.dom_g[t], self.dom_angle[t] = g, arr
            self.expand(j, f)
            return None
        self.exhausted = True
        return None

    def _settle(self, t: int, angle: float, g: float) -> None:
        """An arrival settled for candidate id ``t``: on the front of its list."""
        q = self.n_set
        if q == self.set_next.shape[0]:
            self.set_next = np.concatenate([self.set_next, np.zeros(q, dtype=np.int64)])
            self.set_angle = np.concatenate([self.set_angle, np.zeros(q)])
            self.set_g = np.concatenate([self.set_g, np.zeros(q)])
        self.set_next[q], self.set_angle[q], self.set_g[q] = self.set_head[t], angle, g
        self.set_head[t] = q
        self.n_set = q + 1

    def g_of(self, k: int) -> float:
        """The cost of state ``k``'s arrival."""
        return self.states[k].g

    def pieces_to(self, k: int) -> list[Arc | Segment]:
        """The path from the root to state ``k``: alternating arcs (on the circles it leaves) and segments."""
        chain = []
        while k > 0:
            chain.append(self.states[k])
            k = self.states[k].parent
        chain.reverse()
        pieces: list[Arc | Segment] = []
        for st in chain:
            if st.arc is not None:
                pieces.append(st.arc)
            assert st.segment is not None
            pieces.append(st.segment)
        return pieces
