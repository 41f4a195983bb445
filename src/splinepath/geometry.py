"""Batched geometric queries against axis-aligned rectangles.

Every function takes whole arrays: points ``(N, 2)``, segments as two arrays of
end points ``(N, 2)``, rectangles ``(M, 4)`` as ``x0, y0, x1, y1``, and answers
all pairs in one numpy call, shape ``(N, M)``. Rectangles are closed sets.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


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
