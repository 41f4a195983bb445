"""Theta* (any-angle), as Nav2's Theta* planner users know it: Lazy Theta* (Nash, Koenig and Tovey, 2010).

The nodes are those of grid A* (:mod:`splinepath.planners.grid_search`), but a
node's parent may be any expanded node it sees: when a neighbour is reached,
it takes its predecessor's parent optimistically, and the line of sight is
asked of ``checker.segments_valid`` when the node is expanded (one check per
expansion); without it the node falls back to its best expanded neighbour.
Paths bend only at cell centres, so they are a little longer than the
exact any-angle optimum, and never longer than the grid A* path in practice
(Theta* is not guaranteed shorter, but rarely is not).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ...world.collision import CollisionChecker
from .search import GridPlanResult, grid_search


def theta_star(
    checker: CollisionChecker,
    start: NDArray[np.float64] | tuple[float, float],
    goal: NDArray[np.float64] | tuple[float, float],
    *,
    resolution: float | None = None,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
) -> GridPlanResult:
    """Any-angle path from ``start`` to ``goal`` on the checker's grid (Lazy Theta*).

    Parameters
    ----------
    checker : CollisionChecker
        The only view of the world: ``points_valid`` for the cell centres (one
        batched call), ``segments_valid`` for moves and lines of sight (lazily,
        in batches).
    start, goal : array_like, shape (2,), metres
    resolution : float, metres, optional
        Cell side. Default: the longer side of ``checker.domain`` / 200; on a
        map pass ``resolution=occupancy_map.resolution``.
    rng : ignored
        Accepted for the planners' common interface; the search is deterministic.
    budget : int, optional
        Most nodes to expand; unlimited by default.

    Returns
    -------
    GridPlanResult
    """
    del rng
    return grid_search(checker, np.asarray(start, dtype=np.float64), np.asarray(goal, dtype=np.float64),
                       any_angle=True, resolution=resolution, budget=budget)
