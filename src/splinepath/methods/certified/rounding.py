"""A spline start that already follows the exact shortest path, its bends rounded.

The exact front-end (:func:`splinepath.planners.exact.visibility.tangent_search`) gives the
shortest path as straight tangent segments and arcs about the (grown)
obstacles' corners and circles. :func:`rounded_path` rebuilds that path a
margin ``m`` off them and with its bends rounded at a turn radius ``rho``:

* every arc's circle grows by the margin (radius ``r + m``), where the
  margin shrinks near an end of the path that lies closer than ``2 m`` to
  the circle (a start beside a corner);
* a bend whose radius ``r + m`` is under ``rho`` is replaced by a circle of
  radius ``rho`` that contains its circle and touches it where the bend
  turns half its angle — the rounding that adds ``(rho - r)(theta - 2 sin(theta / 2))``
  to an isolated bend. Bends of one winding whose roundings would overlap
  (joined by a segment shorter than their tangent lengths
  ``rho tan(theta / 2)``, e.g. a hairpin round a thin wall) form one bend,
  rounded by the circle of radius ``rho`` that holds their circles and
  bulges out least at the middle of their turn, as long as one such circle
  exists (one circle for every bend under ``2 rho`` apart bulged out up to
  ``rho`` between them for small turns);
* consecutive circles are joined by their tangent segments in the same
  windings. Where two rounded circles overlap so that no such segment exists
  (an S-bend whose turns are less than about two radii apart, or a rounded
  circle over an end), each touches its bend off the apex, toward the other
  (toward its arrival or departure point, where its circle is tangent to the
  exact path's segment), by the least tilt (bisection, plus 5 % of it) that
  makes the segment exist. A bend of small turn whose neighbours' roundings
  now pass it by (the path would turn the other way about it, by less than a
  quarter turn) is dropped; the certificate judges the segment that replaces it.

:func:`rounded_knots` samples that path into knots: dense on each arc (an
angle step small against ``sqrt(m / R)``), geometrically graded along each
segment away from the arcs, so that the C2 cubic spline through them (chord
parameters) stays within a small fraction of ``m`` of the path. That spline
goes to the certificate like any fitted curve; :func:`rounded_start` returns it
without any fit when it is certified and short enough.

The construction may not exist (the enlarged circles overlap even fully
tilted, a winding reverses); then :func:`rounded_path` returns None and the
fit starts from the seed polyline as before.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from ...curves.arcs import Arc, ArcPath
from ...curves.spline import PathSpline
from ...verify.certificate import Certificate, certify
from ...world.collision import CollisionChecker
from .objectives import sample_parameters
from .rounding_kernels import farthest_center, graded_cuts
from ..._types import FloatArray


TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class _Disc:
    center: FloatArray
    radius: float
    wind: float  # +1 counter-clockwise, -1 clockwise, 0 an end point
    sweep: float  # |sweep| of the front-end's bend(s) it replaces
    margin: float  # the margin it keeps from the front-end's circles


@dataclass(frozen=True)
class RoundedPath:
    """The shortest path a margin off the obstacles, its bends rounded.

    Attributes
    ----------
    arcs : list of (center, radius, start angle, signed sweep)
        One per bend, in order.
    segments : list of (a, b)
        ``segments[i]`` joins arc ``i - 1`` (the start for ``i = 0``) to arc
        ``i`` (the goal for the last).
    margin : float, metres
        The smallest margin kept from the front-end's circles.
    length : float, metres
    groups : list of tuple of int
        The front-end's bends (:func:`bends` indices) each arc replaces.
    """

    arcs: list[tuple[FloatArray, float, float, float]]
    segments: list[tuple[FloatArray, FloatArray]]
    margin: float
    length: float
    groups: list[tuple[int, ...]]

    def near(self, point: FloatArray) -> tuple[int, ...]:
        """The bends whose rounding shapes the piece of the path nearest ``point``: an arc's own,
        or both ends' of a segment."""
        best = math.inf
        out: tuple[int, ...] = ()
        n = len(self.arcs)
        for k, (a, b) in enumerate(self.segments):
            ab = b - a
            f = float(np.clip((point - a) @ ab / max(float(ab @ ab), 1e-300), 0.0, 1.0))
            d = math.dist(point, a + f * ab)
            if d < best:
                best = d
                out = (self.groups[k - 1] if k > 0 else ()) + (self.groups[k] if k < n else ())
        for k, (c, r, _, _) in enumerate(self.arcs):
            d = abs(math.dist(point, c) - r)
            if d < best:
                best, out = d, self.groups[k]
        return out


