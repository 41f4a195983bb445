"""The swept-area certificate: a polygon footprint, driven along a cubic curve, proven clear.

A differential-drive robot drives forward along the curve, its heading the curve's tangent, and
may turn in place at the start (from ``start_yaw``) and at the goal (to ``goal_yaw``), the
shorter way round. This module decides whether *every point of the footprint, over the whole
continuous motion*, keeps the required clearance from every obstacle and stays in the domain:
the turns included, and obstacles small enough to sit wholly inside the footprint.

Method (branch and bound on the curve parameter, as :mod:`.certificate` does for a disc)
----------------------------------------------------------------------------------------
On a parameter interval ``[a, b]`` of a cubic piece, with ``m`` its middle:

* the curve stays within ``e = (b - a)^2 / 8 |c''|max`` of its chord ``S = [c(a), c(b)]``
  (the disc certificate's bound);
* the heading ``theta = atan2(c')`` stays within ``dtheta = (b - a) / 2 * max |theta'|`` of
  ``theta(m)``, with ``|theta'| = |c' x c''| / |c'|^2 <= (|x'| |y''| + |y'| |x''|)max / vmin^2``
  and ``vmin = |c'(m)| - (b - a) / 2 |c''|max`` (no bound, and the interval is cut, while
  ``vmin <= 0``);
* so a footprint point ``p`` (robot frame), at ``c(t) + R(theta(t)) p``, lies within
  ``e + |p| dtheta`` of ``c_S + R(theta(m)) p`` for a point ``c_S`` of the chord: the swept
  area lies within ``delta = e + rho dtheta`` (``rho`` the footprint's largest ``|p|``) of the
  footprint at heading ``theta(m)`` swept along the chord, ``F ⊕ S``.

``F ⊕ S`` is the union of the footprint at both ends and the parallelograms its edges sweep
(any simple polygon: a point of ``F ⊕ S`` in neither end copy lies on an edge's sweep). Its
clearance is computed exactly by the checker: its outline lies on the end copies' edges and the
vertices' traces (each segment's exact clearance, asked once), and it is 0 when an obstacle lies
inside one of its polygons
(:meth:`~splinepath.world.collision.CollisionChecker.polygons_holding`); clearance is
1-Lipschitz, so every point of the swept area keeps at least ``clearance(F ⊕ S) - delta``. An
interval whose bound exceeds the required clearance is proven; the footprint at an interval's
end, at its true heading, that does not keep it is a witness of collision; every other interval
is halved. An in-place turn is cut into heading intervals the same way (``delta = rho`` times half
the interval's angle; the region the footprint at the middle heading).

Guarantee: CERTIFIED only when every interval is proven. COLLISION only with a witness pose.
A motion that grazes the clearance more closely than the budget resolves is UNDECIDED, never
called safe.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..curves.stretches import Stretches
from ..world.collision import CollisionChecker
from ..motion.footprint import Footprint
from .._types import FloatArray, IntArray
from .certificate import CertificateStatus, CubicCurve, Intervals, first_intervals, halved

__all__ = ["FootprintCertificate", "FootprintWitness", "certify_footprint", "curve_heading", "end_turns",
           "footprint_params", "motion_poses"]


@dataclass(frozen=True)
class FootprintWitness:
    """Where the footprint fails: the pose, the footprint point nearest the obstacle and the obstacle.

    ``s`` is the curve's parameter (an in-place turn's is that of its end: 0 or the last);
    ``yaw`` the heading there; ``point`` the world point of the posed footprint found nearest
    an obstacle (sampled along its nearest edge: for the report, not for the proof) and
    ``body_point`` the same point in the robot's frame; ``obstacle`` the index of the nearest
    obstacle in the scenario (-1: the domain's border); ``clearance`` the posed footprint's exact
    clearance there (metres; 0 when an obstacle is inside it).
    """

    s: float
    x: float
    y: float
    yaw: float
    point: tuple[float, float]
    body_point: tuple[float, float]
    obstacle: int
    clearance: float
    turning: bool


@dataclass(frozen=True)
class FootprintCertificate:
    """The outcome of :func:`certify_footprint`.

    ``min_clearance``: the smallest exact clearance of the footprint at the poses examined (an
    upper bound on the motion's minimum); ``min_clearance_lower``: the proven lower bound of the
    swept area's clearance (CERTIFIED, UNDECIDED); ``witness``: where it fails (COLLISION);
    ``n_intervals``: intervals examined; ``tol``: the bracket aimed at on the minimum.
    """

    status: CertificateStatus
    required_clearance: float
    min_clearance: float
    min_clearance_lower: float
    witness: FootprintWitness | None
    n_intervals: int
    tol: float

    @property
    def collision_free(self) -> bool:
        """True only when the whole swept area is proven to keep the clearance."""
        return self.status is CertificateStatus.CERTIFIED


def _derivs(coef: FloatArray, piece: Any, d: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Position, first and second derivative of pieces ``piece`` at local parameters ``d``."""
    c0, c1, c2, c3 = (coef[k, piece] for k in range(4))
    dd = d[:, None]
    pos = ((c0 * dd + c1) * dd + c2) * dd + c3
    vel = (3.0 * c0 * dd + 2.0 * c1) * dd + c2
    acc = 6.0 * c0 * dd + 2.0 * c1
    return pos, vel, acc


def curve_heading(curve: CubicCurve, s: Any) -> FloatArray:
    """The heading (the tangent's angle, radians) of ``curve`` at parameters ``s``."""
    t = np.asarray(curve.breakpoints, dtype=float)
    s = np.atleast_1d(np.asarray(s, dtype=float))
    piece = np.clip(np.searchsorted(t, s, side="right") - 1, 0, t.size - 2)
    _, vel, _ = _derivs(np.asarray(curve.coefficients, dtype=float), piece, s - t[piece])
    out: FloatArray = np.arctan2(vel[:, 1], vel[:, 0])
    return out


def motion_poses(curve: Any, *, start_yaw: float | None = None, goal_yaw: float | None = None,
                 step: float = 0.01, params: Any = None, turn_step: float | None = None) -> FloatArray:
    """The motion :func:`certify_footprint` proves, as poses ``(x, y, yaw)`` (K, 3): the turn in
    place from ``start_yaw``, the curve heading its tangent, the turn to ``goal_yaw``; for figures
    and files. The curve at ``params`` (default: about ``step`` apart), the turns every
    ``turn_step`` radians at most (default ``step``); an in-place turn is a run of poses at one point.
    The yaw is continuous (unwrapped from the first pose's: ``start_yaw`` when given), so
    consecutive poses differ by the turn between them, never by 2 pi."""
    t = np.asarray(curve.breakpoints, dtype=float)
    if params is None:
        n = max(2, int(np.ceil(float(curve.length()) / step)) + 1) if hasattr(curve, "length") else 2001
        s = np.linspace(t[0], t[-1], n)
    else:
        s = np.asarray(params, dtype=float)
    xy = np.asarray(curve(s), dtype=float)
    yaw = curve_heading(curve, s)
    rows = [np.column_stack([xy, yaw])]
    ang_step = step if turn_step is None else float(turn_step)
    for at, fr, to, first in ((0, start_yaw, yaw[0], True), (-1, yaw[-1], goal_yaw, False)):
        if fr is None or to is None:
            continue
        by = _turn_delta(float(fr), float(to))
        k = max(2, int(np.ceil(abs(by) / ang_step)) + 1)
        turn = np.column_stack([np.repeat(xy[at][None], k, axis=0), float(fr) + by * np.linspace(0.0, 1.0, k)])
        if first:
            rows.insert(0, turn[:-1])
        else:
            rows.append(turn[1:])
    out = np.vstack(rows)
    out[:, 2] = np.unwrap(out[:, 2])
    return out


def footprint_params(curve: CubicCurve, footprint: Any, *, max_move: float = 0.01,
                     max_sag: float | None = None, max_rounds: int = 30) -> FloatArray:
    """Parameters along ``curve``, its breakpoints included, such that between two consecutive
    ones no point of the footprint (posed heading the tangent) moves more than ``max_move`` metres,
    and (when given) every chord of the curve between them stays within ``max_sag`` of it.

    A rigid motion moves the points of a polygon farthest at a vertex (``|d + (R - I) p|`` is
    convex in ``p``), so the posed vertices' displacements are measured; an interval that moves
    one too far, or whose ``h^2 / 8 |c''|max`` exceeds ``max_sag``, is halved, until none does.
    """
    fp = Footprint.parse(footprint)
    t = np.asarray(curve.breakpoints, dtype=float)
    coef = np.asarray(curve.coefficients, dtype=float)
    lo = t[:-1]
    hi = t[1:]
    piece = np.arange(t.size - 1)
    for _ in range(max_rounds):
        pa, va, aa = _derivs(coef, piece, lo - t[piece])
        pb, vb, ab = _derivs(coef, piece, hi - t[piece])
        fa = fp.posed(pa[:, 0], pa[:, 1], np.arctan2(va[:, 1], va[:, 0]))
        fb = fp.posed(pb[:, 0], pb[:, 1], np.arctan2(vb[:, 1], vb[:, 0]))
        move = np.hypot(*(fb - fa).transpose(2, 0, 1)).max(axis=1)
        bad = move > max_move
        if max_sag is not None:
            amax = np.hypot(*np.maximum(np.abs(aa), np.abs(ab)).T)
            bad |= (hi - lo) ** 2 / 8.0 * amax > max_sag
        if not bad.any():
            break
        mid = 0.5 * (lo[bad] + hi[bad])
        order = np.argsort(np.concatenate([lo, mid]), kind="stable")
        lo, hi = np.concatenate([lo, mid])[order], np.concatenate([np.where(bad, mid[np.cumsum(bad) - 1], hi), hi[bad]])[order]
        piece = np.concatenate([piece, piece[bad]])[order]
    out: FloatArray = np.concatenate([lo, t[-1:]])
    return out


def _abs_max_quadratic(c0: FloatArray, c1: FloatArray, c2: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
    """max |3 c0 d^2 + 2 c1 d + c2| over d in [lo, hi], per row and coordinate (c's shape (K, 2))."""
    def f(d: FloatArray) -> FloatArray:
        out: FloatArray = np.abs((3.0 * c0 * d + 2.0 * c1) * d + c2)
        return out

    lo2, hi2 = lo[:, None], hi[:, None]
    best = np.maximum(f(lo2), f(hi2))
    with np.errstate(divide="ignore", invalid="ignore"):
        v = np.where(c0 != 0.0, -c1 / (3.0 * c0), lo2)
    inside = (v > lo2) & (v < hi2)
    return np.where(inside, np.maximum(best, f(np.where(inside, v, lo2))), best)


def _swept_polygons(fp: Footprint, pa: FloatArray, pb: FloatArray, yaw: FloatArray) -> FloatArray:
    """Per interval, the footprint at ``yaw`` at both chord ends and its edges' sweeps along the
    chord, shape (K, n + 2, m, 2) with m = max(n, 4) (short polygons padded by repeating their last
    vertex: a repeated vertex adds a zero-length edge and leaves the even-odd rule unchanged)."""
    fa = fp.posed(pa[:, 0], pa[:, 1], yaw)  # (K, n, 2)
    fb = fp.posed(pb[:, 0], pb[:, 1], yaw)
    k_n, n = fa.shape[0], fa.shape[1]
    m = max(n, 4)
    out = np.empty((k_n, n + 2, m, 2))
    out[:, 0, :n], out[:, 0, n:] = fa, fa[:, -1:]
    out[:, 1, :n], out[:, 1, n:] = fb, fb[:, -1:]
    nxt = np.roll(np.arange(n), -1)
    par = np.stack([fa, fa[:, nxt], fb[:, nxt], fb], axis=2)  # (K, n, 4, 2)
    out[:, 2:, :4] = par
    out[:, 2:, 4:] = par[:, :, 3:4]
    return out


def _region_clearance(checker: CollisionChecker, fp: Footprint, pa: FloatArray, pb: FloatArray,
                      yaw: FloatArray) -> FloatArray:
    """Per interval, the smallest exact clearance over ``F ⊕ S``: the footprint at ``yaw`` swept
    along the chord ``pa pb``, shape (K,). Its outline lies on the edges of both end copies and the
    vertices' traces (each asked once); an obstacle wholly inside lies inside one of its polygons."""
    fa = fp.posed(pa[:, 0], pa[:, 1], yaw)  # (K, n, 2)
    fb = fp.posed(pb[:, 0], pb[:, 1], yaw)
    k_n, n = fa.shape[0], fa.shape[1]
    nxt = np.roll(np.arange(n), -1)
    starts = np.concatenate([fa, fb, fa], axis=1).reshape(-1, 2)
    ends = np.concatenate([fa[:, nxt], fb[:, nxt], fb], axis=1).reshape(-1, 2)
    out: FloatArray = checker.clearance_of_segments(starts, ends).reshape(k_n, 3 * n).min(axis=1)
    ask = np.flatnonzero(out > 0.0)
    if ask.size:
        polys = _swept_polygons(fp, pa[ask], pb[ask], yaw[ask])
        held = checker.polygons_holding(polys.reshape(-1, *polys.shape[2:])).reshape(ask.size, -1).any(axis=1)
        out[ask[held]] = 0.0
    return out


def _witness(checker: CollisionChecker, fp: Footprint, s: float, x: float, y: float, yaw: float,
             turning: bool) -> FootprintWitness:
    posed = fp.posed(x, y, yaw)[0]
    clr = float(checker.polygons_clearance(posed[None])[0])
    a, b = posed, np.roll(posed, -1, axis=0)
    edge_clr = checker.clearance_of_segments(a, b)
    reach = checker.clearance + 1e-9 * checker.diagonal + 1e-12
    if edge_clr.min() <= checker.clearance or clr > 0.0:  # an edge comes too near: its nearest point
        edge = int(np.argmin(edge_clr))
        u = np.linspace(0.0, 1.0, 65)[:, None]
        pts = a[edge] + u * (b[edge] - a[edge])
        point = pts[int(np.argmin(checker.clearance_of_points(pts)))]
        near = checker.nearest_obstacles((float(point[0]), float(point[1])), max(clr, 0.0) + reach)
    else:  # an obstacle inside the footprint, its outline clear: that obstacle's point nearest the robot's
        prox = checker.proximity(np.array([[x, y]]), fp.radius + reach, border=False)
        k = int(np.argmin(prox.distance)) if prox.distance.size else -1
        point = np.array([x, y]) - (prox.distance[k] * prox.gradient[k] if k >= 0 else 0.0)
        near = [int(prox.obstacle[k])] if k >= 0 else []
    c, sn = math.cos(yaw), math.sin(yaw)
    dx, dy = point[0] - x, point[1] - y
    body = (c * dx + sn * dy, -sn * dx + c * dy)
    return FootprintWitness(s, x, y, yaw, (float(point[0]), float(point[1])), (float(body[0]), float(body[1])),
                            near[0] if near else -1, clr, turning)


def end_turns(curve: CubicCurve, start_yaw: float | None, goal_yaw: float | None) -> tuple[float, float]:
    """The signed turns in place :func:`certify_footprint` proves: from ``start_yaw`` to the curve's
    heading at its start, and from its heading at the goal to ``goal_yaw`` (0 where not given)."""
    t = np.asarray(curve.breakpoints, dtype=float)
    head = curve_heading(curve, [t[0], t[-1]])
    return (0.0 if start_yaw is None else _turn_delta(float(start_yaw), float(head[0])),
            0.0 if goal_yaw is None else _turn_delta(float(head[1]), float(goal_yaw)))


def _turn_delta(a: float, b: float) -> float:
    """The signed shorter turn from heading ``a`` to ``b``, in (-pi, pi]."""
    d = math.remainder(b - a, 2.0 * math.pi)
    return math.pi if d == -math.pi else d


def certify_footprint(
    curve: CubicCurve,
    checker: CollisionChecker,
    footprint: Any,
    *,
    start_yaw: float | None = None,
    goal_yaw: float | None = None,
    tol: float | None = None,
    initial_splits: int = 2,
    max_rounds: int = 40,
    max_intervals: int = 1 << 16,
) -> FootprintCertificate:
    """Decide whether the footprint, driven along ``curve`` (heading its tangent) with in-place
    turns from ``start_yaw`` and to ``goal_yaw`` (when given), keeps ``checker.clearance``.

    Parameters
    ----------
    curve : CubicCurve
        The path (:class:`~splinepath.curves.spline.PathSpline` or any cubic pieces).
    checker : CollisionChecker
        Its ``clearance`` is the clearance every footprint point keeps (0: touching is a collision).
    footprint : Footprint or its vertices
        In the robot's frame (:class:`~splinepath.motion.footprint.Footprint`).
    start_yaw, goal_yaw : float, radians, optional
        The robot's heading before it drives off and after it arrives; None: the curve's own.
    tol : float, metres, optional
        Bracket aimed at on the minimum clearance (default 1e-4 x the domain's diagonal).
    initial_splits, max_rounds, max_intervals
        As :func:`~splinepath.verify.certificate.certify`: intervals per piece (and per quarter
        turn) to start from, halvings at most, open intervals at most in a round.

    Returns
    -------
    FootprintCertificate
    """
    fp = Footprint.parse(footprint)
    diag = checker.scenario.diagonal
    tol = 1e-4 * diag if tol is None else float(tol)
    required = checker.clearance
    rho = fp.radius
    t = np.asarray(curve.breakpoints, dtype=float)
    coef = np.asarray(curve.coefficients, dtype=float)
    goal_knot = np.asarray(curve.knots[-1], dtype=float)
    h_last = t[-1] - t[-2]
    iv: Intervals = first_intervals(curve, initial_splits)
    ends = (curve_heading(curve, [t[0]])[0], curve_heading(curve, [t[-1]])[0])
    turns: list[tuple[float, FloatArray, float, float]] = []  # (s, where, from, by)
    if start_yaw is not None:
        turns.append((float(t[0]), np.asarray(curve.knots[0], dtype=float), float(start_yaw),
                      _turn_delta(float(start_yaw), float(ends[0]))))
    if goal_yaw is not None:
        turns.append((float(t[-1]), goal_knot, float(ends[1]), _turn_delta(float(ends[1]), float(goal_yaw))))
    # heading intervals of the turns: (turn index, from, to)
    tv = [(k, fr + by * j / n, fr + by * (j + 1) / n) for k, (_, _, fr, by) in enumerate(turns)
          for n in [max(1, int(math.ceil(abs(by) / (math.pi / 2) * initial_splits)))] if by != 0.0
          for j in range(n)]
    turn_idx = np.array([v[0] for v in tv], dtype=np.int64)
    turn_lo = np.array([v[1] for v in tv], dtype=float)
    turn_hi = np.array([v[2] for v in tv], dtype=float)
    best, lower_done, n_seen = math.inf, math.inf, 0
    witness: FootprintWitness | None = None
    status = CertificateStatus.CERTIFIED
    lower_all = np.zeros(0)
    open_all = np.zeros(0, dtype=bool)
    for _ in range(max_rounds):
        k_c, k_t = iv.lo.size, turn_lo.size
        n_seen += k_c + k_t
        # -- the curve's intervals
        p_lo, v_lo, a_lo = _derivs(coef, iv.piece, iv.lo)
        p_hi, v_hi, a_hi = _derivs(coef, iv.piece, iv.hi)
        p_hi[(iv.piece == t.size - 2) & (iv.hi == h_last)] = goal_knot
        mid = 0.5 * (iv.lo + iv.hi)
        _, v_m, _ = _derivs(coef, iv.piece, mid)
        half = 0.5 * (iv.hi - iv.lo)
        amax = np.maximum(np.abs(a_lo), np.abs(a_hi))  # |x''|, |y''| max (linear)
        c0, c1, c2 = (coef[k, iv.piece] for k in range(3))
        vmax = _abs_max_quadratic(c0, c1, c2, iv.lo, iv.hi)
        vmin = np.hypot(*v_m.T) - half * np.hypot(*amax.T)
        with np.errstate(divide="ignore", invalid="ignore"):
            rate = (vmax[:, 0] * amax[:, 1] + vmax[:, 1] * amax[:, 0]) / vmin**2
        dtheta = np.where(vmin > 0.0, np.minimum(half * rate, 2.0), 2.0)
        delta = (iv.hi - iv.lo) ** 2 / 8.0 * np.hypot(*amax.T) + rho * dtheta
        yaw_m = np.arctan2(v_m[:, 1], v_m[:, 0])
        region = _region_clearance(checker, fp, p_lo, p_hi, yaw_m)
        # -- the turns' intervals
        where = np.array([turns[k][1] for k in turn_idx], dtype=float).reshape(-1, 2)
        t_mid = 0.5 * (turn_lo + turn_hi)
        t_region = checker.polygons_clearance(fp.posed(where[:, 0], where[:, 1], t_mid)) if k_t else np.zeros(0)
        t_delta = rho * 0.5 * np.abs(turn_hi - turn_lo)
        # -- exact poses at the ends: witnesses and the smallest clearance seen
        yaw_lo, yaw_hi = np.arctan2(v_lo[:, 1], v_lo[:, 0]), np.arctan2(v_hi[:, 1], v_hi[:, 0])
        pose_x = np.concatenate([p_lo[:, 0], p_hi[:, 0], where[:, 0], where[:, 0]])
        pose_y = np.concatenate([p_lo[:, 1], p_hi[:, 1], where[:, 1], where[:, 1]])
        pose_yaw = np.concatenate([yaw_lo, yaw_hi, turn_lo, turn_hi])
        exact = checker.polygons_clearance(fp.posed(pose_x, pose_y, pose_yaw))
        best = min(best, float(exact.min()))
        bad = np.flatnonzero(exact <= required)
        if bad.size:
            i = int(bad[0])
            if i < 2 * k_c:
                k = i % k_c
                s = float(t[iv.piece[k]] + (iv.lo[k] if i < k_c else iv.hi[k]))
                turning = False
            else:
                k = (i - 2 * k_c) % k_t
                s, turning = turns[int(turn_idx[k])][0], True
            witness = _witness(checker, fp, s, float(pose_x[i]), float(pose_y[i]), float(pose_yaw[i]), turning)
            status = CertificateStatus.COLLISION
            lower_done = min(lower_done, float(exact.min()))
            break
        lower_all = np.concatenate([region - delta, t_region - t_delta])
        open_all = (lower_all <= required) | (lower_all < best - tol)
        if (~open_all).any():
            lower_done = min(lower_done, float(lower_all[~open_all].min()))
        if not open_all.any():
            break
        if 2 * int(open_all.sum()) > max_intervals:
            break
        iv = halved(iv, open_all[:k_c])
        keep = open_all[k_c:]
        t_mid = t_mid[keep]
        turn_idx = np.tile(turn_idx[keep], 2)
        turn_lo, turn_hi = np.concatenate([turn_lo[keep], t_mid]), np.concatenate([t_mid, turn_hi[keep]])
    if status is CertificateStatus.CERTIFIED and open_all.any():
        lower_done = min(lower_done, float(lower_all[open_all].min()))
        if (lower_all[open_all] <= required).any():
            status = CertificateStatus.UNDECIDED
    return FootprintCertificate(status=status, required_clearance=required, min_clearance=best,
                                min_clearance_lower=min(lower_done, best), witness=witness,
                                n_intervals=n_seen, tol=tol)


# -- a motion of several drives (turns in place mid-path, or cusps) ---------------------------------
#
# A drive in reverse (direction -1) heads its tangent turned by pi: the footprint posed so is the
# footprint turned by pi (every vertex negated) posed heading the tangent, so each drive is certified
# as a forward one, in its curve's own frame, with that footprint.

def _frame(direction: int) -> float:
    """What the robot's heading exceeds the curve's tangent by on a drive of ``direction``."""
    return 0.0 if direction > 0 else math.pi


def drive_footprint(footprint: Any, direction: int) -> Footprint:
    """The footprint as a drive of ``direction`` poses it heading the curve's tangent (in reverse: turned by pi)."""
    fp = Footprint.parse(footprint)
    return fp if direction > 0 else Footprint(tuple((-x, -y) for x, y in fp.vertices))


def stretch_yaws(stretches: Stretches, start_yaw: float | None,
                 goal_yaw: float | None) -> list[tuple[float | None, float | None]]:
    """The headings each drive of ``stretches`` turns from at its start and to at its end, in place,
    in the drive's own frame (its tangent's; the robot's heading less pi in reverse): the first from
    ``start_yaw``, each later one from the heading the robot arrived with at the end of the drive
    before it (the turn between two drives is the later one's; none at a cusp, where the heading
    goes on), the last to ``goal_yaw``."""
    n = len(stretches.curves)
    joins = stretches.joins
    out = []
    for i, d in enumerate(stretches.directions):
        a = start_yaw if i == 0 else float(joins[i - 1, 2])
        b = goal_yaw if i == n - 1 else None
        out.append((None if a is None else a - _frame(d), None if b is None else b - _frame(d)))
    return out


def certify_stretches(stretches: Stretches, checker: CollisionChecker, footprint: Any, *,
                      start_yaw: float | None = None, goal_yaw: float | None = None) -> FootprintCertificate:
    """:func:`certify_footprint` of a motion of several drives (each with the turn in place before
    it, the last with the turn to ``goal_yaw``; a reverse drive with the footprint turned by pi):
    certified when every drive is. A witness's ``s`` is the motion's parameter (:class:`Stretches`),
    its ``yaw`` and ``body_point`` the robot's."""
    certs = [certify_footprint(c, checker, drive_footprint(footprint, d), start_yaw=a, goal_yaw=b)
             for c, d, (a, b) in zip(stretches.curves, stretches.directions,
                                      stretch_yaws(stretches, start_yaw, goal_yaw))]
    return joined_certificate(certs, stretches.offsets, stretches.directions)


def joined_certificate(certs: list[FootprintCertificate], offsets: Any,
                       directions: Any = None) -> FootprintCertificate:
    """One certificate of a motion from its drives' (``offsets``: where each drive's parameter starts;
    ``directions``: each drive's, default forward: a reverse drive's witness is turned back into the
    robot's frame)."""
    statuses = [c.status for c in certs]
    status = (CertificateStatus.COLLISION if CertificateStatus.COLLISION in statuses
              else CertificateStatus.CERTIFIED if all(s is CertificateStatus.CERTIFIED for s in statuses)
              else CertificateStatus.UNDECIDED)
    worst = min(range(len(certs)), key=lambda i: (certs[i].status is not CertificateStatus.COLLISION,
                                                   certs[i].min_clearance))
    w = certs[worst].witness
    witness = None
    if w is not None:
        witness = dataclasses.replace(w, s=float(offsets[worst]) + w.s)
        if directions is not None and int(directions[worst]) < 0:
            witness = dataclasses.replace(witness, yaw=float(math.remainder(w.yaw + math.pi, 2.0 * math.pi)),
                                          body_point=(-w.body_point[0], -w.body_point[1]))
    return FootprintCertificate(status=status, required_clearance=certs[0].required_clearance,
                                min_clearance=min(c.min_clearance for c in certs),
                                min_clearance_lower=min(c.min_clearance_lower for c in certs), witness=witness,
                                n_intervals=sum(c.n_intervals for c in certs), tol=max(c.tol for c in certs))


def stretch_turns(stretches: Stretches, start_yaw: float | None, goal_yaw: float | None) -> list[tuple[float, float]]:
    """Per drive, the signed turns in place before and after it (:func:`end_turns`; a turn between two
    drives is the later one's start turn; 0 at a cusp)."""
    return [end_turns(c, a, b) for c, (a, b) in zip(stretches.curves, stretch_yaws(stretches, start_yaw, goal_yaw))]


def stretches_poses(stretches: Stretches, *, start_yaw: float | None, goal_yaw: float | None, step: float,
                    turn_step: float) -> FloatArray:
    """:func:`motion_poses` of every drive in turn, the robot's heading (in reverse, the tangent's turned
    by pi), the turns in place between them included (each join once), the yaw continuous."""
    return stretches_motion(stretches, start_yaw=start_yaw, goal_yaw=goal_yaw, step=step, turn_step=turn_step)[0]


def stretches_motion(stretches: Stretches, *, start_yaw: float | None, goal_yaw: float | None, step: float,
                     turn_step: float) -> tuple[FloatArray, IntArray]:
    """:func:`stretches_poses` and each pose's direction (+1, -1; a cusp's pose twice, once each way)."""
    parts, dirs = [], []
    for i, (c, d, (a, b)) in enumerate(zip(stretches.curves, stretches.directions,
                                           stretch_yaws(stretches, start_yaw, goal_yaw))):
        poses = motion_poses(c, start_yaw=a, goal_yaw=b, params=c.sample_by_length(step).param, turn_step=turn_step)
        poses[:, 2] += _frame(d)
        same = i > 0 and d == stretches.directions[i - 1]  # a join on one direction: its pose once
        parts.append(poses[1:] if same else poses)
        dirs.append(np.full(len(parts[-1]), int(d), dtype=np.int64))
    out: FloatArray = np.vstack(parts)
    out[:, 2] = np.unwrap(out[:, 2])
    directions: IntArray = np.concatenate(dirs)
    return out, directions


def stretches_params(stretches: Stretches, footprint: Any, *, max_move: float,
                     max_sag: float | None = None) -> FloatArray:
    """:func:`footprint_params` of every drive in turn, as the motion's parameters (each join once)."""
    parts = [stretches.offsets[i] + footprint_params(c, drive_footprint(footprint, d), max_move=max_move,
                                                     max_sag=max_sag)
             for i, (c, d) in enumerate(zip(stretches.curves, stretches.directions))]
    out: FloatArray = np.concatenate([parts[0]] + [p[1:] for p in parts[1:]])
    return out
