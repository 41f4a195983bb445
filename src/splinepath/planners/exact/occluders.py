"""Occluders: the obstacles' convex pieces near a state, which prove most of its candidates invalid
before their tangents are computed (dense worlds).

In a world of many small obstacles (100 000 squares in a unit square; 10 000 random rectangles) a
state sees only the circles within a few free paths of it, but the broad phase of
:func:`~splinepath.planners.exact.candidate_kernels.shell_cheapest` reaches every circle whose
bound on ``f`` lies in the shell: an ellipse to the target of thousands of circles, almost all
hidden behind the pieces about the state. Their segments were generated, kept and checked one by
one, to be found invalid.

:func:`occluded_fans` proves them invalid in bulk, by directions: the state's departures (rays
tangent to its circle ``(c, r1)``, in either winding) are binned by direction as the fans of the
kernels are (``RAY_BINS`` bins by pseudo-angle). For a convex piece ``P`` outside the circle seen
from ``c`` within an angle under a quarter turn, between its extreme vertices at angles
``phi_lo <= phi_hi`` and distances ``rho_lo``, ``rho_hi``, every departure of direction ``theta``
with ``phi_lo + asin(r1 / rho_lo) < theta < phi_hi - asin(r1 / rho_hi)`` lies on a line through
``P``'s interior (its vertices lie strictly on both sides of it, whichever point of the circle it
leaves from), and the piece lies ahead of it (within a quarter turn of ``theta``); a segment along
it longer than ``P``'s farthest vertex from ``c`` therefore crosses ``P``: invalid. A bin wholly
inside that range of directions gets that length; the least over the pieces is the bin's. The
pieces are the checker's own (:meth:`~splinepath.world.collision.CollisionChecker.convex_pieces`:
boxes, convex polygons, the triangles of others, discs as their inscribed octagons: subsets of the
obstacles), found by rings of a grid over them, nearest first, until every bin is blocked nearer
than the next ring or the shell needs no farther.

A circle whose two candidates' bins are blocked before their lengths is skipped, and so is a whole
cell (or block) of circles whose directions all fall in bins blocked before the gap to it: the
candidates left are the same but the invalid ones, so the search is the same (it would have found
them invalid; "no path" stays proven by the same graph).
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from ..._jit import jit, jit_inline
from ...world.collision import CHANGE_HOOKS, CollisionChecker, WorldChange
from .lattice_bound import pseudo_angle
from ..._types import FloatArray, IntArray

#: bins of departure directions (the kernels' RAY_BINS; compiled in)
BINS = 2048
#: radians every range of directions is narrowed by, far above rounding
ANGLE_MARGIN = 1e-9
#: grid cells the ring search of one state visits at most
MAX_CELLS = 4096
#: ... and it stops once at most this many bins are open beyond the ring searched (the pieces
#: farther would serve only them: rays through gaps, whose candidates are checked as they were)
OPEN_BINS = 32

#: the occluders of a checker: the grid over the pieces (frame ``ox, oy, cell w, cell h, nx, ny``,
#: each cell's first entry, each entry's piece) and each entry's piece's vertices in the grid's
#: order (vertices (V, 2), each entry's first vertex): ``(vertices, first vertex, frame, starts, pieces)``
Occluders = tuple[FloatArray, IntArray, FloatArray, IntArray, IntArray]

_OCCLUDERS: weakref.WeakKeyDictionary[CollisionChecker, Occluders] = weakref.WeakKeyDictionary()


def no_occluders() -> Occluders:
    """The arguments that turn the occluders off."""
    return (np.zeros((0, 2)), np.zeros(1, dtype=np.int64), np.array([0.0, 0.0, 1.0, 1.0, 1.0, 1.0]),
            np.zeros(2, dtype=np.int64), np.zeros(0, dtype=np.int64))


def occluders(checker: CollisionChecker) -> Occluders:
    """The checker's convex pieces as polygons, with a grid over them (kept with the checker)."""
    got = _OCCLUDERS.get(checker)
    if got is not None:
        return got
    pieces = checker.convex_pieces()
    polys: list[FloatArray] = []
    boxes = pieces.boxes
    if boxes.shape[0]:
        x0, y0, x1, y1 = boxes.T
        polys.append(np.stack([np.column_stack([x0, y0]), np.column_stack([x1, y0]), np.column_stack([x1, y1]),
                               np.column_stack([x0, y1])], axis=1).reshape(-1, 2))
    counts = [np.full(boxes.shape[0], 4, dtype=np.int64)]
    if pieces.discs.shape[0]:
        ang = np.arange(8) * (math.pi / 4)
        d = pieces.discs
        ring = d[:, None, :2] + d[:, None, 2:3] * np.stack([np.cos(ang), np.sin(ang)], axis=1)[None]
        polys.append(ring.reshape(-1, 2))
        counts.append(np.full(d.shape[0], 8, dtype=np.int64))
    for poly in pieces.polygons:
        polys.append(np.asarray(poly, dtype=float).reshape(-1, 2))
        counts.append(np.array([poly.shape[0]], dtype=np.int64))
    xy = np.ascontiguousarray(np.vstack(polys)) if polys else np.zeros((0, 2))
    count = np.concatenate(counts)
    start = np.concatenate([[0], np.cumsum(count)]).astype(np.int64)
    if count.size == 0:
        got = no_occluders()
    else:
        first = start[:-1]
        bx0 = np.minimum.reduceat(xy[:, 0], first)
        by0 = np.minimum.reduceat(xy[:, 1], first)
        bx1 = np.maximum.reduceat(xy[:, 0], first)
        by1 = np.maximum.reduceat(xy[:, 1], first)
        frame, g_start, items = _piece_grid(np.column_stack([bx0, by0, bx1, by1]), checker.domain)
        # each grid entry's piece's vertices, in the grid's order: a ring's pieces are read contiguously
        n_v = count[items]
        e_start = np.concatenate([[0], np.cumsum(n_v)]).astype(np.int64)
        v_idx = np.repeat(start[items], n_v) + (np.arange(int(e_start[-1])) - np.repeat(e_start[:-1], n_v))
        got = (np.ascontiguousarray(xy[v_idx]), e_start, frame, g_start, items)
    _OCCLUDERS[checker] = got
    return got


