"""Cubic splines through path knots, eq. (5): C2, chord-length parameterized by default.

Two views of one curve:

* :func:`sample_splines` builds and samples a whole batch of splines (one per
  particle of a swarm) in one compiled pass; each has its own chord-length
  parameterization, so no single scipy object can hold the batch.
* :class:`PathSpline` is one curve for everything after optimizing: it holds
  its own piecewise cubic coefficients, solved and evaluated as
  :class:`scipy.interpolate.CubicSpline` solves and evaluates them (the same
  tridiagonal system for the slopes, the same power sums; the tests check
  they agree with scipy, natural and clamped), so that planning never imports
  scipy.interpolate, and answers positions, derivatives, curvature, length
  and the polynomial pieces the collision certificate reads.

End conditions are *natural* (zero second derivative at start and goal): the
robot starts and stops without curvature, and two knots already give a line.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

from .._jit import jit

FloatArray = NDArray[np.float64]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)
#: parts of each converged arc-length sub-interval in the table that at_length inverts (1: the
#: degree-15 interpolant of the speed is already exact to ~1e-14 of the length)
_ARC_SPLIT = 1
#: Legendre coefficients from values at the 16 Gauss nodes
_GL_TO_LEGENDRE = np.linalg.inv(np.polynomial.legendre.legvander(_GL_X, _GL_X.size - 1))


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


@jit
def _legendre_sum(c: FloatArray, j: int, x: float) -> float:
    """``sum_n c[n, j] P_n(x)`` by the (stable) forward recurrence."""
    p0, p1 = 1.0, x
    total: float = c[0, j] + c[1, j] * x
    for n in range(1, c.shape[0] - 1):
        p0, p1 = p1, ((2 * n + 1) * x * p1 - n * p0) / (n + 1)
        total += c[n + 1, j] * p1
    return total


@jit
def _invert_arc_length(
    x: FloatArray, rest: FloatArray, idx: NDArray[np.int64], integral: FloatArray, speed: FloatArray, eps: float
) -> None:
    """Solve ``L_part(x) = rest`` on each target's part, in place, by safeguarded Newton steps."""
    for i in range(x.size):
        j = idx[i]
        lo, hi, xi = -1.0, 1.0, x[i]
        for _ in range(60):
            f = _legendre_sum(integral, j, xi) - rest[i]
            if abs(f) <= eps:
                break
            if f > 0:
                hi = xi
            else:
                lo = xi
            df = _legendre_sum(speed, j, xi)
            step = xi - f / df if df > 0 else 0.5 * (lo + hi)
            xi = step if lo < step < hi else 0.5 * (lo + hi)
        x[i] = xi


@jit
def _arc_length_at(
    t: FloatArray, idx: NDArray[np.int64], tb: FloatArray, lb: FloatArray, integral: FloatArray, out: FloatArray
) -> None:
    for i in range(t.size):
        j = idx[i]
        x = 2.0 * (t[i] - tb[j]) / (tb[j + 1] - tb[j]) - 1.0
        out[i] = lb[j] + _legendre_sum(integral, j, min(max(x, -1.0), 1.0))


def polyline_length(points: FloatArray) -> float:
    """Sum of the chords of a polyline ``points`` (N, 2), metres; ``inf`` for an empty one (no path)."""
    pts = np.asarray(points, dtype=float)
    if pts.shape[0] == 0:
        return math.inf
    seg = np.diff(pts, axis=0)
    return float(np.hypot(seg[:, 0], seg[:, 1]).sum())


