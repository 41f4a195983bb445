"""Natural cubic splines as linear algebra: chord parameters, the moments' tridiagonal systems, the
pieces' coefficients and their evaluation, the basis that maps knots to samples, and a whole batch of
splines sampled in one compiled pass (eq. 5, for a swarm).

* :func:`sample_splines` builds and samples a whole batch of splines (one per
  particle of a swarm) in one compiled pass; each has its own chord-length
  parameterization, so no single scipy object can hold the batch.
* :func:`cubic_coefficients` and :func:`evaluate_pieces` are how
  :class:`~splinepath.curves.spline.PathSpline` solves and evaluates one curve,
  as :class:`scipy.interpolate.CubicSpline` does (the same tridiagonal system for
  the slopes, the same power sums; the tests check they agree with scipy,
  natural and clamped), so that planning never imports scipy.interpolate.
* :func:`basis_matrix`: positions and derivatives at fixed samples are linear
  in the knots; :class:`SampleBasis` is the same map as a sparse operator
  (O(samples + knots) a product), which the fit
  (:mod:`splinepath.methods.certified.fit`) differentiates through.

End conditions are *natural* (zero second derivative at start and goal) unless
clamped to given end tangents (:func:`heading_tangent`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .._jit import jit
from .._types import FloatArray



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
    that would otherwise need no scipy.linalg. The loop is compiled
    (:func:`_gtsv`; it ran in Python at ~3.5 us a row: 6-10 ms for the
    1 500-3 000 knots of a fit along a long path on a map).

    Raises
    ------
    numpy.linalg.LinAlgError
        ``A`` is singular (a zero pivot), as scipy does.
    """
    dl, d, du = (np.array(v, dtype=float).reshape(-1) for v in (lower, diag, upper))
    x = np.array(b, dtype=float)
    n = d.shape[0]
    if dl.shape[0] != n - 1 or du.shape[0] != n - 1 or x.shape[0] != n:
        raise ValueError(f"diagonals of sizes {dl.shape[0]}, {n}, {du.shape[0]} do not fit b of shape {x.shape}")
    cols = np.ascontiguousarray(x.reshape(n, -1))
    if not _gtsv(dl, d, du, cols):
        raise np.linalg.LinAlgError("singular matrix")
    out: FloatArray = cols.reshape(x.shape)
    return out


