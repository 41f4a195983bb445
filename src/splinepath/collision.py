"""The validity checker: the only way planners, objectives and verifiers see the world.

A planner asks :class:`CollisionChecker` whether points and segments are
valid, in batches, and how much clearance they have; it never reads the
obstacle list (as OMPL's ``StateValidityChecker``).
"""

from __future__ import annotations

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
        self._rects = scenario.rects

    @property
    def n_obstacles(self) -> int:
        return int(self._rects.shape[0])

    # -- validity ---------------------------------------------------------
    def points_valid(self, points: FloatArray) -> BoolArray:
        """Is each point valid? ``points`` shape (N, 2) -> bool (N,)."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        ok = geometry.box_inner_distance(points, self.domain) >= self.clearance
        if self.n_obstacles:
            d = geometry.point_rect_distance(points, self._rects)
            ok &= (d > self.clearance).all(axis=1)
        return ok

    def segments_valid(self, a: FloatArray, b: FloatArray) -> BoolArray:
        """Is every point of each segment ``a[i] b[i]`` valid? Exact, shape (N,)."""
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        # The shrunk domain is convex: a segment is inside when both ends are.
        ok = (geometry.box_inner_distance(a, self.domain) >= self.clearance) & (
            geometry.box_inner_distance(b, self.domain) >= self.clearance
        )
        if self.n_obstacles:
            if self.clearance == 0.0:
                hit = geometry.segment_rect_intersects(a, b, self._rects).any(axis=1)
            else:
                d = geometry.segment_rect_distance(a, b, self._rects)
                hit = (d <= self.clearance).any(axis=1)
            ok &= ~hit
        return ok

    # -- clearance --------------------------------------------------------
    def clearance_of_points(self, points: FloatArray) -> FloatArray:
        """Clearance of each point, shape (N,), metres.

        The smaller of the distance to the nearest obstacle (0 inside one)
        and the signed distance to the domain's border (negative outside).
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        c = geometry.box_inner_distance(points, self.domain)
        if self.n_obstacles:
            c = np.minimum(c, geometry.point_rect_distance(points, self._rects).min(axis=1))
        return c

    def clearance_of_segments(self, a: FloatArray, b: FloatArray) -> FloatArray:
        """Smallest clearance over every point of each segment, exact, shape (N,)."""
        a = np.asarray(a, dtype=float).reshape(-1, 2)
        b = np.asarray(b, dtype=float).reshape(-1, 2)
        # The signed distance to the border is concave along a segment: its
        # minimum is at an end point.
        c = np.minimum(
            geometry.box_inner_distance(a, self.domain), geometry.box_inner_distance(b, self.domain)
        )
        if self.n_obstacles:
            c = np.minimum(c, geometry.segment_rect_distance(a, b, self._rects).min(axis=1))
        return c

    # -- penalties (eq. 6 and 7) ------------------------------------------
    def obstacle_penetration(self, points: FloatArray) -> FloatArray:
        """Depth of each point in each obstacle grown by the clearance, shape (N, M).

        With ``clearance = 0`` this is the paper's eq. (7) term.
        """
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        if self.clearance == 0.0:
            return geometry.point_rect_penetration(points, self._rects)
        c = self.clearance
        grown = self._rects + np.array([-c, -c, c, c])
        return geometry.point_rect_penetration(points, grown)

    def domain_excess(self, points: FloatArray) -> FloatArray:
        """How far each point lies outside the domain shrunk by the clearance, shape (N,)."""
        points = np.asarray(points, dtype=float).reshape(-1, 2)
        xmin, ymin, xmax, ymax = self.domain
        c = self.clearance
        return geometry.box_outside_distance(points, (xmin + c, ymin + c, xmax - c, ymax - c))
