"""Paths of straight segments and circular arcs: the exact shortest paths keeping a clearance.

A shortest path that keeps a clearance R from obstacles is tangent segments
joined by arcs of radius R about the grown corners and discs
(:mod:`splinepath.planners.exact.visibility` finds it). :class:`ArcPath` is what
its users read of it: the pieces in order, points on it, and its length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from .._types import FloatArray


def polyline_length(points: FloatArray) -> float:
    """Sum of the chords of a polyline ``points`` (N, 2), metres; ``inf`` for an empty one (no path)."""
    pts = np.asarray(points, dtype=float)
    if pts.shape[0] == 0:
        return math.inf
    seg = np.diff(pts, axis=0)
    return float(np.hypot(seg[:, 0], seg[:, 1]).sum())


#: a straight piece, from one point to the next
Segment = tuple[tuple[float, float], tuple[float, float]]


@dataclass(frozen=True)
class Arc:
    """An arc of the path: about ``center`` at ``radius``, from angle ``start`` turning by ``sweep``
    (signed: > 0 counter-clockwise)."""

    center: tuple[float, float]
    radius: float
    start: float
    sweep: float

    @property
    def length(self) -> float:
        return abs(self.sweep) * self.radius

    def points(self, max_step: float = math.pi / 16) -> FloatArray:
        """Points on the arc, ends included, at most ``max_step`` radians apart, shape (n, 2)."""
        n = max(int(math.ceil(abs(self.sweep) / max_step - 1e-12)), 1)
        ang = self.start + np.linspace(0.0, self.sweep, n + 1)
        return np.column_stack([self.center[0] + self.radius * np.cos(ang), self.center[1] + self.radius * np.sin(ang)])


class ArcPath(Protocol):
    """A path of :class:`Arc` pieces (possibly of zero length) and :data:`Segment` pieces, start to goal.

    :class:`~splinepath.planners.exact.visibility.TangentPath` is one.
    """

    @property
    def pieces(self) -> tuple[Arc | Segment, ...]:
        """The pieces, start to goal, arcs and segments alternating."""

    @property
    def points(self) -> FloatArray:
        """Start, the tangent points (arcs sampled on their circles), goal, shape (P, 2)."""

    @property
    def length(self) -> float:
        """Length, metres."""
