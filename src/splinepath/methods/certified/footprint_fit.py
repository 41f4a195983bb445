"""The footprint's fit: a shorter C2 curve whose swept area keeps off the obstacles, certified.

A seed curve (the search over poses' :meth:`~splinepath.planners.se2.hybrid_astar.PoseSearch.curve`)
is proven clear but longer than it need be: the search's arcs wiggle. :func:`fit_footprint`
shortens it, for a robot of polygon ``footprint`` that drives forward heading the curve's tangent.

The objective (the knots ``K`` of a C2 cubic spline, its ends fixed; for a fixed parameterization
the samples ``S = B K``, ``S' = B' K`` are linear in them, as in :mod:`.fit`)::

    F(K) = sum_j |S_{j+1} - S_j|                                 (the sampled polyline's length)
         + (mu / D) sum_{j, p, o} max(0, target - sd_o(S_j + R(theta_j) p))^2
         + (mu / D) sum_{j, q}    max(0, target - sd_F(R(theta_j)^T (q - S_j)))^2

with ``theta_j = atan2(S'_j)`` the heading at sample ``j``, ``target = clearance + margin``,
``D`` the domain's diagonal:

* the second term is the footprint's outline (its vertices, and points along its edges no farther
  apart than ``edge_step``) posed at each sample: ``sd_o`` the checker's signed distance to each
  obstacle and border side near it (:meth:`~splinepath.world.collision.CollisionChecker.proximity`);
* the third is every obstacle corner ``q`` near a sample (:meth:`~.CollisionChecker.corners`),
  seen from the robot: ``sd_F`` its signed distance to the footprint polygon in the robot's frame
  (negative inside). The distance between two polygons is reached at a vertex of one of them, so
  the two terms see the posed footprint's exact clearance from polygonal obstacles at the samples,
  and a corner caught inside the footprint (an obstacle smaller than the body) is pushed out;
  the edge points see curved obstacles.

Both gradients are analytic: through the pose ``(S_j, theta_j)``, ``dtheta / dS' = (-y', x') / |S'|^2``,
and the basis' transpose. L-BFGS-B minimizes ``F`` over the inner knots, each kept within
``reach`` of its start, the penalty's weight raised by continuation (the knots re-parameterized
by chord length before each step).

The ends: fixed points. With ``start_yaw`` (``goal_yaw``) given, the robot turns in place there, and
the fit clamps the curve's end tangent: to the yaw itself when the seed's end heading is within
``snap`` of it (no turn left), otherwise to the seed's end heading, so that the turn in place is
the seed's own. Without a yaw the end is natural and its heading free.

Then :func:`~splinepath.verify.footprint.certify_footprint` judges the curve (the turns in place
included). A curve it does not certify is never returned: the fit tries again with a doubled
margin and denser samples, then blends the knots back toward the start's, and when nothing it
fitted is certified (or nothing is shorter than the seed), the seed is the result, with the
seed's own certificate (which may say COLLISION or UNDECIDED: the seed's, not a false CERTIFIED).
The same input gives the same curve: no randomness anywhere.
"""

from __future__ import annotations

import enum
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...curves.cubic import SampleBasis, heading_tangent
from ...curves.spline import PathSpline, chord_parameters
from ...errors import SettingsError
from ...verify.curvature import CurvatureStatus, certify_curvature, certify_curvature_rate
from ...verify.footprint import FootprintCertificate, certify_footprint, curve_heading
from ...world.collision import CollisionChecker
from ...motion.footprint import Footprint
from ..._types import FloatArray, IntArray
from .objectives import length_terms, sample_parameters

__all__ = ["FitOutcome", "FootprintFit", "fit_footprint"]


class FitOutcome(str, enum.Enum):
    """Which curve :func:`fit_footprint` returned."""

    #: a fitted curve, certified; not longer than the seed unless the seed is not certified
    FITTED = "fitted"
    #: the seed, certified (no fitted curve was certified and shorter)
    SEED = "seed"
    #: the seed, whose certificate does not say CERTIFIED (nor did any fit's)
    UNCERTIFIED = "uncertified"


