"""The tangent search's compiled kernels: the shells of an expansion's candidates, the scan past
candidates dominated or found invalid, and the bounds and cones that skip circles early.

:func:`shell_cheapest` generates the candidate segments of one state with ``f`` in a shell of cost
(its cheapest ``keep`` only, in a dense world; :func:`shell`: all of them)
(the broad phase over the circles' grid of
:func:`~splinepath.planners.exact.circle_grids.circle_cells`, the cones of departure and
arrival, the fans of rays proven blocked and the lattice's blocked cells, see
:mod:`splinepath.planners.exact.visibility`); :func:`advance` takes a batch's candidates in
the heap's order, passing over those invalid or dominated, validating the rest a block at a time,
up to the first to settle; :func:`sector_picks` is the broad phase alone, for every departure of a
node with no bound on cost (the kept search's successors); :func:`sample_arc` samples the circles' sectors and :func:`arc_free_at`
tests an arc along one by its samples. The smaller kernels are inlined into them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..._jit import jit, jit_inline
from .lattice_bound import (
    bound_one, crosses_blocked, fan_of_bin, pseudo_angle, ray_blocked_at, ray_proven_at,
)
from .occluders import box_occluded, circle_occluded, occluded_fans
from ...world.collision import point_valid, segment_free
from ..._types import FloatArray, IntArray


TWO_PI = 2.0 * math.pi

#: radians the cones of :func:`shell` are widened by (far above rounding: they only skip circles
#: the exact tests would reject)
CONE_TOLERANCE = 1e-6
#: bins of departure directions whose fans :func:`shell` proves blocked (in worlds of more than
#: :data:`~splinepath.planners.exact.visibility.RAY_MIN_CIRCLES` circles; compiled into the kernel)
RAY_BINS = 2048
#: fine bins per coarse bin: a whole block or cell of circles is skipped where every coarse fan its
#: candidates' directions may take is proven blocked before their least length
COARSE_BINS = 16


@jit_inline
def arc_delta_one(theta_in: float, alpha: float, wind: float, a0: float, sweep: float, tol: float) -> float:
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
def box_f_bound(x0: float, y0: float, x1: float, y1: float, rmax: float, h_least: float, cx: float, cy: float,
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
def box_off_cone(x0: float, y0: float, x1: float, y1: float, cx: float, cy: float, far: float, e1x: float,
                  e1y: float, e2x: float, e2y: float) -> bool:
    """Is the box at least ``far`` from ``(cx, cy)`` and wholly outside one side of the cone between
    the directions ``e1`` and ``e2`` (see :func:`shell`)?"""
    if math.hypot(max(x0 - cx, 0.0, cx - x1), max(y0 - cy, 0.0, cy - y1)) < far:
        return False
    out1 = out2 = True
    for corner in range(4):
        vx = (x0 if corner % 2 == 0 else x1) - cx
        vy = (y0 if corner < 2 else y1) - cy
        out1 = out1 and e1x * vy - e1y * vx < 0.0
        out2 = out2 and vx * e2y - vy * e2x < 0.0
    return out1 or out2


@jit_inline
def box_fans_blocked(x0: float, y0: float, x1: float, y1: float, rmax: float, cx: float, cy: float, r1: float,
                     wind: float, cfan_t: FloatArray, cfan_reach: FloatArray, ray_rho: FloatArray, ray_ox: float,
                     ray_oy: float, ray_side: float) -> bool:
    """Is every candidate segment from the circle ``(cx, cy, r1)`` (departing in ``wind``) to a circle
    centred in the box (radii at most ``rmax``) proven invalid by the coarse fans (``cfan_t``,
    ``cfan_reach``: as :func:`shell_cheapest`'s fine ones, :data:`RAY_BINS` / :data:`COARSE_BINS`
    bins, cast here as far as needed)? A candidate is at least ``l = sqrt(d^2 - (r1 + rmax)^2)`` long,
    ``d`` the box's distance, and its direction lies within ``asin((r1 + rmax) / d)`` (at most
    ``(r1 + rmax) / l``) of the box's angular span: each coarse fan over that span blocked before
    ``l`` proves them all. The span is taken in pseudo-angles (:func:`pseudo_angle`, no
    trigonometry), which turn no faster than angles, so it is widened by that many units."""
    bx = max(x0 - cx, 0.0, cx - x1)
    by = max(y0 - cy, 0.0, cy - y1)
    dmin = math.sqrt(bx * bx + by * by)
    rr = r1 + rmax
    if not dmin > 1.01 * rr or dmin == 0.0:
        return False
    lmin = math.sqrt(dmin * dmin - rr * rr)
    widen = rr / lmin + CONE_TOLERANCE
    p_mid = pseudo_angle(0.5 * (x0 + x1) - cx, 0.5 * (y0 + y1) - cy)
    lo = hi = 0.0
    for corner in range(4):
        a = pseudo_angle((x0 if corner % 2 == 0 else x1) - cx, (y0 if corner < 2 else y1) - cy) - p_mid
        if a > 2.0:
            a -= 4.0
        elif a < -2.0:
            a += 4.0
        lo = min(lo, a)
        hi = max(hi, a)
    if hi - lo + 2.0 * widen >= 1.0:  # (a quarter turn or more)
        return False
    nb = cfan_t.shape[0]
    k0 = int(((p_mid + lo - widen) % 4.0) * (0.25 * nb)) % nb
    k1 = int(((p_mid + hi + widen) % 4.0) * (0.25 * nb)) % nb
    for q in range((k1 - k0) % nb + 1):
        kb = (k0 + q) % nb
        if cfan_t[kb] < lmin:
            continue
        if cfan_t[kb] < math.inf or cfan_reach[kb] >= lmin:  # proven only beyond, or searched and open
            return False
        fresh = cfan_reach[kb] != cfan_reach[kb]
        reach = 0.0 if fresh else cfan_reach[kb]
        mid, half = fan_of_bin(kb, nb)
        ux, uy = math.cos(mid), math.sin(mid)
        px, py = cx + r1 * wind * uy, cy - r1 * wind * ux
        if fresh:  # first where the neighbouring fans are proven blocked
            for nbk in (kb - 1, kb + 1, kb - 2, kb + 2):
                tn = cfan_t[nbk % nb]
                if tn < lmin and ray_proven_at(px, py, ux, uy, half * r1, half, tn, ray_rho, ray_ox, ray_oy, ray_side):
                    cfan_t[kb] = tn
                    break
        if cfan_t[kb] == math.inf:
            cfan_t[kb], cfan_reach[kb] = ray_blocked_at(px, py, ux, uy, half * r1, half, reach, max(lmin, 2.0 * reach),
                                                        ray_rho, ray_ox, ray_oy, ray_side)
        if not cfan_t[kb] < lmin:
            return False
    return True


@jit_inline
def far_cell_cone(dep_cone: bool, dep_a: float, mx: float, my: float, r1: float, cell_rmax: FloatArray
                  ) -> tuple[float, bool, float, float, float, float]:
    """Whole cells of centres at least ``far`` = 8 (r1 + the largest radius) away are tested against
    the cone of departures (mid ``(mx, my)``, half-angle ``dep_a``) widened by asin(1 / 8): outside
    one of its two sides, none of their circles is a candidate. Returns ``far``, whether the test
    applies, and the widened cone's two sides ``e1``, ``e2``."""
    rmax_all = 0.0
    for i in range(cell_rmax.shape[0]):  # (not .max(): it would load numba's linear algebra, and scipy.linalg)
        rmax_all = max(rmax_all, cell_rmax[i])
    far = 8.0 * (r1 + rmax_all)
    cell_cone = False
    e1x = e1y = e2x = e2y = 0.0
    if dep_cone:
        wide = dep_a + math.asin(0.125)
        if wide <= 0.5 * math.pi:
            cell_cone = True
            mid_a = math.atan2(my, mx)
            e1x, e1y = math.cos(mid_a - wide), math.sin(mid_a - wide)
            e2x, e2y = math.cos(mid_a + wide), math.sin(mid_a + wide)
    return far, cell_cone, e1x, e1y, e2x, e2y


