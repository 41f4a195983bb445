"""One side of the tangent search run compiled: many steps (pop, take, settle, expand) a call.

:class:`~splinepath.planners.exact.search_sides.Side` keeps its search in arrays that
:func:`side_run` reads and grows: the states (:data:`STATE_COLUMNS`), the batches of candidates
(:data:`BATCH_COLUMNS`, each batch's shell in typed lists of arrays), the heap of batches' next
candidates (a typed list of ``(f, batch, cursor)``, cursor -1 for the batch's next shell), the
arrivals settled per candidate id (linked lists), the first arrival per id, and the arcs' samples
(taken here as the search first needs a circle's). Each step is the one the Python loop made
(:func:`~splinepath.planners.exact.candidate_kernels.advance` over the popped batch, the state
settled, its shell by :func:`~splinepath.planners.exact.candidate_kernels.shell_cheapest`), so the
states, their order and the lengths are the same; the loop returns to Python for what it decides
there (the goal's bound widened, connectivity, the turns of the two sides, the budget).
"""

from __future__ import annotations

import heapq
import math
from typing import Any

import numpy as np
from numba import types
from numba.typed import List

from ..._jit import jit
from ..._types import FloatArray, IntArray
from .candidate_kernels import (
    ADVANCE_END, ADVANCE_SAMPLE, ADVANCE_STOP, ADVANCE_WAIT, advance, sample_arc, shell_cheapest,
)

#: a state's row: circle (-1 the root), winding, arrival angle, arrival x, y, cost, parent state,
#: the arc's angle on the parent's circle before the segment, the segment's first point x, y
STATE_COLUMNS = 10
#: a batch's row: parent state, shell lo, hi, span, final (1) or not, the next validation's block
BATCH_COLUMNS = 6

#: :func:`side_run`'s outcomes: a state reached the target (its index returned); the heap ran out
#: (the side is exhausted); the steps asked for are done; the heap's least ``f`` reached the
#: frontier asked for (nothing popped); an arrival reached the best so far (the heap cleared)
RUN_HIT, RUN_EXHAUSTED, RUN_STEPS, RUN_FRONTIER, RUN_STOPPED = 0, 1, 2, 3, 4

_ROWS, _FS, _IDS, _VALID = types.float64[:, ::1], types.float64[::1], types.int64[::1], types.int8[::1]
_HEAP_ITEM = types.Tuple((types.float64, types.int64, types.int64))  # type: ignore[no-untyped-call]


@jit
def new_lists() -> tuple[Any, Any, Any, Any, Any]:
    """A side's empty typed lists: its batches' rows, ``f``, ids and validity, and its heap of
    ``(f, batch, cursor)`` (made here, compiled and cached: made from Python, each process would
    compile numba's constructors again, ~1.5 s)."""
    return (List.empty_list(_ROWS), List.empty_list(_FS), List.empty_list(_IDS), List.empty_list(_VALID),
            List.empty_list(_HEAP_ITEM))


@jit
def _grown_rows(a: FloatArray, n: int) -> FloatArray:
    """``a`` with room for one more row than ``n`` (twice as many rows when full)."""
    if n < a.shape[0]:
        return a
    out = np.zeros((2 * a.shape[0] + 16, a.shape[1]))
    out[:n] = a[:n]
    return out


@jit
def _ensure_arcs(c: int, centers: FloatArray, radii: FloatArray, a0s: FloatArray, arc_clear: Any, arc_full: Any,
                 arc_steps: FloatArray, arc_counts: IntArray, arc_offs: IntArray, arc_sizes: IntArray,
                 arc_prefix: IntArray, arc_used: int, w: Any) -> tuple[IntArray, int]:
    """Circle ``c``'s arc samples taken (when it has a radius and they were not yet): the table of
    prefix sums (grown when full) and its size in use."""
    if c < 0 or arc_clear[c] >= 0 or radii[c] == 0.0:
        return arc_prefix, arc_used
    size = arc_sizes[c]
    if arc_used + size > arc_prefix.shape[0]:
        grown = np.zeros(max(2 * arc_prefix.shape[0], arc_used + size), dtype=np.int64)
        grown[:arc_used] = arc_prefix[:arc_used]
        arc_prefix = grown
    blocked = sample_arc(centers[c, 0], centers[c, 1], radii[c], a0s[c], arc_steps[c], arc_counts[c], arc_full[c], w,
                         arc_prefix, arc_used)
    arc_offs[c] = arc_used
    arc_clear[c] = 1 if blocked == 0 else 0
    return arc_prefix, arc_used + size


