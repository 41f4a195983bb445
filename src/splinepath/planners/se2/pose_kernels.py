"""The compiled loop of the search over poses (:mod:`.hybrid_astar`) and its footprint test.

The loop is :func:`.hybrid_astar.pose_search`'s, move for move (the same moves, keys, shots,
order of the heap, slack and budget): only where it runs changed. Its state lives in arrays the
caller holds (:class:`SearchState`), so the loop can stop and go on: it returns when it ends, when
its arrays are full, or when it needs a tile of the clearance field (below) that is not computed
yet; the caller grows the arrays or computes the tile, and calls it again. An expansion stopped
half-way is done again from its start (nothing of it was kept).

The footprint test
------------------
A pose is clear when every edge of the posed footprint keeps the margin checker's clearance ``m``
(exact: :func:`~splinepath.world.collision.segment_free` on the checker's compiled world). Quick
answers first, from a field of the margin checker's exact
:meth:`~splinepath.world.collision.CollisionChecker.clearance_of_points` ``D`` on lattice points
``h`` apart (computed a tile at a time, when the search first needs it, and kept per checker).
The clearance is 1-Lipschitz, so at a point ``p`` of a lattice cell with corners ``v``,
``max_v D(v) - |p - v| <= clearance(p) <= min_v D(v) + |p - v|``:

* the whole footprint is clear when the lower bound at its origin exceeds ``m`` by its radius
  (every footprint point lies within it); it is not when the upper bound is below ``m`` plus the
  inscribed radius (an obstacle point that near is inside the footprint or within ``m`` of its
  outline);
* an edge is clear when the lower bounds walked along it (each step as long as the bound's
  excess over ``m``: the points it passes keep more than ``m``) reach its end; it is not when the
  upper bound at a point of it is below ``m``; else (a bound within :data:`MIN_STEP` ``h`` of ``m``,
  or a point off the field) the exact segment query answers.

Every quick answer is the exact one (up to a guard of :data:`GUARD` metres, on the safe side).
Why the edges suffice (no test for an obstacle inside the footprint, which the search made once
per start pose): see :mod:`.hybrid_astar`'s notes.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..._jit import jit
from ..._types import BoolArray, FloatArray, IntArray
from ...world.collision import segment_free
from ..exact.lattice_bound import bound_one

#: returns of :func:`run_search`
FOUND, EXHAUSTED, BUDGET, NEED_TILE, FULL = 0, 1, 2, 3, 4
#: the rounding guard on the field's quick answers, metres
GUARD = 1e-9
#: an edge's walk hands over to the exact query once its step is below this many lattice sides
MIN_STEP = 0.25
#: ... or after this many steps
MAX_STEPS = 12


class SearchState(NamedTuple):
    """The loop's state (the caller's arrays, grown between calls).

    ``nodes_f`` (N, 4): x, y, heading, cost; ``nodes_i`` (N, 2): parent (-1: a start pose) and the
    move (index into the curvatures; past them a turn in place, a heading bin up then down; -1 a
    start pose); ``heap_f``, ``heap_i``: the open list's keys
    ``(f, id)`` (an id below 0 is arrival ``-1 - id``); ``arr_f`` (A, 4): an arrival's
    cost, the shot's curvature and length, the goal turn's angle; ``arr_i`` (A, 3): the pose shot
    from, the shot's samples, the turn's samples; ``best_k``, ``best_v``: the least cost that
    reached each cell (:func:`cell_key`), a hash table of open addressing (a power-of-two size,
    empty slots ``-1``, at most half full); ``counts``: nodes, heap size, arrivals, expansions, the
    expansion in progress (-1 none), the tile asked for, cells in the table.
    """

    nodes_f: FloatArray
    nodes_i: IntArray
    heap_f: FloatArray
    heap_i: IntArray
    arr_f: FloatArray
    arr_i: IntArray
    best_k: IntArray
    best_v: FloatArray
    counts: IntArray


class Field(NamedTuple):
    """The clearance field: ``values`` (nx, ny) at ``(ox + i h, oy + j h)`` (nan until its tile is
    computed), ``done`` (tiles of ``tile`` x ``tile`` points), ``m`` the margin checker's clearance."""

    values: FloatArray
    done: BoolArray
    ox: float
    oy: float
    h: float
    tile: int
    m: float