@dataclass(frozen=True)
class FootprintFit:
    """:func:`fit_footprint`'s answer.

    Attributes
    ----------
    curve : PathSpline
        The fitted curve (``outcome`` FITTED) or the seed (SEED, UNCERTIFIED), with the
        parameters and end tangents it was built with.
    certificate : FootprintCertificate
        ``certify_footprint(curve, checker, footprint, start_yaw=, goal_yaw=, tol=)``: the
        certificate of ``curve`` itself, always (its ``tol`` the bracket it was asked for).
    outcome : FitOutcome
    seed_length, length : float, metres
        The seed's and the returned curve's arc lengths.
    margin : float, metres
        The margin the returned fit aimed for (nan for the seed and for a blend).
    rounds : int
        Fitted curves certified (one per margin tried, one per blend).
    nfev : int
        Objective evaluations, all rounds.
    fit_s, certify_s, time_s : float, seconds
        Optimizing; certifying (the seed's too, when it was asked); the whole call.
    """

    curve: PathSpline
    certificate: FootprintCertificate
    outcome: FitOutcome
    seed_length: float
    length: float
    margin: float
    rounds: int
    nfev: int
    fit_s: float
    certify_s: float
    time_s: float

    @property
    def collision_free(self) -> bool:
        """True only when ``curve``'s whole swept area is proven clear (its certificate's word)."""
        return self.certificate.collision_free


def _outline_points(fp: Footprint, edge_step: float) -> FloatArray:
    """The footprint's vertices and points along its edges at most ``edge_step`` apart, robot
    frame, shape (P, 2)."""
    a = fp.points
    b = np.roll(a, -1, axis=0)
    out = []
    for p, q in zip(a, b):
        n = max(1, int(math.ceil(float(np.hypot(*(q - p))) / edge_step)))
        out.append(p + (q - p) * (np.arange(n) / n)[:, None])
    return np.vstack(out)


