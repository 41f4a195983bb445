"""Hybrid A* over poses (x, y, heading) for a polygon footprint: every motion it returns proven clear.

A differential-drive robot of footprint ``F`` (robot frame, :class:`~splinepath.motion.footprint.Footprint`)
drives forward, heading its direction of travel, and may turn in place at the start (from
``start_yaw``) and at the goal (to ``goal_yaw``). The search (Dolgov et al.'s hybrid A*, forward
motions only) keeps continuous poses and prunes by cells of ``resolution`` x ``resolution`` x
``2 pi / heading_bins``:

* **Moves**: from a pose, arcs of length ``L = 2 x resolution`` with curvature ``0``, ``+-k``,
  ``+-2 k``, ``+-4 k`` (``k L`` one heading bin, so that each arc leaves its heading bin; capped
  at ``max_curvature``); a **shot to the goal**: the one arc from the pose through the goal point
  (tangent to the heading), when it turns less than a quarter turn (from every start pose, every
  pose near the goal, and every :data:`SHOT_EVERY`-th farther out). An arrival is kept, and taken
  once no open pose can beat it by more than ``slack`` (its cost plus heuristic is a lower bound).
* **Every motion proven clear**: a move is posed at samples between which no footprint point
  moves more than ``d`` (``d <= resolution / 2``: an arc of length ``s`` and curvature ``kappa``
  moves a point at most ``s (1 + rho |kappa|)``, ``rho`` the footprint's radius), and the
  footprint at every sample must keep ``clearance + d / 2`` (exact, through
  :meth:`~splinepath.world.collision.CollisionChecker.polygons_clearance`: edges and obstacles
  inside): every point the body sweeps between two samples lies within ``d / 2`` of one of them,
  and clearance is 1-Lipschitz. In-place turns alike (``rho`` times the angle between samples).
* **An obstacle inside the footprint** is looked for at the start poses only (their test is
  :meth:`~splinepath.world.collision.CollisionChecker.polygons_valid`, outline and inside); after
  them, the outline's edges suffice. Every motion the search makes starts at a pose whose outline
  and inside are clear, and along it every point of the outline keeps more than ``clearance`` (the
  samples' margin, above): no point of an obstacle grown by the clearance ever lies on the
  outline, so none can pass from outside the footprint to inside it. At every sample, then, the
  edges' test gives the verdict of ``polygons_valid``.
* **The loop is compiled** (:mod:`.pose_kernels`: the same moves, cells, shots and order of the
  open list as written here first in Python, pose for pose), and the edges are tested first
  against a field of the margin checker's exact clearance on a lattice of ``FIELD_SIDE x
  resolution`` (:mod:`.clearance_tiles`: computed by tiles where the search goes, kept per
  checker), the exact segment query answering where the field's bounds are unsure: the verdicts
  are the exact ones.
* **Heuristic**: the larger of the straight line and the lattice's proven lower bound on the free
  distance to the goal (:mod:`~splinepath.planners.exact.lattice_bound`) for the disc inscribed
  in the footprint about the path's point, grown by the clearance: the point the path follows
  keeps at least that disc's radius from every obstacle, so its path is one of that disc's.
* **"No path exists"** only when proven: the inscribed disc itself has none (the exact tangent
  search's proof). Otherwise an exhausted search says "no path at resolution (dxy, dtheta)".
* **An invalid start or goal** only when proven: the inscribed disc does not fit there, or the
  footprint at the given ``start_yaw`` / ``goal_yaw`` does not keep the clearance (exact). An end
  pose that keeps the clearance but not the moves' margin (the clearance plus half their sample
  step), or, with no yaw given, no heading of the search's that keeps the margin, is "no path at
  resolution": the search cannot leave it, though the body fits there.

Hybrid A* is not optimal: the path it finds is a feasible seed, shortened by the fit.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...curves.spline import PathSpline
from ...world.collision import CollisionChecker, scratch_for
from ...motion.footprint import Footprint
from ..._types import BoolArray, FloatArray
from ..base import PlannerStatus, as_point

__all__ = ["PoseSearch", "pose_search"]

#: the shot to the goal is tried at every expansion within this many moves' lengths of it, and at
#: every SHOT_EVERY-th farther out (a long shot poses many samples)
SHOT_REACH = 16
SHOT_EVERY = 16
#: the cost of a radian turned in place mid-path (``turn_in_place="anywhere"``), metres of path
ROTATION_PENALTY = 1.0
#: the side of the clearance field's lattice (:mod:`.clearance_tiles`), in cells of the search
FIELD_SIDE = 0.5


@dataclass(frozen=True)
class PoseSearch:
    """:func:`pose_search`'s answer.

    ``poses`` (K, 3): the motion's poses ``(x, y, yaw)``, dense (consecutive ones within the
    resolution of each other), ends included; an in-place turn is a run of poses at one point.
    ``path`` (K, 2) their points; ``length`` the path's length (the turns add none); ``resolution``
    ``(dxy, dtheta)``; ``expansions`` poses expanded; ``inscribed_length`` the exact shortest
    path of the inscribed disc (a lower bound on ``length``; nan when not computed).
    """

    status: PlannerStatus
    reason: str
    poses: FloatArray
    path: FloatArray
    length: float
    expansions: int
    resolution: tuple[float, float]
    inscribed_length: float
    time_s: float

    @property
    def found(self) -> bool:
        return self.status is PlannerStatus.FOUND

    def drives(self) -> list[FloatArray]:
        """The poses of each drive, (K_i, 3) each: the motion cut where the robot turns in place
        mid-path (one drive when it turns only at the ends; the turns' poses left out, the
        points where it turns shared by the drives on either side)."""
        if not self.found:
            raise ValueError(f"the search found no path ({self.status.value}): there are no drives")
        moves = np.hypot(*np.diff(self.path, axis=0).T) > 1e-12
        edges = np.diff(np.concatenate([[0], moves.astype(np.int8), [0]]))
        firsts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)  # runs of moving steps
        out = []
        for a, b in zip(firsts, ends):
            idx = np.concatenate([[a], a + 1 + np.flatnonzero(moves[a:b])])  # one pose per distinct point
            out.append(self.poses[idx])
        return out

    def curves(self, every: int = 4) -> list[PathSpline]:
        """A C2 cubic spline (natural, chord-length parameters) through every ``every``-th point of
        each drive (:meth:`drives`), its ends included. Their swept area, and the turns in place
        between them, are not proven here: :func:`~splinepath.verify.footprint.certify_footprint` does.
        """
        out = []
        for poses in self.drives():
            pts = poses[:, :2]
            idx = np.unique(np.concatenate([np.arange(0, len(pts), max(1, int(every))), [len(pts) - 1]]))
            out.append(PathSpline(pts[idx]))
        return out

    def curve(self, every: int = 4) -> PathSpline:
        """The curve of a path with one drive (:meth:`curves`; the turns in place at its ends)."""
        curves = self.curves(every)
        if len(curves) != 1:
            raise ValueError(f"the path turns in place mid-path: it has {len(curves)} drives (see curves())")
        return curves[0]


def pose_search(
    checker: CollisionChecker,
    footprint: Any,
    start: Any,
    goal: Any,
    *,
    start_yaw: float | None = None,
    goal_yaw: float | None = None,
    resolution: float | None = None,
    heading_bins: int = 72,
    max_curvature: float | None = None,
    max_expansions: int = 200_000,
    slack: float = 0.02,
    weight: float = 1.05,
    turn_in_place: str = "ends",
    rotation_penalty: float = ROTATION_PENALTY,
) -> PoseSearch:
    """Search poses from ``start`` to ``goal`` for ``footprint`` keeping ``checker.clearance``.

    Parameters
    ----------
    checker : CollisionChecker
        Its clearance is what every footprint point keeps (0: not touching).
    footprint : Footprint or its vertices (robot frame, metres)
    start, goal : (x, y)
    start_yaw, goal_yaw : float, radians, optional
        The heading to turn from at the start and to at the goal, in place; None: free.
    resolution : float, metres, optional
        The cells' side (default: the inscribed disc's radius / 4, at least 1e-3 x the domain's
        diagonal).
    heading_bins : int
        Heading cells in a full turn.
    max_curvature : float, 1/m, optional
        The moves' largest curvature (default ``4 k``, see the module's notes).
    max_expansions : int
        Poses expanded at most (then BUDGET_EXHAUSTED).
    slack : float
        An arrival at the goal is taken once no open pose's cost plus heuristic is below it by more
        than this fraction (0: the cheapest the moves and shots reach; larger: sooner, longer).
    weight : float
        The heuristic's weight (weighted A*: 1 the plain one; above, far fewer poses expanded where
        the inscribed disc's bound is loose for the body, for a path at most that factor longer
        than the best the moves reach). The fit shortens what the search leaves.
    turn_in_place : {"ends", "anywhere"}
        Where the robot may turn in place: at the start and the goal only (default), or also at
        any pose of the path (moves of a heading bin each way), where the body cannot turn
        while driving: a room at the end of a corridor too tight to take on a curve. The path
        is then several drives, each heading its tangent, with the robot at rest between them.
    rotation_penalty : float, metres per radian
        With ``"anywhere"``: the cost of a radian turned in place mid-path, in metres of path (as
        Nav2's Smac lattice planner's ``rotation_penalty``: high enough that the search turns on
        the spot only where driving round costs more). The ends' turns cost nothing.
    """
    t0 = time.perf_counter()
    fp = Footprint.parse(footprint)
    s, g = as_point(start, "start"), as_point(goal, "goal")
    c = checker.clearance
    rho, r_in = fp.radius, fp.inscribed_radius
    diag = checker.diagonal
    dxy = float(resolution) if resolution is not None else max(r_in / 4.0, 1e-3 * diag)
    if not (dxy > 0 and math.isfinite(dxy)):
        raise ValueError(f"resolution must be a finite number > 0, got {resolution!r}")
    if not (weight >= 1.0 and math.isfinite(weight)):
        raise ValueError(f"weight must be a finite number >= 1, got {weight!r}")
    if not (slack >= 0.0 and math.isfinite(slack)):
        raise ValueError(f"slack must be a finite number >= 0, got {slack!r}")
    if turn_in_place not in ("ends", "anywhere"):
        raise ValueError(f"turn_in_place must be 'ends' or 'anywhere', got {turn_in_place!r}")
    if not (rotation_penalty >= 0.0 and math.isfinite(rotation_penalty)):
        raise ValueError(f"rotation_penalty must be a finite number >= 0 (metres per radian), got {rotation_penalty!r}")
    if int(heading_bins) < 8:
        raise ValueError(f"heading_bins must be at least 8, got {heading_bins!r}")
    bins = int(heading_bins)
    dth = 2.0 * math.pi / bins
    step = 2.0 * dxy
    d_move = 0.5 * dxy
    k1 = dth / step
    kappas = np.array([0.0, k1, -k1, 2 * k1, -2 * k1, 4 * k1, -4 * k1])
    if max_curvature is not None:
        kappas = kappas[np.abs(kappas) <= float(max_curvature)]
    #: samples of each move: no footprint point moves more than d_move between two
    samples = np.maximum(1, np.ceil(step * (1.0 + rho * np.abs(kappas)) / d_move)).astype(np.int64)
    res = (dxy, dth)
    per_bin = max(1, int(math.ceil(dth * rho / d_move)))  # samples of a heading bin's turn in place

    def answer(status: PlannerStatus, reason: str, poses: FloatArray | None = None, expansions: int = 0,
               inscribed: float = math.nan) -> PoseSearch:
        p = np.zeros((0, 3)) if poses is None else poses
        pts = p[:, :2]
        length = float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else (0.0 if len(pts) else math.inf)
        return PoseSearch(status, reason, p, pts, length, expansions, res, inscribed, time.perf_counter() - t0)

    margin = checker.with_clearance(c + 0.5 * d_move)  # every move's samples are within d_move

    def clear(poses: FloatArray) -> BoolArray:
        """Per pose (shape (..., 3)): does the footprint keep ``c`` plus half the largest move to
        it (at most ``d_move``: the margin's checker)?"""
        flat = poses.reshape(-1, 3)
        out: BoolArray = margin.polygons_valid(fp.posed(flat[:, 0], flat[:, 1], flat[:, 2])).reshape(poses.shape[:-1])
        return out

    # -- the inscribed disc: the proof of "no path", the heuristic's bound
    inner = checker.with_clearance(c + r_in) if r_in > 0 else checker
    for label, p, status in (("start", s, PlannerStatus.INVALID_START), ("goal", g, PlannerStatus.INVALID_GOAL)):
        if not inner.points_valid(p[None])[0]:
            return answer(status, f"the footprint's inscribed disc (radius {r_in:.4g} m) at the {label} comes within "
                                  f"{c:g} m of an obstacle or the border: the robot does not fit there at any heading")
    from ..exact.visibility import tangent_search

    disc = tangent_search(inner, s, g)
    if disc.status is PlannerStatus.NO_PATH:
        return answer(PlannerStatus.NO_PATH, f"no path exists: the disc inscribed in the footprint (radius {r_in:.4g} m, "
                                             f"clearance {c:g} m) has none ({disc.proof or 'proven by the exact search'})",
                      inscribed=math.inf)
    inscribed = disc.length if disc.status is PlannerStatus.FOUND else math.nan
    from ..exact.lattice_bound import MAX_CELLS, goal_bound

    bound = goal_bound(inner, MAX_CELLS, g)

    def h(points: FloatArray) -> FloatArray:
        out: FloatArray = weight * np.maximum(np.hypot(points[:, 0] - g[0], points[:, 1] - g[1]), bound.at(points))
        return out

    def short_of_margin(label: str, yaw: float | None) -> PoseSearch:
        """An end pose that keeps the clearance but not the moves' margin (or, with no yaw, none of
        the search's headings keeps the margin): the search cannot leave it at this resolution; the
        end is not proven invalid (the inscribed disc fits there)."""
        where = f"heading {yaw:.4g} rad, keeps {c:g} m" if yaw is not None else "keeps it at none of its headings"
        return answer(PlannerStatus.NO_PATH_AT_RESOLUTION,
                      f"no path at resolution ({dxy:.4g} m, {math.degrees(dth):.3g} deg): the footprint at the {label}, "
                      f"{where} but not the search's margin of {c + 0.5 * d_move:.4g} m (the clearance plus half a "
                      f"move's sample step; a finer resolution asks less)")

    def exactly_valid(p: FloatArray, yaw: float) -> bool:
        return bool(checker.polygons_valid(fp.posed(p[0], p[1], yaw))[0])

    # -- the roots: the start's headings (turning in place from start_yaw, while the turn is clear)
    heads = np.arange(bins) * dth
    if start_yaw is None:
        ok = clear(np.column_stack([np.full(bins, s[0]), np.full(bins, s[1]), heads]))
        roots = [(float(a), np.zeros((0, 3))) for a in heads[ok]]
    else:
        y0 = float(start_yaw)
        if not clear(np.array([[s[0], s[1], y0]]))[0]:
            if exactly_valid(s, y0):
                return short_of_margin("start", y0)
            return answer(PlannerStatus.INVALID_START, f"the footprint at the start, heading {y0:.4g} rad, comes within "
                                                       f"{c:g} m of an obstacle or the border")
        roots = [(y0, np.zeros((0, 3)))]
        for sign in (1.0, -1.0):  # a half turn each way, posed once; the turn is clear up to its first failure
            ang = y0 + sign * dth * np.arange(1, (bins // 2) * per_bin + 1) / per_bin
            turn = np.column_stack([np.full(ang.size, s[0]), np.full(ang.size, s[1]), ang])
            ok = clear(turn)
            for k in range(1, bins // 2 + 1):
                if not ok[(k - 1) * per_bin:k * per_bin].all():
                    break
                roots.append((y0 + sign * k * dth, np.vstack([[s[0], s[1], y0], turn[:k * per_bin]])))
    if not roots:  # the inscribed disc fits: some heading between the bins may too (not proven invalid)
        return short_of_margin("start", None)
    if goal_yaw is not None and not clear(np.array([[g[0], g[1], float(goal_yaw)]]))[0]:
        if exactly_valid(g, float(goal_yaw)):
            return short_of_margin("goal", float(goal_yaw))
        return answer(PlannerStatus.INVALID_GOAL, f"the footprint at the goal, heading {float(goal_yaw):.4g} rad, comes "
                                                  f"within {c:g} m of an obstacle or the border")

    # -- the search: the compiled loop (pose_kernels.run_search), its state in arrays held here
    from . import pose_kernels as pk
    from .clearance_tiles import field_for, fill

    field = field_for(margin, FIELD_SIDE * dxy)
    world = margin.compiled()
    scratch = scratch_for(world)
    bins_grid = np.array([int(math.floor((checker.domain[0] - 2.0 * step) / dxy)) - 1,
                          int(math.floor((checker.domain[1] - 2.0 * step) / dxy)) - 1,
                          int(math.ceil((checker.domain[3] - checker.domain[1] + 4.0 * step) / dxy)) + 4, bins],
                         dtype=np.int64)
    bo = np.array([bound.origin[0], bound.origin[1], bound.side])
    par = np.array([dxy, dth, step, d_move, rho, r_in, g[0], g[1], math.nan if goal_yaw is None else float(goal_yaw),
                    weight, slack, float(SHOT_REACH), float(rotation_penalty)])
    ipar = np.array([max_expansions, SHOT_EVERY, goal_yaw is not None, turn_in_place == "anywhere", per_bin],
                    dtype=np.int64)
    fpx, fpy = np.ascontiguousarray(fp.points[:, 0]), np.ascontiguousarray(fp.points[:, 1])
    cap = 1024
    st = pk.SearchState(np.empty((cap, 4)), np.empty((cap, 2), dtype=np.int64), np.empty(2 * cap),
                        np.empty(2 * cap, dtype=np.int64), np.empty((cap, 4)), np.empty((cap, 3), dtype=np.int64),
                        np.full(4 * cap, -1, dtype=np.int64), np.empty(4 * cap),
                        np.array([0, 0, 0, 0, -1, -1, 0], dtype=np.int64))
    root_motion: dict[int, FloatArray] = {}
    h0 = pk.heuristic(float(s[0]), float(s[1]), float(g[0]), float(g[1]), weight, bo, bound.dist)
    for th, turn in roots:
        cell = pk.cell_key(float(s[0]), float(s[1]), th, bins_grid, dxy, dth)
        if pk.best_get(st.best_k, st.best_v, cell) < math.inf:
            continue  # a root already took its cell
        if int(st.counts[0]) + 1 > st.nodes_f.shape[0] or 2 * (int(st.counts[6]) + 1) > st.best_k.shape[0]:
            st = _grown(st)
        st.counts[6] += pk.best_set(st.best_k, st.best_v, cell, 0.0)
        q = int(st.counts[0])
        st.nodes_f[q] = (s[0], s[1], th, 0.0)
        st.nodes_i[q] = (-1, -1)
        root_motion[q] = np.vstack([turn, [[s[0], s[1], th]]])
        st.counts[0] = q + 1
        st.counts[1] = pk.heap_push(st.heap_f, st.heap_i, int(st.counts[1]), h0, q)
    while True:
        code = pk.run_search(st, par, ipar, bins_grid, kappas, samples, fpx, fpy, field, world, scratch, bo,
                             bound.dist)
        if code == pk.NEED_TILE:
            fill(margin, field, int(st.counts[5]))
        elif code == pk.FULL:
            st = _grown(st)
        else:
            break
    expansions = int(st.counts[3])
    if code == pk.BUDGET:
        return answer(PlannerStatus.BUDGET_EXHAUSTED, f"no path within {max_expansions} expanded poses",
                      expansions=expansions - 1, inscribed=inscribed)
    if code == pk.EXHAUSTED:
        return answer(PlannerStatus.NO_PATH_AT_RESOLUTION,
                      f"no path at resolution ({dxy:.4g} m, {math.degrees(dth):.3g} deg): every pose the moves reach "
                      f"was expanded (a finer resolution may find one)", expansions=expansions, inscribed=inscribed)
    # FOUND: the last arrival; the motions into its chain of poses, posed again as the loop posed them
    a = int(st.counts[2]) - 1
    _, kap, arc, by = (float(v) for v in st.arr_f[a])
    node, n_shot, n_end = (int(v) for v in st.arr_i[a])
    x, y, th = (float(v) for v in st.nodes_f[node, :3])
    shot = pk.arc_poses(x, y, th, kap, arc, n_shot)
    end = pk.turn_poses(float(g[0]), float(g[1]), float(shot[-1, 2]), by, n_end) if n_end else np.zeros((0, 3))
    chain = [np.vstack([shot, end])]
    while node >= 0:
        up, move = (int(v) for v in st.nodes_i[node])
        if up < 0:
            chain.append(root_motion[node])
        else:
            px, py, pth = (float(v) for v in st.nodes_f[up, :3])
            if move < kappas.size:
                chain.append(pk.arc_poses(px, py, pth, float(kappas[move]), step, int(samples[move])))
            else:  # a turn in place mid-path, a heading bin up or down
                chain.append(pk.turn_poses(px, py, pth, dth if move == kappas.size else -dth, per_bin))
        node = up
    poses = np.vstack(chain[::-1])
    poses[0, :2], poses[-1, :2] = s, g  # exact ends (the shot ends there up to rounding)
    return answer(PlannerStatus.FOUND, f"a path of poses at resolution ({dxy:.4g} m, {math.degrees(dth):.3g} deg), "
                                       f"every motion proven clear", poses, expansions, inscribed)


def _grown(st: Any) -> Any:
    """The search's state with twice the room (its arrays copied)."""
    def twice(a: Any, n: int) -> Any:
        out = np.empty((2 * a.shape[0],) + a.shape[1:], dtype=a.dtype)
        out[:n] = a[:n]
        return out

    from .pose_kernels import rehashed

    n_nodes, n_heap, n_arr = (int(v) for v in st.counts[:3])
    keys, values = rehashed(st.best_k, st.best_v, 2 * st.best_k.shape[0])
    return type(st)(twice(st.nodes_f, n_nodes), twice(st.nodes_i, n_nodes), twice(st.heap_f, n_heap),
                    twice(st.heap_i, n_heap), twice(st.arr_f, n_arr), twice(st.arr_i, n_arr), keys, values, st.counts)
