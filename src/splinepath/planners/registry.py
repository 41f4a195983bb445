"""The planners' registry: every planner of the common interface by name, with what it is as data.

Each entry is a :class:`PlannerInfo` (as OMPL's
``PlannerSpecs``): its family, its budget's unit and default, whether it is
complete, whether it can prove that no path exists, and which extra it needs.
The command line's help, the comparison and the certified front-end read
these records; none of them tests a planner's name. An entry is callable
(it imports its planner on first use)::

    PLANNERS["rrt_star"](checker, start, goal, rng=1, budget=500) -> PlannerResult
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import SplinepathError

if TYPE_CHECKING:
    from ..world.collision import CollisionChecker
    from .base import Planner, PlannerResult


@dataclass(frozen=True)
class PlannerInfo:
    """What a registered planner is, as data (OMPL's ``PlannerSpecs``); calling it runs the planner.

    Attributes
    ----------
    name : str
        Its name in :data:`splinepath.planners.PLANNERS`.
    target : str
        ``"module:function"``, the module relative to :mod:`splinepath.planners` (imported on first use).
    family : {"exact", "sampling", "grid", "optimizing", "peers"}
        The folder of :mod:`splinepath.planners` it lives in.
    summary : str
        One line: what it does.
    budget_unit : str
        What ``budget`` counts (``"iterations"``, ``"samples"``, ``"seconds"``, ...).
    default_budget : int, float or None
        Its budget when none is given (None: unbounded).
    complete : bool
        Finds a path whenever one exists.
    resolution_complete : bool
        Finds a path whenever its grid holds one (grid planners).
    proves_no_path : bool
        Can answer ``NO_PATH``, a proof that none exists.
    optimizing : bool
        Shortens its path as the budget allows (OMPL's ``optimizingPaths``).
    uses_rng : bool
        Draws random numbers (``rng`` matters).
    extra : str or None
        The pip extra it needs (``pip install 'splinepath[EXTRA]'``).
    answers : {"polyline", "curve"}
        ``"curve"``: a continuous curve (``PlannerResult.curve``), judged by the certificate.
    front_end_budget : (int, int) or None
        As the certified method's front-end with no budget given: its first budget, doubled up to
        the second while it finds no path (an anytime planner); None: one run at its default.
    takes_time_limit : bool
        Its settings take ``time_limit`` (seconds) beside the budget.
    label : str
        How figures name its path (default ``"<name> path"``).
    """

    name: str
    target: str
    family: str
    summary: str
    budget_unit: str
    default_budget: int | float | None
    complete: bool = False
    resolution_complete: bool = False
    proves_no_path: bool = False
    optimizing: bool = False
    uses_rng: bool = True
    extra: str | None = None
    answers: str = "polyline"
    front_end_budget: tuple[int, int] | None = None
    takes_time_limit: bool = False
    label: str = ""

    @property
    def path_label(self) -> str:
        """How figures name its path."""
        return self.label or f"{self.name} path"

    @property
    def budget_is_time(self) -> bool:
        """The budget is a time cap in seconds (a float), not a count."""
        return self.budget_unit == "seconds"

    def budget_value(self, budget: float | None) -> int | float | None:
        """``budget`` in this planner's type: a float for a time cap, an int for a whole count."""
        if budget is None or self.budget_is_time or not float(budget).is_integer():
            return budget
        return int(budget)

    def describe_budget(self, budget: float | None = None) -> str:
        """``"2000 iterations"``, ``"0.5 seconds"``, ``"unbounded expansions"``: ``budget`` or the default."""
        value = self.default_budget if budget is None else budget
        if value is None:
            return f"unbounded {self.budget_unit}"
        return f"{value:g} {self.budget_unit}" if self.budget_is_time else f"{int(value)} {self.budget_unit}"

    def load(self) -> Planner:
        """The planner function (its module imported now)."""
        module, _, function = self.target.partition(":")
        fn: Planner = getattr(importlib.import_module(f".{module}", __package__), function)
        return fn

    def __call__(self, checker: CollisionChecker, start: Any, goal: Any, **kwargs: Any) -> PlannerResult:
        return self.load()(checker, start, goal, **kwargs)



#: every planner of the common interface, by name (the families' folders hold them)
PLANNERS: dict[str, PlannerInfo] = {info.name: info for info in (
    PlannerInfo("visibility", "exact.visibility:visibility", "exact",
                "the exact shortest path keeping the clearance: A* on the tangent-visibility graph",
                budget_unit="expanded states", default_budget=1_000_000, complete=True, proves_no_path=True,
                optimizing=True, uses_rng=False),
    PlannerInfo("rrt_star", "sampling.rrt_star:rrt_star_planner", "sampling",
                "RRT* (Karaman and Frazzoli), shortened after its first solution until the budget is spent",
                budget_unit="iterations", default_budget=2000, optimizing=True, front_end_budget=(1000, 32000),
                takes_time_limit=True, label="p_RRT*"),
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