@jit_inline
def new_fans(nb: int) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """A state's (or node's) fans, none cast: the fine ones' ``fan_t`` (inf: not proven blocked),
    ``fan_reach`` (NaN: not cast), middle directions and half-widths, and the coarse ones' ``t``
    and reach (``nb`` fine bins, ``nb / COARSE_BINS`` coarse)."""
    return (np.full(nb, math.inf), np.full(nb, np.nan), np.zeros(nb), np.zeros(nb),
            np.full(nb // COARSE_BINS, math.inf), np.full(nb // COARSE_BINS, np.nan))


@jit_inline
def circle_fans_blocked(dx: float, dy: float, dist: float, r1: float, r_c: float, wind: float, cx: float, cy: float,
                        fan_t: FloatArray, fan_reach: FloatArray, fan_dir: FloatArray, fan_half: FloatArray,
                        cfan_t: FloatArray, ray_rho: FloatArray, ray_ox: float, ray_oy: float, ray_side: float) -> bool:
    """Are both candidates from the circle ``(cx, cy, r1)`` (departing in ``wind``) to the circle of
    radius ``r_c`` centred ``(dx, dy)`` away (``dist`` > ``r1 + r_c``), arriving in either winding,
    proven invalid by the fans of departures (:data:`RAY_BINS` bins; ``fan_t`` where each is
    proven blocked, inf: not yet; ``fan_reach`` how far it was searched, NaN: not cast)? Their
    lengths are ``sqrt(dist^2 - delta^2)``, their directions the centre line turned by
    ``atan2(delta, length)``: each is proven invalid when its fan is blocked before its length,
    first where a neighbouring fan is (when one sample there proves it), else where a cast finds
    it (as far as this circle needs, casts going on where the last stopped). A coarse fan (``cfan_t``,
    :func:`box_fans_blocked`'s) holding the bin and proven blocked before proves it first."""
    for s_arr in (1.0, -1.0):
        dl = wind * r1 - s_arr * r_c
        lc = math.sqrt(dist * dist - dl * dl)
        kb = min(int(pseudo_angle(dx * lc - dy * dl, dy * lc + dx * dl) * (0.25 * RAY_BINS)), RAY_BINS - 1)
        if cfan_t[kb // COARSE_BINS] < lc:
            continue
        if fan_t[kb] == math.inf and not fan_reach[kb] >= lc:  # (NaN: not cast)
            fresh = fan_reach[kb] != fan_reach[kb]
            if fresh:  # not cast yet: the bin's middle ray and half-width
                fan_dir[kb], fan_half[kb] = fan_of_bin(kb, RAY_BINS)
                fan_reach[kb] = 0.0
            ux, uy = math.cos(fan_dir[kb]), math.sin(fan_dir[kb])
            px, py = cx + r1 * wind * uy, cy - r1 * wind * ux
            if fresh:  # first where the neighbouring fans are proven blocked
                for nbk in (kb - 1, kb + 1, kb - 2, kb + 2):
                    tn = fan_t[nbk % RAY_BINS]
                    if tn < lc and ray_proven_at(px, py, ux, uy, fan_half[kb] * r1, fan_half[kb], tn, ray_rho, ray_ox,
                                                 ray_oy, ray_side):
                        fan_t[kb] = tn
                        break
            if fan_t[kb] == math.inf:
                fan_t[kb], fan_reach[kb] = ray_blocked_at(px, py, ux, uy, fan_half[kb] * r1, fan_half[kb], fan_reach[kb],
                                                          max(lc, 2.0 * fan_reach[kb]), ray_rho, ray_ox, ray_oy, ray_side)
        if not fan_t[kb] < lc:
            return False
    return True


@jit_inline
def box_unseen(x0: float, y0: float, x1: float, y1: float, rmax: float, cx: float, cy: float, r1: float,
               wind: float, cell_cone: bool, far: float, e1x: float, e1y: float, e2x: float, e2y: float,
               cfan_t: FloatArray, cfan_reach: FloatArray, ray_rho: FloatArray, ray_ox: float, ray_oy: float,
               ray_side: float) -> bool:
    """Does a node see none of the circles centred in the box (radii at most ``rmax``): far and off
    its cone of departures (:func:`box_off_cone`), or behind coarse fans blocked before
    (:func:`box_fans_blocked`)?"""
    if cell_cone and box_off_cone(x0, y0, x1, y1, cx, cy, far, e1x, e1y, e2x, e2y):
        return True
    return box_fans_blocked(x0, y0, x1, y1, rmax, cx, cy, r1, wind, cfan_t, cfan_reach, ray_rho, ray_ox, ray_oy,
                            ray_side)


@jit
def sector_picks(
    cx: float, cy: float, r1: float, wind: float, circle_in: int, a0_in: float, sweep_in: float,
    cell_box: FloatArray, cell_rmax: FloatArray, cell_start: IntArray, cell_items: IntArray, block_box: FloatArray,
    block_rmax: FloatArray, block_start: IntArray, item_d: FloatArray, ray_rho: FloatArray, ray_ox: float,
    ray_oy: float, ray_side: float,
) -> IntArray:
    """The circles (ids, ascending) that the broad phase of :func:`shell_cheapest` keeps for every
    departure of a node: the circle ``(cx, cy, r1)`` (``circle_in``; -1: a point, ``r1`` 0) left in
    ``wind`` anywhere in its sector ``[a0_in, a0_in + sweep_in]``, with no bound on cost. Skipped:
    circles outside the cone of departures, and those whose candidates the fans prove invalid
    (whole blocks and cells by the coarse fans, circles by the fine ones). Every candidate of the
    node to a circle not returned is invalid or leaves outside the sector."""
    half = 0.5 * math.pi
    dep_cone = circle_in >= 0 and sweep_in < TWO_PI - 1e-12
    mx = my = dep_cos = dep_sin = dep_a = 0.0
    if dep_cone:
        dep_a = 0.5 * sweep_in + CONE_TOLERANCE
        mid = a0_in + 0.5 * sweep_in + wind * half
        mx, my = math.cos(mid), math.sin(mid)
        dep_cos, dep_sin = math.cos(dep_a), math.sin(dep_a)
        dep_cone = dep_a <= half
    far, cell_cone, e1x, e1y, e2x, e2y = far_cell_cone(dep_cone, dep_a, mx, my, r1, cell_rmax)
    fan_t, fan_reach, fan_dir, fan_half, cfan_t, cfan_reach = new_fans(RAY_BINS)
    picks = np.empty(64, dtype=np.int64)  # (grown as needed: a node sees few circles)
    m = 0
    for blk in range(block_rmax.shape[0]):
        if cell_start[block_start[blk]] == cell_start[block_start[blk + 1]]:
            continue
        if box_unseen(block_box[blk, 0], block_box[blk, 1], block_box[blk, 2], block_box[blk, 3], block_rmax[blk], cx,
                      cy, r1, wind, cell_cone, far, e1x, e1y, e2x, e2y, cfan_t, cfan_reach, ray_rho, ray_ox, ray_oy,
                      ray_side):
            continue
        for i in range(block_start[blk], block_start[blk + 1]):
            a = cell_start[i]
            b = cell_start[i + 1]
            if a == b or box_unseen(cell_box[i, 0], cell_box[i, 1], cell_box[i, 2], cell_box[i, 3], cell_rmax[i], cx,
                                    cy, r1, wind, cell_cone, far, e1x, e1y, e2x, e2y, cfan_t, cfan_reach, ray_rho,
                                    ray_ox, ray_oy, ray_side):
                continue
            for q in range(a, b):
                c = cell_items[q]
                if c == circle_in:
                    continue
                dx, dy, r_c = item_d[q, 0] - cx, item_d[q, 1] - cy, item_d[q, 2]
                dist = math.hypot(dx, dy)
                if dep_cone and dist > 0.0:
                    sn = min((r1 + r_c) / dist, 1.0)
                    if (dx * mx + dy * my) / dist < dep_cos * math.sqrt(1.0 - sn * sn) - dep_sin * sn:
                        continue
                if dist > r1 + r_c and circle_fans_blocked(dx, dy, dist, r1, r_c, wind, cx, cy, fan_t, fan_reach,
                                                           fan_dir, fan_half, cfan_t, ray_rho, ray_ox, ray_oy,
                                                           ray_side):
                    continue
                if m == picks.shape[0]:
                    grown = np.empty(2 * m, dtype=np.int64)
                    grown[:m] = picks
                    picks = grown
                picks[m] = c
                m += 1
    return np.sort(picks[:m])


@jit
def shell_cheapest(
    c1: FloatArray, r1: float, wind: float, g0: float, circle_in: int, theta_in: float, a0_in: float,
    sweep_in: float, centers: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray,
    to_target: FloatArray, use_h: bool, target: FloatArray, lo: float, hi: float, cap: float, ang_tol: float,
    cell_box: FloatArray, cell_rmax: FloatArray, cell_start: IntArray, cell_items: IntArray,
    block_box: FloatArray, block_rmax: FloatArray, block_start: IntArray, bound_dist: FloatArray, bound_ox: float,
    bound_oy: float, bound_side: float, blocked: NDArray[np.bool_],
    blocked_ox: float, blocked_oy: float, blocked_side: float, cell_h: FloatArray, block_h: FloatArray,
    cones: FloatArray,
    prune: bool, dom_g: FloatArray, dom_angle: FloatArray, arc_clear: NDArray[np.int8], eps: float,
    ray_rho: FloatArray, ray_ox: float, ray_oy: float, ray_side: float, keep: int, item_d: FloatArray,
    occ_xy: FloatArray, occ_start: IntArray, occ_frame: FloatArray, occ_gstart: IntArray, occ_gitems: IntArray,
) -> tuple[FloatArray, FloatArray, IntArray, bool, float]:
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
    ``block_start[b + 1]``; see :func:`~splinepath.planners.exact.circle_grids.circle_cells`).

    The heuristic is the straight line to the target, or the lattice's bound
    (:mod:`splinepath.planners.exact.lattice_bound`) when ``bound_dist`` is not empty. A candidate whose segment
    has a point inside a ``blocked`` cell of a lattice (when not empty) is invalid, and dropped.
    With ``prune``, circles outside the cones of directions the departure (the state's sector
    left) and the arrival (the other's sector, see :func:`~splinepath.planners.exact.circle_grids.arrival_cones`) allow are skipped
    before their tangents are computed: the same candidates, sooner. A candidate already
    dominated by the first arrival settled on its circle and winding (``dom_g``, ``dom_angle``
    per id; inf: none) is dropped where that circle's arcs are all free (``arc_clear`` 1), the
    test the search makes when it pops one (arrivals only accumulate: it stays dominated).

    With ``keep`` > 0 the shell holds the ``keep`` cheapest only (ties kept): the blocks of cells
    are visited by their bound on ``f``, and once ``keep`` candidates are found the ``keep``-th
    least ``f`` so far bounds the rest, so that in a dense world the circles of a wide shell are
    not all computed to be cut (100 000 squares: tens of thousands of circles in the first
    shell, an ellipse to the target). The shell then ends at ``hi_used``: every candidate with
    ``f`` in ``(lo, hi_used]`` is returned, the next shell starts there. ``item_d`` holds the
    circles' centres, radii and ``to_target`` in the cells' order (:func:`item_data`). With
    occluders (``occ_*``, :func:`~splinepath.planners.exact.occluders.occluders`; none: one empty
    piece), candidates proven to cross a piece of an obstacle are skipped unseen.

    Returns rows ``(g, departure angle, arrival angle, departure x, y, arrival x, y, arc angle)``,
    their ``f`` and ids, whether no circle was left out by the bound on ``f`` (so that none
    is left for a later shell), and ``hi_used`` (``hi``, or less where ``keep`` cut the shell).
    """
    n = centers.shape[0]
    half = 0.5 * math.pi
    lattice_h = bound_dist.size > 0
    # The departures left to the state, as a cone of travel directions (mid (mx, my), half-angle
    # dep_a): a segment's direction differs from the centres' by asin(|delta| / dist) at most,
    # so a circle outside the cone widened by that is skipped before any trigonometry.
    dep_cone = prune and circle_in >= 0 and sweep_in < TWO_PI - 1e-12
    mx = my = dep_cos = dep_sin = dep_a = 0.0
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
    far, cell_cone, e1x, e1y, e2x, e2y = far_cell_cone(dep_cone, dep_a, mx, my, r1, cell_rmax)
    filtered = blocked.size > 0
    # Fans of departures: bin k of RAY_BINS holds the departures (rays tangent to the state's circle
    # in its winding) of directions of pseudo-angle in [4 k, 4 (k + 1)) / RAY_BINS; fan_t[k] a t at
    # which all its rays are proven invalid: where a neighbouring fan is, when one sample there
    # proves it (ray_proven_at), else the first found by a cast (ray_blocked_at, as far as a circle
    # needs it, when it first does). A circle whose two candidates' fans are blocked before their
    # lengths is skipped: both segments hold an invalid point.
    cull = ray_rho.size > 0
    nb = RAY_BINS if cull else 0
    # (coarse ones for whole blocks and cells)
    fan_t, fan_reach, fan_dir, fan_half, cfan_t, cfan_reach = new_fans(nb)
    # The occluders' bins (:mod:`.occluders`, when given): lengths beyond which every departure in a
    # bin of directions crosses a piece of an obstacle; circles, cells and blocks whose candidates
    # all do are skipped before any tangent is computed (none of them is valid)
    occ = occluded_fans(c1[0], c1[1], r1, hi - g0 if hi < math.inf else math.inf, occ_xy, occ_start, occ_frame,
                        occ_gstart, occ_gitems)
    occ_on = occ.size > 0
    # The blocks of cells that may hold a candidate, visited by their lower bound on f: once
    # ``keep`` candidates are found, the keep-th least f so far bounds the shell (hi_eff), and the
    # blocks, cells, circles and candidates beyond it are left for the next shell, which starts
    # there. The candidates returned are then every one with f in (lo, hi_used], hi_used the
    # keep-th least (ties kept): the same as all of them cut there, without computing the rest.
    nblk = block_rmax.shape[0]
    blk_lb = np.empty(nblk)
    blk_id = np.empty(nblk, dtype=np.int64)
    n_live = 0
    most = 0  # the most circles of a live block
    everything = True  # no circle left for a later shell
    for blk in range(nblk):
        if cell_start[block_start[blk]] == cell_start[block_start[blk + 1]]:
            continue  # no circle
        x0, y0, x1, y1 = block_box[blk, 0], block_box[blk, 1], block_box[blk, 2], block_box[blk, 3]
        lb_blk = box_f_bound(x0, y0, x1, y1, block_rmax[blk], block_h[blk], c1[0], c1[1], r1, g0, use_h,
                             target[0], target[1])  # the cells' bound, for the block
        if hi < math.inf and lb_blk > hi:
            everything = False
            continue
        if cell_cone and box_off_cone(x0, y0, x1, y1, c1[0], c1[1], far, e1x, e1y, e2x, e2y):
            continue  # the far cells' cone test (below), for the whole block
        if occ_on and box_occluded(occ, x0, y0, x1, y1, block_rmax[blk], c1[0], c1[1], r1):
            continue  # hidden: every candidate to its circles crosses an occluder
        blk_lb[n_live] = lb_blk
        blk_id[n_live] = blk
        n_live += 1
        most = max(most, cell_start[block_start[blk + 1]] - cell_start[block_start[blk]])
    by_bound = np.argsort(blk_lb[:n_live]) if keep > 0 else np.arange(n_live)
    pick = np.empty(most, dtype=np.int64)  # a block's circles at a time (not the world's: 1 MB a shell)
    room = 64
    rows = np.empty((room, 8))
    fs = np.empty(room)
    ids = np.empty(room, dtype=np.int64)
    k = 0
    hi_eff = hi
    next_cut = keep if keep > 0 else -1
    half = 0.5 * math.pi
    # chunk 0: the target alone; chunk q > 0: the circles of the q-th block by bound
    for chunk in range(n_live + 1):
        with_target = chunk == 0
        m = 0
        if chunk > 0:
            blk = blk_id[by_bound[chunk - 1]]
            if keep > 0 and blk_lb[by_bound[chunk - 1]] > hi_eff:
                everything = False
                break  # this block and those after it: beyond the keep-th least f
            if cull and box_fans_blocked(block_box[blk, 0], block_box[blk, 1], block_box[blk, 2], block_box[blk, 3],
                                         block_rmax[blk], c1[0], c1[1], r1, wind, cfan_t, cfan_reach, ray_rho, ray_ox,
                                         ray_oy, ray_side):
                continue  # every candidate to its circles is invalid
            for i in range(block_start[blk], block_start[blk + 1]):
                a = cell_start[i]
                b = cell_start[i + 1]
                if a == b:
                    continue
                x0, y0, x1, y1 = cell_box[i, 0], cell_box[i, 1], cell_box[i, 2], cell_box[i, 3]
                if hi_eff < math.inf and box_f_bound(x0, y0, x1, y1, cell_rmax[i], cell_h[i], c1[0], c1[1], r1, g0, use_h,
                                                  target[0], target[1]) > hi_eff:
                    everything = False
                    continue
                # cells of centres at least `far` away, outside one side of the widened cone: none of
                # their circles is a candidate
                if cell_cone and box_off_cone(x0, y0, x1, y1, c1[0], c1[1], far, e1x, e1y, e2x, e2y):
                    continue
                if occ_on and box_occluded(occ, x0, y0, x1, y1, cell_rmax[i], c1[0], c1[1], r1):
                    continue
                if cull and box_fans_blocked(x0, y0, x1, y1, cell_rmax[i], c1[0], c1[1], r1, wind, cfan_t, cfan_reach,
                                             ray_rho, ray_ox, ray_oy, ray_side):
                    continue
                for q in range(a, b):
                    c = cell_items[q]
                    # (the circle's centre, radius and bound read in the cells' order: contiguous)
                    dx, dy, r_c = item_d[q, 0] - c1[0], item_d[q, 1] - c1[1], item_d[q, 2]
                    dist = math.hypot(dx, dy)
                    lb = g0 + max(dist - r1 - r_c, 0.0)
                    if use_h:
                        lb += item_d[q, 3]
                    if lb > hi_eff:
                        everything = False
                        continue
                    if dep_cone and dist > 0.0:
                        sn = min((r1 + r_c) / dist, 1.0)
                        if (dx * mx + dy * my) / dist < dep_cos * math.sqrt(1.0 - sn * sn) - dep_sin * sn:
                            continue
                    if occ_on and dist > r1 + r_c and circle_occluded(occ, dx, dy, dist, r1, wind, r_c):
                        continue
                    if cull and dist > r1 + r_c and circle_fans_blocked(
                            dx, dy, dist, r1, r_c, wind, c1[0], c1[1], fan_t, fan_reach, fan_dir, fan_half, cfan_t,
                            ray_rho, ray_ox, ray_oy, ray_side):
                        continue
                    pick[m] = c
                    m += 1
        for w in range(2):
            s2 = 1.0 if w == 0 else -1.0
            for j in range(m + (1 if w == 1 and with_target else 0)):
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
                if g0 + length + hd > hi_eff:  # left for a later shell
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
                    d_arc = arc_delta_one(theta_in, dep, wind, a0_in, sweep_in, ang_tol)
                    if d_arc != d_arc:
                        continue
                g = g0 + r1 * d_arc + length
                if not is_target:
                    k_id = c if w == 0 else c + n
                    if dom_g[k_id] < math.inf and arc_clear[c] == 1:
                        d_dom = arc_delta_one(dom_angle[k_id], arr, s2, a0s[c], sweeps[c], ang_tol)
                        if d_dom == d_dom and dom_g[k_id] + r2 * d_dom <= g + eps:
                            continue
                f = g + hd
                if not (f > lo and f < cap):
                    continue
                if f > hi_eff:  # left for a later shell
                    everything = False
                    continue
                # the departure point, at phi - wind pi / 2
                p1x, p1y = c1[0] + r1 * wind * sph, c1[1] - r1 * wind * cph
                if filtered and crosses_blocked(p1x, p1y, p2x, p2y, blocked_ox, blocked_oy, blocked_side, blocked):
                    continue
                if k == rows.shape[0]:  # full: twice the room
                    rows, fs, ids = _grown(rows, fs, ids)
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
        if next_cut > 0 and k >= next_cut:
            # the keep-th least f so far bounds the shell from now on; those beyond it are dropped
            t_keep = np.sort(fs[:k])[keep - 1]  # (not np.partition: it loads numba's linear algebra)
            if t_keep < hi_eff:
                hi_eff = t_keep
                everything = False
                j2 = 0
                for j in range(k):
                    if fs[j] <= hi_eff:
                        if j2 != j:
                            rows[j2] = rows[j]
                            fs[j2] = fs[j]
                            ids[j2] = ids[j]
                        j2 += 1
                k = j2
            next_cut = k + keep
    order = np.argsort(fs[:k], kind="mergesort")
    hi_used = hi_eff
    if keep > 0 and k > keep:
        # the keep-th least and its ties: the shell ends there
        cut = keep
        t_keep = fs[order[cut - 1]]
        while cut < k and fs[order[cut]] <= t_keep:
            cut += 1
        if cut < k:
            order = order[:cut]
            hi_used = t_keep
            everything = False
    elif hi_eff < hi:
        hi_used = hi_eff
    return rows[order], fs[order], ids[order], everything, hi_used


@jit
def shell(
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
    """Every candidate of a state with ``f`` in ``(lo, hi]`` and below ``cap``, sorted by ``f``:
    :func:`shell_cheapest` with no ``keep``."""
    h_items = to_target if use_h else np.zeros(0)
    rows, fs, ids, everything, _ = shell_cheapest(
        c1, r1, wind, g0, circle_in, theta_in, a0_in, sweep_in, centers, radii, a0s, sweeps, to_target, use_h,
        target, lo, hi, cap, ang_tol, cell_box, cell_rmax, cell_start, cell_items, block_box, block_rmax,
        block_start, bound_dist, bound_ox, bound_oy, bound_side, blocked, blocked_ox, blocked_oy, blocked_side,
        cell_h, block_h, cones, prune, dom_g, dom_angle, arc_clear, eps, ray_rho, ray_ox, ray_oy, ray_side, 0,
        item_data(centers, radii, h_items, cell_items), np.zeros((0, 2)),
        np.zeros(1, dtype=np.int64), np.ones(6), np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64),
    )
    return rows, fs, ids, everything


@jit
def item_data(centers: FloatArray, radii: FloatArray, to_target: FloatArray, cell_items: IntArray) -> FloatArray:
    """What :func:`shell_cheapest` reads of each circle in the cells' order (``cell_items``): rows
    ``(x, y, radius, to_target)`` (``to_target`` 0 where it is empty)."""
    out = np.empty((cell_items.shape[0], 4))
    for q in range(cell_items.shape[0]):
        c = cell_items[q]
        out[q, 0] = centers[c, 0]
        out[q, 1] = centers[c, 1]
        out[q, 2] = radii[c]
        out[q, 3] = to_target[c] if to_target.size else 0.0
    return out


@jit
def _grown(rows: FloatArray, fs: FloatArray, ids: IntArray) -> tuple[FloatArray, FloatArray, IntArray]:
    """The candidate buffers of :func:`shell_cheapest` with twice the room, the rows kept."""
    room = 2 * rows.shape[0]
    r2 = np.empty((room, 8))
    f2 = np.empty(room)
    i2 = np.empty(room, dtype=np.int64)
    r2[: rows.shape[0]] = rows
    f2[: fs.shape[0]] = fs
    i2[: ids.shape[0]] = ids
    return r2, f2, i2


# -- the arcs' samples ---------------------------------------------------------
@jit_inline
def arc_free_at(theta: float, wind: float, delta: float, a0: float, full: bool, step_c: float, off: int, size: int,
                prefix: IntArray, ang_tol: float) -> bool:
    """Is the arc of a circle from ``theta`` turning ``delta`` (>= 0) in ``wind`` free: no blocked
    sample inside it? The circle's sector starts at ``a0``; its samples ``step_c`` apart have their
    prefix sums of blocked ones at ``prefix[off:off + size]`` (a full circle's over two turns)."""
    u = (theta - a0) % TWO_PI
    if not full and u > TWO_PI - ang_tol:
        u -= TWO_PI
    lo = u - delta if wind < 0 else u
    if full:
        lo %= TWO_PI
    k1 = max(math.ceil(lo / step_c - 1e-9), 0)
    k2 = min(math.floor((lo + delta) / step_c + 1e-9), size - 2)
    return bool(k2 < k1 or prefix[off + k2 + 1] - prefix[off + k1] == 0)


@jit
def sample_arc(cx: float, cy: float, r: float, a0: float, step_c: float, m: int, full: bool, w: Any,
               prefix: IntArray, off: int) -> int:
    """The ``m`` samples ``a0 + step_c j`` of the circle ``(cx, cy, r)`` checked in the world ``w``
    (:meth:`~splinepath.world.collision.CollisionChecker.compiled`), the prefix sums of the blocked
    ones written to ``prefix[off:]`` (``m + 1`` of them, a ``full`` circle's ``2 m + 1``, over two
    turns). Returns the samples blocked."""
    prefix[off] = 0
    n = 0
    for j in range(m):
        ang = a0 + step_c * j
        if not point_valid(cx + r * math.cos(ang), cy + r * math.sin(ang), w):
            n += 1
        prefix[off + j + 1] = n
    if full:
        for j in range(m):
            prefix[off + m + j + 1] = n + prefix[off + j + 1]
    return n


# -- a batch's candidates taken in order -------------------------------------------
#: :func:`advance`'s outcomes: a candidate to settle; the batch's next candidate waits on the heap
#: behind another batch's; the batch's shell is used up; a circle's arcs must be sampled first; the
#: search's best arrival is reached
ADVANCE_TAKE, ADVANCE_WAIT, ADVANCE_END, ADVANCE_SAMPLE, ADVANCE_STOP = 0, 1, 2, 3, 4


@jit
def advance(
    ids: IntArray, payload: FloatArray, fs: FloatArray, valid: NDArray[np.int8], cur: int, popped: int, b: int,
    top_f: float, top_b: int, top_cur: int, stop_f: float, n: int,
    set_head: IntArray, set_next: IntArray, set_angle: FloatArray, set_g: FloatArray,
    dom_g: FloatArray, dom_angle: FloatArray, radii: FloatArray, a0s: FloatArray, sweeps: FloatArray,
    eps: float, ang_tol: float, arc_clear: NDArray[np.int8], arc_full: NDArray[np.bool_], arc_steps: FloatArray,
    arc_offs: IntArray, arc_sizes: IntArray, arc_prefix: IntArray,
    parent_circle: int, parent_angle: float, parent_wind: float, block: int, validate_max: int, w: Any,
    scratch: IntArray,
) -> tuple[int, int, int, int, int]:
    """Batch ``b``'s candidates from ``cur`` (``ids``, ``payload``, ``fs`` as :func:`shell` returns
    them, ``valid`` -1 unchecked, 0 invalid, 1 valid), taken as the search's heap would give them
    while each comes before the heap's least entry ``(top_f, top_b, top_cur)`` (``popped``, the one
    the heap gave, comes first whatever it holds): those found invalid
    or dominated are passed over (whatever the heap holds: they stay so), and the first valid
    undominated one is returned to be settled.

    A candidate is dominated when an arrival settled on its circle in its winding (the list from
    ``set_head[id]`` through ``set_next``, with ``set_angle``, ``set_g``) reaches its arrival angle
    along a free arc at no more cost (within ``eps``). Unchecked candidates are validated ``block``
    at a time from the one reached (the block doubling up to ``validate_max`` after each): the
    segment exactly in ``w`` (the checker's compiled world at the validity threshold), the arc
    left on the parent's circle (``parent_circle``, from ``parent_angle`` in ``parent_wind``, its
    samples taken) by its samples.

    Returns ``(outcome, k, block, checks, circle)``: :data:`ADVANCE_TAKE` (candidate ``k``),
    :data:`ADVANCE_WAIT` (``k`` goes back on the heap), :data:`ADVANCE_END` (none left),
    :data:`ADVANCE_SAMPLE` (circle ``circle``'s arcs must be sampled; call again from ``k``) or
    :data:`ADVANCE_STOP` (``k``'s ``f`` reaches ``stop_f``), the block size now and the segments
    checked."""
    checks = 0
    k = cur
    size = ids.shape[0]
    while k < size:
        if valid[k] == 0:
            k += 1
            continue
        t = ids[k]
        g, arr = payload[k, 0], payload[k, 2]
        if t < 2 * n:
            c = t % n
            wind = 1.0 if t < n else -1.0
            # the first arrival settled, where every arc of the circle is free (the shell's test)
            if dom_g[t] != math.inf and arc_clear[c] == 1:
                d_dom = arc_delta_one(dom_angle[t], arr, wind, a0s[c], sweeps[c], ang_tol)
                if d_dom == d_dom and dom_g[t] + radii[c] * d_dom <= g + eps:
                    k += 1
                    continue
            q = set_head[t]
            dominated = False
            while q >= 0:
                d = arc_delta_one(set_angle[q], arr, wind, a0s[c], sweeps[c], ang_tol)
                if d == d and set_g[q] + radii[c] * d <= g + eps:
                    if radii[c] == 0.0:
                        dominated = True
                        break
                    if arc_clear[c] < 0:
                        return ADVANCE_SAMPLE, k, block, checks, c
                    if arc_clear[c] == 1 or arc_free_at(set_angle[q], wind, d, a0s[c], arc_full[c], arc_steps[c],
                                                        arc_offs[c], arc_sizes[c], arc_prefix, ang_tol):
                        dominated = True
                        break
                q = set_next[q]
            if dominated:
                k += 1
                continue
        # (a candidate dominated or invalid stays so: passed over whatever the heap holds; the rest
        # is taken in the heap's order)
        f = fs[k]
        if k != popped and not (f < top_f or (f == top_f and (b < top_b or (b == top_b and k < top_cur)))):
            return ADVANCE_WAIT, k, block, checks, -1
        if f >= stop_f:
            return ADVANCE_STOP, k, block, checks, -1
        if valid[k] < 0:
            last = min(k + block, size)
            block = min(2 * block, validate_max)
            for i in range(k, last):
                if valid[i] >= 0:
                    continue
                ok = segment_free(payload[i, 3], payload[i, 4], payload[i, 5], payload[i, 6], w, scratch)
                checks += 1
                if ok and parent_circle >= 0 and radii[parent_circle] != 0.0 and arc_clear[parent_circle] != 1:
                    ok = arc_free_at(parent_angle, parent_wind, payload[i, 7], a0s[parent_circle],
                                     arc_full[parent_circle], arc_steps[parent_circle], arc_offs[parent_circle],
                                     arc_sizes[parent_circle], arc_prefix, ang_tol)
                valid[i] = 1 if ok else 0
        if valid[k] == 0:
            k += 1
            continue
        return ADVANCE_TAKE, k, block, checks, -1
    return ADVANCE_END, k, block, checks, -1