@jit
def ensure_arcs(ids: IntArray, centers: FloatArray, radii: FloatArray, a0s: FloatArray, arc_clear: Any, arc_full: Any,
                arc_steps: FloatArray, arc_counts: IntArray, arc_offs: IntArray, arc_sizes: IntArray,
                arc_prefix: IntArray, arc_used: int, w: Any) -> tuple[IntArray, int]:
    """:func:`_ensure_arcs` for each circle of ``ids``: the table of prefix sums and its size in use."""
    for q in range(ids.shape[0]):
        arc_prefix, arc_used = _ensure_arcs(ids[q], centers, radii, a0s, arc_clear, arc_full, arc_steps, arc_counts,
                                            arc_offs, arc_sizes, arc_prefix, arc_used, w)
    return arc_prefix, arc_used


@jit
def _generate(
    b: int, S: FloatArray, B: FloatArray, cand_rows: Any, cand_f: Any, cand_ids: Any, cand_valid: Any, heap: Any,
    best_len: float, dom_g: FloatArray, dom_angle: FloatArray,
    centers: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray, eps: float, ang_tol: float,
    cell_box: FloatArray, cell_rmax: FloatArray, cell_start: IntArray, cell_items: IntArray,
    block_box: FloatArray, block_rmax: FloatArray, block_start: IntArray, cones: FloatArray,
    blocked: Any, blocked_ox: float, blocked_oy: float, blocked_side: float,
    ray_rho: FloatArray, ray_ox: float, ray_oy: float, ray_side: float,
    occ_xy: FloatArray, occ_start: IntArray, occ_frame: FloatArray, occ_gstart: IntArray, occ_gitems: IntArray,
    keep: int, to_target: FloatArray, use_h: bool, target: FloatArray, bound_dist: FloatArray, bound_ox: float,
    bound_oy: float, bound_side: float, cell_h: FloatArray, block_h: FloatArray, item_d: FloatArray,
    arc_clear: Any,
) -> None:
    """Batch ``b``'s shell ``(lo, hi]`` (:func:`~.candidate_kernels.shell_cheapest`): its candidates
    sorted into the batch's lists, its head on the heap (or its next shell, unless final)."""
    k = int(B[b, 0])
    on = int(S[k, 0])
    if on < 0:
        c1 = np.array([S[k, 3], S[k, 4]])
        r1 = 0.0
    else:
        c1 = centers[on].copy()
        r1 = radii[on]
    hi = B[b, 2]
    cap = math.inf
    if best_len < math.inf:
        hi = min(hi, best_len - eps)
        cap = best_len - eps
    a0_on = a0s[on] if on >= 0 else 0.0
    sweep_on = sweeps[on] if on >= 0 else 0.0
    # (no expression with control flow inside a call of this many arguments: numba cannot read it)
    rows, fs, ids, everything, hi_used = shell_cheapest(
        c1, r1, S[k, 1], S[k, 5], on, S[k, 2], a0_on, sweep_on,
        centers, radii, a0s, sweeps, to_target, use_h, target, B[b, 1], hi, cap, ang_tol,
        cell_box, cell_rmax, cell_start, cell_items, block_box, block_rmax, block_start,
        bound_dist, bound_ox, bound_oy, bound_side, blocked, blocked_ox, blocked_oy, blocked_side,
        cell_h, block_h, cones, True, dom_g, dom_angle, arc_clear, eps, ray_rho, ray_ox, ray_oy, ray_side,
        keep, item_d, occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems,
    )
    to_goal = S[k, 5] + max(math.hypot(target[0] - c1[0], target[1] - c1[1]) - r1, 0.0)
    final = math.isinf(hi) or (everything and to_goal <= hi) or hi < B[b, 2]
    if hi_used < hi:
        # a dense world: the shell kept its cheapest only (ties kept together), so that what the
        # search holds stays bounded; it ends at the last kept, the next starts there
        B[b, 2], final = hi_used, False
    B[b, 4] = 1.0 if final else 0.0
    cand_rows[b] = rows
    cand_f[b] = fs
    cand_ids[b] = ids
    cand_valid[b] = np.full(ids.shape[0], -1, dtype=np.int8)
    if ids.shape[0]:
        heapq.heappush(heap, (fs[0], b, 0))
    elif B[b, 4] == 0.0:
        heapq.heappush(heap, (B[b, 2], b, -1))


