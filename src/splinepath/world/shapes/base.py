"""What every obstacle shape offers the world model and the checker.

A shape is a frozen dataclass with a ``kind`` (its name in scenario files)
that knows how to read and write itself, its bounding box and corners, its
exact shapely form (for figures, the exact optimum and the independent
check), and how to *lower* itself into the compiled primitive families of
:mod:`splinepath.geometry` (boxes, discs, polygon edges and triangles). The
checker only calls :meth:`Shape.lower`: it never asks which kind it holds.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar, Protocol, runtime_checkable

from ..._types import FloatArray



class PrimitiveSink(Protocol):
    """Where a shape puts its primitives (see :class:`splinepath.geometry.world.WorldBuilder`)."""

    def add_box(self, bounds: tuple[float, float, float, float], owner: int) -> None: ...

    def add_disc(self, center: tuple[float, float], radius: float, owner: int) -> None: ...

    def add_polygon(self, rings: list[FloatArray], triangles: FloatArray, owner: int) -> None: ...


@runtime_checkable
class Shape(Protocol):
    """An obstacle: a closed set in the plane (metres)."""

    kind: ClassVar[str]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """Axis-aligned bounding box ``(x0, y0, x1, y1)``."""
        ...

    @property
    def corners(self) -> FloatArray:
        """Vertices of the shape's outline, shape (V, 2) (none for a circle): eq. (4)'s corners."""
        ...

    def contains(self, point: tuple[float, float]) -> bool:
        """Is ``point`` in the closed shape?"""
        ...

    def to_dict(self) -> dict[str, Any]: ...

    def to_shapely(self, *, quad_segs: int = 64) -> Any:
        """The shape as a shapely geometry (a circle as an inscribed polygon with ``quad_segs`` per quarter)."""
        ...

    def grown_shapely(self, clearance: float, *, square: bool, quad_segs: int = 64, outer: bool = False) -> Any:
        """The shape grown by ``clearance`` as a shapely polygon: Euclidean (round joins), or for a
        rectangle with ``square`` a larger rectangle. Round parts have ``quad_segs`` segments a
        quarter, inscribed in the true arcs, or circumscribed about them with ``outer``."""
        ...

    def lower(self, sink: PrimitiveSink, owner: int) -> None:
        """Add this shape's primitives to ``sink``, tagged with obstacle index ``owner``."""
        ...


class ShapeReader(Protocol):
    kind: ClassVar[str]

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], what: str) -> Shape: ...