# -- the moves -------------------------------------------------------------------------------------
@jit
def arc_pose(x: float, y: float, th: float, kap: float, s: float) -> tuple[float, float, float]:
    """The pose after ``s`` along the arc of curvature ``kap`` from ``(x, y, th)``."""
    if abs(kap * s) < 1e-9:
        return x + s * math.cos(th), y + s * math.sin(th), th + kap * s
    return (x + (math.sin(th + kap * s) - math.sin(th)) / kap, y + (math.cos(th) - math.cos(th + kap * s)) / kap,
            th + kap * s)


@jit
def arc_poses(x: float, y: float, th: float, kap: float, length: float, n: int) -> FloatArray:
    """The poses at ``length k / n`` (k = 1..n) along the arc, shape (n, 3)."""
    out = np.empty((n, 3))
    for k in range(1, n + 1):
        out[k - 1, 0], out[k - 1, 1], out[k - 1, 2] = arc_pose(x, y, th, kap, length * (k / n))
    return out


@jit
def turn_poses(x: float, y: float, fr: float, by: float, n: int) -> FloatArray:
    """An in-place turn's poses from heading ``fr`` by ``by`` (``fr`` excluded), shape (n, 3)."""
    out = np.empty((n, 3))
    for k in range(1, n + 1):
        out[k - 1, 0], out[k - 1, 1], out[k - 1, 2] = x, y, fr + by * k / n
    return out


@jit
def remainder(x: float, y: float) -> float:
    """``math.remainder`` (IEEE: ``x - n y``, ``n`` the integer nearest ``x / y``), exactly."""
    r: float = np.fmod(x, y)
    if r > 0.5 * y:
        r -= y
    elif r < -0.5 * y:
        r += y
    return r


# -- the field's bounds ----------------------------------------------------------------------------
@jit
def _bounds(px: float, py: float, f: Field) -> tuple[float, float, int]:
    """Lower and upper bounds on the clearance at ``(px, py)`` from its lattice cell's corners, and
    the tile to compute first (-1: none; a tile holds its cells' corners). Off the field:
    ``(-inf, inf, -1)``."""
    nx, ny = f.values.shape
    fi = math.floor((px - f.ox) / f.h)
    fj = math.floor((py - f.oy) / f.h)
    if not (0 <= fi < nx - 1 and 0 <= fj < ny - 1):
        return -np.inf, np.inf, -1
    i, j = int(fi), int(fj)
    ti, tj = i // f.tile, j // f.tile
    if not f.done[ti, tj]:
        return -np.inf, np.inf, ti * f.done.shape[1] + tj
    lo, hi = -np.inf, np.inf
    for a in range(2):
        for b in range(2):
            d = f.values[i + a, j + b]
            ex, ey = px - (f.ox + (i + a) * f.h), py - (f.oy + (j + b) * f.h)
            r = math.sqrt(ex * ex + ey * ey)
            lo = max(lo, d - r)
            hi = min(hi, d + r)
    return lo, hi, -1


@jit
def _edge(ax: float, ay: float, bx: float, by: float, f: Field) -> int:
    """The field's answer for segment ``ab``: 1 clear, 0 not, 2 unsure, ``-1 - t`` tile ``t`` needed."""
    length = math.hypot(bx - ax, by - ay)
    ux, uy = (bx - ax) / length if length > 0 else 0.0, (by - ay) / length if length > 0 else 0.0
    hi_m, lo_m = f.m + GUARD, f.m - GUARD
    t = 0.0
    for _ in range(MAX_STEPS):
        lo, hi, need = _bounds(ax + t * ux, ay + t * uy, f)
        if need >= 0:
            return -1 - need
        if hi < lo_m:
            return 0
        gap = lo - hi_m
        if gap < MIN_STEP * f.h:
            return 2
        if length - t < gap:
            return 1
        t += gap
    return 2


@jit
def _exact_pose(x: float, y: float, th: float, fpx: FloatArray, fpy: FloatArray, world: Any, scratch: IntArray) -> int:
    """Every edge clear, by the exact segment query alone (1 or 0)."""
    c, s = math.cos(th), math.sin(th)
    n = fpx.shape[0]
    for k in range(n):
        q = (k + 1) % n
        if not segment_free(x + c * fpx[k] - s * fpy[k], y + s * fpx[k] + c * fpy[k], x + c * fpx[q] - s * fpy[q],
                            y + s * fpx[q] + c * fpy[q], world, scratch):
            return 0
    return 1


