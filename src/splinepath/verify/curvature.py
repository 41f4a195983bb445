"""A certificate that a piecewise-cubic curve never turns tighter than a radius.

On a cubic piece ``c(u) = (x(u), y(u))`` the curvature bound
``|kappa| <= 1 / rho`` is the polynomial inequality

    f(u) = (x'^2 + y'^2)^3 - rho^2 (x' y'' - y' x'')^2 >= 0,

of degree 12 in the piece's parameter. On an interval, ``f`` is a convex
combination of its Bernstein coefficients, so if they are all >= 0 the
bound holds on the whole interval (they must exceed 1e-12 of the terms' size,
a margin far above their rounding errors, or the interval stays open); if ``f`` is negative at a point the bound
is violated there (a witness); otherwise the interval is halved. Intervals
still open after ``max_depth`` halvings leave the bound UNDECIDED, never
called met.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.polynomial import polynomial as P
from numpy.typing import NDArray

from ..curves.spline import PathSpline
from .._types import FloatArray



class CurvatureStatus(str, enum.Enum):
    #: curvature <= 1 / radius proven on the whole curve
    MET = "met"
    #: a point of the curve turns tighter (witness)
    VIOLATED = "violated"
    #: not decided within the subdivision budget (treated as not met)
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class CurvatureCertificate:
    """Outcome of :func:`certify_curvature`.

    Attributes
    ----------
    status : CurvatureStatus
    min_turn_radius : float, metres
        The radius asked for: curvature at most ``1 / min_turn_radius``.
    max_curvature : float, 1/metres
        The largest curvature found (at the witness, or over dense samples).
    witness : tuple (s, x, y) or None
        A parameter and point turning tighter (VIOLATED only).
    n_intervals : int
    max_curvature_rate : float, 1/metres^2
        The largest ``|d kappa / ds|`` over dense samples (:func:`max_curvature_rate`): how fast
        the steering must turn per metre driven (a figure read off samples).
    rate_limit : float, 1/metres^2, optional
        A steering rate limit asked for, ``|d kappa / ds| <= rate_limit``
        (:func:`certify_curvature_rate`); None when none was.
    rate_status : CurvatureStatus, optional
        Its certificate's word (None without a limit); ``rate_witness`` a point past it.
    """

    status: CurvatureStatus
    min_turn_radius: float
    max_curvature: float
    witness: tuple[float, float, float] | None
    n_intervals: int
    max_curvature_rate: float = math.nan
    rate_limit: float | None = None
    rate_status: CurvatureStatus | None = None
    rate_witness: tuple[float, float, float] | None = None

    @property
    def met(self) -> bool:
        """The turn radius, and the rate limit when one was asked for, proven on the whole curve."""
        return self.status is CurvatureStatus.MET and self.rate_status in (None, CurvatureStatus.MET)


DEGREE = 12


def _bernstein_matrix(n: int) -> FloatArray:
    """``M`` with Bernstein coefficients on [0, 1] ``= M @`` power coefficients (lowest power first)."""
    m = np.zeros((n + 1, n + 1))
    for j in range(n + 1):
        for i in range(j + 1):
            m[j, i] = math.comb(j, i) / math.comb(n, i)
    return m


def _halving_matrices(n: int) -> tuple[FloatArray, FloatArray]:
    """de Casteljau at 1/2: the Bernstein coefficients of the left and right halves are ``L @ b`` and ``R @ b``."""
    left = np.zeros((n + 1, n + 1))
    for j in range(n + 1):
        for i in range(j + 1):
            left[j, i] = math.comb(j, i) / 2.0**j
    right = left[::-1, ::-1].copy()
    return left, right


_M = _bernstein_matrix(DEGREE)
_L, _R = _halving_matrices(DEGREE)


def max_curvature_rate(spline: Any, samples: int = 64) -> float:
    """The largest ``|d kappa / ds|`` (1/m^2) of a C2 cubic curve over ``samples`` points a piece, its
    ends included: ``(C' S - 3 C (x' x'' + y' y'')) / S^3`` with ``C = x' y'' - y' x''`` and
    ``S = x'^2 + y'^2`` (a figure read off samples, not a bound)."""
    t = np.asarray(spline.breakpoints, dtype=float)
    frac = np.linspace(0.0, 1.0, int(samples) + 1)
    u = np.unique((t[:-1, None] + np.diff(t)[:, None] * frac[None, :]).ravel())
    d1, d2, d3 = spline(u, 1), spline(u, 2), spline(u, 3)
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    rate = d1[:, 0] * d3[:, 1] - d1[:, 1] * d3[:, 0]  # C' (x'' y'' - y'' x'' vanishes)
    speed2 = np.maximum(d1[:, 0] ** 2 + d1[:, 1] ** 2, 1e-300)
    dot = d1[:, 0] * d2[:, 0] + d1[:, 1] * d2[:, 1]
    return float(np.max(np.abs(rate * speed2 - 3.0 * cross * dot) / speed2**3))


def certify_curvature(
    spline: PathSpline, min_turn_radius: float, *, max_depth: int = 30, max_intervals: int = 50_000
) -> CurvatureCertificate:
    """Decide whether the whole curve keeps its curvature at most ``1 / min_turn_radius``.

    Parameters
    ----------
    spline : PathSpline
    min_turn_radius : float, metres, > 0
    max_depth : int
        Halvings of an interval at most.
    max_intervals : int
        Intervals examined at most (a curve whose curvature touches the bound
        keeps intervals open); past it what is open is UNDECIDED.

    Returns
    -------
    CurvatureCertificate
    """
    rho = float(min_turn_radius)
    if not (math.isfinite(rho) and rho > 0):
        raise ValueError(f"min_turn_radius must be a finite number > 0, got {min_turn_radius!r}")
    t = spline.breakpoints
    coef = spline.coefficients  # (4, pieces, 2): highest power first, local parameter
    n_seen = 0
    status = CurvatureStatus.MET
    witness: tuple[float, float, float] | None = None
    # A witness first, cheaply: the inequality at dense samples of every piece.
    dense = np.linspace(0.0, spline.duration, 64 * (t.size - 1) + 1)
    kappa = np.abs(spline.curvature(dense))
    worst = int(np.argmax(kappa))
    if kappa[worst] * rho > 1.0 + 1e-12:
        p = spline(np.array([dense[worst]]))[0]
        return CurvatureCertificate(CurvatureStatus.VIOLATED, rho, float(kappa[worst]),
                                    (float(dense[worst]), float(p[0]), float(p[1])), 0, max_curvature_rate(spline))
    for i in range(t.size - 1):
        h = float(t[i + 1] - t[i])
        fx = [P.polyder(coef[::-1, i, d]) for d in (0, 1)]  # x', y' (lowest power first)
        fxx = [P.polyder(f) for f in fx]
        speed2 = P.polyadd(P.polymul(fx[0], fx[0]), P.polymul(fx[1], fx[1]))
        cross = P.polysub(P.polymul(fx[0], fxx[1]), P.polymul(fx[1], fxx[0]))
        cube = P.polymul(P.polymul(speed2, speed2), speed2)
        f = P.polysub(cube, rho * rho * P.polymul(cross, cross))
        power = np.zeros(DEGREE + 1)
        power[: f.size] = f[: DEGREE + 1] * h ** np.arange(min(f.size, DEGREE + 1))  # in t = u / h
        # Rounding: the coefficients of f carry errors of ~1e-16 of its terms' size, so a sign is
        # trusted only beyond 1e-12 of it (a near-cusp, where both terms vanish, stays open: not met).
        def in_t(poly: NDArray[np.floating[Any]]) -> FloatArray:  # coefficients in t = u / h
            return poly[: DEGREE + 1] * h ** np.arange(min(poly.size, DEGREE + 1))

        size = max(float(np.max(np.abs(in_t(cube)))), rho * rho * float(np.max(np.abs(in_t(P.polymul(cross, cross))))))
        tol = 1e-12 * max(size, 1e-300)
        stack = [(_M @ power, 0.0, 1.0, 0)]
        while stack:
            bern, a, b, depth = stack.pop()
            n_seen += 1
            if (bern >= tol).all():
                continue
            if min(bern[0], bern[-1]) < -tol:
                u = (a if bern[0] <= bern[-1] else b) * h
                s = float(t[i] + u)
                p = spline(np.array([s]))[0]
                witness = (s, float(p[0]), float(p[1]))
                status = CurvatureStatus.VIOLATED
                break
            if depth >= max_depth or n_seen >= max_intervals:
                status = CurvatureStatus.UNDECIDED
                continue
            mid = 0.5 * (a + b)
            stack.extend([(_L @ bern, a, mid, depth + 1), (_R @ bern, mid, b, depth + 1)])
        if status is CurvatureStatus.VIOLATED:
            break
    samples = np.linspace(0.0, spline.duration, 4000)
    kmax = float(np.abs(spline.curvature(samples)).max())
    if witness is not None:
        kmax = max(kmax, float(abs(spline.curvature(np.array([witness[0]]))[0])))
    return CurvatureCertificate(status, rho, kmax, witness, n_seen, max_curvature_rate(spline))


def _nonnegative(bern: FloatArray, tol: float, max_depth: int, budget: int) -> tuple[str, float, int]:
    """Is the polynomial of Bernstein coefficients ``bern`` (on [0, 1]) >= 0 there? ``("yes" | "no" |
    "open", where, intervals)``: no with a point (its parameter in [0, 1]) where it is below
    ``-tol``; open when halving ``max_depth`` times or ``budget`` intervals did not decide."""
    stack = [(bern, 0.0, 1.0, 0)]
    n = 0
    verdict = "yes"
    while stack:
        b, a, c, depth = stack.pop()
        n += 1
        if (b >= tol).all():
            continue
        if min(b[0], b[-1]) < -tol:
            return "no", (a if b[0] <= b[-1] else c), n
        if depth >= max_depth or n >= budget:
            verdict = "open"
            continue
        mid = 0.5 * (a + c)
        stack.extend([(_L @ b, a, mid, depth + 1), (_R @ b, mid, c, depth + 1)])
    return verdict, math.nan, n


def certify_curvature_rate(spline: Any, rate_limit: float, *, max_depth: int = 30,
                           max_intervals: int = 50_000) -> tuple[CurvatureStatus, tuple[float, float, float] | None, int]:
    """Decide whether ``|d kappa / ds| <= rate_limit`` (1/m^2) on the whole curve.

    On a cubic piece ``d kappa / ds = N / S^3`` with ``S = |c'|^2``, ``C = c' x c''`` and
    ``N = (c' x c''') S - 3 C (c' . c'')`` (degree 6), so the bound is the two polynomial
    inequalities ``sigma S^3 - N >= 0`` and ``sigma S^3 + N >= 0`` (degree 12), decided as
    :func:`certify_curvature` decides its one: Bernstein coefficients above 1e-12 of the terms'
    size, halving where undecided, a witness where one is negative at a point.

    Returns
    -------
    (status, witness (s, x, y) or None, intervals examined)
    """
    sigma = float(rate_limit)
    if not (math.isfinite(sigma) and sigma > 0):
        raise ValueError(f"rate_limit must be a finite number > 0, got {rate_limit!r}")
    t = np.asarray(spline.breakpoints, dtype=float)
    coef = np.asarray(spline.coefficients, dtype=float)
    n_seen = 0
    status = CurvatureStatus.MET
    for i in range(t.size - 1):
        h = float(t[i + 1] - t[i])
        d1: list[Any] = [P.polyder(coef[::-1, i, d]) for d in (0, 1)]
        d2: list[Any] = [P.polyder(f) for f in d1]
        d3: list[Any] = [P.polyder(f) for f in d2]
        speed2: Any = P.polyadd(P.polymul(d1[0], d1[0]), P.polymul(d1[1], d1[1]))
        cross = P.polysub(P.polymul(d1[0], d2[1]), P.polymul(d1[1], d2[0]))
        turn = P.polysub(P.polymul(d1[0], d3[1]), P.polymul(d1[1], d3[0]))
        dot = P.polyadd(P.polymul(d1[0], d2[0]), P.polymul(d1[1], d2[1]))
        num = P.polysub(P.polymul(turn, speed2), 3.0 * P.polymul(cross, dot))
        cube = sigma * P.polymul(P.polymul(speed2, speed2), speed2)

        def in_t(poly: NDArray[np.floating[Any]]) -> FloatArray:  # coefficients in t = u / h, DEGREE + 1 of them
            out = np.zeros(DEGREE + 1)
            k = min(poly.size, DEGREE + 1)
            out[:k] = poly[:k] * h ** np.arange(k)
            return out

        size = max(float(np.max(np.abs(in_t(cube)))), float(np.max(np.abs(in_t(num)))))
        tol = 1e-12 * max(size, 1e-300)
        for sign in (1.0, -1.0):
            verdict, where, n = _nonnegative(_M @ (in_t(cube) - sign * in_t(num)), tol, max_depth,
                                             max(1, max_intervals - n_seen))
            n_seen += n
            if verdict == "no":
                u = float(t[i] + where * h)
                p = spline(np.array([u]))[0]
                return CurvatureStatus.VIOLATED, (u, float(p[0]), float(p[1])), n_seen
            if verdict == "open":
                status = CurvatureStatus.UNDECIDED
    return status, None, n_seen