def _half_tan(sweep: float) -> float:
    """tan(|sweep| / 2), capped at 1 (a quarter turn) for bends that turn further."""
    return math.tan(min(abs(sweep), 0.5 * math.pi) / 2.0)


def _tangent(d1: _Disc, d2: _Disc) -> tuple[FloatArray, FloatArray] | None:
    """The segment leaving ``d1`` and reaching ``d2`` in their windings, or None if none exists."""
    delta = d2.center - d1.center
    dist2 = float(delta @ delta)
    k = d2.wind * d2.radius - d1.wind * d1.radius
    l2 = dist2 - k * k
    if not l2 > 1e-24 * max(dist2, 1e-300):
        return None
    length = math.sqrt(l2)
    rot = np.array([-delta[1], delta[0]])
    d = (length * delta - k * rot) / dist2
    n = np.array([-d[1], d[0]])
    return d1.center - d1.wind * d1.radius * n, d2.center - d2.wind * d2.radius * n


def _farthest_center(centers: FloatArray, room: FloatArray, u: FloatArray) -> FloatArray | None:
    """The point ``c`` of largest ``c . u`` with ``|c - centers[i]| <= room[i]`` for all ``i``, or None
    (:func:`~.rounding_kernels.farthest_center`: one disc's own farthest point or a crossing of
    two of the circles)."""
    found, x, y = farthest_center(np.ascontiguousarray(centers, dtype=float), np.ascontiguousarray(room, dtype=float),
                                  float(u[0]), float(u[1]))
    return np.array([x, y]) if found else None


def rounded_path(
    tangent: ArcPath, *, margin: float | FloatArray, radius: float | FloatArray
) -> RoundedPath | None:
    """The front-end's path ``margin`` off its circles, bends rounded at ``radius`` (see the module).

    ``margin`` and ``radius`` are one value or one per bend (the path's arcs of
    non-zero sweep, in order). Returns None when the construction does not exist.
    """
    out = rounded_or_faults(tangent, margin, radius)
    return out if isinstance(out, RoundedPath) else None


def bends(tangent: ArcPath) -> list[Arc]:
    """The arcs of non-zero sweep of the front-end's path, in order."""
    return [p for p in tangent.pieces if isinstance(p, Arc) and abs(p.sweep) >= 1e-12]


