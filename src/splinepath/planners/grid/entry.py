"""Grid A* and Theta* behind the planners' one interface (:mod:`.base`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
import time

from ..base import PlannerResult, PlannerStatus, as_point, endpoint_failure
from .astar import grid_astar
from .search import GridPlanResult, GridPlanStatus
from .theta_star import theta_star


def _as_result(name: str, res: GridPlanResult, settings: dict[str, Any]) -> PlannerResult:
    if res.status is GridPlanStatus.FOUND:
        status = PlannerStatus.FOUND
    else:
        # No path on this grid is no proof: a finer grid may find one.
        status = PlannerStatus.BUDGET_EXHAUSTED
    return PlannerResult(
        planner=name,
        status=status,
        reason=res.reason,
        path=np.asarray(res.polyline, dtype=float).reshape(-1, 2),
        length=float(res.length),
        iterations=int(res.expansions),
        time_s=float(res.time),
        settings={**settings, "resolution": res.resolution},
    )


def _grid_planner(
    name: str, search: Any, checker: CollisionChecker, start: Any, goal: Any, rng: Any, budget: int | None,
    resolution: float | None,
) -> PlannerResult:
    bad = endpoint_failure(name, checker, as_point(start, "start"), as_point(goal, "goal"), time.perf_counter(),
                           {"resolution": resolution})
    if bad is not None:
        return bad
    res = search(checker, start, goal, resolution=resolution, rng=rng, budget=budget)
    return _as_result(name, res, {"resolution": resolution})


def astar_planner(
    checker: CollisionChecker, start: Any, goal: Any, *, rng: Any = None, budget: int | None = None,
    resolution: float | None = None,
) -> PlannerResult:
    """8-connected grid A* (:func:`~splinepath.planners.grid_astar`); ``budget``: expansions."""
    return _grid_planner("astar", grid_astar, checker, start, goal, rng, budget, resolution)


def theta_star_planner(
    checker: CollisionChecker, start: Any, goal: Any, *, rng: Any = None, budget: int | None = None,
    resolution: float | None = None,
) -> PlannerResult:
    """Any-angle Lazy Theta* (:func:`~splinepath.planners.theta_star`); ``budget``: expansions."""
    return _grid_planner("theta_star", theta_star, checker, start, goal, rng, budget, resolution)
