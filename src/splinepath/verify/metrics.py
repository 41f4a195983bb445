"""Path metrics: length, curvature, clearance and continuity at the knots."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..world.collision import CollisionChecker
from ..curves.spline import PathSpline
from ..curves.stretches import Stretches
from .._types import FloatArray



@dataclass(frozen=True)
class PathMetrics:
    """Figures of one continuous path.

    Attributes
    ----------
    length : float, metres
    max_curvature : float, 1/metres
        Largest |kappa| over the curve (dense sampling).
    integrated_squared_curvature : float, 1/metres
        Integral of kappa^2 over arc length.
    min_clearance : float, metres
        Smallest clearance of the curve, signed: negative inside an obstacle
        or outside the domain (from the certificate when given: for a plan
        that collides, the measured deepest point of the continuous curve,
        :func:`~splinepath.verify.certificate.measure_collision`; else dense
        sampling).
    max_penetration : float, metres
        Deepest point of the curve inside an obstacle or outside the domain,
        0 if none; with a clearance, how far the curve comes inside it. For a
        plan that collides, the clearance minus the certificate's measured
        ``min_clearance`` (the continuous curve); else dense sampling.
    max_jump_d1, max_jump_d2 : float
        Largest jump of the first and second derivatives across an interior
        knot, relative to the derivative's scale there: ~1e-15 shows C2.
    """

    length: float
    max_curvature: float
    integrated_squared_curvature: float
    min_clearance: float
    max_penetration: float
    max_jump_d1: float
    max_jump_d2: float


def knot_jumps(spline: PathSpline | Stretches) -> tuple[float, float]:
    """Largest relative jump of the first and second derivatives at interior knots."""
    if isinstance(spline, Stretches):  # each drive's own knots (the joins are where the robot stops)
        jumps = [knot_jumps(c) for c in spline.curves]
        return max(j for j, _ in jumps), max(j for _, j in jumps)
    t = spline.breakpoints[1:-1]
    if t.size == 0:
        return 0.0, 0.0
    coef = spline.coefficients
    h = np.diff(spline.breakpoints)[:-1, None]
    left, right = coef[:, :-1], coef[:, 1:]  # pieces ending and starting at each knot
    # Derivatives at the end of the left piece (local parameter h) and start of the right one.
    d1_left = 3 * left[0] * h**2 + 2 * left[1] * h + left[2]
    d2_left = 6 * left[0] * h + 2 * left[1]
    d1_right = right[2]
    d2_right = 2 * right[1]
    scale1 = np.maximum(np.abs(d1_right).max(), 1e-300)
    scale2 = np.maximum(np.abs(d2_right).max(), np.abs(d2_left).max())
    j1 = float(np.abs(d1_left - d1_right).max() / scale1)
    j2 = float(np.abs(d2_left - d2_right).max() / max(scale2, 1e-300))
    return j1, j2


def max_penetration(points: FloatArray, checker: CollisionChecker) -> float:
    """Deepest of ``points`` inside an obstacle or outside the domain, metres (0 if none).

    With a (Euclidean) clearance: how far the points come inside it.
    """
    if checker.clearance > 0.0:
        return max(0.0, checker.clearance - float(checker.clearance_of_points(points).min()))
    pen = checker.obstacle_penetration_max(points)
    deepest = float(pen.max()) if pen.size else 0.0
    return max(deepest, float(checker.domain_excess(points).max()))


def path_metrics(
    spline: PathSpline | Stretches,
    checker: CollisionChecker,
    *,
    min_clearance: float | None = None,
    penetration_checker: CollisionChecker | None = None,
    n_dense: int = 4000,
    proven_clear: bool = False,
) -> PathMetrics:
    """Compute :class:`PathMetrics` for a spline.

    Clearance is measured with ``checker``; penetration with
    ``penetration_checker`` when given (e.g. the inflated world a plan kept
    its clearance in), else with ``checker``. ``proven_clear``: a certificate
    proved the continuous curve keeps the clearance, so no sample comes inside
    it and the penetration is 0 without measuring it.
    """
    s = np.linspace(0.0, spline.duration, n_dense)
    kappa = spline.curvature(s)
    d1 = spline(s, 1)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    integrand = kappa**2 * speed
    isc = float(np.sum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(s)))
    pts = spline(s)
    if min_clearance is None:
        min_clearance = float(checker.signed_distance(pts)[0].min())  # negative inside
    max_pen = 0.0 if proven_clear else max_penetration(pts, checker if penetration_checker is None else penetration_checker)
    j1, j2 = knot_jumps(spline)
    return PathMetrics(
        length=spline.length(),
        max_curvature=float(np.abs(kappa).max()),
        integrated_squared_curvature=isc,
        min_clearance=float(min_clearance),
        max_penetration=max_pen,
        max_jump_d1=j1,
        max_jump_d2=j2,
    )
