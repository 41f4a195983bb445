"""Certified smoothing: the shortest C2 cubic spline that keeps the clearance.

The knots of a natural cubic spline are optimized by L-BFGS with analytic
gradients. For a fixed parameterization ``t`` of the knots the spline and
its first two derivatives are linear in them, ``S = B @ K`` (likewise
``S'``, ``S''``) with a basis sampled once per fit (a sparse operator,
:class:`~splinepath.curves.cubic.SampleBasis`), so the objective

    F(K) = sum_j |S_{j+1} - S_j|
           + (mu / D) * sum_{j, i} max(0, target - sd_i(S_j))^2
           + (mu / D) * sum_j (r * max(0, r |kappa_j| - 1))^2

(length of a dense polyline on the curve; a quadratic penalty on the signed
distance ``sd_i`` to each obstacle near the curve and to each side of the
domain, ``target = clearance + margin``; a penalty on curvature above
``1 / r``; ``D`` the domain's diagonal, so that the fit is scale-free) and
its gradient cost one compiled kernel and two matrix products. The penalty
weight grows by continuation, re-parameterizing the knots by chord length
before each step. The final curve, with the parameters it was fitted with,
goes to :func:`~splinepath.verify.certificate.certify`. It is accepted when it is
certified with a quarter of the margin to spare; otherwise the fit repeats
with extra samples where the curve passes obstacle corners (and, from the
second retry on, a doubled margin).

With the exact front-end's path, none of this usually runs for the length objective:
:func:`~.rounding.rounded_start` builds the spline through that path a margin off
the obstacles with its bends rounded at the turn radius (:mod:`.rounding`),
and when the same certificate accepts it, it is the result, with no
optimization.

Other objectives replace the length term (:mod:`.objectives`); the penalties and
the certificate stay as they are, so every objective's curve is certified the
same way.
"""

from __future__ import annotations

import dataclasses
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...curves.arcs import ArcPath
from ...curves.spline import PathSpline, chord_parameters
from ...curves.cubic import SampleBasis
from ...verify.certificate import Certificate
from ...world.collision import CollisionChecker
from .objectives import EnergyTerm, SoftTerm, length_terms, sample_parameters, time_terms
from .rounding import SmoothingResult, certify_timed, rounded_start
from ..._types import FloatArray



@dataclass(frozen=True)
class FitSpec:
    """One fit's problem, in metres: what :func:`smooth_certified` needs beside the seed and the checker.

    Attributes
    ----------
    spacing, corner_offset : float, metres
        See :func:`initial_knots`.
    margin : float, metres
        Extra clearance the fit aims for, doubled on each retry.
    per_piece : int
        Samples per spline piece in the objective (more are added where the
        curve passes obstacle corners).
    mu_schedule : tuple of float
        Penalty weights of the continuation, scale-free: the fit minimizes
        ``L + (mu / D) * sum v^2`` with ``D`` the domain's diagonal, so a
        scenario scaled by any factor gives the same curve scaled. The knots
        are re-parameterized by chord length before each.
    max_iter : int
        L-BFGS iterations per fit.
    max_retries : int
        Certification rounds at most; each adds samples at the closest
        approaches and doubles the margin if the certificate failed.
    min_turn_radius : float, metres
        Penalize curvature above ``1 / min_turn_radius`` at the samples (0: no
        limit, the shortest curve, whose turns at corners are very tight). A
        kinematic target, not a safety constraint: the result's metrics report
        the curvature reached.
    start_tangent, end_tangent : ndarray, shape (2,), optional
        Clamp the curve's first derivative at the start (end) to it: a heading
        (:func:`splinepath.curves.spline.heading_tangent`); natural ends otherwise.
    time_limits : (v_max, a_lat_max, omega_max), optional
        Minimize a smooth surrogate of the driving time under these limits
        (:func:`~.objectives.time_terms`; 0 leaves a limit out) instead of the length.
    energy : EnergyTerm, optional
        Add ``energy.weight`` times the smooth surrogate of the drive energy
        (:func:`~.objectives.energy_terms`, joules) to the objective, instead of the
        length; with ``time_limits`` too, the fit minimizes time + weight x energy.
    seed_margin : float, metres, optional
        The margin the front-end's seed kept (default ``margin``).
    start_margin : float, metres, optional
        The margin the rounded start keeps, at most (default: the smaller of
        ``margin`` and ``seed_margin``).
    curvature_strict : bool
        The turn radius is to be proven: the rounded start must keep it everywhere.
    soft_term : SoftTerm, optional
        Add a soft term on the samples to the objective (:class:`~.objectives.SoftTerm`): the
        preferred clearance's (its shortfall integral and its length budget,
        :class:`~.objectives.PreferenceTerm`) or a costmap's (:class:`~.objectives.CostTerm`).
    reach : float, metres, optional
        How far each knot may move from its seed (default: the larger of 2 % of the diagonal,
        twice the turn radius and ten margins).
    ftol, gtol : float
        L-BFGS-B's stopping tolerances (relative decrease of the objective, projected gradient).
    """

    spacing: float
    corner_offset: float
    margin: float
    per_piece: int = 32
    mu_schedule: tuple[float, ...] = (1e3, 1e6)
    max_iter: int = 150
    max_retries: int = 6
    min_turn_radius: float = 0.0
    start_tangent: FloatArray | None = None
    end_tangent: FloatArray | None = None
    time_limits: tuple[float, float, float] | None = None
    energy: EnergyTerm | None = None
    seed_margin: float | None = None
    start_margin: float | None = None
    curvature_strict: bool = False
    soft_term: SoftTerm | None = None
    reach: float | None = None
    ftol: float = 1e-11
    gtol: float = 1e-8


