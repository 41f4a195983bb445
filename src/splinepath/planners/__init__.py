"""Planners that find a collision-free path; each sees only a checker.

:data:`PLANNERS` maps a name to a planner's record (:class:`PlannerInfo`: its
family, budget, completeness) and runs it when called, with the one interface
of :mod:`splinepath.planners.base`::

    fn(checker, start, goal, *, rng=None, budget=None, **settings) -> PlannerResult

The families are folders: ``exact/``, ``sampling/``, ``grid/``,
``optimizing/`` and ``peers/`` (OMPL's and Drake's). The names below are
loaded on first use (PEP 562): the registry itself imports no planner.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

if TYPE_CHECKING:
    from .base import Planner, PlannerResult, PlannerStatus
    from .exact.visibility import visibility
    from .grid.search import GridPlanResult, GridPlanStatus, grid_astar, theta_star
    from .optimizing.chomp import chomp
    from .optimizing.potential_field import potential_field
    from .optimizing.trajopt import trajopt
    from .peers.gcs import gcs
    from .registry import PLANNERS, PlannerInfo, UnknownPlanner, get_planner, planner_info
    from .sampling.prm_star import prm_star
    from .sampling.rrt import rrt
    from .sampling.rrt_star import Problem, rrt_star, rrt_star_planner


#: public name -> the module of this package that defines it
_LAZY = {
    "PLANNERS": "registry", "UnknownPlanner": "registry", "get_planner": "registry", "planner_info": "registry",
    "Planner": "base", "PlannerInfo": "registry", "PlannerResult": "base", "PlannerStatus": "base",
    "visibility": "exact.visibility",
    "Problem": "sampling.rrt_star", "rrt_star": "sampling.rrt_star", "rrt_star_planner": "sampling.rrt_star",
    "rrt": "sampling.rrt", "prm_star": "sampling.prm_star",
    "GridPlanResult": "grid.search", "GridPlanStatus": "grid.search", "grid_astar": "grid.search",
    "theta_star": "grid.search",
    "chomp": "optimizing.chomp", "potential_field": "optimizing.potential_field", "trajopt": "optimizing.trajopt",
    "gcs": "peers.gcs",
}

__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)
__all__ = [
    "GridPlanResult", "GridPlanStatus", "PLANNERS", "Planner", "PlannerInfo", "PlannerResult",
    "PlannerStatus", "Problem", "UnknownPlanner", "chomp", "gcs", "get_planner", "grid_astar", "planner_info",
    "potential_field", "prm_star", "rrt", "rrt_star", "rrt_star_planner", "theta_star", "trajopt",
    "visibility",
]
