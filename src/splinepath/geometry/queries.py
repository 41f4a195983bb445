"""Batched compiled queries over a :class:`~.world.World`: the checker's engine.

Each query dispatches per primitive family (:mod:`.box`, :mod:`.disc`,
:mod:`.edge`) behind the grid of :mod:`.index`, so a query costs about the
number of primitives near it. Distances are exact (up to rounding);
"clearance" is the Euclidean distance to the nearest obstacle (0 inside one)
or to the border, boxes measured as ``distance to the stored box + box_pad``.
"""

from __future__ import annotations

import math

import numpy as np

from . import box, disc, edge
from .._jit import jit
from .index import cell_x, cell_y, column_span, segment_column
from .world import World
from .._types import BoolArray, FloatArray, IntArray



# -- one primitive -----------------------------------------------------------
@jit
def _point_distance(x: float, y: float, p: int, w: World) -> float:
    """Distance from (x, y) to primitive ``p`` (triangles: 0 inside, inf outside: edges measure them)."""
    nb = w.boxes.shape[0]
    if p < nb:
        return box.point_distance(x, y, w.boxes, p) + w.box_pad
    p -= nb
    nd = w.discs.shape[0]
    if p < nd:
        return disc.point_distance(x, y, w.discs, p)
    p -= nd
    ne = w.edges.shape[0]
    if p < ne:
        return edge.edge_point_distance(x, y, w.edges, p)
    return 0.0 if edge.triangle_contains(x, y, w.tris, p - ne) else np.inf


@jit
def _segment_distance(ax: float, ay: float, bx: float, by: float, p: int, w: World) -> float:
    nb = w.boxes.shape[0]
    if p < nb:
        return box.segment_distance(ax, ay, bx, by, w.boxes, p) + w.box_pad
    p -= nb
    nd = w.discs.shape[0]
    if p < nd:
        return disc.segment_distance(ax, ay, bx, by, w.discs, p)
    p -= nd
    ne = w.edges.shape[0]
    if p < ne:
        return edge.edge_segment_distance(ax, ay, bx, by, w.edges, p)
    p -= ne
    if edge.triangle_contains(ax, ay, w.tris, p) or edge.triangle_contains(bx, by, w.tris, p):
        return 0.0
    return np.inf


@jit
def _box_gap(p: int, lo_x: float, hi_x: float, lo_y: float, hi_y: float, w: World) -> float:
    """The distance from box ``p`` (stored, without ``box_pad``) to the rectangle ``[lo_x, hi_x] x
    [lo_y, hi_y]``: a lower bound on its distance to any segment in it, the bounding box."""
    gx = max(w.boxes[p, 0] - hi_x, lo_x - w.boxes[p, 2], 0.0)
    gy = max(w.boxes[p, 1] - hi_y, lo_y - w.boxes[p, 3], 0.0)
    return math.sqrt(gx * gx + gy * gy)


@jit
def _box_far(p: int, lo_x: float, hi_x: float, lo_y: float, hi_y: float, ax: float, ay: float, ux: float,
             uy: float, w: World) -> float:
    """A lower bound on the distance from box ``p`` (stored, without ``box_pad``) to a segment: the
    larger of its distance to the segment's bounding box and to its line (through ``(ax, ay)``, unit
    normal ``(ux, uy)``; 0, 0 for a point)."""
    hx, hy = 0.5 * (w.boxes[p, 2] - w.boxes[p, 0]), 0.5 * (w.boxes[p, 3] - w.boxes[p, 1])
    off = abs((w.boxes[p, 0] + hx - ax) * ux + (w.boxes[p, 1] + hy - ay) * uy) - hx * abs(ux) - hy * abs(uy)
    return max(_box_gap(p, lo_x, hi_x, lo_y, hi_y, w), off)


@jit
def _segment_hits(ax: float, ay: float, bx: float, by: float, p: int, w: World) -> bool:
    """Does segment ``ab`` meet primitive ``p`` (clearance 0)?"""
    nb = w.boxes.shape[0]
    if p < nb:
        return box.segment_hits(ax, ay, bx, by, w.boxes, p)
    p -= nb
    nd = w.discs.shape[0]
    if p < nd:
        return disc.segment_hits(ax, ay, bx, by, w.discs, p)
    p -= nd
    ne = w.edges.shape[0]
    if p < ne:
        return edge.edge_segment_hits(ax, ay, bx, by, w.edges, p)
    p -= ne
    return edge.triangle_contains(ax, ay, w.tris, p) or edge.triangle_contains(bx, by, w.tris, p)