def rounded_or_faults(
    tangent: ArcPath, margin: float | FloatArray, radius: float | FloatArray,
    tilt: float | FloatArray = 0.5, apart: NDArray[np.bool_] | None = None,
) -> RoundedPath | tuple[int, ...]:
    """:func:`rounded_path`, or the indices of the bends at fault where the construction does not exist
    (none: no path to round).

    ``tilt`` (one value or one per bend, in [0, 1]): where a bend rounded alone touches its circle,
    as the fraction of its turn (0.5: the apex; 0: where it arrives, so that the rounding does not
    bulge across the segment before it, all of it across the one after; see :func:`room_tilts`).
    A bend tilted off 0.5 keeps its tilt (the tilting of overlapping roundings leaves it alone).
    ``apart[j]`` (one per bend): bend ``j`` is not rounded in one circle with the bend before it
    (the segment between them runs along a passage too narrow for that circle's bulge).
    """
    if not tangent.pieces:
        return ()
    start = np.asarray(tangent.points[0], dtype=float)
    goal = np.asarray(tangent.points[-1], dtype=float)
    arcs = bends(tangent)
    ms = np.broadcast_to(np.asarray(margin, dtype=float), (len(arcs),))
    rhos = np.broadcast_to(np.asarray(radius, dtype=float), (len(arcs),))
    fs = np.broadcast_to(np.asarray(tilt, dtype=float), (len(arcs),))
    gaps: list[float] = []  # segment length before each arc
    gap = math.inf
    for piece in tangent.pieces:
        if isinstance(piece, Arc):
            if abs(piece.sweep) >= 1e-12:
                gaps.append(gap)
        else:
            gap = math.dist(piece[0], piece[1])

    def own_margin(k: int) -> float:
        # The margin shrinks beside an end that lies within 2 m of the circle.
        a = arcs[k]
        mk = float(ms[k])
        for end in (start, goal):
            mk = min(mk, 0.5 * (math.dist(end, a.center) - a.radius))
        return mk

    # Each disc is built from its group of bends and a tilt f in [0, 1]: it touches the group's
    # circles at the direction the turn reaches after the fraction f of its turning (0.5: the apex).
    specs: list[tuple[list[int], NDArray[np.float64], float]] = []  # group, its margins, rho
    i = 0
    while i < len(arcs):
        a = arcs[i]
        mi = own_margin(i)
        if not mi > 0.0:
            return (i,)
        rho = float(rhos[i])
        if a.radius + mi >= rho:
            specs.append(([i], np.array([mi]), 0.0))
            i += 1
            continue
        # A group: following arcs of the same winding, small, whose roundings would overlap (the
        # segment between them shorter than the two tangent lengths rho tan(theta / 2) at their
        # apexes: a hairpin round a thin wall), as long as one circle of the radius holds them all.
        group = [i]
        j = i + 1
        while (j < len(arcs) and arcs[j].radius + own_margin(j) < rho and (apart is None or not apart[j])
               and (arcs[j].sweep > 0) == (a.sweep > 0)
               and gaps[j] < rho * (_half_tan(arcs[j - 1].sweep) + _half_tan(arcs[j].sweep))):
            if not own_margin(j) > 0.0:
                return (j,)
            cs = np.array([arcs[g].center for g in (*group, j)], dtype=float)
            room = rho - np.array([arcs[g].radius + own_margin(g) for g in (*group, j)])
            if _farthest_center(cs, room, np.array([1.0, 0.0])) is None:
                break  # no circle of the radius holds them: the next disc starts here
            group.append(j)
            j += 1
        margins = np.array([own_margin(k) for k in group])
        specs.append((group, margins, rho))
        i = j

    def disc(k: int, f: float) -> _Disc | None:
        group, margins, rho = specs[k]
        a = arcs[group[0]]
        wind = 1.0 if a.sweep > 0 else -1.0
        if rho == 0.0:  # the bend's own circle, grown by the margin
            return _Disc(np.asarray(a.center, dtype=float), a.radius + float(margins[0]), wind, abs(a.sweep),
                         float(margins[0]))
        total = sum(arcs[g].sweep for g in group)
        ang = a.start + f * total
        u = np.array([math.cos(ang), math.sin(ang)])
        cs = np.array([arcs[g].center for g in group], dtype=float)
        rs = np.array([arcs[g].radius for g in group]) + margins
        # The circle of the radius that holds the group's circles and bulges out least along u.
        c = _farthest_center(cs, rho - rs, -u)
        return None if c is None else _Disc(c, rho, wind, abs(total), float(margins.min()))

    end_margin = float(ms.max(initial=0.0))
    tilts = [float(fs[g[0]]) if len(g) == 1 and r > 0.0 else 0.5 for g, _, r in specs]
    made: list[_Disc] = []
    for k in range(len(specs)):
        d = disc(k, tilts[k])
        if d is None:
            return tuple(specs[k][0])  # the group does not fit in one circle of the radius
        made.append(d)
    alive = list(range(len(specs)))  # the specs whose disc the path wraps
    while True:
        out = _joined(start, goal, end_margin, [made[q] for q in alive], [tilts[q] for q in alive],
                      [specs[q][2] > 0.0 for q in alive], lambda j, f: disc(alive[j], f))
        if isinstance(out, int):  # a disc the path no longer wraps: that bend's corner is passed by
            del alive[out]
            continue
        if isinstance(out, list):
            return tuple(b for j in out for b in specs[alive[j]][0])
        discs, segments, new_tilts = out
        for j, q in enumerate(alive):
            made[q], tilts[q] = discs[j + 1], new_tilts[j]
        break
    groups = [tuple(specs[q][0]) for q in alive]
    out_arcs: list[tuple[FloatArray, float, float, float]] = []
    length = sum(math.dist(a, b) for a, b in segments)
    for k, d in enumerate(discs[1:-1], start=1):
        p_in, p_out = segments[k - 1][1], segments[k][0]
        a_in = math.atan2(p_in[1] - d.center[1], p_in[0] - d.center[0])
        sweep = _wrap(d, p_in, p_out)
        out_arcs.append((d.center, d.radius, a_in, d.wind * sweep))
        length += d.radius * sweep
    return RoundedPath(out_arcs, segments, min(d.margin for d in discs[1:-1]) if len(discs) > 2 else
                       discs[0].margin, float(length), groups)


