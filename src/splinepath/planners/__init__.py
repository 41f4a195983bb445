"""Planners that find a collision-free polyline; each sees only a checker.

:data:`PLANNERS` maps a name to a planner with the one interface of
:mod:`splinepath.planners.base`::

    fn(checker, start, goal, *, rng=None, budget=None, **settings) -> PlannerResult
"""

from __future__ import annotations

from ..errors import SplinepathError
from .base import Planner, PlannerResult, PlannerStatus
from .chomp import chomp
from .gcs import gcs
from .grid_astar import grid_astar
from .grid_entry import astar_planner, theta_star_planner
from .grid_search import GridPlanResult, GridPlanStatus
from .ompl_peers import ompl_bit_star, ompl_informed_rrt_star, ompl_prm_star
from .potential_field import potential_field
from .prm_star import prm_star
from .rrt import rrt
from .rrt_star import Problem, rrt_star
from .rrt_star_entry import rrt_star_planner
from .theta_star import theta_star
from .trajopt import trajopt
from .visibility_entry import visibility

#: every planner of the common interface, by name
PLANNERS: dict[str, Planner] = {
    # the exact front-end of the certified method (complete: proves "no path")
    "visibility": visibility,
    "rrt_star": rrt_star_planner,
    "rrt": rrt,
    "prm_star": prm_star,
    "potential_field": potential_field,
    "chomp": chomp,
    "trajopt": trajopt,
    "astar": astar_planner,
    "theta_star": theta_star_planner,
    # OMPL's (the compare extra; budget: a time cap in seconds)
    "ompl_prm_star": ompl_prm_star,
    "ompl_informed_rrt_star": ompl_informed_rrt_star,
    "ompl_bit_star": ompl_bit_star,
    # Drake's Graph of Convex Sets (the gcs extra; budget: the most IRIS regions)
    "gcs": gcs,
}


class UnknownPlanner(SplinepathError, ValueError):
    """No planner of that name is registered."""


def get_planner(name: str) -> Planner:
    """The planner registered as ``name``; :class:`UnknownPlanner` names the known ones otherwise."""
    try:
        return PLANNERS[name]
    except (KeyError, TypeError):
        raise UnknownPlanner(
            f"unknown planner {name!r}; choose one of {', '.join(sorted(PLANNERS))}"
        ) from None


__all__ = [
    "GridPlanResult",
    "GridPlanStatus",
    "PLANNERS",
    "Planner",
    "PlannerResult",
    "PlannerStatus",
    "Problem",
    "UnknownPlanner",
    "chomp",
    "gcs",
    "get_planner",
    "grid_astar",
    "potential_field",
    "prm_star",
    "rrt",
    "rrt_star",
    "rrt_star_planner",
    "theta_star",
    "trajopt",
    "visibility",
]
