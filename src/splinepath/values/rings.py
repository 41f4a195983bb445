"""Simple polygon rings: the checks a polygon obstacle and a robot's footprint share."""

from __future__ import annotations

import numpy as np

#: a ring of (x, y) vertices, not closed (the first is not repeated)
Ring = tuple[tuple[float, float], ...]


def ring_problem(ring: Ring) -> str | None:
    """Why ``ring`` is not a simple ring of non-zero area, or None."""
    import shapely

    xy = np.asarray(ring, dtype=float)
    if np.unique(xy, axis=0).shape[0] < 3:
        return "has fewer than 3 distinct vertices"
    if np.linalg.matrix_rank(xy - xy[0]) < 2:
        return "has zero area (its vertices are collinear)"
    if not shapely.LinearRing(xy).is_simple:
        return "is self-intersecting"
    if shapely.Polygon(xy).area <= 0.0:
        return "has zero area"
    return None


def open_ring(ring: Ring) -> Ring:
    """Drop a repeated closing vertex."""
    if len(ring) > 3 and ring[0] == ring[-1]:
        return ring[:-1]
    return ring