def _wrap(d: _Disc, p_in: FloatArray, p_out: FloatArray) -> float:
    """How far the path turns about disc ``d`` from ``p_in`` to ``p_out`` in its winding, in [0, 2 pi)."""
    a_in = math.atan2(p_in[1] - d.center[1], p_in[0] - d.center[0])
    a_out = math.atan2(p_out[1] - d.center[1], p_out[0] - d.center[0])
    sweep = (d.wind * (a_out - a_in)) % TWO_PI
    return 0.0 if sweep > TWO_PI - 1e-9 else sweep


def _joined(
    start: FloatArray, goal: FloatArray, end_margin: float, inner: list[_Disc], tilts: list[float],
    movable: list[bool], rebuild: Callable[[int, float], _Disc | None],
) -> tuple[list[_Disc], list[tuple[FloatArray, FloatArray]], list[float]] | list[int] | int:
    """The tangent segments joining the ends through the discs ``inner`` in order.

    Where two consecutive discs (or a disc and an end) overlap so that no segment exists, the
    movable ones (rounded, not tilted yet) are rebuilt tilted toward each other (``rebuild(j, f)``:
    disc ``j`` touching its bends at the fraction ``f`` of their turn). Returns the discs (ends
    included), segments and tilts; or the list of the discs at fault when no segment exists; or
    the index of a disc the path turns the wrong way about by less than a quarter turn (its bend is
    passed by: the caller drops it).
    """
    discs = [_Disc(start, 0.0, 0.0, 0.0, end_margin), *inner, _Disc(goal, 0.0, 0.0, 0.0, end_margin)]
    tilts = list(tilts)
    n = len(inner)

    def tilt(k: int) -> tuple[FloatArray, FloatArray] | None:
        # Segment k (from discs[k] to discs[k + 1]) with the movable of the two discs turned toward
        # each other by the least tilt (bisection) that makes it exist; None if the full tilt does not.
        moving = [(j - 1, sign) for j, sign in ((k, 1.0), (k + 1, -1.0))
                  if 1 <= j <= n and movable[j - 1] and tilts[j - 1] == 0.5]
        if not moving:
            return None

        def build(tau: float) -> tuple[list[_Disc], tuple[FloatArray, FloatArray] | None] | None:
            pair = [discs[k], discs[k + 1]]
            new: list[_Disc] = []
            for q, sign in moving:
                d = rebuild(q, 0.5 + 0.5 * sign * tau)
                if d is None:
                    return None
                new.append(d)
                pair[q + 1 - k] = d
            return new, _tangent(pair[0], pair[1])

        full = build(1.0)
        if full is None or full[1] is None:
            return None
        lo, hi = 0.0, 1.0
        while hi - lo > 1e-3:
            mid = 0.5 * (lo + hi)
            got = build(mid)
            if got is not None and got[1] is not None:
                hi = mid
            else:
                lo = mid
        # A little past the least tilt, so that the segment is not a point where the curvature flips.
        tau = min(1.0, 1.05 * hi)
        chosen = build(tau)
        if chosen is None or chosen[1] is None:
            tau, chosen = 1.0, full
        for (q, sign), d in zip(moving, chosen[0]):
            tilts[q] = 0.5 + 0.5 * sign * tau
            discs[q + 1] = d
        return chosen[1]

    segments: list[tuple[FloatArray, FloatArray]] = []
    for k in range(n + 1):  # (tilting may replace the discs as it goes)
        seg = _tangent(discs[k], discs[k + 1])
        if seg is None:
            before = tilts[k - 1] if k >= 1 else 0.5
            seg = tilt(k)
            if seg is None:
                return [j for j in (k - 1, k) if 0 <= j < n]
            if k >= 1 and tilts[k - 1] != before:  # disc k moved: the segment reaching it again
                prev = _tangent(discs[k - 1], discs[k])
                if prev is None:
                    return [j for j in (k - 2, k - 1) if 0 <= j < n]
                segments[-1] = prev
        segments.append(seg)
    for k in range(1, n + 1):
        d = discs[k]
        sweep = _wrap(d, segments[k - 1][1], segments[k][0])
        if sweep > d.sweep + 0.5 * math.pi:
            # The winding reversed: the circle is no longer wrapped as the bend was.
            return k - 1 if TWO_PI - sweep < 0.5 * math.pi else [k - 1]
    return discs, segments, tilts


