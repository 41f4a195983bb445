"""A spline start that already follows the exact shortest path, its bends rounded.

The exact front-end (:func:`splinepath.visibility.tangent_search`) gives the
shortest path as straight tangent segments and arcs about the (grown)
obstacles' corners and circles. :func:`rounded_path` rebuilds that path a
margin ``m`` off them and with its bends rounded at a turn radius ``rho``:

* every arc's circle grows by the margin (radius ``r + m``), where the
  margin shrinks near an end of the path that lies closer than ``2 m`` to
  the circle (a start beside a corner);
* a bend whose radius ``r + m`` is under ``rho`` (bends joined by segments
  shorter than ``2 rho`` form one bend, as in
  :func:`splinepath.frontend.curvature_allowance`) is replaced by a circle of
  radius ``rho`` that contains its circles and touches them where the bend
  turns half its angle — the rounding that adds ``(rho - r)(theta - 2 sin(theta / 2))``
  to an isolated bend;
* consecutive circles are joined by their tangent segments in the same
  windings.

:func:`rounded_knots` samples that path into knots: dense on each arc (an
angle step small against ``sqrt(m / R)``), geometrically graded along each
segment away from the arcs, so that the C2 cubic spline through them (chord
parameters) stays within a small fraction of ``m`` of the path. That spline
goes to the certificate like any fitted curve; :mod:`splinepath.smoothing`
returns it without optimizing when it is certified and short enough.

The construction may not exist (the enlarged circles overlap an end, a
winding reverses); then :func:`rounded_path` returns None and the fit starts
from the seed polyline as before.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .visibility import Arc, TangentPath

FloatArray = NDArray[np.float64]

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
    """The point ``c`` of largest ``c . u`` with ``|c - centers[i]| <= room[i]`` for all ``i``, or None.

    The feasible set is an intersection of discs: its farthest point along ``u``
    is one disc's own farthest point or a crossing of two of the circles.
    """
    if (room < 0.0).any():
        return None
    cand = [centers + room[:, None] * u[None, :]]
    n = centers.shape[0]
    for i in range(n):
        for j in range(i + 1, n):
            d = centers[j] - centers[i]
            dist = math.hypot(d[0], d[1])
            if dist == 0.0 or dist > room[i] + room[j] or dist < abs(room[i] - room[j]):
                continue
            a = (room[i] ** 2 - room[j] ** 2 + dist**2) / (2.0 * dist)
            h = math.sqrt(max(room[i] ** 2 - a * a, 0.0))
            base = centers[i] + a * d / dist
            perp = np.array([-d[1], d[0]]) / dist
            cand.append(np.vstack([base + h * perp, base - h * perp]))
    pts = np.vstack(cand)
    tol = 1e-12 * max(float(room.max()), 1e-300)
    ok = (np.hypot(*(pts[:, None, :] - centers[None, :, :]).transpose(2, 0, 1)) <= room[None, :] + tol).all(axis=1)
    if not ok.any():
        return None
    pts = pts[ok]
    best: FloatArray = pts[int(np.argmax(pts @ u))]
    return best


def rounded_path(
    tangent: TangentPath, *, margin: float | FloatArray, radius: float | FloatArray
) -> RoundedPath | None:
    """The front-end's path ``margin`` off its circles, bends rounded at ``radius`` (see the module).

    ``margin`` and ``radius`` are one value or one per bend (the path's arcs of
    non-zero sweep, in order). Returns None when the construction does not exist.
    """
    out = _rounded(tangent, margin, radius)
    return out if isinstance(out, RoundedPath) else None


def bends(tangent: TangentPath) -> list[Arc]:
    """The arcs of non-zero sweep of the front-end's path, in order."""
    return [p for p in tangent.pieces if isinstance(p, Arc) and abs(p.sweep) >= 1e-12]