@jit
def side_run(
    expand_root: bool, root_f: float, max_steps: int, f_stop: float, best_len: float,
    S: FloatArray, n_s: int, B: FloatArray, n_b: int, cand_rows: Any, cand_f: Any, cand_ids: Any, cand_valid: Any,
    heap: Any, set_head: IntArray, set_next: IntArray, set_angle: FloatArray, set_g: FloatArray, n_set: int,
    dom_g: FloatArray, dom_angle: FloatArray,
    centers: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray, eps: float, ang_tol: float,
    first_span: float, validate_first: int, validate_max: int,
    cell_box: FloatArray, cell_rmax: FloatArray, cell_start: IntArray, cell_items: IntArray,
    block_box: FloatArray, block_rmax: FloatArray, block_start: IntArray, cones: FloatArray,
    blocked: Any, blocked_ox: float, blocked_oy: float, blocked_side: float,
    ray_rho: FloatArray, ray_ox: float, ray_oy: float, ray_side: float,
    occ_xy: FloatArray, occ_start: IntArray, occ_frame: FloatArray, occ_gstart: IntArray, occ_gitems: IntArray,
    w: Any, scratch: IntArray, keep: int,
    to_target: FloatArray, use_h: bool, target: FloatArray, bound_dist: FloatArray, bound_ox: float,
    bound_oy: float, bound_side: float, cell_h: FloatArray, block_h: FloatArray, item_d: FloatArray,
    arc_clear: Any, arc_full: Any, arc_steps: FloatArray, arc_counts: IntArray, arc_offs: IntArray,
    arc_sizes: IntArray, arc_prefix: IntArray, arc_used: int,
) -> tuple[int, int, int, int, FloatArray, int, FloatArray, int, IntArray, FloatArray, FloatArray, int, IntArray,
           int, int, float]:
    """Expand the root (``expand_root``, its ``f`` ``root_f``), or run up to ``max_steps`` steps of
    the side (each: candidates popped until one is settled and expanded, or the target reached).

    Before each step but the first, the run returns when the heap's least ``f`` reaches ``f_stop``
    (the caller widens the goal's bound there; the first step goes on whatever it is, so that a
    bound that cannot widen further does not stop the search). ``best_len`` (inf: none) is
    the best arrival at the target so far, which caps the shells.

    Returns ``(outcome, steps, expansions, hit, S, n_s, B, n_b, set_next, set_angle, set_g, n_set,
    arc_prefix, arc_used, checks, frontier)``: :data:`RUN_HIT` (``hit`` the state at the target) or
    another of the ``RUN_`` outcomes, the steps taken and states expanded, the tables (grown where
    full), the segments checked and the heap's least ``f`` now (inf: empty)."""
    n = centers.shape[0]
    checks = 0
    expansions = 0
    steps = 0
    stop_f = best_len - eps if best_len < math.inf else math.inf
    # the state to expand next (-1: none): the root, or each one settled
    to_expand, f_expand = (0, root_f) if expand_root else (-1, 0.0)
    outcome, hit = RUN_STEPS, -1
    while True:
        if to_expand >= 0:
            # expand: a batch for the state, its first shell generated
            k = to_expand
            to_expand = -1
            expansions += 1
            B = _grown_rows(B, n_b)
            b = n_b
            n_b += 1
            B[b, 0], B[b, 1], B[b, 2], B[b, 3], B[b, 4], B[b, 5] = k, -math.inf, f_expand + first_span, first_span, 0.0, \
                validate_first
            cand_rows.append(np.zeros((0, 8)))
            cand_f.append(np.zeros(0))
            cand_ids.append(np.zeros(0, dtype=np.int64))
            cand_valid.append(np.zeros(0, dtype=np.int8))
            gen = b
        else:
            gen = -1
        if gen >= 0:
            _generate(gen, S, B, cand_rows, cand_f, cand_ids, cand_valid, heap, best_len, dom_g, dom_angle, centers,
                      radii, a0s, sweeps, eps, ang_tol, cell_box, cell_rmax, cell_start, cell_items, block_box,
                      block_rmax, block_start, cones, blocked, blocked_ox, blocked_oy, blocked_side, ray_rho, ray_ox,
                      ray_oy, ray_side, occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems, keep, to_target, use_h,
                      target, bound_dist, bound_ox, bound_oy, bound_side, cell_h, block_h, item_d, arc_clear)
            continue
        if expand_root:
            break
        # one step: pop until a candidate is settled and expanded (or the target reached)
        if steps >= max_steps:
            outcome = RUN_STEPS
            break
        if len(heap) == 0:
            outcome = RUN_EXHAUSTED
            break
        if steps > 0 and heap[0][0] >= f_stop:
            outcome = RUN_FRONTIER
            break
        taken = False
        while len(heap) > 0:
            f, b, cur = heapq.heappop(heap)
            if f >= stop_f:
                heap.clear()
                outcome = RUN_STOPPED
                break
            if cur < 0:  # the frontier reached the end of this batch's shell: generate the next
                B[b, 1], B[b, 3] = B[b, 2], 2.0 * B[b, 3]
                B[b, 2] = B[b, 1] + B[b, 3]
                _generate(b, S, B, cand_rows, cand_f, cand_ids, cand_valid, heap, best_len, dom_g, dom_angle,
                          centers, radii, a0s, sweeps, eps, ang_tol, cell_box, cell_rmax, cell_start, cell_items,
                          block_box, block_rmax, block_start, cones, blocked, blocked_ox, blocked_oy, blocked_side,
                          ray_rho, ray_ox, ray_oy, ray_side, occ_xy, occ_start, occ_frame, occ_gstart, occ_gitems,
                          keep, to_target, use_h, target, bound_dist, bound_ox, bound_oy, bound_side, cell_h,
                          block_h, item_d, arc_clear)
                continue
            k = int(B[b, 0])
            pc = int(S[k, 0])
            arc_prefix, arc_used = _ensure_arcs(pc, centers, radii, a0s, arc_clear, arc_full, arc_steps, arc_counts,
                                                arc_offs, arc_sizes, arc_prefix, arc_used, w)
            if len(heap) > 0:
                top_f, top_b, top_cur = heap[0]
            else:
                top_f, top_b, top_cur = math.inf, -1, -1
            popped = cur
            ids_b, rows_b, fs_b, valid_b = cand_ids[b], cand_rows[b], cand_f[b], cand_valid[b]
            while True:
                res, cur, block, n_checked, sample = advance(
                    ids_b, rows_b, fs_b, valid_b, cur, popped, b, top_f, top_b, top_cur, stop_f, n, set_head,
                    set_next, set_angle, set_g, dom_g, dom_angle, radii, a0s, sweeps, eps, ang_tol, arc_clear,
                    arc_full, arc_steps, arc_offs, arc_sizes, arc_prefix, pc, S[k, 2], S[k, 1], int(B[b, 5]),
                    validate_max, w, scratch,
                )
                B[b, 5] = block
                checks += n_checked
                if res != ADVANCE_SAMPLE:
                    break
                arc_prefix, arc_used = _ensure_arcs(sample, centers, radii, a0s, arc_clear, arc_full, arc_steps,
                                                    arc_counts, arc_offs, arc_sizes, arc_prefix, arc_used, w)
            if res == ADVANCE_STOP:
                heap.clear()
                outcome = RUN_STOPPED
                break
            if res == ADVANCE_WAIT:
                heapq.heappush(heap, (fs_b[cur], b, cur))
                continue
            if res == ADVANCE_END:
                if B[b, 4] == 0.0:
                    heapq.heappush(heap, (B[b, 2], b, -1))
                continue
            # ADVANCE_TAKE: candidate cur becomes a state
            f_take = fs_b[cur]
            if cur + 1 < ids_b.shape[0]:
                heapq.heappush(heap, (fs_b[cur + 1], b, cur + 1))
            elif B[b, 4] == 0.0:
                heapq.heappush(heap, (B[b, 2], b, -1))
            t = ids_b[cur]
            at_target = t == 2 * n
            S = _grown_rows(S, n_s)
            j = n_s
            n_s += 1
            S[j, 0] = -2.0 if at_target else float(t % n)
            S[j, 1] = 1.0 if at_target or t < n else -1.0
            S[j, 2] = rows_b[cur, 2]
            S[j, 3], S[j, 4] = rows_b[cur, 5], rows_b[cur, 6]
            S[j, 5] = rows_b[cur, 0]
            S[j, 6] = k
            S[j, 7] = rows_b[cur, 7]
            S[j, 8], S[j, 9] = rows_b[cur, 3], rows_b[cur, 4]
            taken = True
            if at_target:
                outcome, hit = RUN_HIT, j
                break
            # settled: on the front of its id's list, and the id's first arrival
            if n_set == set_next.shape[0]:
                grown_next = np.zeros(2 * n_set + 16, dtype=np.int64)
                grown_angle = np.zeros(2 * n_set + 16)
                grown_g = np.zeros(2 * n_set + 16)
                grown_next[:n_set], grown_angle[:n_set], grown_g[:n_set] = set_next[:n_set], set_angle[:n_set], \
                    set_g[:n_set]
                set_next, set_angle, set_g = grown_next, grown_angle, grown_g
            set_next[n_set], set_angle[n_set], set_g[n_set] = set_head[t], S[j, 2], S[j, 5]
            set_head[t] = n_set
            n_set += 1
            if dom_g[t] == math.inf:
                dom_g[t], dom_angle[t] = S[j, 5], S[j, 2]
            to_expand, f_expand = j, f_take
            break
        if outcome == RUN_HIT or outcome == RUN_STOPPED:
            steps += 1 if taken else 0
            break
        if not taken:  # the heap ran out while popping
            outcome = RUN_EXHAUSTED
            break
        steps += 1
    frontier = heap[0][0] if len(heap) > 0 else math.inf
    return (outcome, steps, expansions, hit, S, n_s, B, n_b, set_next, set_angle, set_g, n_set, arc_prefix, arc_used,
            checks, frontier)