@jit
def _inner(x: float, y: float, dom: FloatArray) -> float:
    """Signed distance to the domain's border: > 0 inside."""
    d: float = min(min(x - dom[0], dom[2] - x), min(y - dom[1], dom[3] - y))
    return d


# -- validity ----------------------------------------------------------------
@jit
def point_valid(x: float, y: float, w: World) -> bool:
    """In the domain shrunk by the clearance and farther than it from every obstacle."""
    c = w.clearance
    if not _inner(x, y, w.domain) >= c:
        return False
    if w.items.size == 0:
        return True
    k = cell_y(y, w.frame, w.ny) * w.nx + cell_x(x, w.frame, w.nx)
    for q in range(w.start[k], w.start[k + 1]):
        if not _point_distance(x, y, w.items[q], w) > c:
            return False
    return True


@jit
def points_valid(points: FloatArray, w: World) -> BoolArray:
    out = np.empty(points.shape[0], dtype=np.bool_)
    for i in range(points.shape[0]):
        out[i] = point_valid(points[i, 0], points[i, 1], w)
    return out


@jit
def segment_free(ax: float, ay: float, bx: float, by: float, w: World, scratch: IntArray) -> bool:
    """Is every point of segment ``ab`` valid? Exact. ``scratch`` has shape (>= nx, 3) (not used
    since the cells are walked lazily; kept for the callers).

    The compiled query planners call (:meth:`CollisionChecker.compiled`).
    """
    c = w.clearance
    # The shrunk domain is convex: a segment is inside when both ends are.
    if not (_inner(ax, ay, w.domain) >= c and _inner(bx, by, w.domain) >= c):
        return False
    if w.items.size == 0:
        return True
    # The cells along the segment, from its end a on (column by column, each column's cells in
    # the segment's direction), each found as it is reached: a segment blocked near a is rejected
    # without the cells of the rest of it (in a dense world most candidates are).
    ix0, ix1 = column_span(ax, bx, w.frame, w.nx)
    # Boxes proven farther than the clearance (by a margin past any rounding) from the segment's
    # bounding box or its line are passed over without the exact distance (most, in a map).
    nb = w.boxes.shape[0]
    lo_x, hi_x, lo_y, hi_y = min(ax, bx), max(ax, bx), min(ay, by), max(ay, by)
    far = c + 1e-12 * (1.0 + abs(ax) + abs(ay) + abs(bx) + abs(by))
    seg_len = math.hypot(bx - ax, by - ay)
    ux, uy = (-(by - ay) / seg_len, (bx - ax) / seg_len) if seg_len > 0.0 else (0.0, 0.0)
    for t in range(ix1 - ix0 + 1):
        ix = ix0 + t if ax <= bx else ix1 - t
        iy_lo, iy_hi = segment_column(ix, ax, ay, bx, by, w.frame, w.nx, w.ny)
        for u in range(iy_hi - iy_lo + 1):
            iy = iy_lo + u if ay <= by else iy_hi - u
            k = iy * w.nx + ix
            for q in range(w.start[k], w.start[k + 1]):
                p = w.items[q]
                if p < nb and c > 0.0 and _box_far(p, lo_x, hi_x, lo_y, hi_y, ax, ay, ux, uy, w) + w.box_pad > far:
                    continue
                if c == 0.0:
                    if _segment_hits(ax, ay, bx, by, p, w):
                        return False
                elif not _segment_distance(ax, ay, bx, by, p, w) > c:
                    return False
    return True


@jit
def segments_valid(a: FloatArray, b: FloatArray, w: World) -> BoolArray:
    out = np.empty(a.shape[0], dtype=np.bool_)
    scratch = np.empty((w.nx, 3), dtype=np.int64)
    for i in range(a.shape[0]):
        out[i] = segment_free(a[i, 0], a[i, 1], b[i, 0], b[i, 1], w, scratch)
    return out