def _graded(a: FloatArray, b: FloatArray, h_a: float, h_b: float, h_max: float, growth: float) -> FloatArray:
    """Points strictly inside segment ``a``-``b``: steps ``h_a`` at ``a`` and ``h_b`` at ``b`` growing by
    ``growth`` toward the middle, at most ``h_max`` (:func:`~.rounding_kernels.graded_cuts`)."""
    length = math.dist(a, b)
    if length <= 0.0:
        return np.zeros((0, 2))
    f = graded_cuts(length, float(h_a), float(h_b), float(h_max), float(growth))
    out: FloatArray = a[None, :] + f[:, None] * (b - a)[None, :]
    return out


def rounded_knots(path: RoundedPath, *, spacing: float, growth: float = 1.6) -> FloatArray:
    """Knots along ``path`` for an interpolating C2 cubic spline (see the module), shape (U, 2).

    Parameters
    ----------
    path : RoundedPath
    spacing : float, metres
        Largest step between knots along a segment.
    growth : float
        Ratio of consecutive steps along a segment.
    """
    m = max(path.margin, 1e-300)
    steps: list[float] = []  # the knot step on each arc
    arc_pts: list[FloatArray] = []
    for center, rad, a0, sweep in path.arcs:
        delta = min(math.pi / 16, max(math.sqrt(0.5 * m / rad), math.pi / 256))
        n = max(int(math.ceil(abs(sweep) / delta - 1e-9)), 6)
        ang = a0 + np.linspace(0.0, sweep, n + 1)
        arc_pts.append(np.column_stack([center[0] + rad * np.cos(ang), center[1] + rad * np.sin(ang)]))
        steps.append(rad * min(delta, abs(sweep) / n if sweep else delta))
    pts: list[FloatArray] = []
    n_arcs = len(path.arcs)
    for k, (a, b) in enumerate(path.segments):
        h_a = steps[k - 1] if k > 0 else spacing
        h_b = steps[k] if k < n_arcs else spacing
        h_a = max(h_a, 1e-12 * spacing)
        h_b = max(h_b, 1e-12 * spacing)
        if k == 0:
            pts.append(a[None])
        pts.append(_graded(a, b, h_a, h_b, spacing, growth))
        if k < n_arcs:
            pts.append(arc_pts[k])  # its first point is b
        else:
            pts.append(b[None])
    out = np.vstack(pts)
    keep = np.r_[True, np.hypot(*np.diff(out, axis=0).T) > 1e-12 * max(spacing, 1e-300)]
    keep[-1] = True
    out = out[keep]
    if out.shape[0] >= 3 and math.dist(out[-1], out[-2]) <= 1e-12 * spacing:
        out = np.delete(out, -2, axis=0)
    return out


# -- the rounded start: the spline through the rounded path, when it certifies ----------
@dataclass(frozen=True)
class SmoothingResult:
    """A certified curve and how it was made: the rounded start's (:func:`rounded_start`) or the fit's
    (:func:`~.fit.smooth_certified`).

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
    verify_s : float, seconds
        Spent in the certificates (of every try).
    """

    spline: PathSpline
    certificate: Certificate
    margin: float
    n_rounds: int
    nfev: int
    history: FloatArray
    verify_s: float = 0.0




def certify_timed(spline: PathSpline, checker: CollisionChecker, initial_splits: int = 32) -> tuple[Certificate, float]:
    """:func:`~splinepath.verify.certificate.certify` and the seconds it took."""
    t0 = time.perf_counter()
    cert = certify(spline, checker, initial_splits=initial_splits)
    return cert, time.perf_counter() - t0


def spare_width(arcs: list[Arc], checker: CollisionChecker, reach: float, steps: int = 12) -> FloatArray:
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



