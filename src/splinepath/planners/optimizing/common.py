"""What the optimizers share: their settings' check, the waypoints CHOMP and TrajOpt move (in
units of the domain's diagonal), and the obstacles near points, measured beyond the clearance.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
from ..base import resample_polyline
from ..._types import FloatArray, IntArray


__all__ = ["Waypoints", "check_positive", "obstacles_within"]


def check_positive(**values: float) -> None:
    """A ``ValueError`` naming the first of ``values`` (in the order given) that is not a finite number > 0."""
    for label, v in values.items():
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{label} must be a finite number > 0, got {v!r}")


def obstacles_within(checker: CollisionChecker, points: FloatArray, reach: float
                     ) -> tuple[IntArray, FloatArray, FloatArray]:
    """Every (point, obstacle) pair closer than ``reach`` beyond the clearance, ``points`` (N, 2) in
    metres, ``reach`` x the domain's diagonal: (point index, distance beyond the clearance x the
    diagonal, unit gradient of the distance), from :meth:`CollisionChecker.proximity`."""
    diag = checker.diagonal
    prox = checker.proximity(points, checker.clearance + reach * diag)
    return prox.point, (prox.distance - checker.clearance) / diag, prox.gradient


class Waypoints:
    """``n`` free waypoints between the fixed ends ``a`` and ``b`` (metres), in units of the domain's
    diagonal from its lower-left corner: the variables of CHOMP and TrajOpt."""

    def __init__(self, checker: CollisionChecker, a: FloatArray, b: FloatArray, n: int) -> None:
        self.checker = checker
        self.a = a
        self.b = b
        self.origin = np.asarray(checker.domain[:2], dtype=float)
        self.diag = checker.diagonal
        self.q0 = (a - self.origin) / self.diag
        self.qg = (b - self.origin) / self.diag
        self.n = n

    def full(self, x: FloatArray) -> FloatArray:
        """The ends and the waypoints ``x`` ((N, 2) or flat (2N,)), shape (N + 2, 2)."""
        return np.vstack([self.q0, x.reshape(-1, 2), self.qg])

    def world(self, u: FloatArray) -> FloatArray:
        """Points in diagonal units back in metres."""
        out: FloatArray = u * self.diag + self.origin
        return out

    def initial(self, init: Any) -> FloatArray:
        """The first waypoints (N, 2): ``init`` (a polyline from start to goal, metres; its ends
        replaced by ``a`` and ``b``), or the straight segment when None, resampled by arc length."""
        seed = np.vstack([self.a, self.b]) if init is None else np.asarray(init, dtype=float).reshape(-1, 2)
        if seed.shape[0] < 2 or not np.isfinite(seed).all():
            raise ValueError("init must be a finite polyline of at least 2 points, shape (M, 2)")
        seed = np.vstack([self.a, seed[1:-1], self.b])
        out: FloatArray = (resample_polyline(seed, self.n + 2)[1:-1] - self.origin) / self.diag
        return out

    def polyline(self, x: FloatArray) -> FloatArray:
        """The trajectory of the waypoints ``x`` in metres, from ``a`` to ``b`` exactly, shape (N + 2, 2)."""
        path = self.world(self.full(x))
        path[0], path[-1] = self.a, self.b
        return path
