"""Batched geometric queries against axis-aligned rectangles.

Every function takes whole arrays: points ``(N, 2)``, segments as two arrays of
end points ``(N, 2)``, rectangles ``(M, 4)`` as ``x0, y0, x1, y1``, and answers
all pairs in one numpy call, shape ``(N, M)``. Rectangles are closed sets.

Below them, compiled kernels (numba) answer the same questions over a uniform
grid index (:func:`build_grid`), visiting only the rectangles near each
query, with the same floating-point formulas: the numpy functions are the
reference the kernels are tested against.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, NamedTuple, TypeVar, cast

import numba
import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]


def point_rect_distance(points: FloatArray, rects: FloatArray) -> FloatArray:
    """Euclidean distance from each point to each closed rectangle (0 inside).

    Parameters
    ----------
    points : ndarray, shape (N, 2)
    rects : ndarray, shape (M, 4)

    Returns
    -------
    ndarray, shape (N, M)

    Examples
    --------
    >>> point_rect_distance(np.array([[2.0, 0.5]]), np.array([[0, 0, 1, 1.0]]))
    array([[1.]])
    """
    x = points[:, 0:1]
    y = points[:, 1:2]
    dx = np.maximum(np.maximum(rects[None, :, 0] - x, x - rects[None, :, 2]), 0.0)
    dy = np.maximum(np.maximum(rects[None, :, 1] - y, y - rects[None, :, 3]), 0.0)
    return np.hypot(dx, dy)


def point_rect_penetration(points: FloatArray, rects: FloatArray) -> FloatArray:
    """Depth of each point inside each rectangle: distance to its nearest edge, 0 outside.

    This is the per-point term of the paper's obstacle penalty, eq. (7):
    ``min(|x - x_lb|, |x - x_ub|, |y - y_lb|, |y - y_ub|)`` for a point inside.

    Returns
    -------
    ndarray, shape (N, M)
    """
    x = points[:, 0:1]
    y = points[:, 1:2]
    depth = np.minimum(
        np.minimum(x - rects[None, :, 0], rects[None, :, 2] - x),
        np.minimum(y - rects[None, :, 1], rects[None, :, 3] - y),
    )
    return np.maximum(depth, 0.0)


def segment_rect_intersects(a: FloatArray, b: FloatArray, rects: FloatArray) -> BoolArray:
    """Does segment ``a[i] b[i]`` meet closed rectangle ``rects[j]``? Exact (Liang-Barsky).

    A segment that crosses a wall between two free end points is caught.

    Parameters
    ----------
    a, b : ndarray, shape (N, 2)
    rects : ndarray, shape (M, 4)

    Returns
    -------
    ndarray of bool, shape (N, M)
    """
    d = b - a
    t0 = np.zeros((a.shape[0], rects.shape[0]))
    t1 = np.ones_like(t0)
    ok = np.ones(t0.shape, dtype=bool)
    for axis in (0, 1):
        p = d[:, axis : axis + 1]
        lo = rects[None, :, axis] - a[:, axis : axis + 1]
        hi = rects[None, :, axis + 2] - a[:, axis : axis + 1]
        parallel = p == 0.0
        # A segment parallel to this axis' slab must start inside it.
        ok &= ~parallel | ((lo <= 0.0) & (hi >= 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            ta = np.where(parallel, -np.inf, lo / p)
            tb = np.where(parallel, np.inf, hi / p)
        t0 = np.maximum(t0, np.minimum(ta, tb))
        t1 = np.minimum(t1, np.maximum(ta, tb))
    return ok & (t0 <= t1)


def point_segment_distance(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance from each of K points to each of N segments.

    Parameters
    ----------
    points : ndarray, shape (K, 2)
    a, b : ndarray, shape (N, 2)

    Returns
    -------
    ndarray, shape (N, K)
    """
    d = b - a
    dd = np.einsum("ij,ij->i", d, d)[:, None]
    rel = points[None, :, :] - a[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dd > 0.0, np.einsum("nkj,nj->nk", rel, d) / dd, 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a[:, None, :] + t[..., None] * d[:, None, :]
    return np.hypot(closest[..., 0] - points[None, :, 0], closest[..., 1] - points[None, :, 1])


def segment_rect_distance(a: FloatArray, b: FloatArray, rects: FloatArray) -> FloatArray:
    """Exact Euclidean distance between segment ``a[i] b[i]`` and rectangle ``rects[j]``.

    Zero when they meet. Otherwise the distance between two disjoint convex
    sets is reached at a vertex of one of them: an end point of the segment or
    a corner of the rectangle.

    Returns
    -------
    ndarray, shape (N, M)
    """
    m = rects.shape[0]
    d_end = np.minimum(point_rect_distance(a, rects), point_rect_distance(b, rects))
    corners = np.stack(
        [rects[:, [0, 1]], rects[:, [2, 1]], rects[:, [2, 3]], rects[:, [0, 3]]], axis=1
    ).reshape(-1, 2)
    d_corner = point_segment_distance(corners, a, b).reshape(a.shape[0], m, 4).min(axis=2)
    dist = np.minimum(d_end, d_corner)
    return np.where(segment_rect_intersects(a, b, rects), 0.0, dist)


def box_inner_distance(points: FloatArray, box: tuple[float, float, float, float]) -> FloatArray:
    """Signed distance from each point to the border of a box: > 0 inside, < 0 outside.

    Inside, this is the distance to the nearest side; outside, minus the
    largest excess over a side (a lower bound of the true distance).

    Returns
    -------
    ndarray, shape (N,)
    """
    xmin, ymin, xmax, ymax = box
    x = points[:, 0]
    y = points[:, 1]
    return np.minimum(np.minimum(x - xmin, xmax - x), np.minimum(y - ymin, ymax - y))


def box_outside_distance(points: FloatArray, box: tuple[float, float, float, float]) -> FloatArray:
    """Euclidean distance from each point to a closed box (0 inside), shape (N,)."""
    return point_rect_distance(points, np.asarray([box], dtype=float))[:, 0]


# ---------------------------------------------------------------------------
# Compiled kernels and a uniform-grid index over the rectangles.
#
# The numpy functions above are the reference: they answer every pair in
# O(N M). The kernels below answer the same questions with the same
# floating-point formulas, one scalar pair at a time, visiting only the
# rectangles that a uniform grid says can matter, so a query costs about the
# number of rectangles near it, not the number in the world. Tests check that
# both give the same numbers.
# ---------------------------------------------------------------------------

_F = TypeVar("_F", bound=Callable[..., Any])


def jit(fn: _F) -> _F:
    """Compile ``fn`` with numba: nopython mode, machine code cached on disk
    (``__pycache__`` beside the source, or ``NUMBA_CACHE_DIR``), and numpy's
    floating-point rules (division by zero gives inf, not an exception)."""
    return cast(_F, numba.njit(cache=True, nogil=True, error_model="numpy")(fn))


class RectGrid(NamedTuple):
    """A uniform grid over the rectangles: cell ``c`` lists ``items[start[c]:start[c+1]]``.

    Attributes
    ----------
    frame : ndarray, shape (4,)
        ``ox, oy, cw, ch``: origin of cell (0, 0) and cell width and height, metres.
    nx, ny : int
        Cells along x and y; cell ``(ix, iy)`` has index ``iy * nx + ix``.
    start : ndarray of int64, shape (nx * ny + 1,)
    items : ndarray of int64
        Rectangle indices, ascending within each cell. A rectangle is listed
        in every cell that its bounds grown by ``pad`` overlap.
    pad : float, metres
        Growth applied when listing: at least the clearance the queries use.
    """

    frame: FloatArray
    nx: int
    ny: int
    start: IntArray
    items: IntArray
    pad: float


def build_grid(
    rects: FloatArray,
    domain: tuple[float, float, float, float],
    *,
    pad: float = 0.0,
    cells_per_rect: float = 1.0,
    max_cells: int = 1 << 16,
) -> RectGrid:
    """Index ``rects`` (M, 4) in a uniform grid over the domain and the rectangles.

    About ``cells_per_rect * M`` cells with the domain's aspect ratio (one cell
    for a handful of rectangles, where brute force is fastest); coarser when
    large rectangles would be listed in too many cells.

    Parameters
    ----------
    rects : ndarray, shape (M, 4)
    domain : tuple (xmin, ymin, xmax, ymax), metres
    pad : float, metres
        Rectangles are listed in every cell within ``pad`` of them; queries
        that look ``c`` metres around a point need ``pad >= c``.
    """
    rects = np.ascontiguousarray(rects, dtype=np.float64).reshape(-1, 4)
    m = rects.shape[0]
    xmin, ymin, xmax, ymax = (float(v) for v in domain)
    if m:
        xmin = min(xmin, float(rects[:, 0].min()) - pad)
        ymin = min(ymin, float(rects[:, 1].min()) - pad)
        xmax = max(xmax, float(rects[:, 2].max()) + pad)
        ymax = max(ymax, float(rects[:, 3].max()) + pad)
    width, height = xmax - xmin, ymax - ymin
    # Grow the pad a hair so that rounding never drops a rectangle from a cell
    # it touches; listing extra rectangles only costs time, never answers.
    scale = max(abs(xmin), abs(xmax), abs(ymin), abs(ymax), width, height)
    pad_eff = pad * (1.0 + 1e-9) + 1e-12 * scale
    target = 1 if m <= 16 else min(max_cells, int(cells_per_rect * m))
    nx = max(1, round(math.sqrt(target * width / height)))
    ny = max(1, round(target / nx))
    while True:
        cw, ch = width / nx, height / ny
        ix0 = np.clip(np.floor((rects[:, 0] - pad_eff - xmin) / cw), 0, nx - 1).astype(np.int64)
        ix1 = np.clip(np.floor((rects[:, 2] + pad_eff - xmin) / cw), 0, nx - 1).astype(np.int64)
        iy0 = np.clip(np.floor((rects[:, 1] - pad_eff - ymin) / ch), 0, ny - 1).astype(np.int64)
        iy1 = np.clip(np.floor((rects[:, 3] + pad_eff - ymin) / ch), 0, ny - 1).astype(np.int64)
        spans = (ix1 - ix0 + 1) * (iy1 - iy0 + 1)
        total = int(spans.sum())
        if total <= 8 * m + nx * ny or nx * ny == 1:
            break
        nx, ny = max(1, nx // 2), max(1, ny // 2)
    # Every (rectangle, cell) pair, then grouped by cell; the stable sort keeps
    # each cell's rectangles in ascending order.
    rect = np.repeat(np.arange(m, dtype=np.int64), spans)
    k = np.arange(total, dtype=np.int64) - np.repeat(np.cumsum(spans) - spans, spans)
    w = (ix1 - ix0 + 1)[rect]
    cell = (iy0[rect] + k // w) * nx + ix0[rect] + k % w
    order = np.argsort(cell, kind="stable")
    items = np.ascontiguousarray(rect[order])
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    np.cumsum(np.bincount(cell, minlength=nx * ny), out=start[1:])
    frame = np.array([xmin, ymin, width / nx, height / ny])
    return RectGrid(frame, nx, ny, start, items, float(pad))


# -- scalar formulas (the same operations as the numpy reference) -----------
@jit
def _point_rect_distance(x: float, y: float, rects: FloatArray, r: int) -> float:
    dx = max(max(rects[r, 0] - x, x - rects[r, 2]), 0.0)
    dy = max(max(rects[r, 1] - y, y - rects[r, 3]), 0.0)
    return math.hypot(dx, dy)


@jit
def _point_rect_penetration(x: float, y: float, rects: FloatArray, r: int, c: float) -> float:
    depth: float = min(
        min(x - (rects[r, 0] - c), (rects[r, 2] + c) - x),
        min(y - (rects[r, 1] - c), (rects[r, 3] + c) - y),
    )
    return max(depth, 0.0)


@jit
def _clip_slab(p: float, lo: float, hi: float, t0: float, t1: float) -> tuple[float, float]:
    """One axis of Liang-Barsky: narrow ``[t0, t1]`` to where ``lo <= p t <= hi``; empty as (1, 0)."""
    if p == 0.0:
        if lo <= 0.0 and hi >= 0.0:
            return t0, t1
        return 1.0, 0.0
    ta = lo / p
    tb = hi / p
    return max(t0, min(ta, tb)), min(t1, max(ta, tb))


@jit
def _segment_box_intersects(
    ax: float, ay: float, bx: float, by: float, x0: float, y0: float, x1: float, y1: float
) -> bool:
    # Liang-Barsky, as segment_rect_intersects.
    t0, t1 = _clip_slab(bx - ax, x0 - ax, x1 - ax, 0.0, 1.0)
    t0, t1 = _clip_slab(by - ay, y0 - ay, y1 - ay, t0, t1)
    return t0 <= t1


@jit
def _point_segment_distance(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> float:
    dx = bx - ax
    dy = by - ay
    dd = dx * dx + dy * dy
    t = ((px - ax) * dx + (py - ay) * dy) / dd if dd > 0.0 else 0.0
    t = min(max(t, 0.0), 1.0)
    return math.hypot((ax + t * dx) - px, (ay + t * dy) - py)


@jit
def _segment_rect_distance(
    ax: float, ay: float, bx: float, by: float, rects: FloatArray, r: int
) -> float:
    x0, y0, x1, y1 = rects[r, 0], rects[r, 1], rects[r, 2], rects[r, 3]
    if _segment_box_intersects(ax, ay, bx, by, x0, y0, x1, y1):
        return 0.0
    d = min(_point_rect_distance(ax, ay, rects, r), _point_rect_distance(bx, by, rects, r))
    d = min(d, _point_segment_distance(x0, y0, ax, ay, bx, by))
    d = min(d, _point_segment_distance(x1, y0, ax, ay, bx, by))
    d = min(d, _point_segment_distance(x1, y1, ax, ay, bx, by))
    d = min(d, _point_segment_distance(x0, y1, ax, ay, bx, by))
    return d


@jit
def _box_inner_distance(x: float, y: float, box: FloatArray) -> float:
    d: float = min(min(x - box[0], box[2] - x), min(y - box[1], box[3] - y))
    return d


# -- grid walks --------------------------------------------------------------
@jit
def _cell_x(x: float, frame: FloatArray, nx: int) -> int:
    f = math.floor((x - frame[0]) / frame[2])
    return 0 if f < 0 else (nx - 1 if f > nx - 1 else int(f))


@jit
def _cell_y(y: float, frame: FloatArray, ny: int) -> int:
    f = math.floor((y - frame[1]) / frame[3])
    return 0 if f < 0 else (ny - 1 if f > ny - 1 else int(f))


@jit
def _segment_columns(
    ax: float, ay: float, bx: float, by: float, frame: FloatArray, nx: int, ny: int, out: IntArray
) -> int:
    """Cells within a hair of segment ``ab`` as ``(ix, iy_lo, iy_hi)`` rows of ``out``; returns the row count."""
    eps_x = 1e-9 * frame[2]
    eps_y = 1e-9 * frame[3]
    lo_x = min(ax, bx)
    hi_x = max(ax, bx)
    ix0 = _cell_x(lo_x - eps_x, frame, nx)
    ix1 = _cell_x(hi_x + eps_x, frame, nx)
    dx = bx - ax
    dy = by - ay
    rows = 0
    for ix in range(ix0, ix1 + 1):
        cx0 = max(frame[0] + ix * frame[2] - eps_x, lo_x)
        cx1 = min(frame[0] + (ix + 1) * frame[2] + eps_x, hi_x)
        if ix == 0:
            cx0 = lo_x
        if ix == nx - 1:
            cx1 = hi_x
        if dx == 0.0:
            ylo = min(ay, by)
            yhi = max(ay, by)
        else:
            ta = min(max((cx0 - ax) / dx, 0.0), 1.0)
            tb = min(max((cx1 - ax) / dx, 0.0), 1.0)
            ya = ay + ta * dy
            yb = ay + tb * dy
            ylo = min(ya, yb)
            yhi = max(ya, yb)
        out[rows, 0] = ix
        out[rows, 1] = _cell_y(ylo - eps_y, frame, ny)
        out[rows, 2] = _cell_y(yhi + eps_y, frame, ny)
        rows += 1
    return rows


@jit
def _nearest_distance(
    px: float, py: float, bound: float, rects: FloatArray,
    frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray,
) -> float:
    """``min(bound, distance from (px, py) to the nearest rectangle)``, exact."""
    best = bound
    if best <= 0.0 or rects.shape[0] == 0:
        return best
    cx = _cell_x(px, frame, nx)
    cy = _cell_y(py, frame, ny)
    cmin = min(frame[2], frame[3]) * (1.0 - 1e-9)
    for k in range(max(nx, ny)):
        if (k - 1) * cmin > best:
            break
        for iy in range(max(cy - k, 0), min(cy + k, ny - 1) + 1):
            ring = iy == cy - k or iy == cy + k
            stride = 1 if ring else 2 * k
            ix = cx - k
            while ix <= cx + k:
                if 0 <= ix < nx:
                    c = iy * nx + ix
                    for q in range(start[c], start[c + 1]):
                        d = _point_rect_distance(px, py, rects, items[q])
                        if d < best:
                            best = d
                if stride == 0:
                    break
                ix += stride
    return best


# -- batched queries over the grid ------------------------------------------
@jit
def grid_points_valid(
    points: FloatArray, box: FloatArray, clearance: float, rects: FloatArray,
    frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray,
) -> BoolArray:
    """As ``CollisionChecker.points_valid``: in ``box`` by ``clearance`` and farther than it from every rectangle."""
    n = points.shape[0]
    out = np.empty(n, dtype=np.bool_)
    for i in range(n):
        x = points[i, 0]
        y = points[i, 1]
        ok = _box_inner_distance(x, y, box) >= clearance
        if ok and rects.shape[0]:
            c = _cell_y(y, frame, ny) * nx + _cell_x(x, frame, nx)
            for q in range(start[c], start[c + 1]):
                if not _point_rect_distance(x, y, rects, items[q]) > clearance:
                    ok = False
                    break
        out[i] = ok
    return out


@jit
def grid_segment_free(
    ax: float, ay: float, bx: float, by: float, box: FloatArray, clearance: float,
    rects: FloatArray, frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray,
    scratch: IntArray,
) -> bool:
    """Is every point of segment ``ab`` valid? ``scratch`` has shape (>= nx, 3)."""
    if not (_box_inner_distance(ax, ay, box) >= clearance and _box_inner_distance(bx, by, box) >= clearance):
        return False
    if rects.shape[0] == 0:
        return True
    rows = _segment_columns(ax, ay, bx, by, frame, nx, ny, scratch)
    for k in range(rows):
        ix = scratch[k, 0]
        for iy in range(scratch[k, 1], scratch[k, 2] + 1):
            c = iy * nx + ix
            for q in range(start[c], start[c + 1]):
                r = items[q]
                if clearance == 0.0:
                    if _segment_box_intersects(
                        ax, ay, bx, by, rects[r, 0], rects[r, 1], rects[r, 2], rects[r, 3]
                    ):
                        return False
                elif _segment_rect_distance(ax, ay, bx, by, rects, r) <= clearance:
                    return False
    return True


@jit
def grid_segments_valid(
    a: FloatArray, b: FloatArray, box: FloatArray, clearance: float, rects: FloatArray,
    frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray,
) -> BoolArray:
    """As ``CollisionChecker.segments_valid``, exact."""
    n = a.shape[0]
    out = np.empty(n, dtype=np.bool_)
    scratch = np.empty((nx, 3), dtype=np.int64)
    for i in range(n):
        out[i] = grid_segment_free(
            a[i, 0], a[i, 1], b[i, 0], b[i, 1], box, clearance, rects, frame, nx, ny,
            start, items, scratch,
        )
    return out


@jit
def grid_clearance_of_points(
    points: FloatArray, box: FloatArray, rects: FloatArray,
    frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray,
) -> FloatArray:
    """As ``CollisionChecker.clearance_of_points``: min(border distance, nearest rectangle)."""
    n = points.shape[0]
    out = np.empty(n)
    for i in range(n):
        x = points[i, 0]
        y = points[i, 1]
        out[i] = _nearest_distance(x, y, _box_inner_distance(x, y, box), rects, frame, nx, ny, start, items)
    return out


@jit
def grid_clearance_of_segments(
    a: FloatArray, b: FloatArray, box: FloatArray, rects: FloatArray,
    frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray,
) -> FloatArray:
    """As ``CollisionChecker.clearance_of_segments``, exact."""
    n = a.shape[0]
    out = np.empty(n)
    for i in range(n):
        ax, ay, bx, by = a[i, 0], a[i, 1], b[i, 0], b[i, 1]
        best = min(_box_inner_distance(ax, ay, box), _box_inner_distance(bx, by, box))
        if best > 0.0 and rects.shape[0]:
            # An upper bound from one end, then every cell within it of the segment.
            best = _nearest_distance(ax, ay, best, rects, frame, nx, ny, start, items)
            ix0 = _cell_x(min(ax, bx) - best * (1.0 + 1e-9), frame, nx)
            ix1 = _cell_x(max(ax, bx) + best * (1.0 + 1e-9), frame, nx)
            iy0 = _cell_y(min(ay, by) - best * (1.0 + 1e-9), frame, ny)
            iy1 = _cell_y(max(ay, by) + best * (1.0 + 1e-9), frame, ny)
            for iy in range(iy0, iy1 + 1):
                for ix in range(ix0, ix1 + 1):
                    c = iy * nx + ix
                    for q in range(start[c], start[c + 1]):
                        if best <= 0.0:
                            break
                        d = _segment_rect_distance(ax, ay, bx, by, rects, items[q])
                        if d < best:
                            best = d
        out[i] = best
    return out


@jit
def grid_penetration(
    points: FloatArray, grow: float, rects: FloatArray,
    frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray, out: FloatArray,
) -> None:
    """Fill ``out`` (N, M), zeros on entry, with each point's depth in each rectangle grown by ``grow``."""
    for i in range(points.shape[0]):
        x = points[i, 0]
        y = points[i, 1]
        c = _cell_y(y, frame, ny) * nx + _cell_x(x, frame, nx)
        for q in range(start[c], start[c + 1]):
            r = items[q]
            out[i, r] = _point_rect_penetration(x, y, rects, r, grow)


@jit
def grid_penetration_reduce(
    points: FloatArray, grow: float, rects: FloatArray,
    frame: FloatArray, nx: int, ny: int, start: IntArray, items: IntArray, deepest: bool,
) -> FloatArray:
    """Each point's depth in the rectangles grown by ``grow``: the largest if ``deepest``, else the sum in index order, shape (N,)."""
    n = points.shape[0]
    out = np.zeros(n)
    for i in range(n):
        x = points[i, 0]
        y = points[i, 1]
        c = _cell_y(y, frame, ny) * nx + _cell_x(x, frame, nx)
        s = 0.0
        for q in range(start[c], start[c + 1]):
            d = _point_rect_penetration(x, y, rects, items[q], grow)
            s = max(s, d) if deepest else s + d
        out[i] = s
    return out


@jit
def box_excess(points: FloatArray, box: FloatArray) -> FloatArray:
    """As :func:`box_outside_distance`: Euclidean distance from each point to ``box`` (4,), shape (N,)."""
    n = points.shape[0]
    out = np.empty(n)
    for i in range(n):
        x = points[i, 0]
        y = points[i, 1]
        dx = max(max(box[0] - x, x - box[2]), 0.0)
        dy = max(max(box[1] - y, y - box[3]), 0.0)
        out[i] = math.hypot(dx, dy)
    return out