def side_room(tangent: ArcPath, checker: CollisionChecker, reach: float, steps: int = 24
              ) -> tuple[FloatArray, FloatArray]:
    """Free room beyond the clearance beside the segments at each bend: how far, up to ``reach``,
    the half of the segment arriving at (leaving) the bend next to it can be moved out, along the
    bend's outward normal where it arrives (leaves), and stay valid (bisection to
    ``reach / 2^steps``); ``inf`` when the whole reach is free. A segment shorter than 1e-12 m, or
    none (an end), has ``inf``.

    A bend rounded at a radius larger than its own bulges across both segments
    (:func:`room_tilts`); in a passage barely wider than the clearance that bulge meets the wall
    across the passage, which the room at the bend's apex (:func:`spare_width`) does not see.
    """
    arcs = bends(tangent)
    n = len(arcs)
    segs: list[tuple[FloatArray, FloatArray] | None] = []  # the segment before each bend, then the last
    last: tuple[FloatArray, FloatArray] | None = None
    for piece in tangent.pieces:
        if isinstance(piece, Arc):
            if abs(piece.sweep) >= 1e-12:
                segs.append(last)
                last = None
        else:
            last = (np.asarray(piece[0], dtype=float), np.asarray(piece[1], dtype=float))
    segs.append(last)
    rows: list[tuple[int, int, FloatArray, FloatArray, FloatArray]] = []  # bend, side, near end, middle, normal
    for k, a in enumerate(arcs):
        for side, seg, ang in ((0, segs[k], a.start), (1, segs[k + 1], a.start + a.sweep)):
            if seg is None or math.dist(seg[0], seg[1]) < 1e-12:
                continue
            near = seg[1] if side == 0 else seg[0]
            rows.append((k, side, near, 0.5 * (seg[0] + seg[1]), np.array([math.cos(ang), math.sin(ang)])))
    room = np.full((2, n), np.inf)
    if not rows:
        return room[0], room[1]
    p = np.array([r[2] for r in rows])
    q = np.array([r[3] for r in rows])
    u = np.array([r[4] for r in rows])
    far = checker.segments_valid(p + reach * u, q + reach * u)
    lo = np.zeros(len(rows))
    hi = np.full(len(rows), reach)
    open_ = np.flatnonzero(~far)
    for _ in range(steps if open_.size else 0):
        half = 0.5 * (lo[open_] + hi[open_])
        off = half[:, None] * u[open_]
        ok = checker.segments_valid(p[open_] + off, q[open_] + off)
        lo[open_] = np.where(ok, half, lo[open_])
        hi[open_] = np.where(ok, hi[open_], half)
    got = np.where(far, np.inf, lo)
    for i, (k, side, _, _, _) in enumerate(rows):
        room[side, k] = got[i]
    return room[0], room[1]


def _joining_lengths(tangent: ArcPath) -> FloatArray:
    """The length of the segment arriving at each bend (the start's for the first), shape (bends,)."""
    out: list[float] = []
    gap = 0.0
    for piece in tangent.pieces:
        if isinstance(piece, Arc):
            if abs(piece.sweep) >= 1e-12:
                out.append(gap)
                gap = 0.0
        else:
            gap += math.dist(piece[0], piece[1])
    return np.asarray(out, dtype=float)


