"""Result objects and status enums: everything a computation returns is data."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


class PlanStatus(str, enum.Enum):
    """Outcome of :func:`splinepath.plan`."""

    #: the continuous curve is certified free of obstacles and inside the domain
    COLLISION_FREE = "collision_free"
    #: a curve was found, but some point of it violates a constraint
    IN_COLLISION = "in_collision"
    #: the certificate could not decide within its resolution (treated as unsafe)
    UNCERTIFIED = "uncertified"
    #: certified collision-free, but the curvature bound asked for is not proven (turn_radius)
    CURVATURE_NOT_MET = "curvature_bound_not_achieved"


@dataclass(frozen=True)
class OptimizeResult:
    """Result of a population optimizer, shaped like ``scipy.optimize.OptimizeResult``.

    Attributes
    ----------
    x : ndarray, shape (D,)
        Best point found.
    fun : float
        Its cost.
    nit : int
        Iterations run.
    nfev : int
        Objective evaluations (particles times iterations, plus the initial swarm).
    history : ndarray, shape (nit,)
        Best cost after each iteration.
    success : bool
    message : str
    """

    x: FloatArray
    fun: float
    nit: int
    nfev: int
    history: FloatArray = field(repr=False)
    success: bool = True
    message: str = ""


def __getattr__(name: str) -> object:
    """``RRTStarResult`` and ``RRTStatus`` (now :class:`~splinepath.planners.base.PlannerStatus`), where
    earlier versions defined them."""
    if name == "RRTStarResult":
        from .planners.sampling.rrt_star import RRTStarResult

        return RRTStarResult
    if name == "RRTStatus":
        from .planners.base import PlannerStatus

        return PlannerStatus
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
