"""A continuous curve of cubic polynomial pieces that need not be C2: what a peer planner returns.

:class:`~splinepath.curves.spline.PathSpline` is the C2 spline through knots the
certified method fits. Other planners (Drake's GCS: a piecewise Bézier
trajectory) return cubic pieces that meet with only C0 or C1 continuity.
:class:`PiecewiseCubic` holds such a curve in the same form the certificate
reads (:attr:`breakpoints`, :attr:`coefficients`, :attr:`knots`), so
:func:`splinepath.verify.certificate.certify` judges it exactly as it judges our own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from .._types import FloatArray


__all__ = ["PiecewiseCubic"]

_GL_X, _GL_W = np.polynomial.legendre.leggauss(16)

#: Bernstein (control points) -> power basis in u = (t - t_i) / h, highest power first
_BERNSTEIN_TO_POWER = np.array(
    [
        [-1.0, 3.0, -3.0, 1.0],
        [3.0, -6.0, 3.0, 0.0],
        [-3.0, 3.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 0.0],
    ]
)


@dataclass(frozen=True)
class PiecewiseCubic:
    """A planar curve of cubic pieces on increasing breakpoints, continuous where pieces meet.

    On piece ``i``, ``c(t) = sum_k coefficients[k, i] * (t - t_i) ** (3 - k)``
    for ``t`` in ``[t_i, t_{i+1}]`` (the layout of
    :attr:`PathSpline.coefficients <splinepath.curves.spline.PathSpline.coefficients>`).

    Parameters
    ----------
    breakpoints : ndarray, shape (N + 1,)
        Increasing piece boundaries (a planner's time, seconds, or any parameter).
    coefficients : ndarray, shape (4, N, 2)
        Local polynomial coefficients, highest power first.
    knots : ndarray, shape (N + 1, 2), metres
        The curve at the breakpoints: the start, where pieces meet, the goal.
        Piece ``i`` starts at ``knots[i]`` exactly (its constant term) and
        ends at ``knots[i + 1]`` up to rounding of the polynomial's value.
    """

    breakpoints: FloatArray
    coefficients: FloatArray
    knots: FloatArray

    def __post_init__(self) -> None:
        t = np.array(self.breakpoints, dtype=float).reshape(-1)
        c = np.array(self.coefficients, dtype=float)
        k = np.array(self.knots, dtype=float)
        n = t.size - 1
        if n < 1 or not (np.diff(t) > 0).all() or not np.isfinite(t).all():
            raise ValueError(f"breakpoints must be at least two increasing finite numbers, got {t!r}")
        if c.shape != (4, n, 2) or not np.isfinite(c).all():
            raise ValueError(f"coefficients must be finite, shape (4, {n}, 2), got {c.shape}")
        if k.shape != (n + 1, 2) or not np.isfinite(k).all():
            raise ValueError(f"knots must be finite, shape ({n + 1}, 2), got {k.shape}")
        if not np.array_equal(c[3], k[:-1]):
            raise ValueError("each piece must start at its knot (constant term == knots[i])")
        for name, v in (("breakpoints", t), ("coefficients", c), ("knots", k)):
            v.setflags(write=False)
            object.__setattr__(self, name, v)

    @classmethod
    def from_bezier(cls, control_points: FloatArray, breakpoints: FloatArray) -> PiecewiseCubic:
        """The curve of cubic Bézier pieces ``control_points`` (N, 4, 2) on ``breakpoints`` (N + 1,).

        Piece ``i`` runs from ``control_points[i, 0]`` to
        ``control_points[i, 3]`` over ``[t_i, t_{i+1}]``; the caller makes
        consecutive pieces meet (``control_points[i, 3] == control_points[i + 1, 0]``).
        """
        p = np.asarray(control_points, dtype=float)
        t = np.asarray(breakpoints, dtype=float).reshape(-1)
        if p.ndim != 3 or p.shape[1:] != (4, 2) or t.size != p.shape[0] + 1:
            raise ValueError(f"control points must have shape (N, 4, 2) with N + 1 breakpoints, got {p.shape}, {t.size}")
        h = np.diff(t)
        u_coef = np.einsum("kj,njd->knd", _BERNSTEIN_TO_POWER, p)  # in u = (t - t_i) / h
        scale = h[None, :] ** -np.arange(3, -1, -1, dtype=float)[:, None]  # u^m = (t - t_i)^m / h^m
        coef = u_coef * scale[:, :, None]
        coef[3] = p[:, 0]
        knots = np.vstack([p[:, 0], p[-1:, 3]])
        return cls(t, coef, knots)

    @property
    def duration(self) -> float:
        """The parameter at the goal, from ``breakpoints[0]``."""
        return float(self.breakpoints[-1] - self.breakpoints[0])

    @property
    def n_pieces(self) -> int:
        return int(self.breakpoints.size - 1)

    def __call__(self, t: FloatArray | float, order: int = 0) -> FloatArray:
        """Positions (``order=0``) or derivatives (1, 2, 3) at parameters ``t``, shape ``t.shape + (2,)``.

        Parameters outside ``[breakpoints[0], breakpoints[-1]]`` are clamped onto it.
        """
        if order not in (0, 1, 2, 3):
            raise ValueError(f"order must be 0, 1, 2 or 3, got {order!r}")
        t = np.asarray(t, dtype=float)
        flat = np.clip(t.reshape(-1), self.breakpoints[0], self.breakpoints[-1])
        i = np.clip(np.searchsorted(self.breakpoints, flat, side="right") - 1, 0, self.n_pieces - 1)
        d = (flat - self.breakpoints[i])[:, None]
        c = self.coefficients[:, i]  # (4, M, 2)
        if order == 0:
            out = ((c[0] * d + c[1]) * d + c[2]) * d + c[3]
        elif order == 1:
            out = (3.0 * c[0] * d + 2.0 * c[1]) * d + c[2]
        elif order == 2:
            out = 6.0 * c[0] * d + 2.0 * c[1]
        else:
            out = np.broadcast_to(6.0 * c[0], d.shape[:1] + (2,)).copy()
        res: FloatArray = out.reshape(t.shape + (2,))
        return res

    def piece_lengths(self) -> FloatArray:
        """Arc length of each piece, shape (N,), metres (16-point Gauss-Legendre of the speed)."""
        a, b = self.breakpoints[:-1], self.breakpoints[1:]
        half = 0.5 * (b - a)
        s = (0.5 * (a + b))[:, None] + half[:, None] * _GL_X[None, :]
        v = self(s, 1)
        out: FloatArray = (np.hypot(v[..., 0], v[..., 1]) * _GL_W[None, :]).sum(axis=1) * half
        return out

    def length(self) -> float:
        """Arc length of the whole curve, metres."""
        return float(self.piece_lengths().sum())

    def acceleration_bound(self) -> FloatArray:
        """Largest ``|c''|`` on each piece (reached at an end: ``c''`` is linear), shape (N,)."""
        h = np.diff(self.breakpoints)
        c = self.coefficients
        a0 = 2.0 * c[1]
        a1 = 6.0 * c[0] * h[:, None] + 2.0 * c[1]
        out: FloatArray = np.hypot(np.maximum(np.abs(a0[:, 0]), np.abs(a1[:, 0])),
                                   np.maximum(np.abs(a0[:, 1]), np.abs(a1[:, 1])))
        return out

    def polyline(self, max_sag: float, *, min_per_piece: int = 2, max_points: int = 200_000) -> FloatArray:
        """Points along the curve whose chords stay within ``max_sag`` of it, shape (K, 2).

        Each piece is sampled at equal parameter steps ``dt`` with
        ``dt**2 / 8 * max|c''| <= max_sag`` (the certificate's chord bound), so
        every chord lies within ``max_sag`` of the curve; ends exactly at the knots.
        """
        if not max_sag > 0:
            raise ValueError(f"max_sag must be > 0, got {max_sag!r}")
        h = np.diff(self.breakpoints)
        acc = self.acceleration_bound()
        n = np.maximum(np.ceil(h * np.sqrt(acc / (8.0 * max_sag))), min_per_piece - 1).astype(np.int64)
        if int(n.sum()) + 1 > max_points:
            raise ValueError(f"{int(n.sum()) + 1} points would be needed for a sag of {max_sag:g}")
        pts = [self.knots[:1]]
        for i in range(self.n_pieces):
            frac = np.arange(1, n[i] + 1) / n[i]
            seg = self(self.breakpoints[i] + frac[:-1] * h[i])
            pts.append(seg.reshape(-1, 2))
            pts.append(self.knots[i + 1 : i + 2])
        return np.vstack(pts)
