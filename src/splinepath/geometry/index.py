"""The broad phase: a uniform grid over the bounding boxes of every primitive.

Cell ``c`` lists ``items[start[c]:start[c+1]]``, primitive ids ascending; a
primitive is listed in every cell its box grown by ``pad`` overlaps, so a
query that looks ``pad`` around a point needs only the point's cell.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .._jit import jit
from .._types import FloatArray, IntArray



class Grid(NamedTuple):
    """A uniform grid: ``frame = (ox, oy, cw, ch)``, ``nx x ny`` cells, CSR lists of primitive ids."""

    frame: FloatArray
    nx: int
    ny: int
    start: IntArray
    items: IntArray
    pad: float


def build_grid(
    boxes: FloatArray,
    domain: tuple[float, float, float, float],
    *,
    pad: float = 0.0,
    cells_per_item: float = 1.0,
    max_cells: int = 1 << 18,
) -> Grid:
    """Index the bounding boxes ``boxes`` (P, 4) in a uniform grid over the domain and the boxes.

    About ``cells_per_item * P`` cells with the domain's aspect ratio (one cell
    for a handful of primitives, where brute force is fastest); coarser when
    large boxes would be listed in too many cells.
    """
    boxes = np.ascontiguousarray(boxes, dtype=np.float64).reshape(-1, 4)
    m = boxes.shape[0]
    xmin, ymin, xmax, ymax = (float(v) for v in domain)
    if m:
        xmin = min(xmin, float(boxes[:, 0].min()) - pad)
        ymin = min(ymin, float(boxes[:, 1].min()) - pad)
        xmax = max(xmax, float(boxes[:, 2].max()) + pad)
        ymax = max(ymax, float(boxes[:, 3].max()) + pad)
    width, height = xmax - xmin, ymax - ymin
    # Grow the pad a hair so that rounding never drops a primitive from a cell
    # it touches; listing extra primitives only costs time, never answers.
    scale = max(abs(xmin), abs(xmax), abs(ymin), abs(ymax), width, height)
    pad_eff = pad * (1.0 + 1e-9) + 1e-12 * scale
    target = 1 if m <= 16 else min(max_cells, int(cells_per_item * m))
    nx = max(1, round(math.sqrt(target * width / height)))
    ny = max(1, round(target / nx))
    while True:
        cw, ch = width / nx, height / ny
        ix0 = np.clip(np.floor((boxes[:, 0] - pad_eff - xmin) / cw), 0, nx - 1).astype(np.int64)
        ix1 = np.clip(np.floor((boxes[:, 2] + pad_eff - xmin) / cw), 0, nx - 1).astype(np.int64)
        iy0 = np.clip(np.floor((boxes[:, 1] - pad_eff - ymin) / ch), 0, ny - 1).astype(np.int64)
        iy1 = np.clip(np.floor((boxes[:, 3] + pad_eff - ymin) / ch), 0, ny - 1).astype(np.int64)
        spans = (ix1 - ix0 + 1) * (iy1 - iy0 + 1)
        total = int(spans.sum())
        if total <= 8 * m + nx * ny or nx * ny == 1:
            break
        nx, ny = max(1, nx // 2), max(1, ny // 2)
    # Every (primitive, cell) pair, grouped by cell; the stable sort keeps ids ascending.
    item = np.repeat(np.arange(m, dtype=np.int64), spans)
    k = np.arange(total, dtype=np.int64) - np.repeat(np.cumsum(spans) - spans, spans)
    w = (ix1 - ix0 + 1)[item]
    cell = (iy0[item] + k // w) * nx + ix0[item] + k % w
    order = np.argsort(cell, kind="stable")
    items = np.ascontiguousarray(item[order])
    start = np.zeros(nx * ny + 1, dtype=np.int64)
    np.cumsum(np.bincount(cell, minlength=nx * ny), out=start[1:])
    frame = np.array([xmin, ymin, width / nx, height / ny])
    return Grid(frame, nx, ny, start, items, float(pad))


@jit
def cell_x(x: float, frame: FloatArray, nx: int) -> int:
    f = math.floor((x - frame[0]) / frame[2])
    return 0 if f < 0 else (nx - 1 if f > nx - 1 else int(f))


@jit
def cell_y(y: float, frame: FloatArray, ny: int) -> int:
    f = math.floor((y - frame[1]) / frame[3])
    return 0 if f < 0 else (ny - 1 if f > ny - 1 else int(f))


@jit
def segment_column(
    ix: int, ax: float, ay: float, bx: float, by: float, frame: FloatArray, nx: int, ny: int
) -> tuple[int, int]:
    """The rows ``iy_lo, iy_hi`` of the cells of column ``ix`` within a hair of segment ``ab``
    (one row of :func:`segment_columns`)."""
    eps_x = 1e-9 * frame[2]
    eps_y = 1e-9 * frame[3]
    lo_x = min(ax, bx)
    hi_x = max(ax, bx)
    dx = bx - ax
    dy = by - ay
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
    return cell_y(ylo - eps_y, frame, ny), cell_y(yhi + eps_y, frame, ny)


@jit
def column_span(ax: float, bx: float, frame: FloatArray, nx: int) -> tuple[int, int]:
    """The first and last columns of cells within a hair of a segment from x ``ax`` to ``bx``."""
    eps_x = 1e-9 * frame[2]
    return cell_x(min(ax, bx) - eps_x, frame, nx), cell_x(max(ax, bx) + eps_x, frame, nx)


@jit
def segment_columns(
    ax: float, ay: float, bx: float, by: float, frame: FloatArray, nx: int, ny: int, out: IntArray
) -> int:
    """Cells within a hair of segment ``ab`` as ``(ix, iy_lo, iy_hi)`` rows of ``out``; returns the row count."""
    ix0, ix1 = column_span(ax, bx, frame, nx)
    rows = 0
    for ix in range(ix0, ix1 + 1):
        out[rows, 0] = ix
        out[rows, 1], out[rows, 2] = segment_column(ix, ax, ay, bx, by, frame, nx, ny)
        rows += 1
    return rows
