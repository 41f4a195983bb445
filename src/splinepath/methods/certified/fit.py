"""Certified smoothing: the shortest C2 cubic spline that keeps the clearance.

The knots of a natural cubic spline are optimized by L-BFGS with analytic
gradients. For a fixed parameterization ``t`` of the knots the spline and
its first two derivatives are linear in them, ``S = B @ K`` (likewise
``S'``, ``S''``) with basis matrices sampled once per fit, so the objective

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
goes to :func:`~splinepath.certificate.certify`. It is accepted when it is
certified with a quarter of the margin to spare; otherwise the fit repeats
with extra samples where the curve passes obstacle corners (and, from the
second retry on, a doubled margin).

With the exact front-end's path, none of this usually runs for the length objective:
:func:`rounded_start` builds the spline through that path a margin off the
obstacles with its bends rounded at the turn radius
(:mod:`splinepath.rounding`), and when the same certificate accepts it, it is
the result, with no optimization.

Other objectives replace the length term (``objective`` in
:class:`~splinepath.pipeline.CertifiedSettings`); the penalties and the
certificate stay as they are, so every objective's curve is certified the
same way.

* **time** (:func:`_time_terms`): ``sum_j ds_j v_max / v_lim(kappa_j)``.
* **energy** (:func:`_energy_terms`): the drive model of
  :mod:`splinepath.motion.energy` on the time-optimal profile, made smooth.
  From rest to rest the net work at the wheels is ``m g C_rr L``; what the
  drives must supply beyond it is the braking work ``B`` (where the profile
  decelerates harder than rolling resistance does, the brakes take kinetic
  energy; the drives had paid for it), so the battery gives
  ``E = m g C_rr L / eta + (1 / eta - r) B`` with ``r = eta`` under
  regeneration, 0 without. The surrogate takes for the profile the speed
  cap itself, ``x_j = v_lim(kappa_j)^2`` at the fit's samples with
  ``v_lim`` a smooth minimum (a 32-norm of the inverse speeds; the time
  surrogate's 8-norm lowers the speed so gradually that the fit learned to
  brake "within rolling resistance" in a way the real, sharp cap does not),
  and from rest at the start to rest at the goal:
  ``B ~ sum_i smax(0, -(m/2)(x_i - x_{i-1}) - m g C_rr ds_i)`` with
  ``smax(0, y) = (y + sqrt(y^2 + delta^2)) / 2`` and ``delta`` a tenth of
  the rolling work between two samples. What it leaves out: ``a_max`` (the
  cap's profile brakes as late as the cap asks; with ``a_max`` the real one
  brakes earlier and rolling resistance takes a fraction ``g C_rr / a_max``
  more of it) and stretches too short to reach the cap again between two
  bends. How well it tracks: on the energy-optimal curves of the six
  bundled scenarios and nine generated worlds at TurtleBot3 limits (no
  ``a_max``), within 0.59 % of the exact energy of the result's profile
  (median 0.29 %; ``benchmarks/objectives.py``). It saturates in a tight
  turn (a robot nearly stopped there saves almost nothing by widening it a
  little), so :func:`~splinepath.pipeline.plan` starts the energy fit from
  the time objective's curve.
* **weighted**: time + ``lambda`` energy (s/J), both surrogates, in the
  fit's units (metres: the time surrogate is time x ``v_max``, so the
  energy counts ``lambda v_max`` per joule).
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ...verify.certificate import Certificate, certify
from ...world.collision import CollisionChecker
from ..._jit import jit, jit_inline
from .rounding import RoundedPath, rounded_or_faults, bends, rounded_knots
from ...curves.spline import PathSpline, chord_parameters
from ...curves.spline import basis_matrix as spline_basis
from ...curves.arcs import Arc, ArcPath

FloatArray = NDArray[np.float64]


def sample_parameters(t: FloatArray, per_piece: int) -> FloatArray:
    """``per_piece`` equal steps on each piece of breakpoints ``t``, ends included."""
    h = np.diff(t)
    frac = np.arange(per_piece) / per_piece
    s = (t[:-1, None] + h[:, None] * frac[None, :]).ravel()
    return np.append(s, t[-1])


@dataclass(frozen=True)
class SmoothingResult:
    """Outcome of :func:`smooth_certified`.

    Attributes
    ----------
    spline : PathSpline
        The final curve (its own breakpoints).
    certificate : Certificate
    margin : float, metres
        Margin over the clearance the last fit aimed for.
    n_rounds : int
        Fits run (continuation steps times margin retries).
    nfev : int
        Objective evaluations.
    history : ndarray
        Objective value after each fit.
    """

    spline: PathSpline
    certificate: Certificate
    margin: float
    n_rounds: int
    nfev: int
    history: FloatArray


@jit
def _fit_terms(
    s: FloatArray, d1: FloatArray, d2: FloatArray, mu: float, radius: float, with_length: bool = True
) -> tuple[float, FloatArray, FloatArray, FloatArray]:
    """Length and curvature terms of the fit's objective and their gradients.

    ``F = sum_j |s_{j+1} - s_j|`` (length of the sampled polyline; left out
    without ``with_length``, when another term stands in for it)
    ``+ mu sum (r max(0, r |kappa_j| - 1))^2`` (curvature above ``1 / r``,
    with ``kappa = (x' y'' - y' x'') / |s'|^3``; skipped when ``r = 0``).

    Returns
    -------
    f, dF/ds, dF/ds', dF/ds'' : float and three arrays of shape (N, 2)
    """
    n = s.shape[0]
    f = 0.0
    g0 = np.zeros((n, 2))
    for j in range(n - 1 if with_length else 0):
        dx = s[j + 1, 0] - s[j, 0]
        dy = s[j + 1, 1] - s[j, 1]
        seg = max(math.hypot(dx, dy), 1e-300)
        f += seg
        g0[j, 0] -= dx / seg
        g0[j, 1] -= dy / seg
        g0[j + 1, 0] += dx / seg
        g0[j + 1, 1] += dy / seg
    g1 = np.zeros((n, 2))
    g2 = np.zeros((n, 2))
    if radius > 0.0:
        for j in range(n):
            xp, yp = d1[j, 0], d1[j, 1]
            xpp, ypp = d2[j, 0], d2[j, 1]
            q = max(xp * xp + yp * yp, 1e-300)
            q15 = q**1.5
            c = xp * ypp - yp * xpp
            kappa = c / q15
            v = (abs(kappa) * radius - 1.0) * radius
            if v <= 0.0:
                continue
            f += mu * v * v
            dk = 2.0 * mu * v * radius * radius * (1.0 if kappa > 0.0 else -1.0)
            q25 = q15 * q
            g1[j, 0] = dk * (ypp / q15 - 3.0 * c * xp / q25)
            g1[j, 1] = dk * (-xpp / q15 - 3.0 * c * yp / q25)
            g2[j, 0] = dk * (-yp / q15)
            g2[j, 1] = dk * (xp / q15)
    return f, g0, g1, g2


@jit_inline
def _add_curvature_gradient(
    g1: FloatArray, g2: FloatArray, j: int, dk: float, d1: FloatArray, d2: FloatArray
) -> None:
    """Add ``dk`` (d f / d kappa at sample ``j``) times d kappa / d s' and d kappa / d s''
    (``kappa = (x' y'' - y' x'') / |s'|^3``) to the gradients ``g1``, ``g2``."""
    xp, yp = d1[j, 0], d1[j, 1]
    xpp, ypp = d2[j, 0], d2[j, 1]
    q = max(xp * xp + yp * yp, 1e-300)
    q15 = q**1.5
    c = xp * ypp - yp * xpp
    q25 = q15 * q
    g1[j, 0] += dk * (ypp / q15 - 3.0 * c * xp / q25)
    g1[j, 1] += dk * (-xpp / q15 - 3.0 * c * yp / q25)
    g2[j, 0] += dk * (-yp / q15)
    g2[j, 1] += dk * (xp / q15)


@jit
def _time_terms(
    s: FloatArray, d1: FloatArray, d2: FloatArray, v_max: float, a_lat: float, omega: float, eps: float
) -> tuple[float, FloatArray, FloatArray, FloatArray]:
    """A smooth surrogate of the driving time, times ``v_max`` (metres, like the length):
    ``sum_j |s_{j+1} - s_j| v_max W_j`` with ``W = 1 / v_lim(kappa)`` the inverse of the
    speed the curvature allows, ``v_lim = min(v_max, sqrt(a_lat / |kappa|), omega / |kappa|)``,
    taken as a smooth maximum (an 8-norm) of ``1 / v_max``, ``sqrt(|kappa| / a_lat)`` and
    ``|kappa| / omega`` (a limit <= 0 is left out). On straight stretches it is the length.

    Returns
    -------
    f, dF/ds, dF/ds', dF/ds'' : float and three arrays of shape (N, 2)
    """
    n = s.shape[0]
    p = 8.0
    g0 = np.zeros((n, 2))
    g1 = np.zeros((n, 2))
    g2 = np.zeros((n, 2))
    f = 0.0
    for j in range(n - 1):
        xp, yp = d1[j, 0], d1[j, 1]
        xpp, ypp = d2[j, 0], d2[j, 1]
        q = max(xp * xp + yp * yp, 1e-300)
        q15 = q**1.5
        c = xp * ypp - yp * xpp
        kappa = c / q15
        k = math.sqrt(kappa * kappa + eps * eps)
        u0 = 1.0 / v_max
        acc = u0**p
        dacc = 0.0  # d(acc)/dk
        if a_lat > 0.0:
            u1 = math.sqrt(k / a_lat)
            acc += u1**p
            dacc += p * u1 ** (p - 1.0) * 0.5 / math.sqrt(k * a_lat)
        if omega > 0.0:
            u2 = k / omega
            acc += u2**p
            dacc += p * u2 ** (p - 1.0) / omega
        w = acc ** (1.0 / p)
        dw_dk = w ** (1.0 - p) / p * dacc
        dx = s[j + 1, 0] - s[j, 0]
        dy = s[j + 1, 1] - s[j, 1]
        seg = max(math.hypot(dx, dy), 1e-300)
        scale = v_max * w
        f += seg * scale
        g0[j, 0] -= scale * dx / seg
        g0[j, 1] -= scale * dy / seg
        g0[j + 1, 0] += scale * dx / seg
        g0[j + 1, 1] += scale * dy / seg
        _add_curvature_gradient(g1, g2, j, seg * v_max * dw_dk * kappa / k, d1, d2)
    return f, g0, g1, g2


@jit
def _energy_terms(
    s: FloatArray, d1: FloatArray, d2: FloatArray, v_max: float, a_lat: float, omega: float, eps: float,
    mass: float, rolling_g: float, efficiency: float, recovery: float, soft: float, p: float,
) -> tuple[float, FloatArray, FloatArray, FloatArray]:
    """A smooth surrogate of the drive energy of the time-optimal profile, joules (the module's
    docstring derives it): ``(m g C_rr / eta) L + (1 / eta - recovery) B``, with ``B`` the braking
    work of the speed cap's profile ``x_j = v_lim(kappa_j)^2`` (``1 / v_lim`` the ``p``-norm of
    ``1 / v_max``, ``sqrt(|kappa| / a_lat)``, ``|kappa| / omega``; a limit <= 0 is left out) from rest to rest: ``sum smax(0, -(m / 2) dx - m g C_rr ds)`` over the intervals
    between samples, and the jumps from rest at the start and to rest at the goal, with
    ``smax(0, y) = (y + sqrt(y^2 + soft^2)) / 2``. ``rolling_g = g C_rr``; ``recovery`` is ``eta``
    with regeneration, 0 without.

    Returns
    -------
    f, dF/ds, dF/ds', dF/ds'' : float and three arrays of shape (N, 2)
    """
    n = s.shape[0]
    g0 = np.zeros((n, 2))
    g1 = np.zeros((n, 2))
    g2 = np.zeros((n, 2))
    x = np.zeros(n)
    dx_dkappa = np.zeros(n)
    for j in range(n):
        xp, yp = d1[j, 0], d1[j, 1]
        xpp, ypp = d2[j, 0], d2[j, 1]
        q = max(xp * xp + yp * yp, 1e-300)
        kappa = (xp * ypp - yp * xpp) / q**1.5
        k = math.sqrt(kappa * kappa + eps * eps)
        # w = (u0^p + u1^p + u2^p)^(1/p), scaled by the largest term (p is large)
        u0 = 1.0 / v_max
        u1 = math.sqrt(k / a_lat) if a_lat > 0.0 else 0.0
        u2 = k / omega if omega > 0.0 else 0.0
        top = max(u0, u1, u2)
        r0, r1, r2 = u0 / top, u1 / top, u2 / top
        w = top * (r0**p + r1**p + r2**p) ** (1.0 / p)
        # dw/du_i = (u_i / w)^(p - 1); du1/dk = u1 / (2 k), du2/dk = 1 / omega
        dw_dk = 0.0
        if a_lat > 0.0:
            dw_dk += (u1 / w) ** (p - 1.0) * 0.5 * u1 / k
        if omega > 0.0:
            dw_dk += (u2 / w) ** (p - 1.0) / omega
        x[j] = 1.0 / (w * w)
        dx_dkappa[j] = -2.0 / (w * w * w) * dw_dk * kappa / k
    c_len = mass * rolling_g / efficiency
    c_brake = 1.0 / efficiency - recovery
    half_m = 0.5 * mass
    # interval i runs from x[i - 1] to x[i] (x[-1] = 0: rest at the start, x[n] = 0: rest at the goal)
    f = 0.0
    dfdx = np.zeros(n)
    for i in range(n + 1):
        x0 = x[i - 1] if i > 0 else 0.0
        x1 = x[i] if i < n else 0.0
        ds = 0.0
        dx = 0.0
        dy = 0.0
        if 0 < i < n:
            dx = s[i, 0] - s[i - 1, 0]
            dy = s[i, 1] - s[i - 1, 1]
            ds = max(math.hypot(dx, dy), 1e-300)
        y = -half_m * (x1 - x0) - mass * rolling_g * ds
        r = math.sqrt(y * y + soft * soft)
        f += c_len * ds + c_brake * 0.5 * (y + r)
        sigma = c_brake * 0.5 * (1.0 + y / r)  # d f / d y
        if i > 0:
            dfdx[i - 1] += sigma * half_m
        if i < n:
            dfdx[i] -= sigma * half_m
        if 0 < i < n:
            dseg = c_len - sigma * mass * rolling_g
            g0[i - 1, 0] -= dseg * dx / ds
            g0[i - 1, 1] -= dseg * dy / ds
            g0[i, 0] += dseg * dx / ds
            g0[i, 1] += dseg * dy / ds
    for j in range(n):
        _add_curvature_gradient(g1, g2, j, dfdx[j] * dx_dkappa[j], d1, d2)
    return f, g0, g1, g2


@dataclass(frozen=True)
class EnergyTerm:
    """The energy surrogate's part of the fit's objective (:func:`_energy_terms`).

    Attributes
    ----------
    v_max, a_lat_max, omega_max : float
        The limits of the speed cap (m/s, m/s^2, rad/s; 0 leaves the last two out).
    mass, rolling_resistance, efficiency, regeneration :
        The drive (:class:`~splinepath.motion.energy.DriveModel`).
    weight : float
        What a joule counts in the fit's objective (metres per joule).
    """

    v_max: float
    a_lat_max: float
    omega_max: float
    mass: float
    rolling_resistance: float
    efficiency: float
    regeneration: bool
    weight: float

    #: exponent of the smooth minimum of the speed limits (the time surrogate's is 8)
    sharpness: float = 32.0

    def soft(self, spacing: float) -> float:
        """Smoothing of the braking's soft max, joules, for samples ``spacing`` metres apart: a tenth
        of the rolling work over that spacing, plus 1e-6 of the kinetic energy at ``v_max``."""
        from ...motion.energy import G

        return 0.1 * self.mass * G * self.rolling_resistance * spacing + 1e-6 * 0.5 * self.mass * self.v_max**2

    def terms(
        self, s: FloatArray, d1: FloatArray, d2: FloatArray, eps: float, spacing: float
    ) -> tuple[float, FloatArray, FloatArray, FloatArray]:
        """The surrogate in joules and its gradients (unweighted), for samples about ``spacing`` apart."""
        from ...motion.energy import G

        return _energy_terms(s, d1, d2, self.v_max, self.a_lat_max, self.omega_max, eps, self.mass,
                             G * self.rolling_resistance, self.efficiency,
                             self.efficiency if self.regeneration else 0.0, self.soft(spacing), self.sharpness)


def surrogate_value(
    spline: PathSpline,
    *,
    per_piece: int,
    eps_kappa: float,
    time_limits: tuple[float, float, float] | None = None,
    energy: EnergyTerm | None = None,
) -> float:
    """The fit's objective on ``spline`` without its penalties: the time surrogate (or the
    length without one) plus ``energy.weight`` times the energy surrogate, sampled as the fit
    samples (``per_piece`` a piece)."""
    u = sample_parameters(np.asarray(spline.breakpoints), per_piece)
    s, d1, d2 = spline(u), spline(u, 1), spline(u, 2)
    if time_limits is not None:
        f = _time_terms(s, d1, d2, *time_limits, eps_kappa)[0]
    elif energy is None:
        f = float(np.hypot(*np.diff(s, axis=0).T).sum())
    else:
        f = 0.0
    if energy is not None and energy.weight != 0.0:
        spacing = float(np.hypot(*np.diff(s, axis=0).T).sum()) / max(u.size - 1, 1)
        f += energy.weight * energy.terms(s, d1, d2, eps_kappa, spacing)[0]
    return float(f)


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


class _Fit:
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
    ) -> None:
        self.time_limits = time_limits
        self.energy = energy
        self.eps_kappa = 1e-6 / checker.diagonal
        self.start = knots[0]
        self.goal = knots[-1]
        self.n = samples.size
        self.n_knots = knots.shape[0]
        self.radius = float(min_turn_radius)
        # Positions, first and second derivatives at the samples are all
        # linear in the knots (and the clamped end tangents): one stacked basis answers the three.
        clamped = (start_tangent is not None, end_tangent is not None)
        self.tangents = np.asarray(
            [v for v in (start_tangent, end_tangent) if v is not None], dtype=float
        ).reshape(-1, 2)
        self.basis = np.vstack([spline_basis(t, samples, order=k, clamped=clamped) for k in (0, 1, 2)])
        self.basis_t = np.ascontiguousarray(self.basis[:, : self.n_knots].T)
        self.checker = checker
        self.target = target
        # the samples' mean spacing on the seed curve: the energy surrogate's smoothing scale
        self.spacing = 0.0
        if energy is not None:
            seed = self.basis[: self.n] @ np.vstack([knots, self.tangents])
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
        f, g0, g1, g2 = _fit_terms(sd[:n], sd[n : 2 * n], sd[2 * n :], self.mu, self.radius, not timed)
        if self.time_limits is not None:
            ft, h0, h1, h2 = _time_terms(sd[:n], sd[n : 2 * n], sd[2 * n :], *self.time_limits, self.eps_kappa)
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
        gk = self.basis_t @ np.vstack([g0, g1, g2])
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


def _timed_certify(
    spline: PathSpline, checker: CollisionChecker, timings: dict[str, float] | None, initial_splits: int = 32
) -> Certificate:
    t0 = time.perf_counter()
    cert = certify(spline, checker, initial_splits=initial_splits)
    if timings is not None:
        timings["verify"] = timings.get("verify", 0.0) + time.perf_counter() - t0
    return cert


def smooth_certified(
    polyline: FloatArray,
    checker: CollisionChecker,
    *,
    spacing: float,
    corner_offset: float,
    margin: float,
    per_piece: int = 32,
    mu_schedule: tuple[float, ...] = (1e3, 1e6),
    max_iter: int = 150,
    max_retries: int = 6,
    min_turn_radius: float = 0.0,
    timings: dict[str, float] | None = None,
    start_tangent: FloatArray | None = None,
    end_tangent: FloatArray | None = None,
    time_limits: tuple[float, float, float] | None = None,
    energy: EnergyTerm | None = None,
    seed_knots: FloatArray | None = None,
    tangent: ArcPath | None = None,
    seed_margin: float | None = None,
    start_margin: float | None = None,
    curvature_strict: bool = False,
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
    timings : dict, optional
        Receives the seconds spent certifying under ``"verify"``.
    time_limits : (v_max, a_lat_max, omega_max), optional
        Minimize a smooth surrogate of the driving time under these limits
        (:func:`_time_terms`; 0 leaves a limit out) instead of the length.
    energy : EnergyTerm, optional
        Add ``energy.weight`` times the smooth surrogate of the drive energy
        (:func:`_energy_terms`, joules) to the objective, instead of the length;
        with ``time_limits`` too, the fit minimizes time + weight x energy.
    seed_knots : ndarray, shape (U, 2), optional
        Start from these knots (e.g. another objective's result, whose ends
        are the polyline's) instead of knots seeded from ``polyline``.
    start_tangent, end_tangent : ndarray, shape (2,), optional
        Clamp the curve's first derivative at the start (end) to it: a heading
        (:func:`splinepath.spline.heading_tangent`); natural ends otherwise.

    tangent : ArcPath, optional
        The exact path the polyline was seeded from (the ``"visibility"`` front-end).
    seed_margin : float, metres, optional
        The margin the front-end's seed kept (default ``margin``).
    start_margin : float, metres, optional
        The margin the rounded start keeps, at most (default: the smaller of
        ``margin`` and ``seed_margin``).
    curvature_strict : bool
        The turn radius is to be proven: the rounded start must keep it everywhere.

    Returns
    -------
    SmoothingResult
    """
    rescue: SmoothingResult | None = None
    if (tangent is not None and time_limits is None and energy is None and seed_knots is None
            and start_tangent is None and end_tangent is None):
        m0 = margin if seed_margin is None or not seed_margin > 0 else min(seed_margin, margin)
        if start_margin is not None and start_margin > 0:
            m0 = min(m0, start_margin)
        rescue, full = rounded_start(tangent, checker, margin=m0, spacing=spacing, min_turn_radius=min_turn_radius,
                                     timings=timings)
        if rescue is not None and full:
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
    options = {"maxiter": max_iter, "gtol": 1e-8, "ftol": 1e-11}

    # Each knot stays in a box about its seed position: the shortest curve lies close to
    # the seed polyline (a margin off the optimal path), and a penalty deep inside an
    # obstacle (a start on a corner) must not fling knots across the world.
    reach = max(0.02 * checker.diagonal, 2.0 * min_turn_radius, 10.0 * margin)
    seed_inner = knots[1:-1].ravel()
    box = list(zip(seed_inner - reach, seed_inner + reach))

    def fit_once(t: FloatArray, samples: FloatArray, mu: float) -> None:
        nonlocal knots, nfev, rounds
        fit = _Fit(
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
        )
        from scipy.optimize import minimize  # 0.3 s to import: only when a fit runs

        res = minimize(fit, knots[1:-1].ravel(), jac=True, method="L-BFGS-B", options=options, bounds=box)
        knots = fit.knots(res.x)
        nfev += fit.nfev
        rounds += 1
        history.append(float(res.fun))

    for mu in mu_schedule:
        t = chord_parameters(knots)
        fit_once(t, sample_parameters(t, per_piece), mu)
    spline = PathSpline(knots, t, start_tangent=start_tangent, end_tangent=end_tangent)
    cert = _timed_certify(spline, checker, timings)
    base = sample_parameters(t, per_piece)
    extra = np.zeros(0)
    def accepted(c: Certificate) -> bool:
        # Certified, and not merely grazing: a quarter of the margin is kept,
        # so that the curve also passes chord-based checks of its samples.
        return c.collision_free and c.min_clearance_lower - checker.clearance >= 0.25 * margin

    for attempt in range(max_retries):
        if accepted(cert):
            break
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
        cert = _timed_certify(spline, checker, timings)
    if rescue is not None:
        # The rounded start certified only with some bends turning tighter than the radius: the
        # fit's curve (which keeps to it better) is kept when it is certified and, unless the
        # radius is to be proven, no more than 0.4 % longer.
        if not cert.collision_free or (not curvature_strict and spline.length() > 1.004 * rescue.spline.length()):
            return dataclasses.replace(rescue, n_rounds=rounds, nfev=nfev)
    return SmoothingResult(
        spline=spline,
        certificate=cert,
        margin=target_margin,
        n_rounds=rounds,
        nfev=nfev,
        history=np.asarray(history),
    )


def _spare_width(arcs: list[Arc], checker: CollisionChecker, reach: float, steps: int = 12) -> FloatArray:
    """Free room beyond the clearance at each bend: how far, up to ``reach``, a segment from the
    bend's apex along its outward normal stays valid (bisection to ``reach / 2^steps``); ``inf``
    when the whole reach is free."""
    if not arcs:
        return np.zeros(0)
    mid = np.array([a.start + 0.5 * a.sweep for a in arcs])
    u = np.column_stack([np.cos(mid), np.sin(mid)])
    apex = np.array([a.center for a in arcs], dtype=float) + np.array([a.radius for a in arcs])[:, None] * u
    far = checker.segments_valid(apex, apex + reach * u)
    lo = np.zeros(len(arcs))
    hi = np.full(len(arcs), reach)
    open_ = np.flatnonzero(~far)
    for _ in range(steps if open_.size else 0):
        half = 0.5 * (lo[open_] + hi[open_])
        ok = checker.segments_valid(apex[open_], apex[open_] + half[:, None] * u[open_])
        lo[open_] = np.where(ok, half, lo[open_])
        hi[open_] = np.where(ok, hi[open_], half)
    out: FloatArray = np.where(far, np.inf, lo)
    return out


#: The rounded start turns its bends at this many times the turn radius: a C2 spline through a
#: line-arc junction overshoots the arc's curvature by about 14 %.
ROUNDING_OVERSHOOT = 1.15


def rounded_start(
    tangent: ArcPath,
    checker: CollisionChecker,
    *,
    margin: float,
    spacing: float,
    min_turn_radius: float = 0.0,
    timings: dict[str, float] | None = None,
    tries: int = 10,
) -> tuple[SmoothingResult | None, bool]:
    """The spline through the exact path a margin off the obstacles, bends rounded
    (:mod:`splinepath.rounding`), when it needs no fit.

    Bends are rounded at ``ROUNDING_OVERSHOOT x min_turn_radius``; each keeps
    ``margin``, or 0.3 x the free room beside it where that is less (a slit). The spline is
    kept only when it is certified with a quarter of its margin to spare and
    its length is that of the rounded path (to 5e-4 relative). Otherwise it is
    rebuilt (``tries`` in all): where the certificate found a collision, the
    bends that shape the piece of the path nearest it (where the construction
    does not exist, the bends at fault) keep a quarter of their margin, twice
    at most, and only then turn at half their rounding radius (in a dense world
    the margin alone pushes the path into obstacles it passes within a margin
    of); where the curve is certified too close, every margin is quartered.
    Where it is certified with every bend at the radius but the spline's
    sampled curvature overshoots ``1 / min_turn_radius`` (a short segment
    between two roundings), the bends there are rounded wider by the excess.

    Returns
    -------
    result : SmoothingResult or None
        The curve (certified), or None when no try certified.
    full : bool
        Every bend was rounded at the full radius and the sampled curvature
        stays under ``1 / min_turn_radius`` (always true without a radius).
    """
    arcs = bends(tangent)
    rhos = np.full(len(arcs), ROUNDING_OVERSHOOT * float(min_turn_radius))
    ms = np.minimum(float(margin), 0.3 * _spare_width(arcs, checker, 8.0 * float(margin)))
    quartered = np.zeros(len(arcs), dtype=np.int64)

    def relax(at_fault: list[int]) -> None:
        # A bend at fault first keeps less margin (twice a quarter), and only then turns tighter:
        # in a dense world the margin alone often pushes the path into an obstacle it passes by.
        idx = np.unique(np.asarray(at_fault, dtype=np.int64))
        done = quartered[idx] >= 2
        rhos[idx[done]] *= 0.5
        ms[idx[~done]] *= 0.25
        quartered[idx[~done]] += 1

    kept: SmoothingResult | None = None  # certified, but turning tighter than the radius somewhere
    for _ in range(tries):
        built = rounded_or_faults(tangent, ms, rhos)
        if not isinstance(built, RoundedPath):
            if not built:
                return None, False
            relax(list(built))  # no such path: the bends at fault keep less margin, then turn tighter
            continue
        knots = rounded_knots(built, spacing=spacing, growth=2.0)
        if knots.shape[0] < 2:
            return None, False
        spline = PathSpline(knots)
        cert = _timed_certify(spline, checker, timings, initial_splits=2)
        if cert.collision_free and cert.min_clearance_lower - checker.clearance >= 0.25 * built.margin:
            length = spline.length()
            if length > built.length * (1.0 + 5e-4):
                return None, False
            result = SmoothingResult(spline=spline, certificate=cert, margin=built.margin, n_rounds=0, nfev=0,
                                     history=np.array([length]))
            if min_turn_radius <= 0.0:
                return result, True
            s = sample_parameters(spline.breakpoints, 16)
            excess = np.abs(spline.curvature(s)) * min_turn_radius
            at_radius = bool((rhos >= ROUNDING_OVERSHOOT * min_turn_radius).all())
            if at_radius and float(excess.max()) <= 1.0:
                return result, True
            kept = kept or result
            if not at_radius:
                return kept, False
            # Every bend at the radius, yet the spline overshoots it (a short segment between two
            # roundings): those bends are rounded wider, by the excess.
            over = np.flatnonzero(excess > 1.0)
            piece = np.searchsorted(spline.breakpoints, s[over], side="right") - 1
            for p in np.unique(piece):
                worst = over[piece == p][int(np.argmax(excess[over[piece == p]]))]
                near = list(built.near(spline(s[worst:worst + 1])[0]))
                rhos[near] *= 1.02 * float(excess[worst])
            continue
        if cert.witness is not None and arcs:
            relax(list(built.near(np.array(cert.witness[1:]))))
        else:
            ms *= 0.25
    return kept, False