# -- clearance ---------------------------------------------------------------
@jit
def _cell_gap2(px: float, py: float, ix: int, iy: int, frame: FloatArray, nx: int, ny: int) -> float:
    """The squared distance from (px, py) to cell (ix, iy) of the index (its border cells reaching
    on outward without end: what lies off the frame is listed there). An item nearer than ``d``
    to the point has its nearest point in a cell at most ``d`` away: farther cells can be passed."""
    x0 = frame[0] + ix * frame[2]
    y0 = frame[1] + iy * frame[3]
    gx = max(x0 - px, 0.0) if ix > 0 else 0.0
    if ix < nx - 1:
        gx = max(gx, px - (x0 + frame[2]))
    gy = max(y0 - py, 0.0) if iy > 0 else 0.0
    if iy < ny - 1:
        gy = max(gy, py - (y0 + frame[3]))
    return gx * gx + gy * gy


@jit
def _nearest_distance(px: float, py: float, bound: float, w: World) -> float:
    """``min(bound, distance from (px, py) to the nearest obstacle)``, exact (ring search)."""
    best = bound
    if best <= 0.0 or w.items.size == 0:
        return best
    nx, ny, frame = w.nx, w.ny, w.frame
    cx = cell_x(px, frame, nx)
    cy = cell_y(py, frame, ny)
    cmin = min(frame[2], frame[3]) * (1.0 - 1e-9)
    for k in range(max(nx, ny)):
        if (k - 1) * cmin > best:
            break
        for iy in range(max(cy - k, 0), min(cy + k, ny - 1) + 1):
            ring = iy == cy - k or iy == cy + k
            stride = 1 if ring else 2 * k
            ix = cx - k
            while ix <= cx + k:
                if 0 <= ix < nx and _cell_gap2(px, py, ix, iy, frame, nx, ny) <= best * best * (1.0 + 1e-9):
                    c = iy * nx + ix
                    for q in range(w.start[c], w.start[c + 1]):
                        d = _point_distance(px, py, w.items[q], w)
                        if d < best:
                            best = d
                if stride == 0:
                    break
                ix += stride
    return best


@jit
def clearance_of_points(points: FloatArray, w: World) -> FloatArray:
    """min(signed distance to the border, distance to the nearest obstacle), shape (N,)."""
    out = np.empty(points.shape[0])
    for i in range(points.shape[0]):
        x = points[i, 0]
        y = points[i, 1]
        out[i] = _nearest_distance(x, y, _inner(x, y, w.domain), w)
    return out


@jit
def clearance_below(points: FloatArray, caps: FloatArray, w: World) -> FloatArray:
    """``min(clearance_of_points, caps)`` per point, shape (N,): exact below the cap, where the
    ring search stops (a cap far below the distance to the border spares most of its rings)."""
    out = np.empty(points.shape[0])
    for i in range(points.shape[0]):
        x = points[i, 0]
        y = points[i, 1]
        out[i] = _nearest_distance(x, y, min(_inner(x, y, w.domain), caps[i]), w)
    return out


@jit
def _obstacle_within(x: float, y: float, within: float, w: World) -> bool:
    """Does an obstacle come nearer than ``within`` to ``(x, y)`` (0 inside one)?"""
    if w.items.size == 0 or not within > 0.0:
        return False
    nx, ny, frame = w.nx, w.ny, w.frame
    # the cells the disc of radius ``within`` about the point meets (an item nearer lies in one)
    ix0, ix1 = cell_x(x - within, frame, nx), cell_x(x + within, frame, nx)
    iy0, iy1 = cell_y(y - within, frame, ny), cell_y(y + within, frame, ny)
    for iy in range(iy0, iy1 + 1):
        for ix in range(ix0, ix1 + 1):
            c = iy * nx + ix
            for q in range(w.start[c], w.start[c + 1]):
                if _point_distance(x, y, w.items[q], w) < within:
                    return True
    return False


@jit
def obstacles_within(points: FloatArray, within: float, w: World) -> BoolArray:
    """Does an obstacle come nearer than ``within`` to each point (0 inside one)? Shape (N,)."""
    out = np.zeros(points.shape[0], dtype=np.bool_)
    for i in range(points.shape[0]):
        out[i] = _obstacle_within(points[i, 0], points[i, 1], within, w)
    return out


