"""The validity checker: the only way planners, objectives and verifiers see the world.

A planner asks :class:`CollisionChecker` whether points and segments are
valid, in batches, and how much clearance they have; it never reads the
obstacle list (as OMPL's ``StateValidityChecker``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from . import geometry
from .scenario import Scenario

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


class CollisionChecker:
    """Batched validity and clearance queries for one scenario.

    A point is valid when it lies in the closed domain shrunk by ``clearance``
    and farther than ``clearance`` from every closed obstacle (with
    ``clearance = 0``: outside every closed obstacle).

    The obstacles are indexed in a uniform grid (:func:`geometry.build_grid`),
    so a query looks only at the obstacles near it: its cost grows with the
    local density of obstacles, not with their number. Answers are exactly
    those of the brute-force formulas in :mod:`splinepath.geometry`.

    Parameters
    ----------
    scenario : Scenario
    clearance : float, metres
        Robot radius or safety margin; 0 (a point robot) as in the paper.
    """

    def __init__(self, scenario: Scenario, *, clearance: float = 0.0) -> None:
        if not np.isfinite(clearance) or clearance < 0.0:
            raise ValueError(f"clearance must be a finite number >= 0, got {clearance!r}")
        self.scenario = scenario
        self.clearance = float(clearance)
        self.domain = scenario.domain
        self._rects = np.ascontiguousarray(scenario.rects, dtype=np.float64)
        self._box = np.asarray(self.domain, dtype=np.float64)
        self._grid = geometry.build_grid(self._rects, self.domain, pad=self.clearance)

    @property
    def n_obstacles(self) -> int:
        return int(self._rects.shape[0])

    @property
    def grid(self) -> geometry.RectGrid:
        """The spatial index over the obstacles."""
        return self._grid

    def kernel_args(self) -> tuple[Any, ...]:
        """The world as flat arrays for compiled planners, in the argument order of
        :func:`geometry.grid_segment_free` after the segment: ``box, clearance,
        rects, frame, nx, ny, start, items``.

        A compiled planner hands these, unread, to the checker's own kernels:
        it still sees a validity checker, not obstacles.
        """
        g = self._grid
        return (self._box, self.clearance, self._rects, g.frame, g.nx, g.ny, g.start, g.items)

    def _index(self) -> tuple[FloatArray, FloatArray, int, int, geometry.IntArray, geometry.IntArray]:
        g = self._grid
        return (self._rects, g.frame, g.nx, g.ny, g.start, g.items)

    # -- validity ---------------------------------------------------------
    def points_valid(self, points: FloatArray) -> BoolArray:
        """Is each point valid? ``points`` shape (N, 2) -> bool (N,)."""
        points = _as_points(points)
        out: BoolArray = geometry.grid_points_valid(points, self._box, self.clearance, *self._index())
        return out

    def segments_valid(self, a: FloatArray, b: FloatArray) -> BoolArray:
        """Is every point of each segment ``a[i] b[i]`` valid? Exact, shape (N,).

        The shrunk domain is convex, so a segment is inside when both ends
        are; against obstacles the test is exact (Liang-Barsky, or the exact
        segment-rectangle distance when ``clearance > 0``).
        """
        a = _as_points(a)
        b = _as_points(b)
        out: BoolArray = geometry.grid_segments_valid(a, b, self._box, self.clearance, *self._index())
        return out

    # -- clearance --------------------------------------------------------
    def clearance_of_points(self, points: FloatArray) -> FloatArray:
        """Clearance of each point, shape (N,), metres.

        The smaller of the distance to the nearest obstacle (0 inside one)
        and the signed distance to the domain's border (negative outside).
        """
        points = _as_points(points)
        out: FloatArray = geometry.grid_clearance_of_points(points, self._box, *self._index())
        return out

    def clearance_of_segments(self, a: FloatArray, b: FloatArray) -> FloatArray:
        """Smallest clearance over every point of each segment, exact, shape (N,).

        The signed distance to the border is concave along a segment: its
        minimum is at an end point.
        """
        a = _as_points(a)
        b = _as_points(b)
        out: FloatArray = geometry.grid_clearance_of_segments(a, b, self._box, *self._index())
        return out

    # -- penalties (eq. 6 and 7) ------------------------------------------
    def obstacle_penetration(self, points: FloatArray) -> FloatArray:
        """Depth of each point in each obstacle grown by the clearance, shape (N, M).

        With ``clearance = 0`` this is the paper's eq. (7) term. The array is
        dense (N x M) but only the pairs the index lists are computed;
        :meth:`obstacle_penetration_sum` and :meth:`obstacle_penetration_max`
        give its row sums and maxima without building it.
        """
        points = _as_points(points)
        out = np.zeros((points.shape[0], self.n_obstacles))
        geometry.grid_penetration(points, self.clearance, *self._index(), out)
        return out

    def obstacle_penetration_sum(self, points: FloatArray) -> FloatArray:
        """``obstacle_penetration(points).sum(axis=1)`` without the (N, M) array, shape (N,)."""
        points = _as_points(points)
        out: FloatArray = geometry.grid_penetration_reduce(points, self.clearance, *self._index(), False)
        return out

    def obstacle_penetration_max(self, points: FloatArray) -> FloatArray:
        """``obstacle_penetration(points).max(axis=1)`` (0 without obstacles) without the (N, M) array, shape (N,)."""
        points = _as_points(points)
        out: FloatArray = geometry.grid_penetration_reduce(points, self.clearance, *self._index(), True)
        return out

    def domain_excess(self, points: FloatArray) -> FloatArray:
        """How far each point lies outside the domain shrunk by the clearance, shape (N,)."""
        points = _as_points(points)
        xmin, ymin, xmax, ymax = self.domain
        c = self.clearance
        box = np.array([xmin + c, ymin + c, xmax - c, ymax - c])
        out: FloatArray = geometry.box_excess(points, box)
        return out


def _as_points(points: FloatArray) -> FloatArray:
    return np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
