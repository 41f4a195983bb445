"""The rounded start's small geometric kernels, compiled (:mod:`.rounding` calls them once per bend
and segment: in numpy their array set-up cost more than their arithmetic).

:func:`farthest_center` finds the farthest point along a direction of an intersection of discs;
:func:`graded_cuts` places the knots inside a segment, steps growing geometrically from its ends.
Both do the arithmetic of the numpy code they replace, in the same order.
"""

from __future__ import annotations

import math

import numpy as np

from ..._jit import jit
from ..._types import FloatArray


@jit
def farthest_center(centers: FloatArray, room: FloatArray, ux: float, uy: float) -> tuple[bool, float, float]:
    """The point ``c`` of largest ``c . u`` with ``|c - centers[i]| <= room[i]`` for all ``i``
    (within 1e-12 of the largest room), and whether one exists.

    The feasible set is an intersection of discs: its farthest point along ``u`` is one disc's own
    farthest point or a crossing of two of the circles. Candidates are tried in that order (each
    disc's, then each pair's two crossings); the first of the largest ``c . u`` is returned."""
    n = centers.shape[0]
    top = 1e-300
    for i in range(n):
        if room[i] < 0.0:
            return False, 0.0, 0.0
        top = max(top, room[i])
    tol = 1e-12 * top
    pts = np.empty((n + n * (n - 1), 2))
    m = 0
    for i in range(n):
        pts[m, 0], pts[m, 1] = centers[i, 0] + room[i] * ux, centers[i, 1] + room[i] * uy
        m += 1
    for i in range(n):
        for j in range(i + 1, n):
            dx, dy = centers[j, 0] - centers[i, 0], centers[j, 1] - centers[i, 1]
            dist = math.hypot(dx, dy)
            if dist == 0.0 or dist > room[i] + room[j] or dist < abs(room[i] - room[j]):
                continue
            a = (room[i] ** 2 - room[j] ** 2 + dist ** 2) / (2.0 * dist)
            h = math.sqrt(max(room[i] ** 2 - a * a, 0.0))
            bx, by = centers[i, 0] + a * dx / dist, centers[i, 1] + a * dy / dist
            px, py = -dy / dist, dx / dist
            pts[m, 0], pts[m, 1] = bx + h * px, by + h * py
            pts[m + 1, 0], pts[m + 1, 1] = bx - h * px, by - h * py
            m += 2
    found = False
    best = -math.inf
    cx = cy = 0.0
    for k in range(m):
        ok = True
        for i in range(n):
            if not math.hypot(pts[k, 0] - centers[i, 0], pts[k, 1] - centers[i, 1]) <= room[i] + tol:
                ok = False
                break
        if ok:
            v = pts[k, 0] * ux + pts[k, 1] * uy
            if not found or v > best:
                found, best, cx, cy = True, v, pts[k, 0], pts[k, 1]
    return found, cx, cy


@jit
def graded_cuts(length: float, h_a: float, h_b: float, h_max: float, growth: float) -> FloatArray:
    """Fractions of a segment of ``length`` (> 0) where its inner knots lie: steps ``h_a`` at one end
    and ``h_b`` at the other growing by ``growth`` toward the middle, at most ``h_max``, the
    smaller end's taken first; a middle step under half the smaller one's is merged."""
    cap = 64
    steps_a = np.empty(cap)
    steps_b = np.empty(cap)
    na = nb = 0
    sa, sb = h_a, h_b
    pos_a = pos_b = 0.0
    while True:
        if pos_a + pos_b + min(sa, sb) >= length:
            break
        if na == cap or nb == cap:
            cap *= 2
            grown_a, grown_b = np.empty(cap), np.empty(cap)
            grown_a[:na], grown_b[:nb] = steps_a[:na], steps_b[:nb]
            steps_a, steps_b = grown_a, grown_b
        if sa <= sb:
            steps_a[na] = sa
            na += 1
            pos_a += sa
            sa = min(sa * growth, h_max)
        else:
            steps_b[nb] = sb
            nb += 1
            pos_b += sb
            sb = min(sb * growth, h_max)
    rest = length - pos_a - pos_b
    cuts = np.empty(na + nb)
    acc = 0.0
    for k in range(na):
        acc += steps_a[k]
        cuts[k] = acc
    acc = 0.0
    for k in range(nb):  # length less each cumulative step from b, in order from the middle out to b
        acc += steps_b[k]
        cuts[na + nb - 1 - k] = length - acc
    n = na + nb
    if rest < 0.5 * min(sa, sb) and n > 0:
        drop = na - 1 if na > 0 else 0  # too short a middle step: the cut nearest the middle goes
        cuts = np.concatenate((cuts[:drop], cuts[drop + 1:]))
    out: FloatArray = cuts / length
    return out
