"""Discs: ``{"type": "circle", "center": [x, y], "radius": r}``."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ...errors import ScenarioError
from ...values.numbers import finite_number, finite_numbers
from ..._types import FloatArray
from .base import PrimitiveSink


@dataclass(frozen=True)
class Circle:
    """Closed disc of ``radius`` about ``center`` (metres)."""

    center: tuple[float, float]
    radius: float
    kind: ClassVar[str] = "circle"

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", finite_numbers(self.center, 2, "circle center"))
        r = finite_number(self.radius, "circle radius")
        if not r > 0:
            raise ScenarioError(f"circle radius must be > 0, got {r}")
        object.__setattr__(self, "radius", r)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], what: str) -> Circle:
        for key in ("center", "radius"):
            if key not in data:
                raise ScenarioError(f"{what} has no {key!r}")
        center = finite_numbers(data["center"], 2, f"{what} center")
        return cls((center[0], center[1]), finite_number(data["radius"], f"{what} radius"))

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        (x, y), r = self.center, self.radius
        return (x - r, y - r, x + r, y + r)

    @property
    def corners(self) -> FloatArray:
        return np.zeros((0, 2))

    def contains(self, point: tuple[float, float]) -> bool:
        return math.hypot(point[0] - self.center[0], point[1] - self.center[1]) <= self.radius

    def to_dict(self) -> dict[str, Any]:
        return {"type": "circle", "center": list(self.center), "radius": self.radius}

    def to_shapely(self, *, quad_segs: int = 64) -> Any:
        import shapely

        return shapely.buffer(shapely.Point(self.center), self.radius, quad_segs=quad_segs)

    def grown_shapely(self, clearance: float, *, square: bool, quad_segs: int = 64, outer: bool = False) -> Any:
        import shapely

        scale = 1.0 / math.cos(math.pi / (4 * quad_segs)) if outer else 1.0
        return shapely.buffer(shapely.Point(self.center), (self.radius + clearance) * scale, quad_segs=quad_segs)

    def lower(self, sink: PrimitiveSink, owner: int) -> None:
        sink.add_disc(self.center, self.radius, owner)