def _polygon_signed_distance(poly: FloatArray, q: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Signed distance of points ``q`` (M, 2) to the polygon ``poly`` (n, 2) (negative inside) and
    its gradient in ``q`` (M, 2)."""
    a = poly[None, :, :]
    ab = np.roll(poly, -1, axis=0)[None] - a  # (1, n, 2)
    aq = q[:, None, :] - a  # (M, n, 2)
    t = np.clip((aq * ab).sum(axis=2) / np.maximum((ab * ab).sum(axis=2), 1e-300), 0.0, 1.0)
    diff = aq - t[..., None] * ab  # q - its nearest point on each edge
    dist = np.hypot(diff[..., 0], diff[..., 1])
    k = np.argmin(dist, axis=1)
    rows = np.arange(q.shape[0])
    d, v = dist[rows, k], diff[rows, k]
    ay, by = a[..., 1], a[..., 1] + ab[..., 1]
    qy = q[:, 1:2]
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[..., 0] + (qy - ay) * ab[..., 0] / ab[..., 1]
    crossing = ((ay > qy) != (by > qy)) & (q[:, 0:1] < x_cross)
    inside = (crossing.sum(axis=1) % 2) == 1
    sign = np.where(inside, -1.0, 1.0)
    normal = np.column_stack([ab[0, k, 1], -ab[0, k, 0]])  # the edge's outward normal (ccw polygon)
    normal /= np.maximum(np.hypot(*normal.T), 1e-300)[:, None]
    grad = np.where((d > 1e-12)[:, None], v / np.maximum(d, 1e-300)[:, None] * sign[:, None], normal)
    return sign * d, grad


class _FootprintObjective:
    """Length plus the footprint's penalties, and the gradient in the inner knots (see the module's notes)."""

    def __init__(self, knots: FloatArray, t: FloatArray, checker: CollisionChecker, fp: Footprint, *,
                 samples: FloatArray, tangents: FloatArray, clamped: tuple[bool, bool], outline: FloatArray,
                 corners: FloatArray, corner_tree: Any, target: float, mu: float, radius: float = 0.0,
                 rate: float = 0.0) -> None:
        self.start, self.goal = knots[0], knots[-1]
        self.n = samples.size
        self.n_knots = knots.shape[0]
        self.basis = SampleBasis(t, samples, clamped=clamped)
        self.tangents = tangents
        self.checker = checker
        self.poly = fp.points
        self.outline = outline
        self.corners = corners
        self.tree = corner_tree
        self.reach = fp.radius + target
        #: the footprint's box grown by the target: a corner outside it is farther than the target
        self.box = (fp.points.min(axis=0) - target, fp.points.max(axis=0) + target)
        #: the corner pairs kept: collected this far beyond the reach (see :meth:`_corner_pairs`)
        self.slack = max(0.25 * fp.radius, 4.0 * target)
        self._kept: tuple[FloatArray, IntArray, IntArray, IntArray] | None = None
        self.target = target
        self.mu = mu
        self.radius = radius  # curvature above 1 / radius is penalized (0: none)
        self.rate = rate  # |d kappa / ds| above it is penalized (0: none)
        self.u = samples
        self.nfev = 0

    def knots(self, z: FloatArray) -> FloatArray:
        return np.vstack([self.start, z.reshape(-1, 2), self.goal])

    def _near(self, pos: FloatArray) -> tuple[IntArray, IntArray, IntArray]:
        """The samples whose footprint may come within the target of an obstacle or the border
        (their centre within ``reach``), and the (sample, corner) pairs within ``reach``: collected
        ``slack`` wider about the samples where they were last collected, again when a sample has
        moved by ``slack`` since (so that none is missed)."""
        if self._kept is None or float(np.max(np.abs(pos - self._kept[0]))) > 0.5 * self.slack:
            near = np.unique(self.checker.proximity(pos, self.reach + self.slack).point)
            if self.tree is not None:
                from scipy.spatial import cKDTree

                found = cKDTree(pos).sparse_distance_matrix(self.tree, self.reach + self.slack, output_type="ndarray")
                j, q = found["i"].astype(np.int64), found["j"].astype(np.int64)
            else:
                j = q = np.zeros(0, dtype=np.int64)
            self._kept = (pos.copy(), near.astype(np.int64), j, q)
        return self._kept[1], self._kept[2], self._kept[3]

    def __call__(self, z: FloatArray) -> tuple[float, FloatArray]:
        self.nfev += 1
        n = self.n
        sd = self.basis @ np.vstack([self.knots(z), self.tangents])
        pos, d1, d2 = sd[:n], sd[n:2 * n], sd[2 * n:]
        f, g0, g1, g2 = length_terms(pos, d1, d2, self.mu, self.radius, True)
        if self.rate > 0.0:
            f += _add_rate_penalty(d1, d2, self.u, self.rate, self.mu, g1, g2)
        theta = np.arctan2(d1[:, 1], d1[:, 0])
        c, s = np.cos(theta), np.sin(theta)
        g_theta = np.zeros(n)
        mu, target = self.mu, self.target
        near, j_corner, q_corner = self._near(pos)
        # -- the outline posed at each sample near an obstacle, against the obstacles and the border
        px, py = self.outline[:, 0], self.outline[:, 1]
        rx = c[near, None] * px - s[near, None] * py  # R p, (near, P)
        ry = s[near, None] * px + c[near, None] * py
        world = np.stack([pos[near, 0:1] + rx, pos[near, 1:2] + ry], axis=-1).reshape(-1, 2)
        prox = self.checker.proximity(world, target)
        if prox.distance.size:
            v = target - prox.distance
            f += mu * float(v @ v)
            g = (-2.0 * mu * v)[:, None] * prox.gradient  # d/d(world point)
            j = near[prox.point // self.outline.shape[0]]
            np.add.at(g0, j, g)
            # d(world point)/d theta = (-(R p)_y, (R p)_x)
            np.add.at(g_theta, j, -g[:, 0] * ry.ravel()[prox.point] + g[:, 1] * rx.ravel()[prox.point])
        # -- every obstacle corner near a sample, seen from the robot
        if j_corner.size:
            j, q_idx = j_corner, q_corner
            dx, dy = self.corners[q_idx, 0] - pos[j, 0], self.corners[q_idx, 1] - pos[j, 1]
            cj, sj = c[j], s[j]
            q = np.column_stack([cj * dx + sj * dy, -sj * dx + cj * dy])  # R^T (corner - pos)
            lo, hi = self.box
            keep = np.flatnonzero((q[:, 0] > lo[0]) & (q[:, 0] < hi[0]) & (q[:, 1] > lo[1]) & (q[:, 1] < hi[1]))
            q, j, cj, sj = q[keep], j[keep], cj[keep], sj[keep]
            dist, grad = _polygon_signed_distance(self.poly, q)
            close = dist < target
            if close.any():
                v = target - dist[close]
                f += mu * float(v @ v)
                w = -2.0 * mu * v
                gq, qn, jn, cn, sn = grad[close], q[close], j[close], cj[close], sj[close]
                # d q / d pos = -R^T, so d sd / d pos = -R gq; d q / d theta = (q_y, -q_x)
                gpos = -np.column_stack([cn * gq[:, 0] - sn * gq[:, 1], sn * gq[:, 0] + cn * gq[:, 1]])
                np.add.at(g0, jn, w[:, None] * gpos)
                np.add.at(g_theta, jn, w * (gq[:, 0] * qn[:, 1] - gq[:, 1] * qn[:, 0]))
        # theta = atan2(y', x'): d theta / d S' = (-y', x') / |S'|^2
        speed2 = np.maximum(d1[:, 0] ** 2 + d1[:, 1] ** 2, 1e-300)
        g1 += (g_theta / speed2)[:, None] * np.column_stack([-d1[:, 1], d1[:, 0]])
        gk = self.basis.rmatmul(np.vstack([g0, g1, g2]))[: self.n_knots]
        return float(f), gk[1:-1].ravel()


def _add_rate_penalty(d1: FloatArray, d2: FloatArray, u: FloatArray, rate: float, mu: float, g1: FloatArray,
                      g2: FloatArray) -> float:
    """``mu sum max(0, (|dkappa/ds| / rate - 1) / sqrt(rate))^2`` over the samples (the third derivative
    c3 from consecutive second derivatives: c2 is linear on a piece), its gradient added to ``g1``, ``g2``.

    ``dkappa/ds = N / S^3`` with ``S = |c1|^2``, ``C = c1 x c2``, ``D = c1 x c3``, ``E = c1 . c2``,
    ``N = D S - 3 C E`` (c1, c2, c3 the curve's derivatives in its parameter)."""
    du = np.maximum(np.diff(u), 1e-300)
    x1, y1, x2, y2 = d1[:-1, 0], d1[:-1, 1], d2[:-1, 0], d2[:-1, 1]
    x3, y3 = (d2[1:, 0] - x2) / du, (d2[1:, 1] - y2) / du
    S = np.maximum(x1 * x1 + y1 * y1, 1e-300)
    C, D, E = x1 * y2 - y1 * x2, x1 * y3 - y1 * x3, x1 * x2 + y1 * y2
    N = D * S - 3.0 * C * E
    r = N / S**3
    scale = 1.0 / math.sqrt(rate)
    v = (np.abs(r) / rate - 1.0) * scale
    on = v > 0.0
    if not on.any():
        return 0.0
    v = np.where(on, v, 0.0)
    dr = 2.0 * mu * v * np.sign(r) * scale / rate  # d f / d r
    inv3, nS4 = 1.0 / S**3, 3.0 * N / S**4
    dr_x1 = dr * ((y3 * S + 2.0 * x1 * D - 3.0 * (y2 * E + C * x2)) * inv3 - nS4 * 2.0 * x1)
    dr_y1 = dr * ((-x3 * S + 2.0 * y1 * D - 3.0 * (-x2 * E + C * y2)) * inv3 - nS4 * 2.0 * y1)
    dr_x2 = dr * (-3.0 * (-y1 * E + C * x1)) * inv3
    dr_y2 = dr * (-3.0 * (x1 * E + C * y1)) * inv3
    dr_x3, dr_y3 = dr * (-y1 * S) * inv3, dr * (x1 * S) * inv3
    g1[:-1, 0] += dr_x1
    g1[:-1, 1] += dr_y1
    g2[:-1, 0] += dr_x2 - dr_x3 / du
    g2[:-1, 1] += dr_y2 - dr_y3 / du
    g2[1:, 0] += dr_x3 / du
    g2[1:, 1] += dr_y3 / du
    return float(mu * (v @ v))


def _resampled_knots(seed: PathSpline, spacing: float) -> FloatArray:
    """Points of ``seed`` at equal arc-length steps of at most ``spacing``, ends exact."""
    total = seed.length()
    n = max(2, int(math.ceil(total / spacing - 1e-9)))
    knots = seed.at_length(np.linspace(0.0, total, n + 1)).xy
    knots[0], knots[-1] = seed.knots[0], seed.knots[-1]
    return knots


def _end_tangent(seed: PathSpline, at: float, yaw: float | None, snap: float) -> FloatArray | None:
    """The end tangent the fit clamps (None: a natural end): ``yaw`` when the seed's heading there
    is within ``snap`` of it, else the seed's heading; None without a yaw."""
    if yaw is None:
        return None
    h = float(curve_heading(seed, [at])[0])
    return heading_tangent(float(yaw) if abs(math.remainder(h - float(yaw), 2.0 * math.pi)) <= snap else h)


def fit_footprint(
    seed: PathSpline,
    checker: CollisionChecker,
    footprint: Any,
    *,
    start_yaw: float | None = None,
    goal_yaw: float | None = None,
    margin: float = 0.01,
    spacing: float | None = None,
    step: float = 0.03,
    edge_step: float = 0.5,
    snap: float = math.radians(10.0),
    reach: float | None = None,
    mu_schedule: tuple[float, ...] = (1e2, 1e4),
    max_iter: int = 200,
    max_rounds: int = 3,
    ftol: float = 1e-5,
    gtol: float = 1e-5,
    tol: float | None = None,
    min_turn_radius: float | None = None,
    turn_margin: float = 0.03,
    max_curvature_rate: float | None = None,
) -> FootprintFit:
    """Shorten ``seed`` for ``footprint`` (heading the tangent, turning in place from ``start_yaw``
    at the start and to ``goal_yaw`` at the goal), keeping the swept area off the obstacles; certified.

    Parameters
    ----------
    seed : PathSpline
        The curve to shorten (e.g. ``pose_search(...).curve()``); its ends are kept.
    checker : CollisionChecker
        Its clearance is what every footprint point keeps.
    footprint : Footprint or its vertices (robot frame, metres)
    start_yaw, goal_yaw : float, radians, optional
        As :func:`~splinepath.verify.footprint.certify_footprint` (and the end tangents: see the
        module's notes).
    margin : float, metres
        The clearance beyond ``checker.clearance`` the penalty aims for (doubled on each retry).
    spacing : float, metres, optional
        The knots' spacing along the seed (default: the footprint's inscribed radius, at least
        ``5 * step``).
    step : float, metres
        Samples of the objective about this far apart along the curve (halved on each retry).
    edge_step : float, metres
        Points of the footprint's outline at most this far apart (its vertices always).
    snap : float, radians
        An end tangent is clamped to the yaw itself when the seed's heading is within this of it.
    reach : float, metres, optional
        How far each knot may move from its start (default: the footprint's radius).
    mu_schedule : tuple of float
        The penalty's weights of the continuation, scale-free (divided by the domain's diagonal).
    max_iter : int
        L-BFGS-B iterations per weight.
    max_rounds : int
        Certified fits at most (1: the fit and no retry).
    ftol, gtol : float
        L-BFGS-B's stopping tolerances (relative decrease of the objective, projected gradient).
    tol : float, metres, optional
        The bracket the certificates aim at on the minimum clearance (see
        :func:`~splinepath.verify.footprint.certify_footprint`); default: half the margin, at
        least the certificate's own default. A fitted curve runs along the walls it is pulled to,
        its near-minimal stretches long: a bracket as tight as the certificate's default
        (1e-4 of the domain's diagonal) cost 5 x its time in the aisle. The proof is the same:
        CERTIFIED only when every interval keeps the clearance; ``min_clearance_lower`` is a
        proven bound, within ``tol`` of the smallest clearance seen.
    min_turn_radius : float, metres, optional
        A car's tightest turn: the objective also penalizes curvature above ``1 / (R (1 +
        turn_margin))`` at its samples, and a fitted curve is kept only when
        :func:`~splinepath.verify.curvature.certify_curvature` proves ``|kappa| <= 1 / R`` on the
        whole of it, as well as its swept area. (A C2 curve through the samples of a path of arcs
        and segments overshoots the arcs' curvature by about a quarter where the curvature jumps,
        at any knot spacing: the fit is what brings it under the radius.)
    turn_margin : float
        The curvature penalty's aim below ``1 / R``, a fraction (the rate penalty's too).
    max_curvature_rate : float, 1/metres^2, optional
        A steering rate limit ``sigma``: the objective also penalizes ``|d kappa / ds|`` above
        ``sigma (1 - turn_margin)`` at its samples, and a fitted curve is kept only when
        :func:`~splinepath.verify.curvature.certify_curvature_rate` proves ``sigma`` on the whole of it.

    Returns
    -------
    FootprintFit
        Never a curve whose certificate is not its own; never longer than the seed when the seed
        certifies.
    """
    t_start = time.perf_counter()
    fp = Footprint.parse(footprint)
    if not isinstance(seed, PathSpline):
        raise SettingsError(f"the seed must be a PathSpline, got {type(seed).__name__}")
    checks: tuple[tuple[str, float | None, bool], ...] = (
        ("margin", margin, True), ("step", step, False), ("edge_step", edge_step, False), ("spacing", spacing, False),
        ("reach", reach, False), ("snap", snap, True), ("tol", tol, False))
    for name, value, zero_ok in checks:
        if value is None:
            continue
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not (number and math.isfinite(value) and (value >= 0.0 if zero_ok else value > 0.0)):
            raise SettingsError(f"{name} must be a finite number {'>= 0' if zero_ok else '> 0'}, got {value!r}")
    if int(max_rounds) < 1:
        raise SettingsError(f"max_rounds must be at least 1, got {max_rounds!r}")
    for name, value in (("min_turn_radius", min_turn_radius), ("turn_margin", turn_margin),
                        ("max_curvature_rate", max_curvature_rate)):
        if value is not None and not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
            raise SettingsError(f"{name} must be a finite number >= 0, got {value!r}")
    radius = float(min_turn_radius or 0.0)
    rate = float(max_curvature_rate or 0.0)

    def steers(curve: PathSpline) -> bool:
        """The turn radius and the rate limit (those asked for) proven on ``curve``."""
        return ((radius == 0.0 or certify_curvature(curve, radius).met)
                and (rate == 0.0 or certify_curvature_rate(curve, rate)[0] is CurvatureStatus.MET))
    seed_length = float(seed.length())
    if not seed_length > 0.0:
        raise SettingsError("the seed has no length: there is nothing to fit")
    spacing = max(fp.inscribed_radius, 5.0 * step) if spacing is None else float(spacing)
    reach = fp.radius if reach is None else float(reach)
    if tol is None:
        tol = max(1e-4 * checker.diagonal, 0.5 * float(margin))
    tangents_given = (_end_tangent(seed, 0.0, start_yaw, snap), _end_tangent(seed, seed.duration, goal_yaw, snap))
    clamped = (tangents_given[0] is not None, tangents_given[1] is not None)
    tangents = np.asarray([v for v in tangents_given if v is not None], dtype=float).reshape(-1, 2)
    corners = checker.corners()
    tree = None
    if corners.shape[0]:
        from scipy.spatial import cKDTree

        tree = cKDTree(corners)
    outline = _outline_points(fp, edge_step)
    from scipy.optimize import minimize

    from .fit import _scipy_blas

    fit_s = certify_s = 0.0
    nfev = rounds = 0
    best: tuple[PathSpline, FootprintCertificate, float, float] | None = None  # curve, cert, length, margin
    target_margin, sample_step = float(margin), float(step)

    def build(k: FloatArray, t: FloatArray) -> PathSpline:
        return PathSpline(k, t, start_tangent=tangents_given[0], end_tangent=tangents_given[1])

    def judge(knots: FloatArray, m: float) -> None:
        nonlocal certify_s, rounds, best
        try:
            curve = build(knots, chord_parameters(knots))
        except ValueError:  # two knots met: no curve to judge
            return
        t0 = time.perf_counter()
        cert = certify_footprint(curve, checker, fp, start_yaw=start_yaw, goal_yaw=goal_yaw, tol=tol)
        turns = not cert.collision_free or steers(curve)
        certify_s += time.perf_counter() - t0
        rounds += 1
        length = float(curve.length())
        if cert.collision_free and turns and (best is None or length < best[2]):
            best = (curve, cert, length, m)

    def descend(knots: FloatArray, mus: tuple[float, ...], centre: FloatArray) -> FloatArray:
        """L-BFGS-B from ``knots``, each inner knot within ``reach`` of ``centre``'s, at each weight."""
        nonlocal nfev
        bounds = list(zip((centre[1:-1] - reach).ravel(), (centre[1:-1] + reach).ravel()))
        with _scipy_blas().limit(limits=1, user_api="blas"):
            for mu in mus:
                t = chord_parameters(knots)
                per_piece = max(2, int(math.ceil(float(np.diff(t).max()) / sample_step)))
                obj = _FootprintObjective(knots, t, checker, fp, samples=sample_parameters(t, per_piece),
                                          tangents=tangents, clamped=clamped, outline=outline, corners=corners,
                                          corner_tree=tree, target=checker.clearance + target_margin,
                                          mu=mu / checker.diagonal,
                                          radius=radius * (1.0 + float(turn_margin)) if radius else 0.0,
                                          rate=rate * (1.0 - float(turn_margin)) if rate else 0.0)
                res = minimize(obj, knots[1:-1].ravel(), jac=True, method="L-BFGS-B", bounds=bounds,
                               options={"maxiter": int(max_iter), "ftol": ftol, "gtol": gtol})
                knots = obj.knots(res.x)
                nfev += obj.nfev
        return knots

    first = _resampled_knots(seed, spacing)
    knots = first
    for attempt in range(int(max_rounds)):
        t0 = time.perf_counter()
        knots = descend(knots, mu_schedule if attempt == 0 else mu_schedule[-1:], first)
        fit_s += time.perf_counter() - t0
        judge(knots, target_margin)
        if best is not None:
            break
        # not certified: a wider margin, denser samples along the curve and the outline
        target_margin *= 2.0
        sample_step *= 0.5
        outline = _outline_points(fp, edge_step * 0.5 ** (attempt + 1))
    if best is None:  # blend toward the start's knots
        for alpha in (0.5, 0.0):
            blend = first + alpha * (knots - first)
            judge(blend, math.nan)
            if best is not None:
                break
    if best is not None and best[2] <= seed_length:
        curve, cert, length, m = best
        return FootprintFit(curve, cert, FitOutcome.FITTED, seed_length, length, m, rounds, nfev, fit_s,
                            certify_s, time.perf_counter() - t_start)
    t0 = time.perf_counter()
    cert = certify_footprint(seed, checker, fp, start_yaw=start_yaw, goal_yaw=goal_yaw, tol=tol)
    certify_s += time.perf_counter() - t0
    seed_turns = not cert.collision_free or steers(seed)
    if best is not None and not (cert.collision_free and seed_turns):  # a fitted curve, longer but certified
        curve, c_best, length, m = best
        return FootprintFit(curve, c_best, FitOutcome.FITTED, seed_length, length, m, rounds, nfev, fit_s,
                            certify_s, time.perf_counter() - t_start)
    outcome = FitOutcome.SEED if cert.collision_free else FitOutcome.UNCERTIFIED
    return FootprintFit(seed, cert, outcome, seed_length, seed_length, math.nan, rounds, nfev, fit_s, certify_s,
                        time.perf_counter() - t_start)
