"""Dilution of an RRT* path, eq. (4) of the paper."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from ..._types import FloatArray

IntArray = NDArray[np.intp]


def dilution_indices(
    path: FloatArray, corners: FloatArray, *, delta: float = 0.05, order: int = 3
) -> IntArray:
    """Indices (0-based, increasing) of the points that eq. (4) keeps.

    Point ``k`` (1-based, as in the paper) is kept when it lies within
    ``delta`` of an obstacle corner, or ``k / order`` is a positive integer;
    the start and goal are always kept.

    Parameters
    ----------
    path : ndarray, shape (K, 2)
    corners : ndarray, shape (C, 2)
        Obstacle corners.
    delta : float, metres
        Closeness threshold (paper: 0.05).
    order : int
        The dilution order n: every n-th point is kept.
    """
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != 2 or path.shape[0] < 2:
        raise ValueError(f"path must have shape (K >= 2, 2), got {path.shape}")
    if order < 1:
        raise ValueError(f"dilution order must be >= 1, got {order}")
    if delta < 0:
        raise ValueError(f"delta must be >= 0, got {delta}")
    k = np.arange(1, path.shape[0] + 1)
    keep = k % order == 0
    keep[0] = keep[-1] = True
    if corners.size:
        d = np.hypot(
            path[:, None, 0] - corners[None, :, 0], path[:, None, 1] - corners[None, :, 1]
        )
        keep |= (d <= delta).any(axis=1)
    return np.flatnonzero(keep)


def dilute(
    path: FloatArray, corners: FloatArray, *, delta: float = 0.05, order: int = 3
) -> FloatArray:
    """The diluted path of eq. (4): the kept points of ``path``, shape (U, 2).

    See :func:`dilution_indices`.

    Examples
    --------
    >>> path = np.array([[0, 0], [1, 0], [2, 0], [3, 0], [4, 0.0]])
    >>> dilute(path, np.array([[1, 0.01]]), delta=0.05, order=3)
    array([[0., 0.],
           [1., 0.],
           [2., 0.],
           [4., 0.]])
    """
    path = np.asarray(path, dtype=float)
    return path[dilution_indices(path, np.asarray(corners, dtype=float).reshape(-1, 2),
                                 delta=delta, order=order)]