def solve_tridiagonal(lower: FloatArray, diag: FloatArray, upper: FloatArray, b: FloatArray) -> FloatArray:
    """``x`` with ``A x = b`` for the tridiagonal ``A`` of diagonals ``lower`` (n-1,), ``diag`` (n,),
    ``upper`` (n-1,); ``b`` (n,) or (n, M), one system per column.

    LAPACK's ``dgtsv`` (Gaussian elimination with partial pivoting, the
    routine :func:`scipy.linalg.solve_banded` calls for one lower and one upper
    diagonal) transcribed operation for operation, in the same order, so the
    solution is the one scipy returns to the last bit (the tests check it on
    systems that pivot and systems that do not).

    Written out rather than imported: importing any of scipy.linalg imports
    all of it, ~0.1 s, the largest single import of a warm ``splinepath plan``
    that would otherwise need no scipy.linalg. The loop runs over the n rows
    in Python (the columns of ``b`` in numpy), ~3.5 us a row: ~0.6 ms for the
    170 knots of a bundled scenario's curve.

    Raises
    ------
    numpy.linalg.LinAlgError
        ``A`` is singular (a zero pivot), as scipy does.
    """
    dl, d, du = (np.asarray(v, dtype=float).tolist() for v in (lower, diag, upper))
    x = np.array(b, dtype=float)
    n = len(d)
    if len(dl) != n - 1 or len(du) != n - 1 or x.shape[0] != n:
        raise ValueError(f"diagonals of sizes {len(dl)}, {n}, {len(du)} do not fit b of shape {x.shape}")
    # elimination; dl[i] ends as the fill-in of the second upper diagonal
    for i in range(n - 1):
        if abs(d[i]) >= abs(dl[i]):  # no row interchange
            if d[i] == 0.0:
                raise np.linalg.LinAlgError("singular matrix")
            fact = dl[i] / d[i]
            d[i + 1] = d[i + 1] - fact * du[i]
            x[i + 1] = x[i + 1] - fact * x[i]
            dl[i] = 0.0
        else:  # interchange rows i and i + 1
            fact = d[i] / dl[i]
            d[i] = dl[i]
            temp = d[i + 1]
            d[i + 1] = du[i] - fact * temp
            if i < n - 2:
                dl[i] = du[i + 1]
                du[i + 1] = -fact * dl[i]
            du[i] = temp
            row = x[i].copy()
            x[i] = x[i + 1]
            x[i + 1] = row - fact * x[i + 1]
    if d[n - 1] == 0.0:
        raise np.linalg.LinAlgError("singular matrix")
    # back substitution
    x[n - 1] = x[n - 1] / d[n - 1]
    if n > 1:
        x[n - 2] = (x[n - 2] - du[n - 2] * x[n - 1]) / d[n - 2]
    for i in range(n - 3, -1, -1):
        x[i] = (x[i] - du[i] * x[i + 1] - dl[i] * x[i + 2]) / d[i]
    return x


