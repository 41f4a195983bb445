"""A continuous collision certificate for piecewise-cubic curves.

The paper checks its constraints only at the J samples; a curve may leave
the free space between them. This module decides, for *every* point of the
curve, whether it keeps the required clearance from the obstacles and the
domain's border, and bounds the curve's minimum clearance from both sides.

Method (branch and bound on the curve parameter)
-------------------------------------------------
Split each cubic piece into parameter intervals ``[a, b]``. On an interval,
the curve ``c`` differs from its chord ``L`` (the segment from ``c(a)`` to
``c(b)``) by at most

    e = (b - a)^2 / 8 * || (max |x''|, max |y''|) ||,

the classic linear-interpolation error bound, applied per coordinate; ``c''``
is linear on a cubic piece, so each ``max |.''|`` is reached at ``a`` or ``b``
and the bound is exact to compute. The clearance of the chord (distance to
the nearest obstacle, signed distance to the border) is computed exactly by
the :class:`~splinepath.world.collision.CollisionChecker`, and clearance is
1-Lipschitz in position, so

    clearance(c(s)) >= clearance(chord) - e     for all s in [a, b].

An interval whose lower bound exceeds the required clearance is proven
safe. An end point that violates the constraint is a witness of collision.
Every other interval is halved, and intervals are also halved while their
lower bound is below the smallest clearance seen at a sample minus ``tol``,
so that the minimum clearance is bracketed to within ``tol``.

Guarantee: ``CertificateStatus.CERTIFIED`` is returned only if every
interval has a proven lower bound above the required clearance, i.e. the
whole continuous curve is collision-free (up to floating-point rounding of
the curve's evaluation, ~1e-15 relative). ``COLLISION`` is returned only with
a witness point that violates a constraint. A curve that grazes an obstacle
closer than the resolution is ``UNDECIDED`` and is never called safe.

The method needs only exact clearance of segments, so it serves every
obstacle shape the checker supports.
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass
from typing import NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from ..world.collision import CollisionChecker
from .._types import BoolArray, FloatArray



class CubicCurve(Protocol):
    """What the certificate reads of a curve: cubic pieces on breakpoints and the goal knot.

    :class:`~splinepath.curves.spline.PathSpline` (our fit) and
    :class:`~splinepath.curves.piecewise.PiecewiseCubic` (a peer planner's pieces) both are one.
    """

    @property
    def breakpoints(self) -> FloatArray:
        """Piece boundaries, shape (N + 1,)."""
        ...

    @property
    def coefficients(self) -> FloatArray:
        """Local polynomial coefficients, highest power first, shape (4, N, 2)."""
        ...

    @property
    def knots(self) -> FloatArray:
        """Points at the breakpoints; the last is the goal, shape (N + 1, 2)."""
        ...


class CertificateStatus(str, enum.Enum):
    CERTIFIED = "certified"
    COLLISION = "collision"
    UNDECIDED = "undecided"


@dataclass(frozen=True)
class Certificate:
    """Outcome of :func:`certify`.

    Attributes
    ----------
    status : CertificateStatus
    required_clearance : float, metres
    min_clearance : float, metres
        Smallest clearance seen at a point of the curve: an upper bound of the
        true minimum, within ``tol`` of it when ``status`` is CERTIFIED. Under
        COLLISION as :func:`measure_collision` leaves it (as
        :func:`splinepath.plan` returns it): the *signed* clearance of the
        curve's deepest point, negative inside an obstacle or outside the
        domain, within ``measure_tol`` of the curve's true minimum; as
        :func:`certify` leaves it, only the smallest clearance seen before
        the first witness (0 inside an obstacle).
    min_clearance_lower : float, metres
        Proven lower bound of the curve's clearance when ``status`` is
        CERTIFIED or UNDECIDED; under COLLISION, the clearance at the witness,
        or, measured, the proven lower bound of the signed minimum.
    witness : tuple (s, x, y) or None
        A parameter and point that violates a constraint (COLLISION only);
        measured, the deepest point found.
    n_intervals : int
        Intervals examined in all.
    tol : float, metres
    measure_tol : float or None, metres
        Width of the bracket ``[min_clearance_lower, min_clearance]`` of a
        measured collision (:func:`measure_collision`); None when not measured.
    """

    status: CertificateStatus
    required_clearance: float
    min_clearance: float
    min_clearance_lower: float
    witness: tuple[float, float, float] | None
    n_intervals: int
    tol: float
    measure_tol: float | None = None

    @property
    def collision_free(self) -> bool:
        """True only when the whole continuous curve is proven to keep the clearance."""
        return self.status is CertificateStatus.CERTIFIED


def _piece_eval(
    coef: FloatArray, piece: NDArray[np.intp], d: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Position and second derivative of pieces ``piece`` at local parameters ``d``."""
    c0, c1, c2, c3 = (coef[k, piece] for k in range(4))  # each (N, 2)
    dd = d[:, None]
    pos = ((c0 * dd + c1) * dd + c2) * dd + c3
    acc = 6.0 * c0 * dd + 2.0 * c1
    return pos, acc


class Intervals(NamedTuple):
    """Parameter intervals of a curve's cubic pieces: local ``[lo, hi]`` on piece ``piece``."""

    lo: FloatArray
    hi: FloatArray
    piece: NDArray[np.intp]


def first_intervals(spline: CubicCurve, splits: int) -> Intervals:
    """Every piece of ``spline`` cut into ``splits`` equal intervals."""
    h = np.diff(spline.breakpoints)
    frac = np.linspace(0.0, 1.0, splits + 1)
    return Intervals((h[:, None] * frac[None, :-1]).ravel(), (h[:, None] * frac[None, 1:]).ravel(),
                      np.repeat(np.arange(h.size), splits))


def chords(spline: CubicCurve, iv: Intervals) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The curve at both ends of each interval (the last one ending exactly at the goal knot: the
    polynomial may round it by 1 ulp), and a bound on the curve's distance from the chord between
    them (``h^2 / 8`` times the largest second derivative, at an end: it is linear)."""
    coef, h = spline.coefficients, np.diff(spline.breakpoints)
    p_lo, a_lo = _piece_eval(coef, iv.piece, iv.lo)
    p_hi, a_hi = _piece_eval(coef, iv.piece, iv.hi)
    last = h.size - 1
    p_hi[(iv.piece == last) & (iv.hi == h[last])] = np.asarray(spline.knots[-1], dtype=float)
    amax = np.maximum(np.abs(a_lo), np.abs(a_hi))
    err: FloatArray = (iv.hi - iv.lo) ** 2 / 8.0 * np.hypot(amax[:, 0], amax[:, 1])
    return p_lo, p_hi, err


def halved(iv: Intervals, keep: BoolArray) -> Intervals:
    """The intervals ``keep``, each cut in two."""
    lo, hi, piece = iv.lo[keep], iv.hi[keep], iv.piece[keep]
    mid = 0.5 * (lo + hi)
    return Intervals(np.concatenate([lo, mid]), np.concatenate([mid, hi]), np.tile(piece, 2))


def _end_values(checker: CollisionChecker, iv: Intervals, ends: FloatArray,
                known: tuple[FloatArray, BoolArray] | None) -> tuple[FloatArray, BoolArray]:
    """The clearance and validity of the intervals' ends (``ends``: their low ends, then their high
    ends), asked of the checker once per point: an end shared by the next interval of the same piece
    (the same parameter, so the same point) is asked once; after a halving (``known``: the halved
    intervals' low- and high-end values, rows 0 and 1) only the middles are new."""
    n = iv.lo.size
    if known is None:
        shared = np.zeros(n, dtype=bool)
        shared[:-1] = (iv.piece[1:] == iv.piece[:-1]) & (iv.lo[1:] == iv.hi[:-1])  # hi[k] is lo[k + 1]
        ask = np.concatenate([np.ones(n, dtype=bool), ~shared])
        clear, ok = np.empty(2 * n), np.empty(2 * n, dtype=bool)
        clear[ask], ok[ask] = checker.clearance_of_points(ends[ask]), checker.points_valid(ends[ask])
        idx = np.flatnonzero(shared)
        clear[n + idx], ok[n + idx] = clear[idx + 1], ok[idx + 1]
        return clear, ok
    half = n // 2  # (halved: the first halves [lo, mid], then the second halves [mid, hi])
    mids = ends[n: n + half]
    c_mid, ok_mid = checker.clearance_of_points(mids), checker.points_valid(mids)
    clear = np.concatenate([known[0][0], c_mid, c_mid, known[0][1]])
    ok = np.concatenate([known[1][0], ok_mid, ok_mid, known[1][1]])
    return clear, ok


#: skip the exact chord clearance where the ends' clearances already close the interval (see
#: :func:`certify`; False only to test that the certificate is the same)
CHEAP_CHORDS = True


def certify(
    spline: CubicCurve,
    checker: CollisionChecker,
    *,
    tol: float | None = None,
    initial_splits: int = 32,
    max_rounds: int = 48,
    max_intervals: int = 1 << 18,
) -> Certificate:
    """Decide whether the whole continuous curve keeps ``checker.clearance``.

    Parameters
    ----------
    spline : PathSpline or any CubicCurve (e.g. :class:`~splinepath.curves.piecewise.PiecewiseCubic`)
        Continuous cubic pieces.
    checker : CollisionChecker
        Its ``clearance`` is the required clearance.
    tol : float, metres, optional
        Width of the bracket on the minimum clearance; default 1e-7 x the
        domain's diagonal.
    initial_splits : int
        Intervals per cubic piece to start from.
    max_rounds : int
        Halvings at most; what is still open then is UNDECIDED.
    max_intervals : int
        Open intervals at most in one round (a curve that runs exactly at the
        required clearance keeps every interval open); past it, what is still
        open is UNDECIDED.

    Returns
    -------
    Certificate
    """
    diag = checker.scenario.diagonal
    tol = 1e-7 * diag if tol is None else float(tol)
    required = checker.clearance
    t = spline.breakpoints
    iv = first_intervals(spline, initial_splits)
    best = np.inf
    lower_done = np.inf
    n_seen = 0
    witness: tuple[float, float, float] | None = None
    status = CertificateStatus.CERTIFIED
    exhausted = True
    known: tuple[FloatArray, BoolArray] | None = None  # the ends' clearances and validity, kept from the last round
    for _ in range(max_rounds):
        n_seen += iv.lo.size
        p_lo, p_hi, err = chords(spline, iv)
        ends = np.vstack([p_lo, p_hi])
        end_clear, ok_ends = _end_values(checker, iv, ends, known)
        best = min(best, float(end_clear.min()))
        bad = ~ok_ends
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            k = i % iv.lo.size
            s_local = float(iv.lo[k] if i < iv.lo.size else iv.hi[k])
            witness = (float(t[iv.piece[k]] + s_local), float(ends[i, 0]), float(ends[i, 1]))
            status = CertificateStatus.COLLISION
            lower_done = min(lower_done, float(end_clear.min()))
            break
        # The ends' clearances bound the chord's from below (1-Lipschitz: (c(a) + c(b) - |ab|) / 2);
        # where that bound less the sag is at least the smallest clearance seen (and above the
        # requirement), the exact chord clearance would close the interval too and could not
        # lower the result (min with ``best``): it is not computed. The same certificate (the
        # bound lowered by 1e-12 of the diagonal, past any rounding of the ends' clearances).
        n_iv = iv.lo.size
        cheap = 0.5 * (end_clear[:n_iv] + end_clear[n_iv:] - np.hypot(*(p_hi - p_lo).T)) - err - 1e-12 * diag
        exact = ~((cheap >= best) & (cheap > required)) | (not CHEAP_CHORDS)
        lower = cheap.copy()
        if exact.any():
            lower[exact] = checker.clearance_of_segments(p_lo[exact], p_hi[exact]) - err[exact]
        open_ = (lower <= required) | (lower < best - tol)
        if (~open_).any():
            lower_done = min(lower_done, float(lower[~open_].min()))
        if not open_.any():
            exhausted = False
            break
        if 2 * int(open_.sum()) > max_intervals:
            break
        known = (end_clear.reshape(2, -1)[:, open_], ok_ends.reshape(2, -1)[:, open_])
        iv = halved(iv, open_)
    if exhausted and status is CertificateStatus.CERTIFIED:
        # Resolution or budget exhausted: what is still open keeps its last lower bound.
        lower_done = min(lower_done, float(lower[open_].min()))
        if (lower[open_] <= required).any():
            status = CertificateStatus.UNDECIDED
    return Certificate(
        status=status,
        required_clearance=required,
        min_clearance=best,
        min_clearance_lower=min(lower_done, best),
        witness=witness,
        n_intervals=n_seen,
        tol=tol,
    )


#: the bracket of a measured collision's depth, x the domain's diagonal (as ``splinepath check``'s)
MEASURE_TOL = 1e-9


def measure_collision(
    spline: CubicCurve,
    checker: CollisionChecker,
    certificate: Certificate,
    *,
    tol: float | None = None,
    initial_splits: int = 32,
    max_rounds: int = 64,
    max_intervals: int = 1 << 18,
) -> Certificate:
    """``certificate`` (of ``spline`` in ``checker``) with a collision measured on the continuous
    curve: its deepest point, and the curve's minimum *signed* clearance bracketed within ``tol``.

    The signed clearance is ``checker.signed_distance`` (negative inside an obstacle or outside
    the domain; in the checker's clearance model, so a curve keeps the clearance where it is above
    ``checker.clearance``); it is 1-Lipschitz in position. On a parameter interval whose chord
    ``a b`` has length ``d`` and the curve's distance from it is at most ``e`` (the sag bound of
    :func:`certify`), every point of the curve has signed clearance at least
    ``(f(a) + f(b) - d) / 2 - e``, and at least ``clearance_of_segments(a, b) - e`` where the chord
    stays out of the clearance zone (there the exact segment clearance is the signed one).
    Intervals are halved while that bound lies below the smallest value seen minus ``tol``.

    Parameters
    ----------
    spline : CubicCurve
    checker : CollisionChecker
    certificate : Certificate
        Of ``spline`` in ``checker``; returned unchanged unless its status is COLLISION.
    tol : float, metres, optional
        Width of the bracket; default :data:`MEASURE_TOL` x the domain's diagonal.

    Returns
    -------
    Certificate
        With ``min_clearance`` the signed clearance of the deepest point seen, ``witness`` that
        point, ``min_clearance_lower`` the proven lower bound (``min_clearance`` minus at most
        ``tol`` unless the budget ran out first), ``measure_tol`` the tolerance and
        ``n_intervals`` counting these intervals too.
    """
    if certificate.status is not CertificateStatus.COLLISION or certificate.witness is None:
        return certificate
    diag = checker.scenario.diagonal
    tol = MEASURE_TOL * diag if tol is None else float(tol)
    required = checker.clearance
    t = spline.breakpoints
    iv = first_intervals(spline, initial_splits)
    _, x_w, y_w = certificate.witness
    best = float(checker.signed_distance(np.array([[x_w, y_w]]))[0][0])
    best_at = certificate.witness
    lower_done = np.inf
    n_seen = 0
    lower = np.zeros(0)
    for _ in range(max_rounds):
        n_seen += iv.lo.size
        p_lo, p_hi, err = chords(spline, iv)
        f_lo = checker.signed_distance(p_lo)[0]
        f_hi = checker.signed_distance(p_hi)[0]
        for f, pts, s_loc in ((f_lo, p_lo, iv.lo), (f_hi, p_hi, iv.hi)):
            k = int(np.argmin(f))
            if f[k] < best:
                best = float(f[k])
                best_at = (float(t[iv.piece[k]] + s_loc[k]), float(pts[k, 0]), float(pts[k, 1]))
        chord = np.hypot(*(p_hi - p_lo).T)
        lower = 0.5 * (f_lo + f_hi - chord) - err
        seg = checker.clearance_of_segments(p_lo, p_hi)
        clear = seg > required  # the chord stays out of the zone: its exact clearance is the signed one
        lower[clear] = np.maximum(lower[clear], seg[clear] - err[clear])
        open_ = lower < best - tol
        if (~open_).any():
            lower_done = min(lower_done, float(lower[~open_].min()))
        lower = lower[open_]
        if not open_.any() or 2 * int(open_.sum()) > max_intervals:
            break
        iv = halved(iv, open_)
    if lower.size:  # the budget ran out: what is still open keeps its bound
        lower_done = min(lower_done, float(lower.min()))
    return dataclasses.replace(
        certificate, min_clearance=best, min_clearance_lower=min(lower_done, best), witness=best_at,
        n_intervals=certificate.n_intervals + n_seen, measure_tol=tol)
