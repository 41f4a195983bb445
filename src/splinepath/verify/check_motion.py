"""The independent check of a motion's drives (:mod:`.check`): turn radius, directions and cusps.

``splinepath check`` rebuilds each drive of a result (scipy's ``CubicSpline``, :func:`.check._curves`)
and, for a robot with a turn radius or a car, checks here:

* **curvature** (and with ``max_curvature_rate`` the steering rate ``|d kappa / ds|``):
  ``|kappa| <= 1 / min_turn_radius`` at dense samples of every drive (at least
  :data:`SAMPLES` a drive and one every millimetre of parameter; a check, not a proof: the proof is the plan's
  :func:`~splinepath.verify.curvature.certify_curvature`);
* **a car's headings**: a car cannot turn in place, so where two drives meet (a cusp when the
  direction changes) its heading goes on (the same tangent line: the tangents opposite at a cusp,
  equal otherwise), and it leaves the start with ``start_yaw`` and reaches the goal with
  ``goal_yaw``, each to :data:`HEADING_TOL` radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._types import FloatArray

#: samples of each drive's curvature, at least
SAMPLES = 4000
#: a car's heading may differ across a join, or from its end yaws, by at most this many radians
HEADING_TOL = 1e-6


@dataclass(frozen=True)
class DrivesCheck:
    """The outcome: ``problems`` (sentences), ``max_curvature`` (1/m, the samples' largest ``|kappa|``),
    ``min_turn_radius`` (m, or None), ``directions`` (per drive), ``cusps`` (the joins where the direction
    changes, by index)."""

    problems: tuple[str, ...]
    max_curvature: float
    min_turn_radius: float | None
    directions: tuple[int, ...]
    cusps: tuple[int, ...]
    max_curvature_rate: float = 0.0


def _heading(spline: Any, t: float, direction: int) -> float:
    d = spline(t, 1)
    return float(math.atan2(d[1], d[0])) + (0.0 if direction > 0 else math.pi)


def _gap(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2.0 * math.pi))


def check_drives(curves: Sequence[tuple[Any, FloatArray, int]], *, min_turn_radius: float | None, car: bool,
                 start_yaw: float | None, goal_yaw: float | None,
                 max_curvature_rate: float | None = None) -> DrivesCheck:
    """Check the drives ``curves`` (each ``(spline, knot parameters, direction)``) as the module says
    (and, with ``max_curvature_rate``, ``|d kappa / ds|`` at the same samples)."""
    problems: list[str] = []
    peak = peak_rate = 0.0
    for i, (spline, params, _) in enumerate(curves):
        n = max(SAMPLES, int(math.ceil((params[-1] - params[0]) / 1e-3)))
        t = np.linspace(params[0], params[-1], n)
        d1, d2 = spline(t, 1), spline(t, 2)
        kappa = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.maximum(np.hypot(*d1.T) ** 3, 1e-300)
        k = int(np.argmax(kappa))
        peak = max(peak, float(kappa[k]))
        if max_curvature_rate:
            d3 = spline(t, 3)
            speed2 = np.maximum(d1[:, 0] ** 2 + d1[:, 1] ** 2, 1e-300)
            signed = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
            rate = np.abs((d1[:, 0] * d3[:, 1] - d1[:, 1] * d3[:, 0]) * speed2
                          - 3.0 * signed * (d1[:, 0] * d2[:, 0] + d1[:, 1] * d2[:, 1])) / speed2**3
            j = int(np.argmax(rate))
            peak_rate = max(peak_rate, float(rate[j]))
            if rate[j] > (1.0 + 1e-6) * max_curvature_rate:
                x, y = spline(t[j])
                problems.append(f"drive {i} steers faster than the rate limit {max_curvature_rate:g} 1/m^2 near "
                                f"({x:.6g}, {y:.6g}) (|dkappa/ds| {rate[j]:.4g})")
        if min_turn_radius and kappa[k] > (1.0 + 1e-6) / min_turn_radius:
            x, y = spline(t[k])
            problems.append(f"drive {i} turns tighter than the turn radius {min_turn_radius:g} m near ({x:.6g}, {y:.6g}) "
                            f"(radius {1.0 / kappa[k]:.4g} m)")
    dirs = tuple(int(d) for _, _, d in curves)
    cusps = tuple(i + 1 for i in range(len(dirs) - 1) if dirs[i] != dirs[i + 1])
    if car:
        for i in range(len(curves) - 1):
            (a, pa, da), (b, pb, db) = curves[i], curves[i + 1]
            jump = _gap(_heading(a, pa[-1], da), _heading(b, pb[0], db))
            if jump > HEADING_TOL:
                what = "cusp" if da != db else "join"
                problems.append(f"at the {what} between drives {i} and {i + 1} the car's heading jumps by {jump:.3g} rad: "
                                f"a car cannot turn in place")
        (first, p0, d0), (last, p1, d1_) = curves[0], curves[-1]
        for label, yaw, heading in (("start", start_yaw, _heading(first, p0[0], d0)),
                                    ("goal", goal_yaw, _heading(last, p1[-1], d1_))):
            if yaw is not None and _gap(float(yaw), heading) > HEADING_TOL:
                problems.append(f"the car's heading at the {label} is {heading:.6g} rad, not its {label}_yaw {float(yaw):.6g}")
    return DrivesCheck(tuple(problems), peak, min_turn_radius, dirs, cusps, peak_rate)