def cubic_coefficients(
    t: FloatArray, y: FloatArray, start: FloatArray | None = None, end: FloatArray | None = None
) -> FloatArray:
    """Pieces of the C2 cubic spline through ``y`` at breakpoints ``t``, natural or clamped at each end.

    Exactly :class:`scipy.interpolate.CubicSpline` with ``bc_type`` ``(2, 0)``
    (natural) or ``(1, start)`` / ``(1, end)`` (clamped): the first derivatives
    at the knots solve scipy's tridiagonal system by the same elimination as
    the LAPACK routine scipy calls for it (:func:`solve_tridiagonal`), then the
    pieces are scipy's cubic Hermite ones, so the coefficients agree with
    scipy's to the last bit (the tests check it).

    Parameters
    ----------
    t : ndarray, shape (U,)
        Strictly increasing breakpoints, U >= 2.
    y : ndarray, shape (U, M)
        Values at the breakpoints (M independent curves or coordinates).
    start, end : ndarray, shape (M,), optional
        Clamped first derivative at that end; None: natural (zero second derivative).

    Returns
    -------
    ndarray, shape (4, U-1, M)
        Highest power first, local to each piece (scipy's ``PPoly.c``).
    """
    dx = np.diff(t)
    dxr = dx[:, None]
    slope = np.diff(y, axis=0) / dxr
    # the banded layout of scipy.linalg.solve_banded: row 0 the upper diagonal, row 1 the
    # diagonal, row 2 the lower one
    a = np.zeros((3, t.size))
    b = np.empty(y.shape)
    a[1, 1:-1] = 2 * (dx[:-1] + dx[1:])
    a[0, 2:] = dx[:-1]
    a[-1, :-2] = dx[1:]
    b[1:-1] = 3 * (dxr[1:] * slope[:-1] + dxr[:-1] * slope[1:])
    if start is None:  # zero second derivative
        a[1, 0] = 2 * dx[0]
        a[0, 1] = dx[0]
        b[0] = 3 * (y[1] - y[0])
    else:
        a[1, 0] = 1
        a[0, 1] = 0
        b[0] = start
    if end is None:
        a[1, -1] = 2 * dx[-1]
        a[-1, -2] = dx[-1]
        b[-1] = 0.0 + 3 * (y[-1] - y[-2])  # scipy adds 0.5 * 0 * dx^2: +0.0, never -0.0
    else:
        a[1, -1] = 1
        a[-1, -2] = 0
        b[-1] = end
    s = solve_tridiagonal(a[2, :-1], a[1], a[0, 1:], b)
    tt = (s[:-1] + s[1:] - 2 * slope) / dxr
    return np.stack((tt / dxr, (slope - s[:-1]) / dxr - tt, s[:-1], y[:-1]))


def evaluate_pieces(t: FloatArray, c: FloatArray, s: FloatArray, order: int = 0) -> FloatArray:
    """The ``order``-th derivative at ``s`` (shape (N,), within ``[t[0], t[-1]]``) of the piecewise
    cubic ``c`` (4, U-1, M) on breakpoints ``t``, shape (N, M); each point in the piece
    ``t[i] <= s < t[i+1]`` (the last piece closed), summed in increasing powers as scipy's
    ``PPoly`` does."""
    if order < 0:
        raise ValueError(f"derivative order must be >= 0, got {order}")
    idx = np.searchsorted(t, s, side="right")
    idx -= 1
    np.clip(idx, 0, t.size - 2, out=idx)
    ds = (s - t.take(idx))[:, None]
    res = np.zeros((s.size, c.shape[2]))
    z: FloatArray | None = None  # ds ** (kp - order), built by products as scipy builds it
    for kp in range(order, 4):
        term = c[3 - kp].take(idx, axis=0)
        if z is not None:
            term *= z
        if order:
            term *= float(math.prod(range(kp, kp - order, -1)))
        res += term
        if kp < 3:
            z = ds if z is None else z * ds
    return res


def heading_tangent(yaw: float, speed: float = 1.0) -> FloatArray:
    """End tangent ``speed * (cos yaw, sin yaw)`` for a heading ``yaw`` (radians), shape (2,).

    With chord-length parameters the curve's speed ``|c'|`` is close to 1, so
    the default ``speed=1`` asks for a tangent of natural size.
    """
    if not (math.isfinite(yaw) and math.isfinite(speed) and speed > 0):
        raise ValueError(f"a heading needs a finite yaw and a speed > 0, got yaw {yaw!r}, speed {speed!r}")
    return np.array([speed * math.cos(yaw), speed * math.sin(yaw)])


