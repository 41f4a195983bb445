"""Which tangent circles lie buried inside other grown obstacles (and so bound no free space).

A circle's sector is sampled every :data:`BURIED_STEP`; the circle is buried when every sample
lies closer than the clearance to the real obstacles or the border, by half the samples'
spacing (clearance is 1-Lipschitz, so the points between the samples are inside too). On a map
many circles have their middle sample inside (ragged walls lose most corners), and every sample
of those was asked for.

They are not all asked: the clearance is 1-Lipschitz, so a sample whose clearance ``c`` is known
proves each sample ``d`` away inside whenever ``c + d`` is below that one's limit (with a margin
far above rounding). Each circle's middle sample is asked first (a circle with one sample out is
not buried: most circles that are not, end there); then every :data:`ANCHOR_STRIDE`-th sample and
the last; only the samples no asked one proves inside are asked then. The answer is the one
every sample asked would give (a sample proven inside is, to far beyond the rounding of its own
clearance), at a fraction of the queries: on the warehouse map at 0.2 m, 124 000 points asked
rather than 358 000.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol

import numpy as np

from .._types import BoolArray, FloatArray, IntArray


class Sectors(Protocol):
    """The tangent circles' sectors, as arrays (the checker's circles are these): centres (N, 2),
    radii, the sectors' first angles and their sweeps (radians)."""

    @property
    def center(self) -> FloatArray: ...
    @property
    def radius(self) -> FloatArray: ...
    @property
    def a0(self) -> FloatArray: ...
    @property
    def sweep(self) -> FloatArray: ...

#: the real obstacles' and the border's clearance of each point (N, 2), capped: ``min(clearance,
#: caps)``, shape (N,) (:meth:`~splinepath.world.collision.CollisionChecker.clearance_below`)
ClearanceOf = Callable[[FloatArray, FloatArray], FloatArray]

#: angle between the samples that prove a tangent circle buried in other grown obstacles
BURIED_STEP = math.pi / 32
#: after each circle's middle sample, every this many-th sample (and the last) is asked; the rest
#: only where those do not prove them inside
ANCHOR_STRIDE = 4


#: whether each arc (centres (N, 2), radii, a0, sweep, the limit, the least step in radians) is
#: proven below the limit (:meth:`~splinepath.world.collision.CollisionChecker.arcs_below`)
ArcsBelow = Callable[[FloatArray, FloatArray, FloatArray, FloatArray, float, FloatArray], BoolArray]


def buried(clearance_of: ClearanceOf, diagonal: float, circ: Sectors, clearance: float,
           arcs_below: ArcsBelow | None = None) -> BoolArray:
    """Circles whose whole sector lies inside other obstacles grown by ``clearance`` (see the
    module's notes; ``clearance_of`` is the world's clearance with none, capped, e.g.
    :meth:`~splinepath.world.collision.CollisionChecker.clearance_below` of its Euclidean
    checker: a sample is asked with its limit as the cap, since above it the circle is not
    buried whatever the clearance is; ``diagonal`` is the domain's diagonal, the margin's scale).

    A point of a circle's sector lies ``clearance`` from the circle's own obstacle (a corner's
    circle has that radius; a disc's, the disc's radius plus it).

    With ``arcs_below``, each sector is first walked by points that each prove the sector about
    them as far as their own clearance leaves room (two or three a sector on ragged walls); the
    samples are asked only of the sectors that leaves. Buried: every circle the samples alone
    prove, and a few more (on the warehouse map at 0.2 m, 11 019 rather than 11 002; 0.10 ->
    0.08 s; the walk alone, 0.03 s, would miss 52 of the samples' and find 17 they do not)."""
    out = np.zeros(circ.center.shape[0], dtype=bool)
    cand = np.flatnonzero((circ.radius > 0.0) & (clearance > 0.0))
    if not cand.size:
        return out
    n = np.ceil(circ.sweep[cand] / BURIED_STEP).astype(np.int64) + 1
    if arcs_below is not None:
        half_step = 0.5 * circ.sweep[cand] / np.maximum(n - 1, 1)  # radians: half the samples' spacing
        walked = arcs_below(circ.center[cand], circ.radius[cand], circ.a0[cand], circ.sweep[cand], clearance,
                            half_step)
        out[cand[walked]] = True
        cand, n = cand[~walked], n[~walked]
        if not cand.size:
            return out
    arc = np.repeat(np.arange(cand.size), n)
    first_of = np.cumsum(n) - n
    j = np.arange(int(n.sum())) - np.repeat(first_of, n)  # each sample's index on its circle
    frac = j / np.repeat(np.maximum(n - 1, 1), n)
    ang = np.repeat(circ.a0[cand], n) + frac * np.repeat(circ.sweep[cand], n)
    r = np.repeat(circ.radius[cand], n)
    pts = np.repeat(circ.center[cand], n, axis=0) + r[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    step = circ.sweep[cand] / np.maximum(n - 1, 1)  # radians between samples
    limit = clearance - 0.5 * r * np.repeat(step, n)
    known = np.full(arc.size, np.nan)  # the clearance of the samples asked
    inside = np.zeros(arc.size, dtype=bool)  # proven inside (asked, or by an asked one)
    # each circle's middle sample first: a circle with one sample out is not buried (most are not)
    first = first_of + n // 2
    _ask(clearance_of, first, pts, known, inside, limit)
    live = inside[first]
    # then the anchors of the circles still live; then the samples they leave unproven
    anchors = (j % ANCHOR_STRIDE == 0) | (j == np.repeat(n - 1, n))
    for pick in (anchors, None):
        todo = live[arc] & ~inside & np.isnan(known)
        if pick is not None:
            todo &= pick
        _ask(clearance_of, np.flatnonzero(todo), pts, known, inside, limit)
        out_any = np.zeros(cand.size, dtype=bool)
        out_any[arc[~np.isnan(known) & ~inside]] = True
        live &= ~out_any
        if pick is not None:
            _prove(j, n, arc, first_of, pts, known, inside, limit, live, diagonal)
    out[cand] = live
    return out


def _ask(clearance_of: ClearanceOf, idx: IntArray, pts: FloatArray, known: FloatArray, inside: BoolArray,
         limit: FloatArray) -> None:
    """The clearance of samples ``idx``, asked (capped at their limit): into ``known``, and
    ``inside`` where below the limit."""
    if idx.size:
        known[idx] = clearance_of(pts[idx], limit[idx])
        inside[idx] = known[idx] < limit[idx]


def _prove(j: IntArray, n: IntArray, arc: IntArray, first_of: IntArray, pts: FloatArray, known: FloatArray,
           inside: BoolArray, limit: FloatArray, live: BoolArray, diagonal: float) -> None:
    """Mark inside the samples of the ``live`` circles that an asked sample of their circle proves
    inside: the anchors on either side and the middle one (clearance is 1-Lipschitz; the margin is
    far above rounding)."""
    s = np.flatnonzero(live[arc] & ~inside & np.isnan(known))
    if not s.size:
        return
    a = arc[s]
    left = first_of[a] + (j[s] // ANCHOR_STRIDE) * ANCHOR_STRIDE
    right = np.minimum(left + ANCHOR_STRIDE, first_of[a] + n[a] - 1)
    proven = np.zeros(s.size, dtype=bool)
    for k in (left, right, first_of[a] + n[a] // 2):
        c = known[k]
        d = np.hypot(pts[s, 0] - pts[k, 0], pts[s, 1] - pts[k, 1])
        proven |= c + d + (1e-9 * d + 1e-12 * diagonal) < limit[s]  # (NaN: not asked, proves nothing)
    inside[s[proven]] = True
