"""The geometric core behind the collision checker: primitive families, a broad phase, compiled queries.

Only :mod:`splinepath.world.collision` (the checker) and the shapes' ``lower``
methods use this package; planners, smoothing and verification ask the
checker.
"""

from .._jit import jit
from .box import point_rect_distance, point_rect_penetration, segment_rect_distance, segment_rect_intersects
from .edge import point_segment_distances
from .index import Grid, build_grid
from .world import World, WorldBuilder

__all__ = [
    "Grid",
    "World",
    "WorldBuilder",
    "build_grid",
    "jit",
    "point_rect_distance",
    "point_rect_penetration",
    "point_segment_distances",
    "segment_rect_distance",
    "segment_rect_intersects",
]