def _rounded(tangent: TangentPath, margin: float | FloatArray, radius: float | FloatArray) -> RoundedPath | int:
    """:func:`rounded_path`, or the index of the bend where the construction failed (-1: none)."""
    if not tangent.found or not tangent.pieces:
        return -1
    start = np.asarray(tangent.points[0], dtype=float)
    goal = np.asarray(tangent.points[-1], dtype=float)
    arcs = bends(tangent)
    ms = np.broadcast_to(np.asarray(margin, dtype=float), (len(arcs),))
    rhos = np.broadcast_to(np.asarray(radius, dtype=float), (len(arcs),))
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

    discs = [_Disc(start, 0.0, 0.0, 0.0, float(ms.max(initial=0.0)))]
    owner = [-1]  # the first bend of each disc
    groups: list[tuple[int, ...]] = []
    i = 0
    while i < len(arcs):
        a = arcs[i]
        mi = own_margin(i)
        if not mi > 0.0:
            return i
        wind = 1.0 if a.sweep > 0 else -1.0
        rho = float(rhos[i])
        if a.radius + mi >= rho:
            discs.append(_Disc(np.asarray(a.center, dtype=float), a.radius + mi, wind, abs(a.sweep), mi))
            owner.append(i)
            groups.append((i,))
            i += 1
            continue
        # A group: following arcs of the same winding, small, joined by segments under 2 rho.
        group = [i]
        j = i + 1
        while (j < len(arcs) and gaps[j] < 2.0 * rho and arcs[j].radius + own_margin(j) < rho
               and (arcs[j].sweep > 0) == (a.sweep > 0)):
            group.append(j)
            j += 1
        margins = np.array([own_margin(k) for k in group])
        if not (margins > 0.0).all():
            return group[int(np.argmin(margins))]
        total = sum(arcs[k].sweep for k in group)
        mid = a.start + 0.5 * total  # radial direction halfway through the turn
        u = np.array([math.cos(mid), math.sin(mid)])
        cs = np.array([arcs[k].center for k in group], dtype=float)
        rs = np.array([arcs[k].radius for k in group]) + margins
        # The circle of the radius that holds the group's circles and bulges out least along u.
        c = _farthest_center(cs, rho - rs, -u)
        if c is None:
            return i  # the group does not fit in one circle of the radius
        discs.append(_Disc(c, rho, wind, abs(total), float(margins.min())))
        owner.append(i)
        groups.append(tuple(group))
        i = j
    discs.append(_Disc(goal, 0.0, 0.0, 0.0, discs[0].margin))
    owner.append(len(arcs) - 1)
    segments: list[tuple[FloatArray, FloatArray]] = []
    for k, (d1, d2) in enumerate(zip(discs[:-1], discs[1:])):
        seg = _tangent(d1, d2)
        if seg is None:
            return max(owner[k], owner[k + 1] if k + 1 < len(discs) - 1 else owner[k])
        segments.append(seg)
    out_arcs: list[tuple[FloatArray, float, float, float]] = []
    length = sum(math.dist(a, b) for a, b in segments)
    for k, d in enumerate(discs[1:-1], start=1):
        p_in, p_out = segments[k - 1][1], segments[k][0]
        a_in = math.atan2(p_in[1] - d.center[1], p_in[0] - d.center[0])
        a_out = math.atan2(p_out[1] - d.center[1], p_out[0] - d.center[0])
        sweep = (d.wind * (a_out - a_in)) % TWO_PI
        if sweep > TWO_PI - 1e-9:
            sweep = 0.0
        if sweep > d.sweep + 0.5 * math.pi:
            return owner[k]  # the winding reversed: the circle is no longer wrapped as the bend was
        out_arcs.append((d.center, d.radius, a_in, d.wind * sweep))
        length += d.radius * sweep
    return RoundedPath(out_arcs, segments, min(d.margin for d in discs[1:-1]) if len(discs) > 2 else
                       discs[0].margin, float(length), groups)


def _graded(a: FloatArray, b: FloatArray, h_a: float, h_b: float, h_max: float, growth: float) -> FloatArray:
    """Points strictly inside segment ``a``-``b``: steps ``h_a`` at ``a`` and ``h_b`` at ``b`` growing by
    ``growth`` toward the middle, at most ``h_max``."""
    length = math.dist(a, b)
    if length <= 0.0:
        return np.zeros((0, 2))
    steps_a: list[float] = []
    steps_b: list[float] = []
    sa, sb = h_a, h_b
    pos_a, pos_b = 0.0, 0.0
    while True:
        if pos_a + pos_b + min(sa, sb) >= length:
            break
        if sa <= sb:
            steps_a.append(sa)
            pos_a += sa
            sa = min(sa * growth, h_max)
        else:
            steps_b.append(sb)
            pos_b += sb
            sb = min(sb * growth, h_max)
    rest = length - pos_a - pos_b  # < min(sa, sb): spread it over the middle step
    cuts = np.cumsum(steps_a).tolist() + (length - np.cumsum(steps_b)[::-1]).tolist()
    if rest < 0.5 * min(sa, sb) and cuts:
        # Too short a middle step: drop the cut nearest the middle.
        cuts.pop(len(steps_a) - 1 if steps_a else 0)
    f = np.asarray(cuts) / length
    return a[None, :] + f[:, None] * (b - a)[None, :]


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