_BLAS: list[tuple[int, Any]] = []


def _scipy_blas() -> Any:
    """threadpoolctl's controller of the BLAS libraries loaded, scipy.optimize's among them (found
    once, and again whenever modules were imported since, as :func:`splinepath.plan` finds its own)."""
    if not _BLAS or _BLAS[0][0] != len(sys.modules):
        from threadpoolctl import ThreadpoolController

        _BLAS[:] = [(len(sys.modules), ThreadpoolController())]
    return _BLAS[0][1]


def clearance_penalty(
    points: FloatArray, checker: CollisionChecker, *, target: float, mu: float
) -> tuple[float, FloatArray]:
    """``mu * sum max(0, target - sd)^2`` over every (point, obstacle or border side) pair, and d/dpoints.

    ``sd`` is the checker's signed distance to each obstacle and border side
    near the point (:meth:`CollisionChecker.proximity`): one term per
    obstacle, so a point between two obstacles is pushed from both.

    Returns
    -------
    f : float
    grad : ndarray, shape (N, 2)
    """
    prox = checker.proximity(points, target)
    v = target - prox.distance
    grad = np.zeros_like(points)
    if v.size:
        w = -2.0 * mu * v
        np.add.at(grad, prox.point, w[:, None] * prox.gradient)
    return float(mu * np.dot(v, v)), grad


class FitObjective:
    """Objective and gradient of one fit with a fixed parameterization and sample set."""

    def __init__(
        self,
        knots: FloatArray,
        t: FloatArray,
        checker: CollisionChecker,
        *,
        samples: FloatArray,
        target: float,
        mu: float,
        min_turn_radius: float = 0.0,
        start_tangent: FloatArray | None = None,
        end_tangent: FloatArray | None = None,
        time_limits: tuple[float, float, float] | None = None,
        energy: EnergyTerm | None = None,
        soft_term: SoftTerm | None = None,
    ) -> None:
        self.time_limits = time_limits
        self.energy = energy
        self.soft_term = soft_term
        self.eps_kappa = 1e-6 / checker.diagonal
        self.start = knots[0]
        self.goal = knots[-1]
        self.n = samples.size
        self.n_knots = knots.shape[0]
        self.radius = float(min_turn_radius)
        # Positions, first and second derivatives at the samples are all
        # linear in the knots (and the clamped end tangents): one stacked basis answers the three,
        # as a sparse operator (O(samples + knots) a product, not their product).
        clamped = (start_tangent is not None, end_tangent is not None)
        self.tangents = np.asarray(
            [v for v in (start_tangent, end_tangent) if v is not None], dtype=float
        ).reshape(-1, 2)
        self.basis = SampleBasis(t, samples, clamped=clamped)
        self.checker = checker
        self.target = target
        # the samples' mean spacing on the seed curve: the energy surrogate's smoothing scale
        self.spacing = 0.0
        if energy is not None:
            seed = (self.basis @ np.vstack([knots, self.tangents]))[: self.n]
            self.spacing = float(np.hypot(*np.diff(seed, axis=0).T).sum()) / max(self.n - 1, 1)
        self.mu = mu
        self.nfev = 0

    def knots(self, z: FloatArray) -> FloatArray:
        return np.vstack([self.start, z.reshape(-1, 2), self.goal])

    def __call__(self, z: FloatArray) -> tuple[float, FloatArray]:
        self.nfev += 1
        k = self.knots(z)
        sd = self.basis @ np.vstack([k, self.tangents])
        n = self.n
        timed = self.time_limits is not None or self.energy is not None  # a surrogate replaces the length
        f, g0, g1, g2 = length_terms(sd[:n], sd[n : 2 * n], sd[2 * n :], self.mu, self.radius, not timed)
        if self.time_limits is not None:
            ft, h0, h1, h2 = time_terms(sd[:n], sd[n : 2 * n], sd[2 * n :], *self.time_limits, self.eps_kappa)
            f += ft
            g0 += h0
            g1 += h1
            g2 += h2
        if self.energy is not None and self.energy.weight != 0.0:
            fe, e0, e1, e2 = self.energy.terms(sd[:n], sd[n : 2 * n], sd[2 * n :], self.eps_kappa, self.spacing)
            w = self.energy.weight
            f += w * fe
            g0 += w * e0
            g1 += w * e1
            g2 += w * e2
        f_pen, g_pen = clearance_penalty(sd[:n], self.checker, target=self.target, mu=self.mu)
        f += f_pen
        g0 += g_pen
        if self.soft_term is not None:
            f_soft, g_soft = self.soft_term.terms(sd[:n])
            f += f_soft
            g0 += g_soft
        gk = self.basis.rmatmul(np.vstack([g0, g1, g2]))[: self.n_knots]
        return float(f), gk[1:-1].ravel()