def basis_matrix(
    t: FloatArray, s: FloatArray, order: int = 0, *, clamped: tuple[bool, bool] = (False, False)
) -> FloatArray:
    """The linear map from knots (and clamped end tangents) to spline samples.

    For the cubic spline on breakpoints ``t`` whose start (end) is clamped to a
    first derivative when ``clamped[0]`` (``clamped[1]``) is true and natural
    otherwise,

    ``PathSpline(knots, t, start_tangent=T0, end_tangent=T1)(s, order) == B @ X``

    where ``X = vstack([knots, T0, T1])`` holds the U knots followed by the
    tangent of each clamped end (in that order; an unclamped end has no row).

    Parameters
    ----------
    t : ndarray, shape (U,)
        Increasing breakpoints.
    s : ndarray, shape (N,)
        Parameters in ``[t[0], t[-1]]``.
    order : int
        Derivative order, 0 to 3.
    clamped : (bool, bool)
        Which ends are clamped.

    Returns
    -------
    ndarray, shape (N, U + clamped[0] + clamped[1])
    """
    t = np.asarray(t, dtype=float)
    s = np.asarray(s, dtype=float)
    u = t.size
    s_flat = s.ravel()
    # one spline per unit input: the knots (clamped ends held at zero tangent), then each
    # clamped end's tangent (knots at zero), each solved as scipy solved them before
    start = np.zeros(u) if clamped[0] else None
    end = np.zeros(u) if clamped[1] else None
    cols = [evaluate_pieces(t, cubic_coefficients(t, np.eye(u), start, end), s_flat, order)]
    zeros = np.zeros((u, 1))
    if clamped[0]:
        cols.append(evaluate_pieces(t, cubic_coefficients(t, zeros, np.ones(1), np.zeros(1) if clamped[1] else None), s_flat, order))
    if clamped[1]:
        cols.append(evaluate_pieces(t, cubic_coefficients(t, zeros, np.zeros(1) if clamped[0] else None, np.ones(1)), s_flat, order))
    return np.concatenate(cols, axis=-1).reshape(s.shape + (u + clamped[0] + clamped[1],))


@dataclass(frozen=True)
class LengthSamples:
    """Points of a curve at given arc lengths (see :meth:`PathSpline.sample_by_length`).

    Attributes
    ----------
    s : ndarray, shape (N,), metres
        Arc length from the start.
    param : ndarray, shape (N,)
        The spline parameter at each point.
    xy : ndarray, shape (N, 2), metres
    yaw : ndarray, shape (N,), radians
        Heading of the tangent, ``atan2(y', x')``, in (-pi, pi].
    curvature : ndarray, shape (N,), 1/metres
        Signed, positive turning left.
    """

    s: FloatArray
    param: FloatArray
    xy: FloatArray
    yaw: FloatArray
    curvature: FloatArray