@jit
def pose_clear(x: float, y: float, th: float, fpx: FloatArray, fpy: FloatArray, rho: float, r_in: float,
               f: Field, world: Any, scratch: IntArray, ask: bool = True) -> int:
    """Is every edge of the footprint (vertices ``fpx, fpy``, robot frame) at ``(x, y, th)`` clear
    by ``f.m``? 1 yes, 0 no, ``-1 - t`` tile ``t`` of the field needed first (with ``ask``; else
    the exact query answers where a tile is missing: a long shot, tried once, should not fill
    the tiles along it)."""
    lo, hi, need = _bounds(x, y, f)
    if need >= 0:
        if not ask:
            return _exact_pose(x, y, th, fpx, fpy, world, scratch)
        return -1 - need
    if lo - rho > f.m + GUARD:
        return 1
    if r_in > 0.0 and hi < r_in + f.m - GUARD:
        return 0
    c, s = math.cos(th), math.sin(th)
    n = fpx.shape[0]
    unsure = 0
    for k in range(n):
        q = (k + 1) % n
        ax, ay = x + c * fpx[k] - s * fpy[k], y + s * fpx[k] + c * fpy[k]
        bx, by = x + c * fpx[q] - s * fpy[q], y + s * fpx[q] + c * fpy[q]
        r = _edge(ax, ay, bx, by, f)
        if r < 0:
            if not ask:
                return _exact_pose(x, y, th, fpx, fpy, world, scratch)
            return r
        if r == 0:
            return 0
        if r == 2:
            unsure |= 1 << k if k < 62 else 0
            if k >= 62 and not segment_free(ax, ay, bx, by, world, scratch):
                return 0
    if unsure:
        for k in range(min(n, 62)):
            if unsure & (1 << k):
                q = (k + 1) % n
                ax, ay = x + c * fpx[k] - s * fpy[k], y + s * fpx[k] + c * fpy[k]
                bx, by = x + c * fpx[q] - s * fpy[q], y + s * fpx[q] + c * fpy[q]
                if not segment_free(ax, ay, bx, by, world, scratch):
                    return 0
    return 1


@jit
def _arc_clear(x: float, y: float, th: float, kap: float, length: float, n: int, fpx: FloatArray, fpy: FloatArray,
               rho: float, r_in: float, f: Field, world: Any, scratch: IntArray, ask: bool) -> int:
    """Every pose of :func:`arc_poses` clear? (as :func:`pose_clear`, the first failure ends it)."""
    for k in range(1, n + 1):
        px, py, pth = arc_pose(x, y, th, kap, length * (k / n))
        r = pose_clear(px, py, pth, fpx, fpy, rho, r_in, f, world, scratch, ask)
        if r != 1:
            return r
    return 1


@jit
def _turn_clear(x: float, y: float, fr: float, by: float, n: int, fpx: FloatArray, fpy: FloatArray, rho: float,
                r_in: float, f: Field, world: Any, scratch: IntArray) -> int:
    for k in range(1, n + 1):
        r = pose_clear(x, y, fr + by * k / n, fpx, fpy, rho, r_in, f, world, scratch)
        if r != 1:
            return r
    return 1


# -- the open list: a binary heap of (f, id), ordered as Python's tuples --------------------------
@jit
def _less(f1: float, i1: int, f2: float, i2: int) -> bool:
    return f1 < f2 or (f1 == f2 and i1 < i2)


@jit
def heap_push(hf: FloatArray, hi: IntArray, size: int, f: float, i: int) -> int:
    k = size
    while k > 0:
        up = (k - 1) >> 1
        if not _less(f, i, hf[up], hi[up]):
            break
        hf[k], hi[k] = hf[up], hi[up]
        k = up
    hf[k], hi[k] = f, i
    return size + 1


@jit
def _heap_pop(hf: FloatArray, hi: IntArray, size: int) -> int:
    """Removes the top (read it first); returns the new size."""
    size -= 1
    f, i = hf[size], hi[size]
    k = 0
    while True:
        c = 2 * k + 1
        if c >= size:
            break
        if c + 1 < size and _less(hf[c + 1], hi[c + 1], hf[c], hi[c]):
            c += 1
        if not _less(hf[c], hi[c], f, i):
            break
        hf[k], hi[k] = hf[c], hi[c]
        k = c
    if size > 0:
        hf[k], hi[k] = f, i
    return size


# -- the loop ----------------------------------------------------------------------------------------
@jit
def cell_key(x: float, y: float, th: float, grid: IntArray, dxy: float, dth: float) -> int:
    """The cell of a pose as one integer (``grid``: x and y cells' offsets, y cells, heading bins)."""
    bins = int(grid[3])
    ix = int(math.floor(x / dxy)) - int(grid[0])
    iy = int(math.floor(y / dxy)) - int(grid[1])
    return (ix * int(grid[2]) + iy) * bins + int(round(th / dth)) % bins


