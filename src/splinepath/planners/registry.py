"""The planners' registry: every planner of the common interface by name, with what it is as data.

Each entry is a :class:`~splinepath.planners.base.PlannerInfo` (as OMPL's
``PlannerSpecs``): its family, its budget's unit and default, whether it is
complete, whether it can prove that no path exists, and which extra it needs.
The command line's help, the comparison and the certified front-end read
these records; none of them tests a planner's name. An entry is callable
(it imports its planner on first use)::

    PLANNERS["rrt_star"](checker, start, goal, rng=1, budget=500) -> PlannerResult
"""

from __future__ import annotations

from ..errors import SplinepathError
from .base import Planner, PlannerInfo

#: every planner of the common interface, by name (the families' folders hold them)
PLANNERS: dict[str, PlannerInfo] = {info.name: info for info in (
    PlannerInfo("visibility", "exact.visibility:visibility", "exact",
                "the exact shortest path keeping the clearance: A* on the tangent-visibility graph",
                budget_unit="expanded states", default_budget=1_000_000, complete=True, proves_no_path=True,
                optimizing=True, uses_rng=False),
    PlannerInfo("rrt_star", "sampling.rrt_star:rrt_star_planner", "sampling",
                "RRT* (Karaman and Frazzoli), shortened after its first solution until the budget is spent",
                budget_unit="iterations", default_budget=2000, optimizing=True),
    PlannerInfo("rrt", "sampling.rrt:rrt", "sampling", "plain RRT with goal bias: stops at the first path",
                budget_unit="samples", default_budget=5000),
    PlannerInfo("prm_star", "sampling.prm_star:prm_star", "sampling", "PRM*: a roadmap of random samples",
                budget_unit="samples", default_budget=1000, optimizing=True),
    PlannerInfo("potential_field", "optimizing.potential_field:potential_field", "optimizing",
                "gradient descent on an attractive and repulsive potential", budget_unit="steps",
                default_budget=5000, uses_rng=False),
    PlannerInfo("chomp", "optimizing.chomp:chomp", "optimizing",
                "CHOMP: covariant gradient descent on smoothness and obstacle cost", budget_unit="iterations",
                default_budget=1000, optimizing=True, uses_rng=False),
    PlannerInfo("trajopt", "optimizing.trajopt:trajopt", "optimizing",
                "TrajOpt: sequential convex optimization with hinge penalties", budget_unit="QP solves",
                default_budget=100, optimizing=True, uses_rng=False),
    PlannerInfo("astar", "grid.search:grid_astar", "grid",
                "8-connected grid A* (Nav2's NavFn / Smac 2-D)", budget_unit="expansions",
                default_budget=None, resolution_complete=True, uses_rng=False),
    PlannerInfo("theta_star", "grid.search:theta_star", "grid",
                "any-angle Lazy Theta* on the grid of A*", budget_unit="expansions", default_budget=None,
                resolution_complete=True, uses_rng=False),
    PlannerInfo("ompl_prm_star", "peers.ompl:ompl_prm_star", "peers", "OMPL's PRM*",
                budget_unit="seconds", default_budget=1.0, optimizing=True, extra="compare"),
    PlannerInfo("ompl_informed_rrt_star", "peers.ompl:ompl_informed_rrt_star", "peers",
                "OMPL's Informed RRT*", budget_unit="seconds", default_budget=1.0, optimizing=True,
                extra="compare"),
    PlannerInfo("ompl_bit_star", "peers.ompl:ompl_bit_star", "peers", "OMPL's BIT*",
                budget_unit="seconds", default_budget=1.0, optimizing=True, extra="compare"),
    PlannerInfo("gcs", "peers.gcs:gcs", "peers",
                "Drake's Graph of Convex Sets: cubic Bezier pieces in convex free regions, certified",
                budget_unit="regions", default_budget=40, proves_no_path=True, optimizing=True, extra="gcs",
                answers="curve"),
)}


class UnknownPlanner(SplinepathError, ValueError):
    """No planner of that name is registered."""


def planner_info(name: str) -> PlannerInfo:
    """The registry's record of ``name``; :class:`UnknownPlanner` names the known ones otherwise."""
    try:
        return PLANNERS[name]
    except (KeyError, TypeError):
        raise UnknownPlanner(
            f"unknown planner {name!r}; choose one of {', '.join(sorted(PLANNERS))}"
        ) from None


def get_planner(name: str) -> Planner:
    """The planner function registered as ``name`` (imported now); :class:`UnknownPlanner` otherwise."""
    return planner_info(name).load()


def default_budget(name: str) -> int | float | None:
    """``name``'s documented default budget, in its unit (None: unbounded)."""
    return planner_info(name).default_budget