@jit
def blocked_cells(ox: float, oy: float, side: float, nx: int, ny: int, r: float, half: float, margin: float,
                  levels: IntArray, within: bool, w: World) -> tuple[BoolArray, IntArray]:
    """The cells of a lattice (``nx`` x ``ny`` of ``side`` from ``(ox, oy)``) proven wholly inside the
    obstacles grown by ``r`` or off the domain shrunk by it, coarse to fine: ``w`` is the world at
    clearance 0 (its clearance, the obstacles' and the border's, is 1-Lipschitz).

    Blocks of ``levels[0]`` cells a side, then ``levels[1]``, ... (each dividing the last; the last
    level 1): a block whose centre's clearance ``c`` proves every cell centre in it deep (``r - c``
    above ``half``, the cells' half diagonal, by the block's reach) is blocked, one proving them all
    shallow (``r - c`` below ``half`` by the reach, and ``c > 0``) is not, the others are split. A
    single cell is blocked when its centre lies more than ``half`` off the shrunk domain or (with
    ``within``) nearer an obstacle than ``r - half``; a cell whose block's centre clearance already
    keeps it at least ``r - half`` from every obstacle is not asked. ``margin`` (1e-12 of the
    domain's diagonal) lies past every rounding. Returns the blocked cells and, without ``within``,
    the single cells left for the caller's test of depth (rows ``i, j``; the border's test done)."""
    out = np.zeros((nx, ny), dtype=np.bool_)
    b0 = levels[0]
    cap_n = 1024
    todo = np.empty((cap_n, 2), dtype=np.int64)
    n_todo = 0
    for i in range(0, nx, b0):
        for j in range(0, ny, b0):
            if n_todo == cap_n:
                cap_n *= 2
                grown = np.empty((cap_n, 2), dtype=np.int64)
                grown[:n_todo] = todo[:n_todo]
                todo = grown
            todo[n_todo, 0], todo[n_todo, 1] = i, j
            n_todo += 1
    # a lower bound on each block's centre clearance, from its parent block's centre (exact there: an
    # undecided block's is below its cap)
    known = np.full(n_todo, -np.inf)  # (nothing known yet: a first level of single cells asks each)
    for k in range(levels.shape[0]):
        b = levels[k]
        if b == 1:
            break
        reach = 0.5 * (b - 1) * math.sqrt(2.0) * side * (1.0 + 1e-9) + margin
        cap = max(r + reach - half, reach) * (1.0 + 1e-9) + margin
        sub = levels[k + 1]
        per = (b // sub) * (b // sub)
        nxt = np.empty((n_todo * per, 2), dtype=np.int64)
        nxt_known = np.empty(n_todo * per)
        n_next = 0
        for t in range(n_todo):
            i, j = todo[t, 0], todo[t, 1]
            x, y = ox + side * (i + 0.5 * b), oy + side * (j + 0.5 * b)
            c = _nearest_distance(x, y, min(_inner(x, y, w.domain), cap), w)
            depth = r - c
            if depth - reach > half:
                for ii in range(i, min(i + b, nx)):
                    for jj in range(j, min(j + b, ny)):
                        out[ii, jj] = True
                continue
            if depth + reach < half and depth + reach < r:
                continue
            for di in range(0, b, sub):
                for dj in range(0, b, sub):
                    if i + di < nx and j + dj < ny:
                        nxt[n_next, 0], nxt[n_next, 1] = i + di, j + dj
                        # the sub-block's centre, nearer the obstacles by at most its offset
                        off = math.hypot((di + 0.5 * sub - 0.5 * b) * side, (dj + 0.5 * sub - 0.5 * b) * side)
                        nxt_known[n_next] = c - off
                        n_next += 1
        todo, known, n_todo = nxt, nxt_known, n_next
    dom = w.domain
    left = np.empty((n_todo, 2), dtype=np.int64)
    n_left = 0
    for t in range(n_todo):
        i, j = todo[t, 0], todo[t, 1]
        x, y = ox + side * (i + 0.5), oy + side * (j + 0.5)
        dx = max(max(dom[0] + r - x, x - (dom[2] - r)), 0.0)
        dy = max(max(dom[1] + r - y, y - (dom[3] - r)), 0.0)
        if math.hypot(dx, dy) > half:
            out[i, j] = True
            continue
        if not within:
            left[n_left, 0], left[n_left, 1] = i, j
            n_left += 1
        elif known[t] - margin < r - half and _obstacle_within(x, y, r - half, w):
            out[i, j] = True
    return out, left[:n_left]


@jit
def arcs_below(centers: FloatArray, radii: FloatArray, a0: FloatArray, sweep: FloatArray, limit: float,
               min_step: FloatArray, w: World) -> BoolArray:
    """Is every point of each arc (centre, radius, from angle ``a0`` through ``sweep`` >= 0) at a
    clearance (as :func:`clearance_of_points`) below ``limit``? True only when proven, shape (N,).

    A point at clearance ``d < limit`` holds every point within ``limit - d`` of it below ``limit``
    (1-Lipschitz), so the arc within ``(limit - d) / r`` radians of it (an arc no shorter than its
    chord). Walked from ``a0``: each next point as far past the part proven as the last one's
    reach, halfway back while its reach falls short of that part; an arc whose points reach less
    than ``min_step`` radians (per arc) is given up (False: not proven)."""
    out = np.zeros(centers.shape[0], dtype=np.bool_)
    for i in range(centers.shape[0]):
        r = radii[i]
        if not r > 0.0:
            continue
        cx, cy = centers[i, 0], centers[i, 1]
        end = a0[i] + sweep[i]
        done = a0[i]  # the arc from a0 to here is proven (nothing yet: the first point is a0)
        a = a0[i]
        ok = False
        while True:
            x, y = cx + r * math.cos(a), cy + r * math.sin(a)
            inner = _inner(x, y, w.domain)
            d = _nearest_distance(x, y, min(inner, limit), w)
            reach = (limit - d) / r * (1.0 - 1e-9) - 1e-12
            if not reach >= min_step[i]:
                break
            if a - reach > done and a > a0[i]:
                a = done + 0.5 * (a - done)  # a gap behind it: nearer
                continue
            done = a + reach
            if done >= end:
                ok = True
                break
            a = min(done + reach, end)
        out[i] = ok
    return out


@jit
def clearance_of_segments(a: FloatArray, b: FloatArray, w: World) -> FloatArray:
    """Smallest clearance over every point of each segment, exact, shape (N,)."""
    out = np.empty(a.shape[0])
    nx, ny, frame = w.nx, w.ny, w.frame
    for i in range(a.shape[0]):
        ax, ay, bx, by = a[i, 0], a[i, 1], b[i, 0], b[i, 1]
        # The signed distance to the border is concave along a segment: its minimum is at an end.
        best = min(_inner(ax, ay, w.domain), _inner(bx, by, w.domain))
        if best > 0.0 and w.items.size:
            # An upper bound from one end, then every cell within it of the segment.
            best = _nearest_distance(ax, ay, best, w)
            grow = best * (1.0 + 1e-9)
            margin = 1e-12 * (1.0 + abs(ax) + abs(ay) + abs(bx) + abs(by))  # past any rounding
            lo_x, hi_x, lo_y, hi_y = min(ax, bx), max(ax, bx), min(ay, by), max(ay, by)
            ix0 = cell_x(lo_x - grow, frame, nx)
            ix1 = cell_x(hi_x + grow, frame, nx)
            iy0 = cell_y(lo_y - grow, frame, ny)
            iy1 = cell_y(hi_y + grow, frame, ny)
            nb = w.boxes.shape[0]
            for iy in range(iy0, iy1 + 1):
                for ix in range(ix0, ix1 + 1):
                    c = iy * nx + ix
                    for q in range(w.start[c], w.start[c + 1]):
                        if best <= 0.0:
                            break
                        p = w.items[q]
                        if p < nb and _box_gap(p, lo_x, hi_x, lo_y, hi_y, w) + w.box_pad > best + margin:
                            continue  # farther than best from the segment's bounding box: it cannot lower it
                        d = _segment_distance(ax, ay, bx, by, p, w)
                        if d < best:
                            best = d
        out[i] = best
    return out


# -- signed distance, per obstacle --------------------------------------------
@jit
def _owner_edge_distance(x: float, y: float, owner: int, w: World) -> tuple[float, float, float]:
    """Distance from (x, y) to polygon ``owner``'s boundary and the closest boundary point."""
    best = np.inf
    qx = x
    qy = y
    for e in range(w.poly_edges[owner, 0], w.poly_edges[owner, 1]):
        cx, cy = edge.closest_on_segment(x, y, w.edges[e, 0], w.edges[e, 1], w.edges[e, 2], w.edges[e, 3])
        d = math.hypot(cx - x, cy - y)
        if d < best:
            best = d
            qx = cx
            qy = cy
    return best, qx, qy


@jit
def _grow(buf: FloatArray, n: int) -> FloatArray:
    if n < buf.shape[0]:
        return buf
    out = np.empty((2 * buf.shape[0] + 16, buf.shape[1]))
    out[:n] = buf[:n]
    return out


@jit
def _pairs(points: FloatArray, reaches: FloatArray, w: World, with_domain: bool) -> FloatArray:
    """Rows ``(point, owner, sd, gx, gy)``: for each point ``j``, every obstacle (owner >= 0) and
    border side (owner -1, if ``with_domain``) whose signed distance is below ``reaches[j]``.

    Signed distances are negative inside; gradients are unit vectors. One loop over the points
    (a call per point would cost more than the work: its array arguments are reference-counted).
    """
    m = max(w.n_obstacles, 1)
    stamp = np.full(w.boxes.shape[0] + w.discs.shape[0] + w.edges.shape[0] + w.tris.shape[0] + 1, -1, dtype=np.int64)
    pbest = np.full(m, np.inf)
    pq = np.zeros((m, 2))
    pin = np.zeros(m, dtype=np.bool_)
    touched = np.full(2 * m, -1, dtype=np.int64)
    buf = np.empty((max(4 * points.shape[0], 16), 5))
    n = 0
    for j in range(points.shape[0]):
        x = points[j, 0]
        y = points[j, 1]
        reach = reaches[j]
        if with_domain:
            dom = w.domain
            for side in range(4):
                if side == 0:
                    sd, gx, gy = x - dom[0], 1.0, 0.0
                elif side == 1:
                    sd, gx, gy = dom[2] - x, -1.0, 0.0
                elif side == 2:
                    sd, gx, gy = y - dom[1], 0.0, 1.0
                else:
                    sd, gx, gy = dom[3] - y, 0.0, -1.0
                if sd < reach:
                    buf = _grow(buf, n)
                    buf[n, 0] = j
                    buf[n, 1] = -1.0
                    buf[n, 2] = sd
                    buf[n, 3] = gx
                    buf[n, 4] = gy
                    n += 1
        if w.items.size == 0:
            continue
        nx, ny, frame = w.nx, w.ny, w.frame
        r = min(reach, 1e300)
        ix0 = cell_x(x - r, frame, nx)
        ix1 = cell_x(x + r, frame, nx)
        iy0 = cell_y(y - r, frame, ny)
        iy1 = cell_y(y + r, frame, ny)
        nb = w.boxes.shape[0]
        nd = w.discs.shape[0]
        ne = w.edges.shape[0]
        n_touched = 0
        for iy in range(iy0, iy1 + 1):
            for ix in range(ix0, ix1 + 1):
                c = iy * nx + ix
                for q in range(w.start[c], w.start[c + 1]):
                    p = w.items[q]
                    if stamp[p] == j:
                        continue
                    stamp[p] = j
                    if p < nb:
                        # Farther than the reach along one axis: no pair (the common case, cheaply).
                        lim = reach - w.box_pad
                        if max(w.boxes[p, 0] - x, x - w.boxes[p, 2]) >= lim or max(w.boxes[p, 1] - y, y - w.boxes[p, 3]) >= lim:
                            continue
                        sd, gx, gy = box.signed_distance(x, y, w.boxes, p)
                        sd += w.box_pad
                        owner = w.box_owner[p]
                    elif p < nb + nd:
                        i = p - nb
                        lim = reach + w.discs[i, 2]
                        if abs(x - w.discs[i, 0]) >= lim or abs(y - w.discs[i, 1]) >= lim:
                            continue
                        sd, gx, gy = disc.signed_distance(x, y, w.discs, i)
                        owner = w.disc_owner[p - nb]
                    else:
                        if p < nb + nd + ne:
                            e = p - nb - nd
                            owner = w.edge_owner[e]
                            qx, qy = edge.closest_on_segment(x, y, w.edges[e, 0], w.edges[e, 1], w.edges[e, 2], w.edges[e, 3])
                            d = math.hypot(qx - x, qy - y)
                            if d < pbest[owner]:
                                pbest[owner] = d
                                pq[owner, 0] = qx
                                pq[owner, 1] = qy
                        else:
                            t = p - nb - nd - ne
                            owner = w.tri_owner[t]
                            if edge.triangle_contains(x, y, w.tris, t):
                                pin[owner] = True
                        # Polygons are settled once every primitive near the point is seen.
                        if touched[owner] != j:
                            touched[owner] = j
                            touched[w.n_obstacles + n_touched] = owner
                            n_touched += 1
                        continue
                    if sd < reach:
                        buf = _grow(buf, n)
                        buf[n, 0] = j
                        buf[n, 1] = owner
                        buf[n, 2] = sd
                        buf[n, 3] = gx
                        buf[n, 4] = gy
                        n += 1
        for k in range(n_touched):
            owner = touched[w.n_obstacles + k]
            d = pbest[owner]
            qx = pq[owner, 0]
            qy = pq[owner, 1]
            inside = pin[owner]
            if inside and not d <= reach:
                # Every edge within the reach was seen; a deeper point needs the whole outline.
                d, qx, qy = _owner_edge_distance(x, y, owner, w)
            sd = -d if inside else d
            if sd < reach and d < np.inf:
                buf = _grow(buf, n)
                buf[n, 0] = j
                buf[n, 1] = owner
                buf[n, 2] = sd
                if d > 0.0:
                    s = -1.0 if inside else 1.0
                    buf[n, 3] = s * (x - qx) / d
                    buf[n, 4] = s * (y - qy) / d
                else:
                    buf[n, 3] = 0.0
                    buf[n, 4] = 0.0
                n += 1
            pbest[owner] = np.inf
            pin[owner] = False
    return buf[:n].copy()


@jit
def proximity(points: FloatArray, reach: float, w: World, with_domain: bool) -> FloatArray:
    """Rows ``(point, owner, sd, gx, gy)``: every obstacle (and border side, owner -1, if
    ``with_domain``) whose signed distance to a point is below ``reach``, shape (K, 5)."""
    return _pairs(points, np.full(points.shape[0], reach), w, with_domain)


@jit
def signed_distance(points: FloatArray, w: World) -> FloatArray:
    """Signed distance to the nearest obstacle or border side (negative inside) and its gradient, (N, 3)."""
    n_pts = points.shape[0]
    reaches = np.empty(n_pts)
    for j in range(n_pts):
        d = _nearest_distance(points[j, 0], points[j, 1], np.inf, w)
        reaches[j] = np.inf if d == np.inf else max(d, 0.0) * (1.0 + 1e-9) + 1e-300
    rows = _pairs(points, reaches, w, True)
    out = np.empty((n_pts, 3))
    out[:, 0] = np.inf
    out[:, 1] = 0.0
    out[:, 2] = 0.0
    for k in range(rows.shape[0]):
        j = int(rows[k, 0])
        if rows[k, 2] < out[j, 0]:
            out[j, 0] = rows[k, 2]
            out[j, 1] = rows[k, 3]
            out[j, 2] = rows[k, 4]
    return out


@jit
def penetration(points: FloatArray, w: World, deepest: bool) -> FloatArray:
    """Each point's depth in the obstacles grown by the clearance (``clearance - sd`` where positive):
    the largest if ``deepest``, else the sum over obstacles, shape (N,). The paper's eq. (7) term."""
    c = w.clearance
    rows = _pairs(points, np.full(points.shape[0], c), w, False)
    out = np.zeros(points.shape[0])
    for k in range(rows.shape[0]):
        j = int(rows[k, 0])
        depth = c - rows[k, 2]
        out[j] = max(out[j], depth) if deepest else out[j] + depth
    return out


@jit
def domain_excess(points: FloatArray, w: World) -> FloatArray:
    """Euclidean distance from each point to the domain shrunk by the clearance, shape (N,)."""
    c = w.clearance
    dom = w.domain
    out = np.empty(points.shape[0])
    for i in range(points.shape[0]):
        x = points[i, 0]
        y = points[i, 1]
        dx = max(max(dom[0] + c - x, x - (dom[2] - c)), 0.0)
        dy = max(max(dom[1] + c - y, y - (dom[3] - c)), 0.0)
        out[i] = math.hypot(dx, dy)
    return out


@jit
def scratch_for(w: World) -> IntArray:
    """The scratch array :func:`segment_free` needs for ``w``."""
    return np.empty((w.nx, 3), dtype=np.int64)
