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


class RRTStatus(str, enum.Enum):
    EXACT_SOLUTION = "exact_solution"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class RRTStarResult:
    """What :func:`splinepath.planners.rrt_star` found.

    Attributes
    ----------
    path : ndarray, shape (K, 2)
        Start to goal, every segment collision-free.
    length : float
        Length of ``path``, metres.
    status : RRTStatus
    n_iter : int
        Iterations run.
    n_nodes : int
        Nodes in the tree.
    first_solution_iter : int
        Iteration at which the goal was first reached.
    cost_history : ndarray, shape (n_iter,)
        Best start-goal cost after each iteration (inf before the first solution).
    """

    path: FloatArray
    length: float
    status: RRTStatus
    n_iter: int
    n_nodes: int
    first_solution_iter: int
    cost_history: FloatArray = field(repr=False)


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
