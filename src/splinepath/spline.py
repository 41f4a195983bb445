"""Cubic splines through path knots, eq. (5): C2, chord-length parameterized by default.

Two views of one curve:

* :func:`sample_splines` builds and samples a whole batch of splines (one per
  particle of a swarm) in one compiled pass; each has its own chord-length
  parameterization, so no single scipy object can hold the batch.
* :class:`PathSpline` is one curve for everything after optimizing: it wraps
  :class:`scipy.interpolate.CubicSpline` (the same natural spline; the tests
  check they agree) and answers positions, derivatives, curvature, length and
  the polynomial pieces the collision certificate reads.

End conditions are *natural* (zero second derivative at start and goal): the
robot starts and stops without curvature, and two knots already give a line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from ._jit import jit

FloatArray = NDArray[np.float64]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)


def chord_parameters(knots: FloatArray) -> FloatArray:
    """Cumulative chord length at each knot, shape (..., U); starts at 0.

    Coincident knots get a tiny positive spacing so the spline stays defined.
    """
    seg = np.diff(knots, axis=-2)
    h = np.hypot(seg[..., 0], seg[..., 1])
    scale = np.maximum(h.sum(axis=-1, keepdims=True), 1e-300)
    h = np.maximum(h, 1e-12 * scale)
    zeros = np.zeros(h.shape[:-1] + (1,))
    return np.concatenate([zeros, np.cumsum(h, axis=-1)], axis=-1)


def natural_moments(t: FloatArray, y: FloatArray) -> FloatArray:
    """Second derivatives at the knots of a batch of natural cubic splines.

    Solves each spline's tridiagonal system (diagonally dominant, so without
    pivoting) by the Thomas algorithm in a compiled loop; agrees with a dense
    solve to ~1e-16 relative.

    Parameters
    ----------
    t : ndarray, shape (S, U)
        Increasing knot parameters.
    y : ndarray, shape (S, U, 2)
        Knot positions.

    Returns
    -------
    ndarray, shape (S, U, 2)
    """
    t = np.ascontiguousarray(t, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    m = np.zeros(y.shape)
    if t.shape[1] >= 3:
        _natural_moments(t, y, m)
    return m


@jit
def _natural_moments_one(t: FloatArray, y: FloatArray, m: FloatArray, cp: FloatArray, rp: FloatArray) -> None:
    # Tridiagonal row i (knot i + 1):
    # h_i m_i + 2 (h_i + h_{i+1}) m_{i+1} + h_{i+1} m_{i+2} = 6 (slope_{i+1} - slope_i).
    n = t.size - 2
    for i in range(n):
        h0 = t[i + 1] - t[i]
        h1 = t[i + 2] - t[i + 1]
        diag = 2.0 * (h0 + h1)
        rhs_x = 6.0 * ((y[i + 2, 0] - y[i + 1, 0]) / h1 - (y[i + 1, 0] - y[i, 0]) / h0)
        rhs_y = 6.0 * ((y[i + 2, 1] - y[i + 1, 1]) / h1 - (y[i + 1, 1] - y[i, 1]) / h0)
        if i:
            w = diag - h0 * cp[i - 1]
            rp[i, 0] = (rhs_x - h0 * rp[i - 1, 0]) / w
            rp[i, 1] = (rhs_y - h0 * rp[i - 1, 1]) / w
        else:
            w = diag
            rp[i, 0] = rhs_x / w
            rp[i, 1] = rhs_y / w
        cp[i] = h1 / w
    m[0, 0] = m[0, 1] = 0.0
    m[n + 1, 0] = m[n + 1, 1] = 0.0
    if n < 1:
        return
    m[n, 0] = rp[n - 1, 0]
    m[n, 1] = rp[n - 1, 1]
    for i in range(n - 2, -1, -1):
        m[i + 1, 0] = rp[i, 0] - cp[i] * m[i + 2, 0]
        m[i + 1, 1] = rp[i, 1] - cp[i] * m[i + 2, 1]


@jit
def _natural_moments(t: FloatArray, y: FloatArray, m: FloatArray) -> None:
    n = t.shape[1]
    cp = np.empty(n)
    rp = np.empty((n, 2))
    for s in range(t.shape[0]):
        _natural_moments_one(t[s], y[s], m[s], cp, rp)


@jit
def _sample_batch(knots: FloatArray, frac: FloatArray, out: FloatArray) -> None:
    s_count, u, _ = knots.shape
    t = np.empty(u)
    m = np.empty((u, 2))
    cp = np.empty(u)
    rp = np.empty((u, 2))
    for s in range(s_count):
        y = knots[s]
        # Chord parameters, as chord_parameters().
        total = 0.0
        for i in range(u - 1):
            cp[i] = math.hypot(y[i + 1, 0] - y[i, 0], y[i + 1, 1] - y[i, 1])
            total += cp[i]
        floor = 1e-12 * max(total, 1e-300)
        t[0] = 0.0
        for i in range(u - 1):
            t[i + 1] = t[i] + max(cp[i], floor)
        _natural_moments_one(t, y, m, cp, rp)
        t_end = t[u - 1]
        i = -1  # interval: number of interior knots at or before the sample
        h = six_h = cx0 = cx1 = cy0 = cy1 = 0.0
        for j in range(frac.size):
            tau = frac[j] * t_end
            i_new = max(i, 0)
            while i_new < u - 2 and t[i_new + 1] <= tau:
                i_new += 1
            if i_new != i:
                i = i_new
                h = t[i + 1] - t[i]
                six_h = 6.0 * h
                cx0 = y[i, 0] / h - m[i, 0] * h / 6.0
                cx1 = y[i + 1, 0] / h - m[i + 1, 0] * h / 6.0
                cy0 = y[i, 1] / h - m[i, 1] * h / 6.0
                cy1 = y[i + 1, 1] / h - m[i + 1, 1] * h / 6.0
            a = t[i + 1] - tau
            b = tau - t[i]
            a3 = a * a * a
            b3 = b * b * b
            out[s, j, 0] = (m[i, 0] * a3 + m[i + 1, 0] * b3) / six_h + cx0 * a + cx1 * b
            out[s, j, 1] = (m[i, 1] * a3 + m[i + 1, 1] * b3) / six_h + cy0 * a + cy1 * b


def sample_splines(knots: FloatArray, n_samples: int) -> FloatArray:
    """Sample a batch of natural cubic splines at equal parameter steps.

    Parameters
    ----------
    knots : ndarray, shape (S, U, 2)
        Knots of S splines (U >= 2 each).
    n_samples : int
        J, samples per spline, ends included.

    Returns
    -------
    ndarray, shape (S, J, 2)
        ``s_j`` of eq. (5) for every spline.
    """
    knots = np.ascontiguousarray(knots, dtype=np.float64)
    if knots.ndim != 3 or knots.shape[1] < 2 or knots.shape[2] != 2:
        raise ValueError(f"knots must have shape (S, U >= 2, 2), got {knots.shape}")
    out = np.empty((knots.shape[0], n_samples, 2))
    _sample_batch(knots, np.linspace(0.0, 1.0, n_samples), out)
    return out


def polyline_length(points: FloatArray) -> float:
    """Sum of the chords of a polyline ``points`` (N, 2), metres."""
    seg = np.diff(np.asarray(points, dtype=float), axis=0)
    return float(np.hypot(seg[:, 0], seg[:, 1]).sum())


@dataclass(frozen=True)
class PathSpline:
    """A natural cubic spline through ``knots``, by default parameterized by chord length.

    Callable like toppra's paths: ``spline(s, order)`` gives positions
    (order 0) or derivatives (1, 2, 3) at parameters ``s`` in
    ``[0, spline.duration]``.

    Parameters
    ----------
    knots : ndarray, shape (U, 2), metres
    params : ndarray, shape (U,), optional
        Increasing knot parameters; default the cumulative chord length of
        ``knots`` (eq. (5) of the paper). Any increasing parameters give a C2
        curve through the knots; the certified method keeps the ones it
        optimized with.
    """

    knots: FloatArray
    params: FloatArray | None = None
    _cs: CubicSpline = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        knots = np.asarray(self.knots, dtype=float)
        if knots.ndim != 2 or knots.shape[1] != 2 or knots.shape[0] < 2:
            raise ValueError(f"knots must have shape (U >= 2, 2), got {knots.shape}")
        knots = knots.copy()
        knots.setflags(write=False)
        object.__setattr__(self, "knots", knots)
        if self.params is None:
            t = chord_parameters(knots)
        else:
            t = np.array(self.params, dtype=float)
            if t.shape != (knots.shape[0],) or not (np.diff(t) > 0).all():
                raise ValueError("params must be increasing, one per knot")
        t.setflags(write=False)
        object.__setattr__(self, "params", t)
        object.__setattr__(self, "_cs", CubicSpline(t, knots, bc_type="natural"))

    @property
    def breakpoints(self) -> FloatArray:
        """Knot parameters, shape (U,)."""
        return np.asarray(self._cs.x)

    @property
    def duration(self) -> float:
        """Parameter at the goal (with the default parameters: the chord length of the knot polygon)."""
        return float(self._cs.x[-1])

    @property
    def coefficients(self) -> FloatArray:
        """Polynomial pieces, shape (4, U-1, 2): highest power first, local to each piece.

        On piece ``i``, ``c(s) = sum_k coefficients[k, i] * (s - t_i) ** (3 - k)``.
        """
        return np.asarray(self._cs.c)

    def __call__(self, s: FloatArray | float, order: int = 0) -> FloatArray:
        return np.asarray(self._cs(s, order))

    def sample(self, n: int) -> FloatArray:
        """``n`` points at equal parameter steps, ends included, shape (n, 2)."""
        return self(np.linspace(0.0, self.duration, n))

    def _arc_lengths(self, a: FloatArray, b: FloatArray) -> FloatArray:
        """16-point Gauss-Legendre arc length of each parameter interval ``[a[i], b[i]]``."""
        mid = 0.5 * (a + b)
        half = 0.5 * (b - a)
        s = (mid[:, None] + half[:, None] * _GL_X[None, :]).ravel()
        d = self(s, 1)
        speed = np.hypot(d[:, 0], d[:, 1]).reshape(-1, _GL_X.size)
        out: FloatArray = speed @ _GL_W * half
        return out

    def dense(self, *, max_gap: float, max_sag: float, min_points: int = 2000) -> FloatArray:
        """Samples, ends included, close enough that every chord stays within ``max_sag`` of the curve.

        A chord over a parameter step ``h`` deviates from the curve by about
        ``h^2 |c''| / 8``; the steps are chosen from the local second
        derivative so that this stays below ``max_sag`` (dense where the curve
        turns sharply), and the chord length below ``max_gap``.

        Returns
        -------
        ndarray, shape (N, 2), N >= ``min_points``
        """
        fine = np.linspace(0.0, self.duration, 20 * min_points + 1)
        acc = self(fine, 2)
        speed = np.hypot(*self(fine, 1).T)
        a = np.hypot(acc[:, 0], acc[:, 1])
        # Allowed parameter step at each fine point, from the sag and the gap.
        step = np.minimum(
            np.sqrt(8.0 * max_sag / np.maximum(a, 1e-300)), max_gap / np.maximum(speed, 1e-300)
        )
        density = 1.0 / step
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]) * np.diff(fine))])
        n = max(min_points, int(np.ceil(cum[-1])) + 1)
        s = np.interp(np.linspace(0.0, cum[-1], n), cum, fine)
        s[0], s[-1] = 0.0, self.duration
        return self(s)

    def length(self) -> float:
        """Arc length of the continuous curve, metres (to ~1e-12 relative).

        16-point Gauss-Legendre per piece, halving a piece until its two halves
        agree with it: the speed ``|c'|`` is not smooth where it nearly
        vanishes (a sharp turn), and one rule per piece can then be off by
        1e-4 relative.
        """
        t = self.breakpoints
        a, b = t[:-1], t[1:]
        whole = self._arc_lengths(a, b)
        tol = 1e-13 * max(float(whole.sum()), 1e-300) / max(self.duration, 1e-300)
        total = 0.0
        for _ in range(40):
            mid = 0.5 * (a + b)
            left, right = self._arc_lengths(a, mid), self._arc_lengths(mid, b)
            halves = left + right
            done = np.abs(halves - whole) <= tol * (b - a)
            total += float(halves[done].sum())
            if done.all():
                break
            a, b, mid = a[~done], b[~done], mid[~done]
            a, b = np.concatenate([a, mid]), np.concatenate([mid, b])
            whole = np.concatenate([left[~done], right[~done]])
        else:
            total += float(whole.sum())
        return total

    def curvature(self, s: FloatArray) -> FloatArray:
        """Signed curvature at parameters ``s``, 1/metres."""
        d1 = self(s, 1)
        d2 = self(s, 2)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        speed = np.hypot(d1[..., 0], d1[..., 1])
        out: FloatArray = cross / np.maximum(speed**3, 1e-300)
        return out