def room_tilts(arcs: list[Arc], margin: FloatArray, radius: FloatArray, room_in: FloatArray,
               room_out: FloatArray, share: float = 0.5) -> tuple[FloatArray, FloatArray]:
    """Tilts and radii at which each bend's rounding bulges across its segments by at most
    ``share`` x the room beside them (:func:`side_room`).

    A bend of turn ``theta`` on a circle of radius ``a = r + m`` rounded by a circle of radius
    ``rho`` that touches it at the fraction ``f`` of its turn lies within
    ``m + (rho - a)(1 - cos(f theta))`` of the segment it arrives by and
    ``m + (rho - a)(1 - cos((1 - f) theta))`` of the one it leaves by. The tilt is the one nearest
    0.5 that keeps both under the share of their room (a doorway's bend turns after the door); where
    none does at ``radius``, the radius is the largest for which one does (then tighter than asked:
    the curvature proof will say so).

    Returns
    -------
    tilt, radius : ndarray, shape (len(arcs),)
    """
    tilt = np.full(len(arcs), 0.5)
    rho = np.array(radius, dtype=float)
    for k, arc in enumerate(arcs):
        theta = min(abs(arc.sweep), math.pi)
        a = arc.radius + float(margin[k])
        if not rho[k] > a or theta <= 0.0:
            continue
        lim_in = share * float(room_in[k]) - float(margin[k])
        lim_out = share * float(room_out[k]) - float(margin[k])

        def most(lim: float, d: float) -> float:
            # the largest fraction f of the turn with d (1 - cos(f theta)) <= lim
            if lim >= d * (1.0 - math.cos(theta)):
                return 1.0
            return 0.0 if lim <= 0.0 else math.acos(1.0 - lim / d) / theta

        d = rho[k] - a
        hi_f, lo_f = most(lim_in, d), 1.0 - most(lim_out, d)
        if lo_f <= hi_f:
            tilt[k] = min(max(0.5, lo_f), hi_f)
            continue
        lo_d, hi_d = 0.0, d  # the largest excess radius for which a tilt exists
        for _ in range(40):
            mid = 0.5 * (lo_d + hi_d)
            if mid <= 0.0 or 1.0 - most(lim_out, mid) <= most(lim_in, mid):
                lo_d = mid
            else:
                hi_d = mid
        rho[k] = a + lo_d
        if lo_d > 0.0:
            tilt[k] = min(max(0.5, 1.0 - most(lim_out, lo_d)), most(lim_in, lo_d))
    return tilt, rho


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
    tries: int = 10,
) -> tuple[SmoothingResult | None, bool, float]:
    """The spline through the exact path a margin off the obstacles, bends rounded
    (:mod:`splinepath.methods.certified.rounding`), when it needs no fit.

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
    Where every bend is at the radius but the spline's sampled curvature
    overshoots ``1 / min_turn_radius`` (a short segment between two
    roundings), the bends there are rounded wider by the excess, at once: that
    try is certified only when a later one fails, none is left or one turns
    tighter, and where it is not certified the tries go back to it and on from
    its failure, as they would have at its turn. So the curves are those of
    certifying each try first, but where a try rounded wider is certified at
    the radius while one put off before it would not have been (the wider one
    is returned); most such tries are certified, and their certificate and
    arc length are saved.

    Returns
    -------
    result : SmoothingResult or None
        The curve (certified), or None when no try certified.
    full : bool
        Every bend was rounded at the full radius and the sampled curvature
        stays under ``1 / min_turn_radius`` (always true without a radius).
    verify_s : float, seconds
        Spent in the certificates.
    """
    arcs = bends(tangent)
    rhos = np.full(len(arcs), ROUNDING_OVERSHOOT * float(min_turn_radius))
    ms = np.minimum(float(margin), 0.3 * spare_width(arcs, checker, 8.0 * float(margin)))
    # The room beside each bend's segments: in a passage barely wider than the clearance the
    # margin and the rounding's bulge must fit across it (a doorway's bends turn outside the door).
    room_in, room_out = side_room(tangent, checker, max(8.0 * float(margin), float(rhos.max(initial=0.0))))
    ms = np.minimum(ms, 0.3 * np.minimum(room_in, room_out))
    # Two bends whose one rounding circle would bulge (its sagitta over the segment between them)
    # further than half the room beside that segment are rounded apart.
    joins = _joining_lengths(tangent)
    room_between = np.r_[np.inf, np.minimum(room_out[:-1], room_in[1:])] if len(arcs) else np.zeros(0)
    apart = 0.5 * room_between < ms + joins**2 / (8.0 * np.maximum(rhos, 1e-300))
    quartered = np.zeros(len(arcs), dtype=np.int64)

    def relax(at_fault: list[int]) -> None:
        # A bend at fault first keeps less margin (twice a quarter), and only then turns tighter:
        # in a dense world the margin alone often pushes the path into an obstacle it passes by.
        idx = np.unique(np.asarray(at_fault, dtype=np.int64))
        done = quartered[idx] >= 2
        rhos[idx[done]] *= 0.5
        ms[idx[~done]] *= 0.25
        quartered[idx[~done]] += 1

    verify_s = 0.0
    kept: SmoothingResult | None = None  # certified, but turning tighter than the radius somewhere
    # A try whose spline overshoots the radius with every bend at it is rounded wider at once, its
    # certificate put off (``deferred``, with the radii before the widening): the tries go on as if
    # it were certified, as it most often is. Where a later try fails (or no try is left, or one
    # turns tighter), the deferred ones are certified in order, as they would have been at their
    # turn (:func:`resolve`), and where one is not, the tries go back to it and on from its failure.
    deferred: list[tuple[RoundedPath, PathSpline, FloatArray]] = []
    left = tries
    speculate = True  # (once the tries have gone back, each is certified first)

    def proven(built: RoundedPath, cert: Certificate) -> bool:
        return cert.collision_free and cert.min_clearance_lower - checker.clearance >= 0.25 * built.margin

    def made(built: RoundedPath, spline: PathSpline, cert: Certificate) -> SmoothingResult:
        return SmoothingResult(spline=spline, certificate=cert, margin=built.margin, n_rounds=0, nfev=0,
                               history=np.array([spline.length()]))

    def too_long(result: SmoothingResult, built: RoundedPath) -> bool:  # (the fit does better)
        return float(result.history[0]) > built.length * (1.0 + 5e-4)

    def failed(built: RoundedPath, cert: Certificate) -> None:
        # where the certificate found a collision, the bends nearest it keep less margin; else all
        nonlocal ms
        if cert.witness is not None and arcs:
            relax(list(built.near(np.array(cert.witness[1:]))))
        else:
            ms *= 0.25

    def resolve() -> str:
        """The deferred tries certified in order: "ok" (each certified; the first kept), "stop" (one
        certified but longer than its rounded path: give up, as at its turn), "back" (one not
        certified: the radii back to its, relaxed at its failure, its later tries given back)."""
        nonlocal kept, left, verify_s, speculate
        for q, (built_d, spline_d, rhos_d) in enumerate(deferred):
            cert_d, dt = certify_timed(spline_d, checker, initial_splits=2)
            verify_s += dt
            if proven(built_d, cert_d):
                first = made(built_d, spline_d, cert_d)
                if too_long(first, built_d):
                    deferred.clear()
                    return "stop"
                kept = kept or first
                continue
            rhos[:] = rhos_d
            left += len(deferred) - q
            deferred.clear()
            failed(built_d, cert_d)
            speculate = False
            return "back"
        deferred.clear()
        return "ok"

    def widen(spline: PathSpline, built: RoundedPath, s: FloatArray, excess: FloatArray) -> None:
        # Every bend at the radius, yet the spline overshoots it (a short segment between two
        # roundings): those bends are rounded wider, by the excess.
        over = np.flatnonzero(excess > 1.0)
        piece = np.searchsorted(spline.breakpoints, s[over], side="right") - 1
        for p in np.unique(piece):
            worst = over[piece == p][int(np.argmax(excess[over[piece == p]]))]
            near = list(built.near(spline(s[worst:worst + 1])[0]))
            rhos[near] *= 1.02 * float(excess[worst])

    while True:
        if left == 0:
            outcome = resolve()
            if outcome == "back":
                continue
            if outcome == "stop":
                return None, False, verify_s
            break
        left -= 1
        tilts, rhos[:] = room_tilts(arcs, ms, rhos, room_in, room_out)
        built = rounded_or_faults(tangent, ms, rhos, tilts, apart)
        if not isinstance(built, RoundedPath):
            if not built:
                return None, False, verify_s
            outcome = resolve()
            if outcome == "stop":
                return None, False, verify_s
            if outcome == "ok":
                relax(list(built))  # no such path: the bends at fault keep less margin, then turn tighter
            continue
        knots = rounded_knots(built, spacing=spacing, growth=2.0)
        if knots.shape[0] < 2:
            return None, False, verify_s
        spline = PathSpline(knots)
        at_radius = bool((rhos >= ROUNDING_OVERSHOOT * min_turn_radius).all())
        if min_turn_radius > 0.0:
            s = sample_parameters(spline.breakpoints, 16)
            excess = np.abs(spline.curvature(s)) * min_turn_radius
            if at_radius and float(excess.max()) > 1.0 and speculate:
                deferred.append((built, spline, rhos.copy()))
                widen(spline, built, s, excess)
                continue
        cert, dt = certify_timed(spline, checker, initial_splits=2)
        verify_s += dt
        if proven(built, cert):
            result = made(built, spline, cert)
            if too_long(result, built):
                return None, False, verify_s
            if min_turn_radius <= 0.0 or (at_radius and float(excess.max()) <= 1.0):
                return replace(result, verify_s=verify_s), True, verify_s
            outcome = resolve()
            if outcome == "back":
                continue
            if outcome == "stop":
                return None, False, verify_s
            kept = kept or result
            if not at_radius:
                return replace(kept, verify_s=verify_s), False, verify_s
            widen(spline, built, s, excess)  # (the tries certify first now: this one was)
            continue
        outcome = resolve()
        if outcome == "stop":
            return None, False, verify_s
        if outcome == "ok":
            failed(built, cert)
    return (None if kept is None else replace(kept, verify_s=verify_s)), False, verify_s