def close_approach_samples(
    spline: PathSpline, checker: CollisionChecker, *, within: float, n_dense: int = 20000, n_local: int = 64
) -> FloatArray:
    """Extra sample parameters where the curve passes closest to each obstacle near it.

    Sampled distance misses a corner between two samples by about
    ``h^2 / (8 d)`` (spacing ``h``, distance ``d``): near a corner the fit
    needs samples far denser than elsewhere. Wherever the curve comes within
    ``within`` of an obstacle, ``n_local`` parameters are returned around
    the closest dense sample of each such approach (+- one dense step).
    """
    s = np.linspace(0.0, spline.duration, n_dense)
    prox = checker.proximity(spline(s), within, border=False)
    if not prox.point.size:
        return np.zeros(0)
    order = np.lexsort((prox.point, prox.obstacle))
    point, owner, dist = prox.point[order], prox.obstacle[order], prox.distance[order]
    # Runs of consecutive samples near one obstacle: one approach each.
    new_run = np.r_[True, (owner[1:] != owner[:-1]) | (point[1:] != point[:-1] + 1)]
    run = np.cumsum(new_run) - 1
    key = np.lexsort((dist, run))
    first = np.r_[True, run[key][1:] != run[key][:-1]]
    best = point[key[first]]
    step = s[1] - s[0]
    local = np.linspace(-step, step, n_local)
    out: FloatArray = np.clip((s[best][:, None] + local[None, :]).ravel(), 0.0, spline.duration)
    return out


def initial_knots(
    polyline: FloatArray, *, spacing: float | FloatArray, corner_offset: float
) -> FloatArray:
    """Knots for a polyline: each bend flanked by two knots, long segments subdivided.

    Parameters
    ----------
    polyline : ndarray, shape (P, 2)
    spacing : float or ndarray of shape (P - 1,), metres
        Largest distance between consecutive knots along each segment.
    corner_offset : float, metres
        Distance of the flanking knots from each bend.
    """
    spacings = np.broadcast_to(np.asarray(spacing, dtype=float), (max(polyline.shape[0] - 1, 0),))
    pts = [polyline[0]]
    for i in range(polyline.shape[0] - 1):
        a, b = polyline[i], polyline[i + 1]
        seg = b - a
        length = float(np.hypot(*seg))
        if length == 0.0:
            continue
        off = min(corner_offset, 0.3 * length)
        inner_a = a + seg * (off / length) if i > 0 else a
        inner_b = b - seg * (off / length) if i < polyline.shape[0] - 2 else b
        span = float(np.hypot(*(inner_b - inner_a)))
        n_mid = max(int(np.ceil(span / spacings[i])), 1)
        for f in np.linspace(0.0, 1.0, n_mid + 1):
            p = inner_a + (inner_b - inner_a) * f
            if f > 0.0 or i > 0:
                pts.append(p)
        if i < polyline.shape[0] - 2:
            pts.append(b)
    out = np.asarray(pts)
    keep = np.ones(out.shape[0], dtype=bool)
    keep[1:] = np.hypot(*np.diff(out, axis=0).T) > 1e-12
    return out[keep]