def _piece_grid(boxes: FloatArray, domain: tuple[float, float, float, float]) -> tuple[FloatArray, IntArray, IntArray]:
    """A uniform grid over the domain and the pieces' boxes, about one piece per cell (2^20 cells at
    most): its frame ``(ox, oy, cell w, cell h, nx, ny)``, each cell's first entry, and the entries
    (each piece listed in every cell its box overlaps, cell by cell)."""
    x0 = min(domain[0], float(boxes[:, 0].min()))
    y0 = min(domain[1], float(boxes[:, 1].min()))
    x1 = max(domain[2], float(boxes[:, 2].max()))
    y1 = max(domain[3], float(boxes[:, 3].max()))
    w, h = max(x1 - x0, 1e-300), max(y1 - y0, 1e-300)
    cells = min(max(boxes.shape[0], 1), 1 << 20)
    nx = max(1, round(math.sqrt(cells * w / h)))
    ny = max(1, round(cells / nx))
    cw, ch = w / nx, h / ny
    ix0 = np.clip(np.floor((boxes[:, 0] - x0) / cw), 0, nx - 1).astype(np.int64)
    ix1 = np.clip(np.floor((boxes[:, 2] - x0) / cw), 0, nx - 1).astype(np.int64)
    iy0 = np.clip(np.floor((boxes[:, 1] - y0) / ch), 0, ny - 1).astype(np.int64)
    iy1 = np.clip(np.floor((boxes[:, 3] - y0) / ch), 0, ny - 1).astype(np.int64)
    spans = (ix1 - ix0 + 1) * (iy1 - iy0 + 1)
    piece = np.repeat(np.arange(boxes.shape[0], dtype=np.int64), spans)
    k = np.arange(int(spans.sum()), dtype=np.int64) - np.repeat(np.cumsum(spans) - spans, spans)
    width = (ix1 - ix0 + 1)[piece]
    cell = (iy0[piece] + k // width) * nx + ix0[piece] + k % width
    order = np.argsort(cell, kind="stable")
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    np.cumsum(np.bincount(cell, minlength=nx * ny), out=start[1:])
    return np.array([x0, y0, cw, ch, float(nx), float(ny)]), start, np.ascontiguousarray(piece[order])


@jit_inline
def _occlude(occ: FloatArray, part: FloatArray, p: int, cx: float, cy: float, r1: float, xy: FloatArray,
             start: IntArray, near: float) -> None:
    """Lower the bins the piece of grid entry ``p`` blocks (see the module's notes) to its farthest
    vertex's distance.

    Directions are measured by pseudo-angle (:func:`~.lattice_bound.pseudo_angle`, a quarter turn
    per unit), no trigonometry: it grows at most as fast as the angle, so narrowing a range of
    pseudo-angles by ``asin(r1 / rho) <= (pi / 2) r1 / rho`` narrows its angles by at least that.
    A piece at least ``near`` away whose first vertex's bin and the two on either side are blocked
    nearer is passed over (a far piece seldom spans more; it would only lower bins already low)."""
    v0, v1 = start[p], start[p + 1]
    dx, dy = xy[v0, 0] - cx, xy[v0, 1] - cy
    if near > 0.0 and (dx != 0.0 or dy != 0.0):
        b0 = min(int(pseudo_angle(dx, dy) * (0.25 * BINS)), BINS - 1)
        if max(occ[b0 - 2], occ[b0 - 1], occ[b0], occ[(b0 + 1) % BINS], occ[(b0 + 2) % BINS]) <= near:
            return
    rho0 = math.sqrt(dx * dx + dy * dy)
    if not rho0 > 0.0:
        return
    p0 = pseudo_angle(dx, dy)
    a_lo = a_hi = 0.0
    rho_lo = rho_hi = rho_far = rho_near = rho0
    for v in range(v0 + 1, v1):
        dx, dy = xy[v, 0] - cx, xy[v, 1] - cy
        rho = math.sqrt(dx * dx + dy * dy)
        if not rho > 0.0:
            return
        rel = pseudo_angle(dx, dy) - p0
        if rel > 2.0:
            rel -= 4.0
        elif rel <= -2.0:
            rel += 4.0
        if rel < a_lo:
            a_lo, rho_lo = rel, rho
        if rel > a_hi:
            a_hi, rho_hi = rel, rho
        rho_far = max(rho_far, rho)
        rho_near = min(rho_near, rho)
    if not (a_hi - a_lo < 1.0 - 1e-6 and rho_near > 2.0 * r1):
        return  # a quarter turn or more seen from here (near, large, or the circle touches it)
    lo = p0 + a_lo + 0.5 * math.pi * min(r1 / rho_lo, 1.0) + ANGLE_MARGIN
    hi = p0 + a_hi - 0.5 * math.pi * min(r1 / rho_hi, 1.0) - ANGLE_MARGIN
    if not hi > lo:
        return
    t = rho_far * (1.0 + 1e-12)
    scale = 0.25 * BINS
    b_lo = lo * scale
    b_hi = hi * scale
    k_lo, k_hi = int(math.ceil(b_lo)), int(math.floor(b_hi))
    for k in range(k_lo, k_hi):  # bins [k, k + 1) within [b_lo, b_hi]
        kk = k % BINS
        if t < occ[kk]:
            occ[kk] = t
    # Bins the range covers in part, from one side: a bin covered from its left by one piece up to
    # x and from its right by another from y <= x is blocked beyond the farther of the two
    # (``part`` per bin: the left cover's reach and length, the right cover's start and length).
    for k, x_left, x_right in ((k_hi, b_hi, -1.0), (k_lo - 1, -1.0, b_lo)):
        kk = k % BINS
        if x_left >= 0.0 and k_hi >= k_lo:  # covers [k, x_left) of bin k
            frac = x_left - k
            if frac > part[kk, 0]:
                part[kk, 0], part[kk, 1] = frac, t
        elif x_right >= 0.0 and k_hi >= k_lo:  # covers (x_right, k + 1) of bin k
            frac = x_right - k
            if frac < part[kk, 2]:
                part[kk, 2], part[kk, 3] = frac, t
        else:
            continue
        if part[kk, 0] > part[kk, 2]:
            t2 = max(part[kk, 1], part[kk, 3])
            if t2 < occ[kk]:
                occ[kk] = t2


@jit
def occluded_fans(cx: float, cy: float, r1: float, reach: float, xy: FloatArray, start: IntArray,
                  frame: FloatArray, g_start: IntArray, g_items: IntArray) -> FloatArray:
    """Per bin of departure directions of a state on the circle ``(cx, cy, r1)``, a length beyond
    which every segment leaving it in that bin is invalid (inf: none proven), from the pieces
    within about ``reach`` of it (:func:`occluders`' arrays); empty when there are none."""
    if start.size <= 1:
        return np.zeros(0)
    occ = np.full(BINS, np.inf)
    part = np.empty((BINS, 4))
    part[:, 0], part[:, 1], part[:, 2], part[:, 3] = 0.0, np.inf, 1.0, np.inf
    ox, oy, cw, chh = frame[0], frame[1], frame[2], frame[3]
    nx, ny = int(frame[4]), int(frame[5])
    ix = min(max(int(math.floor((cx - ox) / cw)), 0), nx - 1)
    iy = min(max(int(math.floor((cy - oy) / chh)), 0), ny - 1)
    cmin = min(cw, chh)
    cells = 0
    for k in range(max(nx, ny)):
        ring_d = (k - 1) * cmin  # every piece listed in ring k or beyond is at least this far
        if ring_d > reach or cells > MAX_CELLS:
            break
        if k >= 2:
            open_bins = 0
            for b in range(BINS):
                if occ[b] > ring_d:
                    open_bins += 1
            if open_bins <= OPEN_BINS:
                break  # (almost) every bin blocked nearer than any piece left
        for jy in range(max(iy - k, 0), min(iy + k, ny - 1) + 1):
            edge_row = jy == iy - k or jy == iy + k
            jx = ix - k
            while jx <= ix + k:
                if 0 <= jx < nx:
                    cells += 1
                    c = jy * nx + jx
                    for q in range(g_start[c], g_start[c + 1]):
                        _occlude(occ, part, q, cx, cy, r1, xy, start, ring_d)
                if edge_row or k == 0:
                    jx += 1
                else:
                    jx += 2 * k
    return occ


@jit_inline
def box_occluded(occ: FloatArray, x0: float, y0: float, x1: float, y1: float, rmax: float, cx: float, cy: float,
                 r1: float) -> bool:
    """Are the candidates of a state on ``(cx, cy, r1)`` to every circle centred in the box (radii at
    most ``rmax``) proven invalid by the bins ``occ`` (:func:`occluded_fans`)? Their directions lie
    within the box's range of directions seen from ``cx, cy`` widened by ``asin((r1 + rmax) / d)``
    (``d`` the distance to the box; by pseudo-angle, as in :func:`_occlude`), and their lengths are
    at least the gap ``d - r1 - rmax``."""
    dx = max(x0 - cx, 0.0, cx - x1)
    dy = max(y0 - cy, 0.0, cy - y1)
    dmin = math.sqrt(dx * dx + dy * dy)
    gap = dmin - r1 - rmax
    if not gap > 0.0:
        return False
    p0 = pseudo_angle(0.5 * (x0 + x1) - cx, 0.5 * (y0 + y1) - cy)
    a_lo = a_hi = 0.0
    for corner in range(4):
        rel = pseudo_angle((x0 if corner % 2 == 0 else x1) - cx, (y0 if corner < 2 else y1) - cy) - p0
        if rel > 2.0:
            rel -= 4.0
        elif rel <= -2.0:
            rel += 4.0
        a_lo = min(a_lo, rel)
        a_hi = max(a_hi, rel)
    w = 0.5 * math.pi * min((r1 + rmax) / dmin, 1.0) + ANGLE_MARGIN
    if a_hi - a_lo + 2.0 * w > 1.0:
        return False
    scale = 0.25 * BINS
    k0, k1 = int(math.floor((p0 + a_lo - w) * scale)), int(math.floor((p0 + a_hi + w) * scale))
    if k1 - k0 > 64:
        return False
    for k in range(k0, k1 + 1):
        if not occ[k % BINS] < gap:
            return False
    return True


@jit_inline
def circle_occluded(occ: FloatArray, dx: float, dy: float, dist: float, r1: float, wind: float, r_c: float) -> bool:
    """Are both candidates of a state on a circle of radius ``r1`` (winding ``wind``) to the circle
    of radius ``r_c`` at ``(dx, dy)`` from it (``dist`` away, disjoint) proven invalid by ``occ``?"""
    for s_arr in (1.0, -1.0):
        dl = wind * r1 - s_arr * r_c
        lc = math.sqrt(dist * dist - dl * dl)
        kb = min(int(pseudo_angle(dx * lc - dy * dl, dy * lc + dx * dl) * (0.25 * BINS)), BINS - 1)
        if not occ[kb] < lc:
            return False
    return True


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    """A prepared world's obstacles changed: its pieces are new."""
    _OCCLUDERS.pop(checker, None)


CHANGE_HOOKS.append(_world_changed)
