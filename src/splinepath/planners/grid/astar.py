"""Grid A* (8-connected), the planner Nav2's NavFn / Smac 2-D users know.

Nodes are the valid cell centres of a square grid over the checker's domain
(:mod:`splinepath.planners.grid_search`); moves go to the 8 neighbours, each
move a segment the checker accepts. The path is the shortest on that graph:
bound to 0 / 45 / 90 degree headings, so longer than the any-angle optimum
(up to 8 % on open ground).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ...world.collision import CollisionChecker
from .search import GridPlanResult, grid_search


def grid_astar(
    checker: CollisionChecker,
    start: NDArray[np.float64] | tuple[float, float],
    goal: NDArray[np.float64] | tuple[float, float],
    *,
    resolution: float | None = None,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
) -> GridPlanResult:
    """Shortest 8-connected grid path from ``start`` to ``goal``.

    Parameters
    ----------
    checker : CollisionChecker
        The only view of the world: ``points_valid`` for the cell centres (one
        batched call), ``segments_valid`` for every move (lazily, in batches).
    start, goal : array_like, shape (2,), metres
        The path begins and ends exactly there; each joins the valid centres
        of the 3 x 3 cells around it.
    resolution : float, metres, optional
        Cell side. Default: the longer side of ``checker.domain`` / 200. On a
        map, pass the map's (``resolution=occupancy_map.resolution``) so that the
        nodes are the map's cell centres.
    rng : ignored
        Accepted for the planners' common interface; the search is deterministic
        (ties broken by insertion order).
    budget : int, optional
        Most nodes to expand; unlimited by default.

    Returns
    -------
    GridPlanResult
        ``status`` FOUND with a polyline valid under the checker, or NO_PATH /
        BUDGET_EXHAUSTED with a ``reason``.
    """
    del rng
    return grid_search(checker, np.asarray(start, dtype=np.float64), np.asarray(goal, dtype=np.float64),
                       any_angle=False, resolution=resolution, budget=budget)