@jit
def heuristic(x: float, y: float, gx: float, gy: float, weight: float, bo: FloatArray, dist: FloatArray) -> float:
    """``weight`` times the larger of the straight line and the lattice bound (``bo``: its origin and side)."""
    return weight * max(math.hypot(x - gx, y - gy), bound_one(x, y, bo[0], bo[1], bo[2], dist))


@jit
def run_search(st: SearchState, par: FloatArray, ipar: IntArray, grid: IntArray, kappas: FloatArray,
               samples: IntArray, fpx: FloatArray, fpy: FloatArray, f: Field, world: Any, scratch: IntArray,
               bo: FloatArray, dist: FloatArray) -> int:
    """The search from the state it was left in, until it ends or needs the caller (the returns
    above). ``par``: dxy, dth, step, d_move, rho, r_in, goal x, goal y, goal yaw (nan: free), weight,
    slack, shot reach, the cost of a radian turned in place mid-path; ``ipar``: budget, shot every,
    whether a goal yaw is set, whether the robot may turn in place at any pose (then two more moves,
    numbered after the arcs: a heading bin's turn each way, of ``ipar[4]`` samples)."""
    dxy, dth, step, d_move, rho, r_in = par[0], par[1], par[2], par[3], par[4], par[5]
    gx, gy, gyaw, weight, slack, reach = par[6], par[7], par[8], par[9], par[10], par[11]
    turn_cost = par[12]
    budget, every, has_yaw, turns, per_bin = ipar[0], ipar[1], ipar[2], ipar[3], ipar[4]
    cnt = st.counts
    m_arcs = kappas.shape[0]
    m_moves = m_arcs + (2 if turns else 0)
    keys = np.empty(m_moves, dtype=np.int64)
    tips = np.empty((m_moves, 4))
    verdict = np.zeros(m_moves, dtype=np.int64)
    two_pi = 2.0 * math.pi
    while True:
        node = cnt[4]
        if node < 0:
            if (cnt[0] + m_moves + 1 > st.nodes_f.shape[0] or cnt[2] + 1 > st.arr_f.shape[0]
                    or cnt[1] + m_moves + 2 > st.heap_f.shape[0] or 2 * (cnt[6] + m_moves) > st.best_k.shape[0]):
                return FULL
            if cnt[1] == 0:
                return EXHAUSTED
            if cnt[2] > 0 and st.arr_f[cnt[2] - 1, 0] <= (1.0 + slack) * st.heap_f[0]:
                return FOUND
            node = st.heap_i[0]
            cnt[1] = _heap_pop(st.heap_f, st.heap_i, cnt[1])
            if node < 0:
                continue  # an arrival beaten by a later one
            x, y, th, cost = st.nodes_f[node, 0], st.nodes_f[node, 1], st.nodes_f[node, 2], st.nodes_f[node, 3]
            if cost > best_get(st.best_k, st.best_v, cell_key(x, y, th, grid, dxy, dth)):
                continue  # a cheaper pose took its cell since
            cnt[3] += 1
            if cnt[3] > budget:
                return BUDGET
            cnt[4] = node
        x, y, th, cost = st.nodes_f[node, 0], st.nodes_f[node, 1], st.nodes_f[node, 2], st.nodes_f[node, 3]
        # the shot to the goal: the arc tangent to the heading through the goal point
        shot = False
        kap = arc = by = 0.0
        n_shot = n_end = 0
        dx, dy = gx - x, gy - y
        d = math.hypot(dx, dy)
        alpha = remainder(math.atan2(dy, dx) - th, two_pi)
        if d > 0 and abs(alpha) < 0.5 * math.pi and (d <= reach * step or cnt[3] % every == 1
                                                      or st.nodes_i[node, 0] < 0):
            kap = 2.0 * math.sin(alpha) / d
            arc = d if abs(alpha) < 1e-12 else d * alpha / math.sin(alpha)
            n_shot = max(1, int(math.ceil(arc * (1.0 + rho * abs(kap)) / d_move)))
            r = _arc_clear(x, y, th, kap, arc, n_shot, fpx, fpy, rho, r_in, f, world, scratch, d <= reach * step)
            if r < 0:
                cnt[5] = -1 - r
                return NEED_TILE
            if r == 1:
                turn_ok = True
                if has_yaw:
                    end = arc_pose(x, y, th, kap, arc * (n_shot / n_shot))[2]
                    by = remainder(gyaw - end, two_pi)
                    if by != 0.0:
                        n_end = max(1, int(math.ceil(abs(by) * rho / d_move)))
                        r = _turn_clear(gx, gy, end, by, n_end, fpx, fpy, rho, r_in, f, world, scratch)
                        if r < 0:
                            cnt[5] = -1 - r
                            return NEED_TILE
                        turn_ok = r == 1
                top = st.arr_f[cnt[2] - 1, 0] if cnt[2] > 0 else np.inf
                shot = turn_ok and cost + arc < top
        # the moves: those into cells not yet reached more cheaply (the arcs, then the turns in place)
        for k in range(m_moves):
            if k < m_arcs:
                px, py, pth = arc_pose(x, y, th, kappas[k], step * (1 / 1))
                g_k = cost + step
            else:
                px, py, pth = x, y, th + (dth if k == m_arcs else -dth)
                g_k = cost + turn_cost * dth
            tips[k, 0], tips[k, 1], tips[k, 2], tips[k, 3] = px, py, pth, g_k
            keys[k] = cell_key(px, py, pth, grid, dxy, dth)
            verdict[k] = 0
            if g_k < best_get(st.best_k, st.best_v, keys[k]):
                if k < m_arcs:
                    r = _arc_clear(x, y, th, kappas[k], step, samples[k], fpx, fpy, rho, r_in, f, world, scratch, True)
                else:
                    r = _turn_clear(x, y, th, pth - th, per_bin, fpx, fpy, rho, r_in, f, world, scratch)
                if r < 0:
                    cnt[5] = -1 - r
                    return NEED_TILE
                verdict[k] = r
        # commit the expansion
        cnt[4] = -1
        if shot:
            a = cnt[2]
            st.arr_f[a, 0], st.arr_f[a, 1], st.arr_f[a, 2], st.arr_f[a, 3] = cost + arc, kap, arc, by
            st.arr_i[a, 0], st.arr_i[a, 1], st.arr_i[a, 2] = node, n_shot, n_end
            cnt[2] = a + 1
            cnt[1] = heap_push(st.heap_f, st.heap_i, cnt[1], cost + arc, -(a + 1))
        for k in range(m_moves):
            g_new = tips[k, 3]
            if verdict[k] != 1 or not g_new < best_get(st.best_k, st.best_v, keys[k]):
                continue
            cnt[6] += best_set(st.best_k, st.best_v, keys[k], g_new)
            q = cnt[0]
            st.nodes_f[q, 0], st.nodes_f[q, 1], st.nodes_f[q, 2], st.nodes_f[q, 3] = tips[k, 0], tips[k, 1], tips[k, 2], g_new
            st.nodes_i[q, 0], st.nodes_i[q, 1] = node, k
            cnt[0] = q + 1
            fh = heuristic(tips[k, 0], tips[k, 1], gx, gy, weight, bo, dist)
            cnt[1] = heap_push(st.heap_f, st.heap_i, cnt[1], g_new + fh, q)