@jit
def _gtsv(dl: FloatArray, d: FloatArray, du: FloatArray, x: FloatArray) -> bool:
    """:func:`solve_tridiagonal`'s elimination and back substitution in place (``x`` (n, M));
    False on a zero pivot."""
    n = d.shape[0]
    m = x.shape[1]
    # elimination; dl[i] ends as the fill-in of the second upper diagonal
    for i in range(n - 1):
        if abs(d[i]) >= abs(dl[i]):  # no row interchange
            if d[i] == 0.0:
                return False
            fact = dl[i] / d[i]
            d[i + 1] = d[i + 1] - fact * du[i]
            for c in range(m):
                x[i + 1, c] = x[i + 1, c] - fact * x[i, c]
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
            for c in range(m):
                row = x[i, c]
                x[i, c] = x[i + 1, c]
                x[i + 1, c] = row - fact * x[i + 1, c]
    if d[n - 1] == 0.0:
        return False
    # back substitution
    for c in range(m):
        x[n - 1, c] = x[n - 1, c] / d[n - 1]
    if n > 1:
        for c in range(m):
            x[n - 2, c] = (x[n - 2, c] - du[n - 2] * x[n - 1, c]) / d[n - 2]
    for i in range(n - 3, -1, -1):
        for c in range(m):
            x[i, c] = (x[i, c] - du[i] * x[i + 1, c] - dl[i] * x[i + 2, c]) / d[i]
    return True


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
    ``PPoly`` does (compiled, :func:`_evaluate_pieces`)."""
    if order < 0:
        raise ValueError(f"derivative order must be >= 0, got {order}")
    factors = np.array([float(math.prod(range(kp, kp - order, -1))) for kp in range(4)])
    out: FloatArray = _evaluate_pieces(_writable(t), _writable(c), _writable(s), int(order), factors)
    return out


def _writable(a: FloatArray) -> FloatArray:
    """``a`` as a writable C-contiguous float array (a copy only where it is not one: a read-only
    array is another numba type, and the kernel is compiled for one)."""
    out = np.ascontiguousarray(a, dtype=float)
    return out if out.flags.writeable else out.copy()


@jit
def _evaluate_pieces(t: FloatArray, c: FloatArray, s: FloatArray, order: int, factors: FloatArray) -> FloatArray:
    """:func:`evaluate_pieces`: per point, its piece's terms ``c[3 - k] ds^(k - order)`` (times the
    derivative's factor ``factors[k]``) added in increasing ``k`` from 0, the powers of ``ds`` built
    by products, as the numpy code did (to the bit)."""
    last = t.shape[0] - 2
    m = c.shape[2]
    res = np.zeros((s.shape[0], m))
    for i in range(s.shape[0]):
        lo, hi = 0, t.shape[0]  # the first breakpoint past s[i] (np.searchsorted's "right": numba's
        while lo < hi:          # would load its linear algebra, and scipy.linalg)
            mid = (lo + hi) // 2
            if t[mid] <= s[i]:
                lo = mid + 1
            else:
                hi = mid
        k = min(max(lo - 1, 0), last)
        ds = s[i] - t[k]
        for j in range(m):
            acc = 0.0
            z = 1.0
            have_z = False
            for kp in range(order, 4):
                term = c[3 - kp, k, j]
                if have_z:
                    term = term * z
                if order:
                    term = term * factors[kp]
                acc = acc + term
                if kp < 3:
                    z = z * ds if have_z else ds
                    have_z = True
            res[i, j] = acc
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


class SampleBasis:
    """:func:`basis_matrix` at orders 0, 1 and 2 stacked, as an operator: ``B @ X`` and ``B.T @ G``
    in O(N + U) time and memory, never the dense (3N, U + c) matrix.

    The spline's value at a sample of piece ``i`` is the cubic Hermite
    combination of ``y[i], y[i+1]`` and the first derivatives ``d[i], d[i+1]``
    (four entries a row of a sparse matrix ``E``), and the derivatives solve the
    tridiagonal system of :func:`cubic_coefficients`, ``A d = R X`` (``R``
    sparse), so ``B = E_y + E_d A^-1 R``: one sparse product and one
    factorized tridiagonal solve each way. It agrees with :func:`basis_matrix`
    to rounding (the tests check it); the dense matrix costs N x U, which for a
    long curve in a dense world (thousands of knots, tens of thousands of
    samples) is gigabytes and most of the fit's time.

    Parameters
    ----------
    t : ndarray, shape (U,)
        Increasing breakpoints, U >= 2.
    s : ndarray, shape (N,)
        Parameters in ``[t[0], t[-1]]``.
    clamped : (bool, bool)
        Which ends are clamped (their tangents are the last rows of ``X``, as in :func:`basis_matrix`).
    """

    def __init__(self, t: FloatArray, s: FloatArray, *, clamped: tuple[bool, bool] = (False, False)) -> None:
        from scipy import sparse  # the fit imports scipy.optimize, which imports these, anyway
        from scipy.sparse.linalg import splu

        t = np.asarray(t, dtype=float)
        s = np.asarray(s, dtype=float).ravel()
        u = t.size
        self.n = s.size
        self.n_in = u + int(clamped[0]) + int(clamped[1])
        h = np.diff(t)
        # the derivatives' system, as cubic_coefficients builds it
        diag = np.empty(u)
        upper = np.empty(u - 1)
        lower = np.empty(u - 1)
        diag[1:-1] = 2 * (h[:-1] + h[1:])
        upper[1:] = h[:-1]
        lower[:-1] = h[1:]
        rows: list[NDArray[np.int64]] = []
        cols: list[NDArray[np.int64]] = []
        vals: list[FloatArray] = []
        i = np.arange(1, u - 1, dtype=np.int64)
        hp, hn = h[:-1], h[1:]  # the pieces before and after knot i
        rows += [i, i, i]
        cols += [i - 1, i, i + 1]
        vals += [-3 * hn / hp, 3 * hn / hp - 3 * hp / hn, 3 * hp / hn]
        if clamped[0]:
            diag[0], upper[0] = 1.0, 0.0
            rows.append(np.array([0], dtype=np.int64))
            cols.append(np.array([u], dtype=np.int64))
            vals.append(np.array([1.0]))
        else:
            diag[0], upper[0] = 2 * h[0], h[0]
            rows.append(np.array([0, 0], dtype=np.int64))
            cols.append(np.array([0, 1], dtype=np.int64))
            vals.append(np.array([-3.0, 3.0]))
        if clamped[1]:
            diag[-1], lower[-1] = 1.0, 0.0
            rows.append(np.array([u - 1], dtype=np.int64))
            cols.append(np.array([u + int(clamped[0])], dtype=np.int64))
            vals.append(np.array([1.0]))
        else:
            diag[-1], lower[-1] = 2 * h[-1], h[-1]
            rows.append(np.array([u - 1, u - 1], dtype=np.int64))
            cols.append(np.array([u - 2, u - 1], dtype=np.int64))
            vals.append(np.array([-3.0, 3.0]))
        self._r = sparse.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                                    shape=(u, self.n_in))
        self._r_t = self._r.T.tocsr()
        a = sparse.diags([lower, diag, upper], [-1, 0, 1], shape=(u, u), format="csc")
        self._lu = splu(a)
        # the Hermite rows: columns y[i], y[i+1] (0..U-1) and d[i], d[i+1] (U..2U-1)
        idx = np.clip(np.searchsorted(t, s, side="right") - 1, 0, u - 2)
        hh = h[idx]
        x = (s - t[idx]) / hh  # in [0, 1]
        x2, x3 = x * x, x * x * x
        w = [
            # order 0
            (1 - 3 * x2 + 2 * x3, 3 * x2 - 2 * x3, hh * (x - 2 * x2 + x3), hh * (x3 - x2)),
            # order 1
            ((6 * x2 - 6 * x) / hh, (6 * x - 6 * x2) / hh, 1 - 4 * x + 3 * x2, 3 * x2 - 2 * x),
            # order 2
            ((12 * x - 6) / hh**2, (6 - 12 * x) / hh**2, (6 * x - 4) / hh, (6 * x - 2) / hh),
        ]
        n = self.n
        r_e = np.concatenate([np.tile(np.arange(n) + k * n, 4) for k in range(3)])
        c_e = np.tile(np.concatenate([idx, idx + 1, u + idx, u + idx + 1]), 3)
        v_e = np.concatenate([np.concatenate(wk) for wk in w])
        e = sparse.csr_matrix((v_e, (r_e, c_e)), shape=(3 * n, 2 * u))
        self._e = e
        self._e_t = e.T.tocsr()
        self._u = u

    @property
    def shape(self) -> tuple[int, int]:
        """``(3N, U + c)``: the rows of orders 0, 1, 2 stacked, by the knots and clamped tangents."""
        return 3 * self.n, self.n_in

    def __matmul__(self, x: FloatArray) -> FloatArray:
        """``B @ x``, x of shape (U + c, M): positions, first then second derivatives at the samples, (3N, M)."""
        x = np.asarray(x, dtype=float)
        d = self._lu.solve(np.ascontiguousarray(self._r @ x))
        out: FloatArray = self._e @ np.vstack([x[: self._u], d.reshape(self._u, -1)])
        return out

    def rmatmul(self, g: FloatArray) -> FloatArray:
        """``B.T @ g``, g of shape (3N, M): shape (U + c, M)."""
        w = self._e_t @ np.asarray(g, dtype=float)
        v = self._lu.solve(np.ascontiguousarray(w[self._u :]), trans="T")
        out: FloatArray = self._r_t @ v.reshape(self._u, -1)
        out[: self._u] += w[: self._u]
        return out
