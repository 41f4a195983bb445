"""Simple polygons, convex or concave, either orientation, with optional holes.

``{"type": "polygon", "vertices": [[x, y], ...], "holes": [[[x, y], ...], ...]}``
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ...errors import ScenarioError
from ...values.rings import Ring, open_ring, ring_problem
from ...values.numbers import point_list
from ..._types import FloatArray
from .base import PrimitiveSink


@dataclass(frozen=True)
class Polygon:
    """A closed simple polygon (metres): an outer ring and optional holes (free space inside it).

    Vertices may come in either orientation; the ring closes by itself (do not
    repeat the first vertex, though a repeat is tolerated).
    """

    vertices: Ring
    holes: tuple[Ring, ...] = ()
    kind: ClassVar[str] = "polygon"
    _shapely: Any = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        import shapely

        verts = open_ring(point_list(self.vertices, "polygon vertices", at_least=3))
        holes = tuple(
            open_ring(point_list(h, f"polygon hole {k}", at_least=3)) for k, h in enumerate(self.holes)
        )
        problem = ring_problem(verts)
        if problem:
            raise ScenarioError(f"polygon {problem}")
        for k, h in enumerate(holes):
            problem = ring_problem(h)
            if problem:
                raise ScenarioError(f"polygon hole {k} {problem}")
        shell = shapely.Polygon(verts)
        for k, h in enumerate(holes):
            if not shell.contains(shapely.Polygon(h)):
                raise ScenarioError(f"polygon hole {k} does not lie inside the polygon")
        geom = shapely.Polygon(verts, holes)
        if holes and not geom.is_valid:
            raise ScenarioError("polygon holes overlap or touch each other")
        object.__setattr__(self, "vertices", verts)
        object.__setattr__(self, "holes", holes)
        object.__setattr__(self, "_shapely", geom)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], what: str) -> Polygon:
        if "vertices" not in data:
            raise ScenarioError(f"{what} has no 'vertices' [[x, y], ...]")
        holes = data.get("holes", [])
        if isinstance(holes, (str, bytes)) or not isinstance(holes, Sequence):
            raise ScenarioError(f"{what} 'holes' must be a list of vertex lists")
        return cls(data["vertices"], tuple(holes))

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        xy = np.asarray(self.vertices)
        return (float(xy[:, 0].min()), float(xy[:, 1].min()), float(xy[:, 0].max()), float(xy[:, 1].max()))

    @property
    def corners(self) -> FloatArray:
        """Every vertex of the outer ring and of the holes, shape (V, 2)."""
        return np.asarray([*self.vertices, *(p for h in self.holes for p in h)], dtype=float).reshape(-1, 2)

    def contains(self, point: tuple[float, float]) -> bool:
        import shapely

        return bool(shapely.covers(self._shapely, shapely.Point(point)))

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"type": "polygon", "vertices": [list(p) for p in self.vertices]}
        if self.holes:
            out["holes"] = [[list(p) for p in h] for h in self.holes]
        return out

    def to_shapely(self, *, quad_segs: int = 64) -> Any:
        return self._shapely

    def grown_shapely(self, clearance: float, *, square: bool, quad_segs: int = 64, outer: bool = False) -> Any:
        import shapely

        if clearance == 0.0:
            return self._shapely
        scale = 1.0 / math.cos(math.pi / (4 * quad_segs)) if outer else 1.0
        return shapely.buffer(self._shapely, clearance * scale, quad_segs=quad_segs, join_style="round")

    def lower(self, sink: PrimitiveSink, owner: int) -> None:
        import shapely
        from shapely.geometry.polygon import orient

        geom = orient(self._shapely, sign=1.0)  # outer ring counter-clockwise, holes clockwise
        rings = [np.asarray(geom.exterior.coords, dtype=float)[:-1]]
        rings += [np.asarray(r.coords, dtype=float)[:-1] for r in geom.interiors]
        tris = shapely.get_parts(shapely.constrained_delaunay_triangles(geom))
        coords = shapely.get_coordinates(tris).reshape(-1, 4, 2)[:, :3, :].reshape(-1, 6)
        sink.add_polygon(rings, coords, owner)