# -- the cells' least costs: a hash table of open addressing in two arrays ----------------------------
@jit
def _slot(keys: IntArray, key: int) -> int:
    """The slot of ``key`` in ``keys``, or the empty one (``-1``) where it would go (linear probing)."""
    mask = keys.shape[0] - 1
    i = (key * 2654435761) & mask
    while keys[i] != key and keys[i] != -1:
        i = (i + 1) & mask
    return int(i)


@jit
def best_get(keys: IntArray, values: FloatArray, key: int) -> float:
    """The least cost that reached cell ``key`` (inf: none yet)."""
    i = _slot(keys, key)
    return float(values[i]) if keys[i] == key else np.inf


@jit
def best_set(keys: IntArray, values: FloatArray, key: int, value: float) -> int:
    """Sets the cost of cell ``key``; 1 when the cell is new to the table, else 0."""
    i = _slot(keys, key)
    new = keys[i] == -1
    keys[i], values[i] = key, value
    return 1 if new else 0


@jit
def rehashed(keys: IntArray, values: FloatArray, size: int) -> tuple[IntArray, FloatArray]:
    """The table's cells in a new one of ``size`` slots (a power of two)."""
    new_k = np.full(size, -1, dtype=np.int64)
    new_v = np.empty(size)
    for i in range(keys.shape[0]):
        if keys[i] != -1:
            best_set(new_k, new_v, keys[i], values[i])
    return new_k, new_v
