"""A robot's footprint: a simple polygon in the robot's frame, posed along a path.

Nav2's convention: metres, x forward, y to the left, the origin at the point the path follows
(``footprint: "[[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]"``). Convex or not,
either orientation; the ring closes by itself. Not an obstacle kind (no ``"type"``): the robot's
own shape, read from ``robot: footprint:`` or ``--footprint``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ScenarioError
from .._types import FloatArray
from ..values.rings import open_ring, ring_problem
from ..values.numbers import point_list


def _signed_area(xy: FloatArray) -> float:
    """The shoelace area of a ring (n, 2), > 0 counter-clockwise."""
    return 0.5 * float(np.sum(xy[:, 0] * np.roll(xy[:, 1], -1) - np.roll(xy[:, 0], -1) * xy[:, 1]))


@dataclass(frozen=True)
class Footprint:
    """A simple polygon in the robot's frame (metres), counter-clockwise once built."""

    vertices: tuple[tuple[float, float], ...]

    def __post_init__(self) -> None:
        verts = open_ring(point_list(self.vertices, "footprint", at_least=3))
        problem = ring_problem(verts)
        if problem:
            raise ScenarioError(f"footprint {problem}")
        if _signed_area(np.asarray(verts, dtype=float)) < 0.0:
            verts = verts[::-1]
        object.__setattr__(self, "vertices", verts)

    @classmethod
    def parse(cls, value: Any) -> Footprint:
        """A footprint from a list of ``[x, y]`` points, an (N, 2) array, or Nav2's string form
        ``"[[x, y], ...]"``; ScenarioError names what is wrong."""
        if isinstance(value, Footprint):
            return value
        if isinstance(value, str):
            try:
                value = json.loads(value)
            except json.JSONDecodeError:
                raise ScenarioError(f"footprint must be a list of [x, y] points such as "
                                    f"\"[[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]\", "
                                    f"got {value!r}") from None
        return cls(value)

    @property
    def points(self) -> FloatArray:
        """The vertices, shape (n, 2), counter-clockwise."""
        return np.asarray(self.vertices, dtype=float)

    @property
    def radius(self) -> float:
        """The largest distance of a footprint point from the origin (the circumscribed disc's)."""
        return float(np.hypot(*self.points.T).max())

    @property
    def inscribed_radius(self) -> float:
        """The radius of the largest disc about the origin inside the footprint (0 when the origin
        lies on or outside it): the path's point keeps at least this from every obstacle."""
        import shapely

        poly, origin = shapely.Polygon(self.points), shapely.Point(0.0, 0.0)
        return float(shapely.distance(origin, poly.exterior)) if poly.contains(origin) else 0.0

    @property
    def area(self) -> float:
        """The footprint's area, square metres."""
        return _signed_area(self.points)

    def posed(self, x: Any, y: Any, yaw: Any) -> FloatArray:
        """The footprint at poses ``(x[k], y[k], yaw[k])`` in the world, shape (K, n, 2)."""
        x, y, yaw = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (x, y, yaw))
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        p = self.points
        out: FloatArray = np.stack([x[:, None] + c * p[:, 0] - s * p[:, 1],
                                    y[:, None] + s * p[:, 0] + c * p[:, 1]], axis=-1)
        return out
