"""Axis-aligned rectangles: ``{"type": "rectangle", "bounds": [x0, y0, x1, y1]}``."""

from __future__ import annotations

from collections.abc import Mapping
import math
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ...errors import ScenarioError
from ...values.numbers import finite_number, finite_numbers
from ..._types import FloatArray
from .base import PrimitiveSink


@dataclass(frozen=True)
class Rectangle:
    """Axis-aligned closed rectangle ``[x0, x1] x [y0, y1]`` (metres)."""

    x0: float
    y0: float
    x1: float
    y1: float
    kind: ClassVar[str] = "rectangle"

    def __post_init__(self) -> None:
        # Plain floats, so that to_dict() serializes (YAML cannot dump numpy scalars).
        for name in ("x0", "y0", "x1", "y1"):
            object.__setattr__(self, name, finite_number(getattr(self, name), "rectangle bounds"))
        if not (self.x1 > self.x0 and self.y1 > self.y0):
            raise ScenarioError(
                f"rectangle {list(self.bounds)} is empty or inverted: need x0 < x1 and y0 < y1"
            )

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], what: str) -> Rectangle:
        if "bounds" not in data:
            raise ScenarioError(f"{what} has no 'bounds' [x0, y0, x1, y1]")
        return cls(*finite_numbers(data["bounds"], 4, f"{what} bounds"))

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return (self.x0, self.y0, self.x1, self.y1)

    @property
    def corners(self) -> FloatArray:
        """The four corners, counter-clockwise from (x0, y0), shape (4, 2)."""
        return np.array(
            [[self.x0, self.y0], [self.x1, self.y0], [self.x1, self.y1], [self.x0, self.y1]]
        )

    def contains(self, point: tuple[float, float]) -> bool:
        return self.x0 <= point[0] <= self.x1 and self.y0 <= point[1] <= self.y1

    def to_dict(self) -> dict[str, Any]:
        return {"type": "rectangle", "bounds": list(self.bounds)}

    def to_shapely(self, *, quad_segs: int = 64) -> Any:
        import shapely

        return shapely.box(self.x0, self.y0, self.x1, self.y1)

    def grown_shapely(self, clearance: float, *, square: bool, quad_segs: int = 64, outer: bool = False) -> Any:
        import shapely

        c = clearance
        if square or c == 0.0:
            return shapely.box(self.x0 - c, self.y0 - c, self.x1 + c, self.y1 + c)
        scale = 1.0 / math.cos(math.pi / (4 * quad_segs)) if outer else 1.0
        return shapely.buffer(self.to_shapely(), c * scale, quad_segs=quad_segs, join_style="round")

    def lower(self, sink: PrimitiveSink, owner: int) -> None:
        sink.add_box(self.bounds, owner)