@dataclass(frozen=True)
class PathSpline:
    """A C2 cubic spline through ``knots``, by default parameterized by chord length.

    The parameter is *not* arc length (with chord-length parameters the speed
    ``|c'|`` stays near 1 but varies); :meth:`at_length` and
    :meth:`sample_by_length` sample by arc length.

    Each end is natural (zero second derivative) unless a tangent is given for
    it: ``start_tangent`` / ``end_tangent`` clamp the first derivative
    ``dc/dparam`` there, which fixes the heading (see :func:`heading_tangent`).

    The spline is a geometric path in toppra's sense, usable as it is by
    ``toppra.algorithm.TOPPRA`` and its constraints, which read only
    ``path_interval``, ``dof`` and ``path(s, order)`` (orders 0, 1, 2, with
    ``s`` a scalar or an array of gridpoints).

    ``spline(s, order)`` gives positions (order 0) or derivatives (1, 2, 3) at
    parameters ``s`` in ``[0, spline.duration]``: shape ``s.shape + (2,)``.
    Parameters outside that interval by at most ``1e-9 * max(duration, 1)``
    (rounding) are clamped onto it; further out the call raises ValueError, it
    never extrapolates.

    Parameters
    ----------
    knots : ndarray, shape (U, 2), metres
    params : ndarray, shape (U,), optional
        Increasing knot parameters, starting at 0; default the cumulative chord
        length of ``knots`` (eq. (5) of the paper). Any increasing parameters
        give a C2 curve through the knots; the certified method keeps the ones
        it optimized with.
    start_tangent, end_tangent : ndarray, shape (2,), optional
        Clamped first derivative at the start / goal (metres per unit of
        parameter); None (default) for a natural end.
    """

    knots: FloatArray
    params: FloatArray | None = None
    start_tangent: FloatArray | None = None
    end_tangent: FloatArray | None = None
    _c: FloatArray = field(init=False, repr=False, compare=False)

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
            if t[0] != 0.0:
                raise ValueError(f"params must start at 0, got {t[0]!r}")
        t.setflags(write=False)
        object.__setattr__(self, "params", t)
        for name in ("start_tangent", "end_tangent"):
            value = getattr(self, name)
            if value is not None:
                v = np.array(value, dtype=float)
                if v.shape != (2,) or not np.isfinite(v).all() or not np.hypot(*v) > 0:
                    raise ValueError(f"{name} must be a finite, non-zero vector of shape (2,), got {value!r}")
                v.setflags(write=False)
                object.__setattr__(self, name, v)
        c = cubic_coefficients(t, knots, self.start_tangent, self.end_tangent)
        c.setflags(write=False)
        object.__setattr__(self, "_c", c)

    @property
    def path_interval(self) -> FloatArray:
        """``[0, duration]``, shape (2,): the parameter interval (toppra's name)."""
        return np.array([0.0, self.duration])

    @property
    def dof(self) -> int:
        """Dimension of the positions: 2 (toppra's name)."""
        return 2

    @property
    def breakpoints(self) -> FloatArray:
        """Knot parameters, shape (U,)."""
        params: FloatArray = self.params  # type: ignore[assignment]  # set in __post_init__
        return params

    @property
    def duration(self) -> float:
        """Parameter at the goal (with the default parameters: the chord length of the knot polygon)."""
        return float(self.breakpoints[-1])

    @property
    def coefficients(self) -> FloatArray:
        """Polynomial pieces, shape (4, U-1, 2): highest power first, local to each piece.

        On piece ``i``, ``c(s) = sum_k coefficients[k, i] * (s - t_i) ** (3 - k)``.
        """
        return self._c

    def __call__(self, s: FloatArray | float, order: int = 0) -> FloatArray:
        """Positions (``order=0``) or derivatives (1, 2, 3) at parameters ``s``, shape ``s.shape + (2,)``.

        Raises ValueError for a parameter outside ``[0, duration]`` beyond
        rounding (``1e-9 * max(duration, 1)``); within it, clamps.
        """
        s = np.asarray(s, dtype=float)
        end = self.duration
        if s.size:
            lo, hi = float(s.min()), float(s.max())
            if lo < 0.0 or hi > end:
                tol = 1e-9 * max(end, 1.0)
                if not (lo >= -tol and hi <= end + tol):
                    bad = lo if not lo >= -tol else hi
                    raise ValueError(f"spline parameter {bad!r} is outside [0, {end!r}]")
                s = np.clip(s, 0.0, end)
        return evaluate_pieces(self.breakpoints, self._c, s.ravel(), order).reshape(s.shape + (2,))

    def yaw(self, s: FloatArray | float) -> FloatArray:
        """Heading of the tangent at parameters ``s``, radians in (-pi, pi], shape ``s.shape``."""
        d = self(s, 1)
        out: FloatArray = np.arctan2(d[..., 1], d[..., 0])
        return out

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

        The step density is integrated on a grid of equal steps on each piece
        (at least 32 a piece, 4 000 in all), where the curve is one cubic: its
        second derivative is linear and its speed smooth there. (A uniform
        grid of ``20 x min_points`` steps cost ~4 ms of every plan for the
        same samples.)

        Returns
        -------
        ndarray, shape (N, 2), N >= ``min_points``
        """
        t = self.breakpoints
        per_piece = max(32, -(-4000 // (t.size - 1)))
        frac = np.linspace(0.0, 1.0, per_piece + 1)[:-1]
        fine = np.concatenate([(t[:-1, None] + np.diff(t)[:, None] * frac[None, :]).ravel(), t[-1:]])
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
        return float(self._arc_table[1][-1])

    @cached_property
    def _arc_table(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """The arc length as a piecewise polynomial of the parameter.

        The adaptive Gauss-Legendre subdivision of :meth:`length` (on each
        sub-interval the 16-point rule has converged to ~1e-13 relative),
        each sub-interval cut into ``_ARC_SPLIT`` equal parts; on each part
        the speed ``|c'|`` is the degree-15 Legendre interpolant of its
        16 Gauss nodes, whose integral is the Gauss-Legendre sum.

        Returns
        -------
        tb : ndarray, shape (M + 1,)
            Part boundaries (parameters).
        lb : ndarray, shape (M + 1,)
            Arc length from the start to each boundary, metres.
        speed : ndarray, shape (16, M)
            Legendre coefficients of the speed on each part, in the local
            variable ``x in [-1, 1]``, times the half-width of the part
            (so they give ``dL/dx``).
        integral : ndarray, shape (17, M)
            Coefficients of ``L(x) - L(-1)`` on each part.
        """
        t = self.breakpoints
        a, b = t[:-1], t[1:]
        whole = self._arc_lengths(a, b)
        tol = 1e-13 * max(float(whole.sum()), 1e-300) / max(self.duration, 1e-300)
        done_a: list[FloatArray] = []
        done_b: list[FloatArray] = []
        for _ in range(40):
            mid = 0.5 * (a + b)
            left, right = self._arc_lengths(a, mid), self._arc_lengths(mid, b)
            done = np.abs(left + right - whole) <= tol * (b - a)
            done_a += [a[done], mid[done]]
            done_b += [mid[done], b[done]]
            if done.all():
                break
            a, b, mid = a[~done], b[~done], mid[~done]
            a, b = np.concatenate([a, mid]), np.concatenate([mid, b])
            whole = np.concatenate([left[~done], right[~done]])
        else:
            done_a.append(a)
            done_b.append(b)
        lo = np.concatenate(done_a)
        order = np.argsort(lo)
        lo, hi = lo[order], np.concatenate(done_b)[order]
        frac = np.arange(_ARC_SPLIT + 1) / _ARC_SPLIT
        edges = lo[:, None] + (hi - lo)[:, None] * frac[None, :]
        pa, pb = edges[:, :-1].ravel(), edges[:, 1:].ravel()
        half = 0.5 * (pb - pa)
        nodes = (0.5 * (pa + pb))[:, None] + half[:, None] * _GL_X[None, :]
        d = self(nodes.ravel(), 1)
        f = np.hypot(d[:, 0], d[:, 1]).reshape(-1, _GL_X.size)
        speed = _GL_TO_LEGENDRE @ (f * half[:, None]).T
        integral = np.polynomial.legendre.legint(speed, lbnd=-1.0, axis=0)
        parts = np.polynomial.legendre.legval(1.0, integral)
        tb = np.append(pa, hi[-1])
        lb = np.concatenate([[0.0], np.cumsum(parts)])
        return tb, lb, np.ascontiguousarray(speed), np.ascontiguousarray(integral)

    def length_at_param(self, t: FloatArray | float) -> FloatArray:
        """Arc length (metres) from the start to parameters ``t``, shape ``t.shape``; exact to ~1e-14 of the length.

        Parameters outside ``[0, duration]`` are treated as :meth:`__call__` does.
        """
        tb, lb, _, integral = self._arc_table
        t_arr = np.asarray(t, dtype=float)
        shape = t_arr.shape
        flat = t_arr.ravel()
        if flat.size and (flat.min() < 0.0 or flat.max() > self.duration):
            self(flat[:1] * 0.0 + flat.min())  # raises beyond rounding
            self(flat[:1] * 0.0 + flat.max())
            flat = np.clip(flat, 0.0, self.duration)
        idx = np.clip(np.searchsorted(tb, flat, side="right") - 1, 0, tb.size - 2).astype(np.int64)
        out = np.empty(flat.size)
        _arc_length_at(np.ascontiguousarray(flat), idx, tb, lb, integral, out)
        result: FloatArray = out.reshape(shape)
        return result

    def param_at_length(self, s: FloatArray | float) -> FloatArray:
        """Spline parameters at arc lengths ``s`` (metres), shape ``s.shape``.

        Inverts the piecewise-polynomial arc length (see ``_arc_table``) by
        safeguarded Newton steps (bisection where a step would leave its
        bracket) to ``1e-13 * length``. Lengths outside ``[0, length]``
        beyond rounding (``1e-9 * max(length, 1)``) raise ValueError; within
        it they are clamped.
        """
        tb, lb, speed, integral = self._arc_table
        total = float(lb[-1])
        target = np.asarray(s, dtype=float)
        shape = target.shape
        target = target.ravel()
        if target.size and (target.min() < 0.0 or target.max() > total):
            tol = 1e-9 * max(total, 1.0)
            lo, hi = float(target.min()), float(target.max())
            if not (lo >= -tol and hi <= total + tol):
                bad = lo if not lo >= -tol else hi
                raise ValueError(f"arc length {bad!r} is outside [0, {total!r}] m")
            target = np.clip(target, 0.0, total)
        idx = np.clip(np.searchsorted(lb, target, side="right") - 1, 0, tb.size - 2)
        la, lc = lb[idx], lb[idx + 1]
        rest = target - la
        frac = np.where(lc > la, rest / np.maximum(lc - la, 1e-300), 0.0)
        x = np.ascontiguousarray(np.clip(2.0 * frac - 1.0, -1.0, 1.0))
        eps = 1e-13 * max(total, 1e-300)
        _invert_arc_length(x, np.ascontiguousarray(rest), idx.astype(np.int64), integral, speed, eps)
        ta, tc = tb[idx], tb[idx + 1]
        param = np.clip(ta + 0.5 * (x + 1.0) * (tc - ta), 0.0, self.duration)
        out: FloatArray = param.reshape(shape)
        return out

    def at_length(self, s: FloatArray | float) -> LengthSamples:
        """Positions, headings and curvature at arc lengths ``s`` (metres from the start), shape (N,).

        Exact to ~1e-12 of the length (see :meth:`param_at_length`, which also
        says what happens outside ``[0, length]``: an error, never an
        extrapolation).
        """
        s_arr = np.atleast_1d(np.asarray(s, dtype=float)).ravel()
        param = self.param_at_length(s_arr)
        total = self.length()
        d1 = self(param, 1)
        d2 = self(param, 2)
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
        speed = np.hypot(d1[:, 0], d1[:, 1])
        return LengthSamples(
            s=np.clip(s_arr, 0.0, total),
            param=param,
            xy=self(param),
            yaw=np.arctan2(d1[:, 1], d1[:, 0]),
            curvature=cross / np.maximum(speed**3, 1e-300),
        )

    def sample_by_length(self, ds: float) -> LengthSamples:
        """Samples at equal arc-length steps ``length / ceil(length / ds) <= ds`` metres, ends included."""
        if not (math.isfinite(ds) and ds > 0):
            raise ValueError(f"ds must be a finite length > 0 m, got {ds!r}")
        total = self.length()
        n = max(1, math.ceil(total / ds - 1e-9))
        s = np.linspace(0.0, total, n + 1)
        return self.at_length(s)

    def curvature(self, s: FloatArray) -> FloatArray:
        """Signed curvature at parameters ``s``, 1/metres."""
        d1 = self(s, 1)
        d2 = self(s, 2)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        speed = np.hypot(d1[..., 0], d1[..., 1])
        out: FloatArray = cross / np.maximum(speed**3, 1e-300)
        return out
