"""Shape builders and box arithmetic of the world generators.

Obstacles are built from numpy arrays in bulk (circles, rectangles, polygons
simple by construction), and measured through their axis-aligned bounding
boxes ``(xmin, ymin, xmax, ymax)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely

from ..shapes import Circle, Polygon, Rectangle, Shape
from ..._types import FloatArray


__all__ = [
    "FloatArray",
    "bounds_of",
    "box_box_distance",
    "box_point_distance",
    "circles",
    "disc_boxes",
    "rectangles",
    "ring",
    "trusted_polygons",
    "with_area",
]


def trusted_polygons(rings: FloatArray) -> list[Shape]:
    """Polygons from an (M, V, 2) array of rings that are simple by construction.

    Validated in one vectorized shapely call (simple, non-zero area); then built
    without :class:`Polygon`'s per-object checks, which cost ~0.4 ms each. Any
    ring that fails goes through the ordinary constructor and its error.
    """
    if rings.shape[0] == 0:
        return []
    geoms = shapely.polygons(rings)
    ok = shapely.is_valid(geoms) & (shapely.area(geoms) > 0)
    out: list[Shape] = []
    for ring_, geom, good in zip(rings.tolist(), geoms, ok):
        verts = tuple((float(x), float(y)) for x, y in ring_)
        if not good:
            out.append(Polygon(verts))
            continue
        poly = object.__new__(Polygon)
        object.__setattr__(poly, "vertices", verts)
        object.__setattr__(poly, "holes", ())
        object.__setattr__(poly, "_shapely", geom)
        out.append(poly)
    return out


def ring(coords: Any) -> tuple[tuple[float, float], ...]:
    """A shapely ring's coordinates as float pairs, without the repeated closing vertex."""
    return tuple((float(x), float(y)) for x, y in np.asarray(coords, dtype=float)[:-1].tolist())


def circles(centers: FloatArray, radii: FloatArray) -> list[Shape]:
    """Circles of ``centers`` (M, 2) and ``radii`` (M,)."""
    return [Circle((x, y), r) for (x, y), r in zip(centers.tolist(), radii.tolist())]


def rectangles(bounds: FloatArray) -> list[Shape]:
    """Rectangles of the boxes ``bounds`` (M, 4)."""
    return [Rectangle(*b) for b in bounds.tolist()]


def disc_boxes(centers: FloatArray, radii: FloatArray) -> FloatArray:
    """Bounding boxes (M, 4) of the discs of ``centers`` (M, 2) and ``radii`` (M,)."""
    out: FloatArray = np.c_[centers - radii[:, None], centers + radii[:, None]]
    return out


def with_area(boxes: FloatArray, size: float) -> FloatArray:
    """The boxes (M, 4) wider and taller than ``1e-9 size`` (drops those clipping flattened)."""
    out: FloatArray = boxes[(boxes[:, 2] - boxes[:, 0] > 1e-9 * size) & (boxes[:, 3] - boxes[:, 1] > 1e-9 * size)]
    return out


def bounds_of(obstacles: Sequence[Shape]) -> FloatArray:
    """Bounding boxes (M, 4) of the obstacles; polygons' in one vectorized shapely call."""
    bounds = np.empty((len(obstacles), 4))
    poly = np.array([isinstance(ob, Polygon) for ob in obstacles], dtype=bool)
    if not poly.all():
        bounds[~poly] = [ob.bounds for ob, q in zip(obstacles, poly) if not q]
    if poly.any():  # Polygon.bounds is a numpy reduction per polygon
        bounds[poly] = shapely.bounds(np.array([ob.to_shapely() for ob, q in zip(obstacles, poly) if q]))
    return bounds


def box_box_distance(a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance between box ``a`` (4,) and each box ``b`` (M, 4), 0 when they overlap."""
    dx = np.maximum(np.maximum(b[:, 0] - a[2], a[0] - b[:, 2]), 0.0)
    dy = np.maximum(np.maximum(b[:, 1] - a[3], a[1] - b[:, 3]), 0.0)
    out: FloatArray = np.hypot(dx, dy)
    return out


def box_point_distance(bounds: FloatArray, p: Sequence[float]) -> FloatArray:
    """Distance from point ``p`` to each box ``bounds`` (M, 4), 0 inside (``p`` taken as a box of no extent)."""
    x, y = float(p[0]), float(p[1])
    return box_box_distance(np.array([x, y, x, y]), bounds)
