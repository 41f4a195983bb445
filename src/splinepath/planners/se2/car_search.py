"""Hybrid A* for a car: poses (x, y, heading) and the direction of travel, every motion proven clear.

A car of footprint ``F`` (robot frame, :class:`~splinepath.motion.footprint.Footprint`; its origin
the point whose path has curvature at most ``1 / R``: for a car, the rear axle's centre) drives
forward and, with ``reverse=True``, in reverse, from pose ``start`` to pose ``goal``. It cannot
turn in place. The search (Dolgov et al.'s hybrid A*) keeps continuous poses and prunes by cells
of ``resolution`` x ``resolution`` x ``2 pi / heading_bins`` and direction:

* **Moves**: from a pose, arcs of curvature ``0``, ``+-1/(2R)``, ``+-1/R``, forward and (with
  ``reverse``) in reverse, of length ``max(R dtheta, sqrt 2 dxy)`` (an arc at ``1/R`` turns at
  least a heading bin); a **shot**: the free-space shortest word (Reeds–Shepp, or Dubins when
  forward only: :mod:`.reeds_shepp`) from the pose to the goal pose, kept when clear. Shots are
  tried from the start, from every pose within :data:`SHOT_REACH` ``R`` (free-space distance) of
  the goal and from every :data:`SHOT_EVERY`-th expanded pose. An arrival is kept, and taken once
  no open pose can beat it by more than ``slack``.
* **Cost**: length forward, ``reverse_penalty`` x length in reverse, plus ``cusp_penalty`` metres
  a change of direction. ``length`` is the plain length; ``cost`` the penalised one.
* **Every motion proven clear**, as :mod:`.hybrid_astar` proves its moves: each arc or segment is
  posed at samples between which no footprint point moves more than ``d = dxy / 2`` (an arc of
  length ``s`` and curvature ``kappa`` moves a point at most ``s (1 + rho |kappa|)``, ``rho`` the
  footprint's radius; in reverse alike), and at every sample the footprint keeps ``clearance +
  d / 2`` (exact: :func:`.pose_kernels.pose_clear`, the outline's edges). Every point swept between
  two samples lies within ``d / 2`` of one of them, and clearance is 1-Lipschitz.
* **An obstacle inside the footprint** is looked for at the start pose (outline and inside,
  :meth:`~splinepath.world.collision.CollisionChecker.polygons_valid`). Every motion starts there
  and every outline point keeps more than the clearance along it: nothing of an obstacle can pass
  from outside the footprint to inside it, so the edges' test is the whole test.
* **Heuristic**: the larger of the free-space Reeds–Shepp (Dubins) distance and the lattice's
  proven lower bound on the inscribed disc's free distance
  (:mod:`~splinepath.planners.exact.lattice_bound`), times the least cost a metre
  (``min(1, reverse_penalty)``) and ``weight``.
* **"No path exists"** only when proven: the disc inscribed in the footprint about its origin has
  no path (the exact tangent search's proof). An exhausted search says "no path at resolution".

Hybrid A* is not optimal: its path is a feasible motion at the resolution, made of the moves' arcs
and one free-space shortest word at its end. In free space it is that word, the optimum.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import SettingsError
from ...world.collision import CollisionChecker, scratch_for
from ...motion.footprint import Footprint
from ..._types import FloatArray, IntArray
from ..base import PlannerStatus

__all__ = ["CarSearch", "car_search"]

#: a shot is tried from every pose within this many turn radii (free-space distance) of the goal
SHOT_REACH = 3.0
#: ... and from every SHOT_EVERY-th expanded pose farther out
SHOT_EVERY = 8
#: the side of the clearance field's lattice, in cells of the search
FIELD_SIDE = 0.5


@dataclass(frozen=True)
class CarSearch:
    """:func:`car_search`'s answer.

    ``poses`` (K, 3): the motion's poses ``(x, y, heading)``, the heading the car's (in reverse the
    motion's tangent + pi), consecutive ones within the resolution of each other, ends included.
    ``directions`` (K,): per pose +1 forward, -1 reverse: the direction of its stretch; a cusp pose
    appears twice, ending one stretch and starting the next. ``stretches``: per stretch (maximal
    run of one direction) its poses (both ends included) and direction. ``cusps``: the arc
    lengths (from the start, of the reference point's path) of the changes of direction.
    ``length`` the path's length (metres, reverse unpenalised); ``cost`` the search's cost (reverse
    length times ``reverse_penalty``, plus ``cusp_penalty`` a cusp); ``free_length`` the
    free-space Reeds–Shepp (Dubins) distance, a lower bound on ``length``; ``inscribed_length`` the
    inscribed disc's exact shortest path, another (nan when not computed); ``resolution``
    ``(dxy, dtheta)``; ``expansions`` poses expanded.
    """

    status: PlannerStatus
    reason: str
    poses: FloatArray
    directions: IntArray
    stretches: tuple[tuple[FloatArray, int], ...]
    cusps: FloatArray
    length: float
    cost: float
    free_length: float
    inscribed_length: float
    expansions: int
    resolution: tuple[float, float]
    time_s: float

    @property
    def found(self) -> bool:
        return self.status is PlannerStatus.FOUND

    @property
    def path(self) -> FloatArray:
        """The reference point's positions (K, 2)."""
        return self.poses[:, :2]


def _pose(p: Any, label: str) -> FloatArray:
    a = np.asarray(p, dtype=float).reshape(-1)
    if a.shape != (3,) or not np.isfinite(a).all():
        raise SettingsError(f"{label} must be a finite pose (x, y, heading), got {p!r}")
    return a


def car_search(
    checker: CollisionChecker,
    footprint: Any,
    start: Any,
    goal: Any,
    *,
    min_turn_radius: float,
    reverse: bool = True,
    reverse_penalty: float = 1.0,
    cusp_penalty: float = 0.0,
    resolution: float | None = None,
    heading_bins: int = 72,
    max_expansions: int = 200_000,
    slack: float = 0.0,
    weight: float = 1.0,
) -> CarSearch:
    """Search motions of a car from pose ``start`` to pose ``goal`` keeping ``checker.clearance``.

    Parameters
    ----------
    checker : CollisionChecker
        Its clearance is what every footprint point keeps (0: not touching).
    footprint : Footprint or its vertices (robot frame, metres; the origin follows the path)
    start, goal : (x, y, heading)
    min_turn_radius : float, metres
        ``R``: the origin's path has curvature at most ``1 / R``.
    reverse : bool
        Whether the car may reverse (Reeds–Shepp); False: forward only (Dubins).
    reverse_penalty : float
        Cost per metre in reverse (> 0; 1: as forward).
    cusp_penalty : float
        Cost in metres of each change of direction (>= 0).
    resolution : float, metres, optional
        The cells' side (default: the inscribed disc's radius / 4, at most a quarter of the moves'
        length ``R dtheta``, at least 1e-3 x the domain's diagonal).
    heading_bins : int
        Heading cells in a full turn.
    max_expansions : int
        Poses expanded at most (then BUDGET_EXHAUSTED).
    slack : float
        An arrival is taken once no open pose's cost plus heuristic is below it by more than this
        fraction.
    weight : float
        The heuristic's weight (>= 1; weighted A*).
    """
    t0 = time.perf_counter()
    fp = Footprint.parse(footprint)
    s, g = _pose(start, "start"), _pose(goal, "goal")
    radius = float(min_turn_radius)
    for name, v, lo in (("min_turn_radius", radius, 0.0), ("reverse_penalty", float(reverse_penalty), 0.0)):
        if not (v > lo and math.isfinite(v)):
            raise SettingsError(f"{name} must be a finite number > 0, got {v!r}")
    if not (cusp_penalty >= 0.0 and math.isfinite(cusp_penalty)):
        raise SettingsError(f"cusp_penalty must be a finite number >= 0, got {cusp_penalty!r}")
    if not (weight >= 1.0 and math.isfinite(weight)):
        raise SettingsError(f"weight must be a finite number >= 1, got {weight!r}")
    if not (slack >= 0.0 and math.isfinite(slack)):
        raise SettingsError(f"slack must be a finite number >= 0, got {slack!r}")
    if int(heading_bins) < 8:
        raise SettingsError(f"heading_bins must be at least 8, got {heading_bins!r}")
    c = checker.clearance
    rho, r_in = fp.radius, fp.inscribed_radius
    dth = 2.0 * math.pi / int(heading_bins)
    dxy = float(resolution) if resolution is not None else max(min(r_in / 4.0, radius * dth / 4.0),
                                                               1e-3 * checker.diagonal)
    if not (dxy > 0 and math.isfinite(dxy)):
        raise SettingsError(f"resolution must be a finite number > 0, got {resolution!r}")
    bins = int(heading_bins)
    res = (dxy, dth)
    at_res = f"({dxy:.4g} m, {math.degrees(dth):.3g} deg)"
    from . import car_kernels as ck
    from . import reeds_shepp as rs

    fam = (rs._FAM_KINDS, rs._FAM_LENS, rs._FAM_BACK)
    free = float((rs.reeds_shepp_lengths if reverse else rs.dubins_lengths)(s, g, radius)[0])

    def answer(status: PlannerStatus, reason: str, parts: list[tuple[FloatArray, int]] | None = None,
               length: float = math.inf, cost: float = math.inf, expansions: int = 0,
               inscribed: float = math.nan, cusps: list[float] | None = None) -> CarSearch:
        parts = parts or []
        poses = np.vstack([p for p, _ in parts]) if parts else np.zeros((0, 3))
        dirs = np.concatenate([np.full(len(p), d, dtype=np.int64) for p, d in parts]) if parts else \
            np.zeros(0, dtype=np.int64)
        return CarSearch(status, reason, poses, dirs, tuple(parts), np.array(cusps or [], dtype=float), length, cost,
                         free, inscribed,
                         expansions, res, time.perf_counter() - t0)

    # -- the ends, and the inscribed disc: the proof of "no path", the heuristic's bound
    inner = checker.with_clearance(c + r_in) if r_in > 0 else checker
    for label, p, status in (("start", s, PlannerStatus.INVALID_START), ("goal", g, PlannerStatus.INVALID_GOAL)):
        if not inner.points_valid(p[None, :2])[0]:
            return answer(status, f"the footprint's inscribed disc (radius {r_in:.4g} m) at the {label} comes within "
                                  f"{c:g} m of an obstacle or the border: the car does not fit there")
        if not checker.polygons_valid(fp.posed(p[0], p[1], p[2]))[0]:
            return answer(status, f"the footprint at the {label}, heading {p[2]:.4g} rad, comes within {c:g} m of an "
                                  f"obstacle or the border")
    d_move = 0.5 * dxy
    margin = checker.with_clearance(c + 0.5 * d_move)
    for label, p in (("start", s), ("goal", g)):
        if not margin.polygons_valid(fp.posed(p[0], p[1], p[2]))[0]:
            return answer(PlannerStatus.NO_PATH_AT_RESOLUTION,
                          f"no path at resolution {at_res}: the footprint at the {label} keeps {c:g} m but not the "
                          f"search's margin of {c + 0.5 * d_move:.4g} m (a finer resolution asks less)")
    from .clearance_tiles import field_for, fill
    from .pose_kernels import arc_poses

    field = field_for(margin, FIELD_SIDE * dxy)
    world = margin.compiled()
    scratch = scratch_for(world)
    step = max(radius * dth, math.sqrt(2.0) * dxy)
    base = np.array([0.0, 0.5, -0.5, 1.0, -1.0]) / radius
    dirs_used = (1.0, -1.0) if reverse else (1.0,)
    kaps = np.concatenate([base for _ in dirs_used])
    steps = np.concatenate([np.full(base.size, d * step) for d in dirs_used])
    samples = np.maximum(1, np.ceil(step * (1.0 + rho * np.abs(kaps)) / d_move)).astype(np.int64)
    x0, y0, x1, y1 = checker.domain
    grid = np.array([int(math.floor((x0 - 2 * step) / dxy)) - 1, int(math.floor((y0 - 2 * step) / dxy)) - 1,
                     int(math.ceil((y1 - y0 + 4 * step) / dxy)) + 4, bins], dtype=np.int64)
    par = np.array([radius, float(reverse_penalty), float(cusp_penalty), dxy, dth, d_move, rho, r_in,
                    g[0], g[1], g[2], float(weight), min(1.0, float(reverse_penalty))])
    fpx, fpy = np.ascontiguousarray(fp.points[:, 0]), np.ascontiguousarray(fp.points[:, 1])
    best = ck.new_best()
    out = np.empty((kaps.size, 6))
    keys = np.empty(kaps.size, dtype=np.int64)
    kinds, lens, counts = np.zeros(5, dtype=np.int64), np.zeros(5), np.zeros(5, dtype=np.int64)

    def retry(fn: Any, *args: Any) -> Any:
        """``fn(*args)`` computing the field's tiles it asks for first."""
        while True:
            r = fn(*args)
            code = r[0] if isinstance(r, tuple) else r
            if code >= 0:
                return r
            fill(margin, field, -1 - int(code))

    # the shot from the start: clear, and as cheap as the free-space bound, it is the answer
    arrival: tuple[float, int, tuple[int, ...], tuple[float, ...], tuple[int, ...]] | None = None
    v, m, added = retry(ck.shot, float(s[0]), float(s[1]), float(s[2]), 0, par, reverse, *fam, fpx, fpy, field, world,
                        scratch, True, kinds, lens, counts)
    if v == 1:
        arrival = (added, 0, tuple(int(k) for k in kinds[:m]), tuple(float(v) for v in lens[:m]),
                   tuple(int(k) for k in counts[:m]))
    direct = arrival is not None and arrival[0] <= (1.0 + slack) * par[ck.P_HSCALE] * free + 1e-12
    inscribed = math.nan
    if not direct:
        from ..exact.visibility import tangent_search

        disc = tangent_search(inner, s[:2], g[:2]) if np.hypot(*(s[:2] - g[:2])) > 0 else None
        if disc is not None and disc.status is PlannerStatus.NO_PATH:
            proof = disc.proof or "proven by the exact search"
            return answer(PlannerStatus.NO_PATH, f"no path exists: the disc inscribed in the footprint (radius "
                                                 f"{r_in:.4g} m, clearance {c:g} m) has none ({proof})",
                          inscribed=math.inf)
        inscribed = disc.length if disc is not None and disc.status is PlannerStatus.FOUND else math.nan

        from ..exact.lattice_bound import MAX_CELLS, goal_bound

        bound = goal_bound(inner, MAX_CELLS, g[:2])
        bo, dist = np.array([bound.origin[0], bound.origin[1], bound.side]), bound.dist
    else:
        bo, dist = np.zeros(3), np.zeros((1, 1))
    # nodes: x, y, heading, direction, cost, parent, move
    nx_: list[float] = [float(s[0])]
    ny_: list[float] = [float(s[1])]
    nth: list[float] = [float(s[2])]
    ndir: list[int] = [0]
    ncost: list[float] = [0.0]
    nparent: list[int] = [-1]
    nmove: list[int] = [-1]
    nkey: list[int] = [ck.cell_key(float(s[0]), float(s[1]), float(s[2]), 1, grid, dxy, dth)]
    ck.best_set(best, nkey[0], 0.0)
    heap: list[tuple[float, int]] = [] if direct else [(0.0, 0)]
    expansions = 0
    while heap:
        f_top, node = heap[0]
        if arrival is not None and arrival[0] <= (1.0 + slack) * f_top:
            break
        heapq.heappop(heap)
        if ncost[node] > ck.best_get(best, nkey[node]):
            continue
        expansions += 1
        if expansions > max_expansions:
            return answer(PlannerStatus.BUDGET_EXHAUSTED, f"no path within {max_expansions} expanded poses",
                          expansions=expansions - 1, inscribed=inscribed)
        x, y, th, dn, cost = nx_[node], ny_[node], nth[node], ndir[node], ncost[node]
        near = ck.free_distance(x, y, th, par, reverse, *fam) <= SHOT_REACH * radius
        if node > 0 and (near or expansions % SHOT_EVERY == 0):
            v, m, added = retry(ck.shot, x, y, th, dn, par, reverse, *fam, fpx, fpy, field, world, scratch, near,
                                kinds, lens, counts)
            if v == 1 and (arrival is None or cost + added < arrival[0]):
                arrival = (cost + added, node, tuple(int(k) for k in kinds[:m]), tuple(float(v) for v in lens[:m]),
                           tuple(int(k) for k in counts[:m]))
                continue  # the arrival is taken from here on if nothing open can beat it
        j = retry(ck.expand, x, y, th, dn, cost, kaps, steps, samples, par, grid, best, reverse, *fam, bo, dist, fpx,
                  fpy, field, world, scratch, out, keys)
        for k in range(j):
            q = len(nx_)
            move = int(out[k, 5])
            nx_.append(float(out[k, 0]))
            ny_.append(float(out[k, 1]))
            nth.append(float(out[k, 2]))
            ndir.append(1 if steps[move] > 0 else -1)
            ncost.append(float(out[k, 3]))
            nparent.append(node)
            nmove.append(move)
            nkey.append(int(keys[k]))
            heapq.heappush(heap, (float(out[k, 4]), q))
    if arrival is None:
        return answer(PlannerStatus.NO_PATH_AT_RESOLUTION,
                      f"no path at resolution {at_res}: every pose the moves reach was expanded (a finer "
                      f"resolution may find one)", expansions=expansions, inscribed=inscribed)
    # the motion: the chain of moves to the pose shot from, then the shot, posed as they were proven
    total_cost, node, s_kinds, s_lens, s_counts = arrival
    pieces: list[tuple[FloatArray, int, float]] = []  # poses (the piece's start excluded), direction, length
    cx, cy, cth = nx_[node], ny_[node], nth[node]
    for kind, ln, n in zip(s_kinds, s_lens, s_counts):
        p = arc_poses(cx, cy, cth, kind / radius, ln, n)
        pieces.append((p, 1 if ln > 0 else -1, abs(ln)))
        cx, cy, cth = (float(v) for v in p[-1])
    chain = []
    while nparent[node] >= 0:
        up, move = nparent[node], nmove[node]
        chain.append((arc_poses(nx_[up], ny_[up], nth[up], float(kaps[move]), float(steps[move]), int(samples[move])),
                      1 if steps[move] > 0 else -1, step))
        node = up
    pieces = chain[::-1] + pieces
    parts: list[tuple[FloatArray, int]] = []
    cur = [np.array([s])]
    cur_dir = pieces[0][1] if pieces else 1
    cusps, run = [], 0.0
    for p, d, ln in pieces:
        if d != cur_dir:
            stretch = np.vstack(cur)
            parts.append((stretch, cur_dir))
            cur, cur_dir = [stretch[-1:]], d
            cusps.append(run)
        cur.append(p)
        run += ln
    parts.append((np.vstack(cur), cur_dir))
    last = parts[-1][0][-1]  # the exact goal (the shot ends there up to rounding), the heading kept continuous
    last[:] = (g[0], g[1], last[2] + math.remainder(g[2] - last[2], 2.0 * math.pi))
    length = float(sum(ln for _, _, ln in pieces))
    return answer(PlannerStatus.FOUND, f"a car's motion at resolution {at_res} with {len(parts) - 1} cusp(s), every "
                                       f"motion proven clear", parts, length, total_cost, expansions, inscribed,
                  cusps)
