"""The compiled steps of the car search (:mod:`.car_search`): one expansion, one shot to the goal.

The footprint test of a pose is :func:`.pose_kernels.pose_clear` (the posed outline's edges against
the margin checker's clearance: the clearance field's quick answers, the exact segment query where
they are unsure), reused as it is; why the edges suffice, and why poses at most ``d`` apart for
every footprint point prove the motion between them, is in :mod:`.car_search`'s notes. A step that
needs a tile of the field not computed yet returns ``-1 - tile`` before it changes anything: the
caller computes the tile and calls it again.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import types
from numba.typed import Dict

from ..._jit import jit
from ..._types import FloatArray, IntArray
from ..exact.lattice_bound import bound_one
from .pose_kernels import Field, arc_pose, pose_clear
from .reeds_shepp import _dubins_word, _relative, _rs_word

#: ``par``'s entries (floats)
P_RADIUS, P_RPEN, P_CPEN, P_DXY, P_DTH, P_DMOVE, P_RHO, P_RIN, P_GX, P_GY, P_GTH, P_WEIGHT, P_HSCALE = range(13)


@jit
def cell_key(x: float, y: float, th: float, dirn: int, grid: IntArray, dxy: float, dth: float) -> int:
    """A pose's cell and direction as one integer (``grid``: x and y cells' offsets, y cells, bins)."""
    bins = int(grid[3])
    ix = int(math.floor(x / dxy)) - int(grid[0])
    iy = int(math.floor(y / dxy)) - int(grid[1])
    return ((ix * int(grid[2]) + iy) * bins + int(round(th / dth)) % bins) * 2 + (1 if dirn < 0 else 0)


@jit
def free_distance(x: float, y: float, th: float, par: FloatArray, reverse: bool, fk: IntArray, fl: IntArray,
                  fb: Any) -> float:
    """The free-space Reeds–Shepp (``reverse``) or Dubins distance from ``(x, y, th)`` to the goal."""
    kinds = np.zeros(5, dtype=np.int64)
    lens = np.zeros(5)
    r = par[P_RADIUS]
    gx, gy, gth = _relative(x, y, th, par[P_GX], par[P_GY], par[P_GTH], r)
    n = _rs_word(gx, gy, gth, fk, fl, fb, kinds, lens) if reverse else _dubins_word(gx, gy, gth, kinds, lens)
    total = 0.0
    for k in range(n):
        total += abs(lens[k])
    out: float = r * total
    return out


@jit
def heuristic(x: float, y: float, th: float, par: FloatArray, reverse: bool, fk: IntArray, fl: IntArray, fb: Any,
              bo: FloatArray, dist: FloatArray) -> float:
    """The weight times the least cost per metre times the larger of the free-space car distance
    and the lattice's lower bound on the inscribed disc's free distance (both lower bounds on the
    length of any clear motion to the goal)."""
    car = free_distance(x, y, th, par, reverse, fk, fl, fb)
    lat = max(math.hypot(x - par[P_GX], y - par[P_GY]), bound_one(x, y, bo[0], bo[1], bo[2], dist))
    out: float = par[P_WEIGHT] * par[P_HSCALE] * max(car, lat)
    return out


@jit
def _arc_clear(x: float, y: float, th: float, kap: float, s: float, n: int, fpx: FloatArray, fpy: FloatArray,
               par: FloatArray, f: Field, world: Any, scratch: IntArray, ask: bool) -> int:
    """The ``n`` poses at ``s k / n`` (k = 1..n, ``s`` signed) along the arc clear? 1, 0, or ``-1 - tile``."""
    for k in range(1, n + 1):
        px, py, pth = arc_pose(x, y, th, kap, s * (k / n))
        r = pose_clear(px, py, pth, fpx, fpy, par[P_RHO], par[P_RIN], f, world, scratch, ask)
        if r != 1:
            return r
    return 1


@jit
def expand(x: float, y: float, th: float, dirn: int, cost: float, kaps: FloatArray, steps: FloatArray,
           samples: IntArray, par: FloatArray, grid: IntArray, best: Any, reverse: bool, fk: IntArray, fl: IntArray,
           fb: Any, bo: FloatArray, dist: FloatArray, fpx: FloatArray, fpy: FloatArray, f: Field, world: Any,
           scratch: IntArray, out: FloatArray, keys: IntArray) -> int:
    """Expand pose ``(x, y, th)`` reached driving ``dirn`` (0: a start) at ``cost``: each move
    ``k`` (curvature ``kaps[k]``, signed length ``steps[k]``, posed at ``samples[k]`` poses) into a
    cell not reached more cheaply and clear is kept (its cell's cost set in ``best``), its tip, cost
    and ``f`` in ``out[j]`` (x, y, heading, cost, f, move), its cell in ``keys[j]``. Returns the
    number kept, or ``-1 - tile`` (nothing changed)."""
    dxy, dth = par[P_DXY], par[P_DTH]
    m = kaps.shape[0]
    ok = np.zeros(m, dtype=np.int64)
    gs = np.empty(m)
    for k in range(m):
        d = 1 if steps[k] > 0 else -1
        g = cost + abs(steps[k]) * (par[P_RPEN] if d < 0 else 1.0)
        if dirn != 0 and d != dirn:
            g += par[P_CPEN]
        px, py, pth = arc_pose(x, y, th, kaps[k], steps[k])
        key = cell_key(px, py, pth, d, grid, dxy, dth)
        out[k, 0], out[k, 1], out[k, 2], out[k, 3], out[k, 5] = px, py, pth, g, k
        keys[k] = key
        gs[k] = g
        if g < best.get(key, np.inf):
            r = _arc_clear(x, y, th, kaps[k], steps[k], samples[k], fpx, fpy, par, f, world, scratch, True)
            if r < 0:
                return r
            ok[k] = r
    j = 0
    for k in range(m):
        if ok[k] != 1 or not gs[k] < best.get(keys[k], np.inf):
            continue
        best[keys[k]] = gs[k]
        for c in range(4):
            out[j, c] = out[k, c]
        out[j, 5] = out[k, 5]
        keys[j] = keys[k]
        out[j, 4] = gs[k] + heuristic(out[j, 0], out[j, 1], out[j, 2], par, reverse, fk, fl, fb, bo, dist)
        j += 1
    return j


@jit
def shot(x: float, y: float, th: float, dirn: int, par: FloatArray, reverse: bool, fk: IntArray, fl: IntArray,
         fb: Any, fpx: FloatArray, fpy: FloatArray, f: Field, world: Any, scratch: IntArray, ask: bool,
         kinds: IntArray, lens: FloatArray, counts: IntArray) -> tuple[int, int, float]:
    """The shortest free-space word from ``(x, y, th)`` (reached driving ``dirn``) to the goal, and
    whether it is clear: ``(verdict, segments, cost added)``, the verdict 1, 0 or ``-1 - tile``;
    the segments' kinds, signed lengths (metres) and sample counts in ``kinds``, ``lens``, ``counts``
    (segments shorter than 1e-10 R dropped)."""
    r = par[P_RADIUS]
    gx, gy, gth = _relative(x, y, th, par[P_GX], par[P_GY], par[P_GTH], r)
    raw_k = np.zeros(5, dtype=np.int64)
    raw_l = np.zeros(5)
    n = _rs_word(gx, gy, gth, fk, fl, fb, raw_k, raw_l) if reverse else _dubins_word(gx, gy, gth, raw_k, raw_l)
    m = 0
    for k in range(n):
        if abs(raw_l[k]) > 1e-10:
            kinds[m], lens[m] = raw_k[k], raw_l[k] * r
            m += 1
    added = 0.0
    last = dirn
    for k in range(m):
        d = 1 if lens[k] > 0 else -1
        added += abs(lens[k]) * (par[P_RPEN] if d < 0 else 1.0)
        if last != 0 and d != last:
            added += par[P_CPEN]
        last = d
        counts[k] = max(1, int(math.ceil(abs(lens[k]) * (1.0 + par[P_RHO] * abs(kinds[k]) / r) / par[P_DMOVE])))
    cx, cy, cth = x, y, th
    for k in range(m):
        kap = kinds[k] / r
        v = _arc_clear(cx, cy, cth, kap, lens[k], counts[k], fpx, fpy, par, f, world, scratch, ask)
        if v != 1:
            return v, m, added
        cx, cy, cth = arc_pose(cx, cy, cth, kap, lens[k])
    return 1, m, added


@jit
def best_get(best: Any, key: int) -> float:
    """``best[key]`` (inf when absent): from Python through a compiled call (a typed dict's own
    Python methods compile at each process's first use)."""
    out: float = best.get(key, np.inf)
    return out


@jit
def best_set(best: Any, key: int, value: float) -> None:
    best[key] = value


@jit
def new_best() -> Any:
    """An empty map from a cell (:func:`cell_key`) to the least cost that reached it, made in
    compiled code (cached on disk: a typed dict made from Python compiles its constructor in
    every process, ~0.6 s)."""
    return Dict.empty(key_type=types.int64, value_type=types.float64)
