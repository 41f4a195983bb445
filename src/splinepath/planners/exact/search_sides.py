"""One side of the tangent search, an A* from one end over the tangent-visibility graph: its
states, the batches of candidates its expansions generate in shells of cost, and its steps (pop
candidates, validate them lazily, settle an arrival and expand it), run compiled many at a call
(:mod:`~splinepath.planners.exact.search_kernel`).

:class:`TangentGraph` holds what both sides of a query share: the grown circles and their grids,
the lattice's blocked cells and the field of the fans' rays, the arcs' samples, the checker at
the validity threshold and the count of segments checked. The search itself, which prepares the
graph and runs the two sides, is :func:`splinepath.planners.exact.visibility.tangent_search`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ...curves.arcs import Arc, Segment
from ...world.collision import CollisionChecker, scratch_for
from .candidate_kernels import item_data, shell_cheapest
from .search_kernel import BATCH_COLUMNS, RUN_EXHAUSTED, RUN_HIT, STATE_COLUMNS, new_lists, side_run
from .circle_grids import ArcStore, GrownCircles
from .lattice_bound import DistanceBound, bound_in_boxes, bound_one
from .occluders import Occluders, no_occluders
from ..._types import FloatArray, IntArray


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
    arcs : ArcStore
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
    arcs: ArcStore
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


#: a shell keeps at most about this many candidates (its cheapest, found without computing the
#: rest: :func:`~splinepath.planners.exact.candidate_kernels.shell_cheapest`); the rest wait for the next
SHELL_MAX_CANDIDATES = 1024


class Side:
    """One A* search: from ``root`` toward ``target`` (the other side only proves pockets).

    Its states, batches of candidates (one per expansion, generated in shells of cost: shell ``i``
    holds, sorted, those with ``f`` in ``(lo, hi]``; the next shell is generated when the search's
    frontier reaches ``hi``), heap and settled arrivals are arrays that the compiled
    :func:`~splinepath.planners.exact.search_kernel.side_run` runs on (columns: ``STATE_COLUMNS``,
    ``BATCH_COLUMNS`` there)."""

    def __init__(
        self, graph: TangentGraph, root: FloatArray, target: FloatArray, *, heuristic: bool,
        bound: DistanceBound | None,
    ) -> None:
        self.graph = graph
        self.root = root
        self.target = np.ascontiguousarray(target, dtype=float)
        self.heuristic = heuristic
        n_c = graph.circles.n
        self._S = np.zeros((64, STATE_COLUMNS))
        self._S[0, :] = (-1.0, 1.0, 0.0, float(root[0]), float(root[1]), 0.0, -1.0, 0.0, 0.0, 0.0)
        self._n_s = 1
        self._B = np.zeros((64, BATCH_COLUMNS))
        self._n_b = 0
        rows, fs, ids, valid, heap = new_lists()
        self._cand = (rows, fs, ids, valid)
        #: (f, batch, cursor); cursor -1: the batch's next shell (read by the kernels only)
        self._heap = heap
        #: the heap's least f (inf: empty)
        self.frontier = math.inf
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

    def expand(self, k: int) -> None:
        """Expand state ``k`` (the root: the first call)."""
        assert k == 0 and self._n_b == 0, "the kernel expands the states it settles"
        self._run(True, self.h((float(self._S[0, 3]), float(self._S[0, 4]))), 0, math.inf)

    def step(self) -> int | None:
        """Pop candidates until one is settled and expanded; return the state index reaching the
        target, if this one does."""
        return self.run(1)

    def run(self, max_steps: int, f_stop: float = math.inf) -> int | None:
        """Up to ``max_steps`` steps (:meth:`step`), stopping before one, but the first, when the
        heap's least ``f`` reaches ``f_stop``; return the state index reaching the target, if
        one does."""
        return self._run(False, 0.0, max_steps, f_stop)

    def _run(self, expand_root: bool, root_f: float, max_steps: int, f_stop: float) -> int | None:
        graph = self.graph
        circles = graph.circles
        blocked, blocked_ox, blocked_oy, blocked_side = graph.filtered
        ray_rho, ray_ox, ray_oy, ray_side = graph.rays
        occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems = graph.occluders
        sb = self.bound
        st = graph.arcs
        rows, f_list, id_list, valid_list = self._cand
        cell_box, cell_rmax, cell_start, cell_items, block_box, block_rmax, block_start = circles.cells
        (outcome, _, expanded, hit, self._S, self._n_s, self._B, self._n_b, self.set_next, self.set_angle, self.set_g,
         self.n_set, st.prefix, st.used, checks, self.frontier) = side_run(
            expand_root, root_f, max_steps, f_stop,
            self.best[0] if self.best is not None else math.inf,
            self._S, self._n_s, self._B, self._n_b, rows, f_list, id_list, valid_list, self._heap,
            self.set_head, self.set_next, self.set_angle, self.set_g, self.n_set, self.dom_g, self.dom_angle,
            circles.centers, circles.radii, circles.a0s, circles.sweeps, graph.eps, graph.ang_tol,
            graph.first_span, graph.validate_first, graph.validate_max,
            cell_box, cell_rmax, cell_start, cell_items, block_box, block_rmax, block_start, circles.cones,
            blocked, blocked_ox, blocked_oy, blocked_side, ray_rho, ray_ox, ray_oy, ray_side,
            occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems, self._world, self._scratch, SHELL_MAX_CANDIDATES,
            self.to_target if self.to_target is not None else self._no_bound, self.to_target is not None,
            self.target, sb.dist if sb is not None else self._no_grid,
            *(sb.origin if sb is not None else (0.0, 0.0)), sb.side if sb is not None else 1.0,
            self.cell_h if self.cell_h is not None else self._cell_zero,
            self.block_h if self.block_h is not None else self._block_zero, self.item_d,
            st.clear, st.full, st.steps, st.counts, st.offs, st.sizes, st.prefix, st.used,
        )
        self.expansions += expanded
        graph.checks += checks
        if outcome == RUN_EXHAUSTED:
            self.exhausted = True
        return hit if outcome == RUN_HIT else None

    def shell(self, k: int, lo: float = -math.inf, hi: float = math.inf, *, keep: int = 0,
              occluders: Occluders | None = None, filtered: FilterArgs | None = None, rays: RayArgs | None = None,
              ) -> tuple[FloatArray, FloatArray, IntArray]:
        """State ``k``'s candidates with ``f`` in ``(lo, hi]`` as the search's shells find them
        now (its cheapest ``keep`` only when > 0), with ``occluders``, the lattice's ``filtered``
        cells and the fans' ``rays`` (each by default the graph's): rows
        (:func:`~splinepath.planners.exact.candidate_kernels.shell_cheapest`'s), ``f`` and ids."""
        graph = self.graph
        circles = graph.circles
        on = int(self._S[k, 0])
        c1 = self._S[k, 3:5].copy() if on < 0 else circles.centers[on]
        sb = self.bound
        blocked, blocked_ox, blocked_oy, blocked_side = graph.filtered if filtered is None else filtered
        ray_rho, ray_ox, ray_oy, ray_side = graph.rays if rays is None else rays
        occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems = graph.occluders if occluders is None else occluders
        rows, f, ids, _, _ = shell_cheapest(
            c1, 0.0 if on < 0 else float(circles.radii[on]), float(self._S[k, 1]), float(self._S[k, 5]), on,
            float(self._S[k, 2]), float(circles.a0s[on]) if on >= 0 else 0.0,
            float(circles.sweeps[on]) if on >= 0 else 0.0, circles.centers, circles.radii, circles.a0s,
            circles.sweeps, self.to_target if self.to_target is not None else self._no_bound,
            self.to_target is not None, self.target, lo, hi, math.inf, graph.ang_tol, *circles.cells,
            sb.dist if sb is not None else self._no_grid, *(sb.origin if sb is not None else (0.0, 0.0)),
            sb.side if sb is not None else 1.0, blocked, blocked_ox, blocked_oy, blocked_side,
            self.cell_h if self.cell_h is not None else self._cell_zero,
            self.block_h if self.block_h is not None else self._block_zero, circles.cones, True,
            self.dom_g, self.dom_angle, graph.arcs.clear, graph.eps, ray_rho, ray_ox, ray_oy, ray_side, keep,
            self.item_d, occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems,
        )
        return rows, f, ids

    @property
    def n_states(self) -> int:
        """The states so far (the root's is 0)."""
        return self._n_s

    def g_of(self, k: int) -> float:
        """The cost of state ``k``'s arrival."""
        return float(self._S[k, 5])

    def pieces_to(self, k: int) -> list[Arc | Segment]:
        """The path from the root to state ``k``: alternating arcs (on the circles it leaves) and segments."""
        chain = []
        while k > 0:
            chain.append(k)
            k = int(self._S[k, 6])
        chain.reverse()
        circles = self.graph.circles
        pieces: list[Arc | Segment] = []
        for j in chain:
            _, _, _, px, py, _, parent, delta, p1x, p1y = self._S[j].tolist()
            pc = int(self._S[int(parent), 0])
            if pc >= 0:
                p_wind, p_angle = float(self._S[int(parent), 1]), float(self._S[int(parent), 2])
                pieces.append(Arc((float(circles.centers[pc, 0]), float(circles.centers[pc, 1])),
                                  float(circles.radii[pc]), p_angle, p_wind * delta))
            pieces.append(((p1x, p1y), (px, py)))
        return pieces