def smooth_certified(
    polyline: FloatArray,
    checker: CollisionChecker,
    spec: FitSpec | None = None,
    *,
    tangent: ArcPath | None = None,
    seed_knots: FloatArray | None = None,
    **fields: Any,
) -> SmoothingResult:
    """Fit the shortest natural cubic spline near ``polyline`` that keeps the clearance.

    With the front-end's exact path (``tangent``), the spline through it a
    margin off the obstacles with its bends rounded (:func:`rounded_start`)
    is tried first, and returned without any fit when it certifies; the fit
    below runs only when it does not (nor with another objective, seed knots
    or clamped end tangents, which that start does not know).

    Parameters
    ----------
    polyline : ndarray, shape (P, 2)
        A valid polyline (e.g. a taut RRT* path); it seeds the knots.
    checker : CollisionChecker
        Its clearance is kept; the result's certificate says whether it was.
    spec : FitSpec
        The fit's problem in metres (spacing, margins, turn radius, end
        tangents, objective terms; see :class:`FitSpec`).
    tangent : ArcPath, optional
        The exact path the polyline was seeded from (an exact front-end's).
    seed_knots : ndarray, shape (U, 2), optional
        Start from these knots (e.g. another objective's result, whose ends
        are the polyline's) instead of knots seeded from ``polyline``.
    **fields
        Fields of :class:`FitSpec` instead of ``spec`` (``spacing=``, ``margin=``, ...).

    Returns
    -------
    SmoothingResult
    """
    spec = FitSpec(**fields) if spec is None else dataclasses.replace(spec, **fields)
    spacing, corner_offset, margin, per_piece = spec.spacing, spec.corner_offset, spec.margin, spec.per_piece
    mu_schedule, max_iter, max_retries, min_turn_radius = spec.mu_schedule, spec.max_iter, spec.max_retries, spec.min_turn_radius
    start_tangent, end_tangent, time_limits, energy = spec.start_tangent, spec.end_tangent, spec.time_limits, spec.energy
    seed_margin, start_margin, curvature_strict = spec.seed_margin, spec.start_margin, spec.curvature_strict
    soft_term = spec.soft_term
    verify_s = 0.0
    rescue: SmoothingResult | None = None
    timed = time_limits is not None or energy is not None
    if tangent is not None and seed_knots is None and start_tangent is None and end_tangent is None:
        # The rounded exact path: the result when it certifies (the length objective), and the
        # fallback of every objective's fit that does not certify (a passage barely wider than the
        # clearance, where the fit's C2 spline from the seed polyline overshoots into a wall).
        m0 = margin if seed_margin is None or not seed_margin > 0 else min(seed_margin, margin)
        if start_margin is not None and start_margin > 0:
            m0 = min(m0, start_margin)
        rescue, full, verify_s = rounded_start(tangent, checker, margin=m0, spacing=spacing,
                                               min_turn_radius=min_turn_radius)
        if rescue is not None and not timed and (full or (not curvature_strict and soft_term is None)):
            # Certified, for the length objective: the result. Where it certified only with some
            # bends turning tighter than the fit's radius (a regularization, no bound to prove:
            # the room beside them is tight), a fit would only trade length for a wider turn there,
            # at the cost of an optimization over the whole curve (on long paths in big worlds,
            # seconds; its curve was the longer one, when it certified at all).
            return rescue
    # A segment that runs along an obstacle (a wall's face, between two of its
    # corners) needs stiffer knots than one across open space, or the spline's
    # overshoot at its bends reaches the wall in between.
    poly = np.asarray(polyline, dtype=float)
    inner_a = 0.9 * poly[:-1] + 0.1 * poly[1:]  # its middle: the ends are bends beside corners anyway
    inner_b = 0.1 * poly[:-1] + 0.9 * poly[1:]
    grazing = checker.clearance_of_segments(inner_a, inner_b) - checker.clearance < 0.05 * checker.diagonal
    knots = initial_knots(poly, spacing=np.where(grazing, min(spacing, 0.05 * checker.diagonal), spacing),
                          corner_offset=corner_offset)
    if seed_knots is not None:  # a warm start: another fit's knots (same ends)
        knots = np.array(seed_knots, dtype=float)
    nfev = 0
    rounds = 0
    history: list[float] = []
    target_margin = margin
    options = {"maxiter": max_iter, "gtol": spec.gtol, "ftol": spec.ftol}

    # Each knot stays in a box about its seed position: the shortest curve lies close to
    # the seed polyline (a margin off the optimal path), and a penalty deep inside an
    # obstacle (a start on a corner) must not fling knots across the world.
    reach = max(0.02 * checker.diagonal, 2.0 * min_turn_radius, 10.0 * margin) if spec.reach is None else spec.reach
    seed_inner = knots[1:-1].ravel()
    box = list(zip(seed_inner - reach, seed_inner + reach))

    def fit_once(t: FloatArray, samples: FloatArray, mu: float) -> None:
        nonlocal knots, nfev, rounds
        fit = FitObjective(
            knots,
            t,
            checker,
            samples=samples,
            target=checker.clearance + target_margin,
            mu=mu / checker.diagonal,
            min_turn_radius=min_turn_radius,
            start_tangent=start_tangent,
            end_tangent=end_tangent,
            time_limits=time_limits,
            energy=energy,
            soft_term=soft_term,
        )
        from scipy.optimize import minimize  # 0.3 s to import: only when a fit runs

        # scipy brings its own BLAS, loaded by that import: plan() limited the BLAS loaded before it
        # to one thread, not this one, whose threads made L-BFGS-B's small products 15x slower.
        with _scipy_blas().limit(limits=1, user_api="blas"):
            res = minimize(fit, knots[1:-1].ravel(), jac=True, method="L-BFGS-B", options=options, bounds=box)
        knots = fit.knots(res.x)
        nfev += fit.nfev
        rounds += 1
        history.append(float(res.fun))

    for mu in mu_schedule:
        t = chord_parameters(knots)
        fit_once(t, sample_parameters(t, per_piece), mu)
    spline = PathSpline(knots, t, start_tangent=start_tangent, end_tangent=end_tangent)
    cert, dt = certify_timed(spline, checker)
    verify_s += dt
    base = sample_parameters(t, per_piece)
    extra = np.zeros(0)
    def accepted(c: Certificate) -> bool:
        # Certified, and not merely grazing: a quarter of the margin is kept,
        # so that the curve also passes chord-based checks of its samples.
        return c.collision_free and c.min_clearance_lower - checker.clearance >= 0.25 * margin

    # The best certified curve so far (the most clearance to spare): in a passage narrower than
    # 2 (clearance + margin / 4) no curve keeps a quarter of the margin, and the retries' wider
    # margins push the curve into the passage's other side; a certified curve is then the result.
    best: tuple[PathSpline, Certificate, float] | None = (spline, cert, target_margin) if cert.collision_free else None
    for attempt in range(max_retries):
        if accepted(cert):
            break
        if best is not None and not cert.collision_free:
            break  # certified before, in collision since: wider margins do not help here
        near = close_approach_samples(spline, checker, within=checker.clearance + 10.0 * target_margin)
        extra = np.concatenate([extra, near])
        if cert.witness is not None:
            w = cert.witness[0]
            half = 1e-3 * spline.duration
            extra = np.concatenate([extra, np.clip(np.linspace(w - half, w + half, 64), 0.0, t[-1])])
        if attempt > 0:
            target_margin *= 2.0
        fit_once(t, np.union1d(base, extra), mu_schedule[-1])
        spline = PathSpline(knots, t, start_tangent=start_tangent, end_tangent=end_tangent)
        cert, dt = certify_timed(spline, checker)
        verify_s += dt
        if cert.collision_free and (best is None or cert.min_clearance_lower > best[1].min_clearance_lower):
            best = (spline, cert, target_margin)
    if best is not None and not accepted(cert):
        spline, cert, target_margin = best
    if rescue is not None:
        # The rounded start certified, but the objective is not the length, a soft term joins it, or
        # the radius is to be proven where some bends turn tighter: the fit's curve is kept when it
        # is certified and, for the length objective unless the radius is to be proven, no more
        # than 0.4 % longer.
        if not cert.collision_free or (not timed and not curvature_strict
                                       and spline.length() > 1.004 * rescue.spline.length()):
            return dataclasses.replace(rescue, n_rounds=rounds, nfev=nfev, verify_s=verify_s)
    return SmoothingResult(
        spline=spline,
        certificate=cert,
        margin=target_margin,
        n_rounds=rounds,
        nfev=nfev,
        history=np.asarray(history),
        verify_s=verify_s,
    )
