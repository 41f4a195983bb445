"""The certified method's settings, by group: the front-end, the fit and the objective.

Lengths are fractions of the domain's diagonal, so a 1 km map plans like a
1 m one. The robot's own fields (radius, turn radius, end headings, speed
limits, drive) are not here: they are the request's robot
(:class:`~splinepath.motion.robot.RobotModel`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar

from ...errors import SettingsError
from ...world.validation import require_settings
from ...request import setting

#: what the certified fit may minimize (:attr:`CertifiedSettings.objective`)
OBJECTIVES = ("length", "time", "energy", "weighted")
#: how a footprint's route is found (``footprint_search``)
FOOTPRINT_SEARCHES = ("auto", "poses")
#: where a footprint robot may turn in place (``turn_in_place``)
TURNS_IN_PLACE = ("ends", "anywhere")

#: the rounded start's margin by default, at most this share of the clearance (see CertifiedSettings)
START_MARGIN_OF_CLEARANCE = 0.005

#: the length budget of a preferred clearance by default: this many times the shortest length
DEFAULT_MAX_DETOUR = 1.05



#: why a plan with ``cost_weight`` needs a costmap
NO_COSTMAP = ("cost_weight (--cost-weight) needs a Nav2 costmap: a map read with --costmap (costmap: true in its "
              "YAML, mode: raw)")


def costs_of(scenario: Any) -> Any:
    """The costmap's costs of a map's scenario (its occupancy grid's
    :attr:`~splinepath.world.maps.OccupancyMap.costs`, a RasterField), or None."""
    return getattr(getattr(scenario, "occupancy", None), "costs", None)


@dataclass(frozen=True)
class BudgetPlan:
    """How the front-end's planner is run: ``first`` budget, doubled up to ``ceiling`` until a path
    is found (``first == ceiling``: one run), with ``settings`` (keywords of the planner)."""

    first: float | None
    ceiling: float | None
    settings: dict[str, Any]


@dataclass(frozen=True)
class CertifiedSettings:
    """Tuning of the certified method; lengths are fractions of the domain's diagonal.

    Attributes
    ----------
    planner : str  (front_end)
        The front-end, any planner of :data:`splinepath.planners.PLANNERS`:
        ``"visibility"`` (default) the exact shortest path keeping the
        clearance, or a proof that none exists; ``"rrt_star"``, ``"astar"``,
        ``"theta_star"``, ``"prm_star"``, ... A polyline planner's path is
        shortcut and pulled taut before the fit; an exact one's (its
        ``arcs``) is rounded at the turn radius.
    planner_budget : int or float, optional  (front_end)
        That planner's ``budget`` in its unit (:class:`~splinepath.planners.registry.PlannerInfo`:
        iterations, samples, seconds, ...); its documented default when None.
    rrt_iterations, rrt_max_iterations : int, optional  (front_end)
        The budget of an anytime front-end (a planner whose record has a ``front_end_budget``:
        RRT*): ``rrt_iterations``, doubled after each failure up to ``rrt_max_iterations``. None
        and None: the record's (RRT*: 1000 doubled up to 32000); a budget given alone is held (one
        run). Other planners take ``planner_budget`` and leave these alone.
    rrt_time_limit : float, optional, seconds  (front_end)
        Per attempt, for a planner whose record says it takes a time limit (RRT*).
    tube : float  (front_end)
        Obstacle corners within ``tube x diagonal`` of a shortcut polyline
        may become bends of the taut path.
    margin : float  (fit)
        Clearance margin the fit aims for, ``x diagonal`` (doubled on failed
        certificates).
    start_margin : float or None  (fit)
        Margin the rounded exact path (the certified curve when it needs no
        fit) keeps off the obstacles, ``x diagonal``, at most ``margin``. Its
        length is the optimum's plus about this much per radian turned. None:
        ``margin``, or ``START_MARGIN_OF_CLEARANCE`` (0.5 %) of the clearance
        where that is less: a robot's size, not the world's (on a 60 m map with
        a 0.2 m radius, 1e-4 x diagonal cost 0.1-0.26 % on random queries, 1 mm
        0.04-0.07 %; worlds planned without a clearance keep ``margin``, whose
        certificate proves a smaller gap more slowly).
    knot_spacing : float  (fit)
        Largest knot spacing along a straight stretch, ``x diagonal``.
    corner_offset : float  (fit)
        Distance of the knots that flank each bend, ``x diagonal``.
    samples_per_piece : int  (fit)
        Samples per spline piece in the fit.
    n_samples : int  (fit)
        J: samples of the returned curve in ``path``.
    max_retries : int  (fit)
        Certification rounds after the first.
    fit_turn_radius : float  (fit)
        Curvature above ``1 / (fit_turn_radius x diagonal)`` is penalized in
        the fit (default 0.003: a 4 mm radius on the paper's 1 m square, which
        costs about 0.1 % of length there); 0 gives the shortest curve, whose
        turns at obstacle corners are then as tight as tens of micrometres. A
        regularization of the fit, not a bound: the robot's ``min_turn_radius``
        (metres) is the bound, proven on the curve. The rounded start of an
        exact path rounds its bends at it where the room beside them allows,
        tighter where it does not; certified, it is the curve (no fit).
        (Named ``min_turn_radius`` before version 0.2.)
    objective : {"length", "time", "energy", "weighted"}  (objective)
        What the fit minimizes: the length (default), or a smooth surrogate of
        the driving time under the robot's ``v_max``, ``a_lat_max``,
        ``omega_max`` (the speed a curvature allows, integrated along the
        curve): wider, faster turns. The exact time-optimal profile is then
        computed on the result (:mod:`splinepath.motion`). ``"energy"``: a
        smooth surrogate of the drive energy of that profile under the robot's
        drive (rolling resistance along the length, plus the kinetic energy
        braked away into the curvature-limited speeds;
        :mod:`splinepath.methods.certified.objectives`). ``"weighted"``: the
        paper's criterion, duration + ``energy_weight`` x energy (both surrogates).
    energy_weight : float or None, seconds per joule  (objective)
        lambda of the ``"weighted"`` objective, finite and >= 0 (0 is the
        ``"time"`` objective); only that objective takes it.
    prefer_clearance : float or None, metres  (clearance)
        P, a preferred clearance, at least the robot's clearance R (its
        radius plus padding, which stays the hard bound the certificate
        proves): the curve keeps P from obstacles wherever that costs no more
        than ``max_detour`` times the shortest length keeping R, and where it
        cannot, keeps as far from them as that budget allows
        (:mod:`splinepath.methods.certified.prefer` defines the objective).
        Needs the exact front-end (``planner="visibility"``) and the
        ``"length"`` objective.
    max_detour : float or None  (clearance)
        F >= 1, the budget of ``prefer_clearance``: the curve is at most F
        times the shortest length keeping R (the exact optimum), or the plain
        plan's length where that is longer. None: 1.05
        (:data:`DEFAULT_MAX_DETOUR`); only ``prefer_clearance`` and ``cost_weight`` take it.
    cost_weight : float or None  (cost)
        W >= 0, the weight of a Nav2 costmap's graded cost (a map read as a
        costmap: ``--costmap``, ``costmap: true``): the fit minimizes
        ``L + W * integral c(s) ds`` with ``c = min(cost, 252) / 252``
        (bilinear between cell centres), within ``max_detour`` times the
        shortest length keeping R; the certificate still proves R
        (:mod:`splinepath.methods.certified.cost` defines it). 0: the plain
        plan, its cost reported. Needs a costmap, the exact front-end and the
        ``"length"`` objective; not with ``prefer_clearance``.
    footprint_search : {"auto", "poses"}  (footprint)
        How a polygon robot's route is found (the robot's ``footprint``;
        :mod:`splinepath.methods.certified.footprint_plan`). ``"auto"``
        (default): the exact shortest path of the disc that covers the
        footprint, where it passes and is at most 5 % longer than the
        inscribed disc's (a lower bound on any path of the body); otherwise,
        and with ``"poses"`` always, the search over poses (x, y, heading).
    pose_resolution : float or None, metres  (footprint)
        The search's cell side (default: a quarter of the inscribed disc's
        radius, at least 1e-3 x the diagonal).
    heading_bins : int  (footprint)
        The search's headings in a full turn (default 72: 5 degrees), >= 8.
    pose_budget : int  (footprint)
        Poses the search expands at most (then "no path found", exit 5).
    footprint_fit : bool  (footprint)
        Shorten the route's curve for the body (default true;
        :func:`~splinepath.methods.certified.footprint_fit.fit_footprint`):
        the search's curve, and the covering disc's where it is over 0.2 %
        longer than the inscribed disc's; the fitted curve is certified and
        never longer than a certified seed.
    turn_in_place : {"ends", "anywhere"}  (footprint)
        Where the robot may turn on the spot: at the start and the goal only
        (default: one smooth drive between them), or also mid-path, where the
        search over poses finds the body cannot turn while driving (a room at
        the end of a tight corridor). The motion is then several drives, each
        its own certified C2 curve, the robot at rest turning between them.
    rotation_penalty : float, metres per radian  (footprint)
        With ``turn_in_place="anywhere"``: what the search charges for a radian
        turned on the spot mid-path, in metres of path (default 1.0; as Nav2's
        Smac lattice planner's ``rotation_penalty``), so that it turns in place
        only where driving round costs more.
    """

    #: the smallest budgets that still run every stage: what a worker warms its kernels with
    QUICK: ClassVar[dict[str, Any]] = {"rrt_iterations": 300, "rrt_max_iterations": 300}

    planner: str = setting("visibility", "front_end")
    planner_budget: float | None = setting(None, "front_end")
    rrt_iterations: int | None = setting(None, "front_end", "iterations")
    rrt_max_iterations: int | None = setting(None, "front_end", "iterations")
    rrt_time_limit: float | None = setting(None, "front_end", "s")
    tube: float = setting(0.1, "front_end", "x diagonal")
    margin: float = setting(1e-4, "fit", "x diagonal")
    start_margin: float | None = setting(None, "fit", "x diagonal")
    knot_spacing: float = setting(0.2, "fit", "x diagonal")
    corner_offset: float = setting(0.01, "fit", "x diagonal")
    samples_per_piece: int = setting(32, "fit")
    n_samples: int = setting(100, "fit")
    max_retries: int = setting(6, "fit")
    fit_turn_radius: float = setting(0.003, "fit", "x diagonal")
    objective: str = setting("length", "objective")
    energy_weight: float | None = setting(None, "objective", "s/J")
    prefer_clearance: float | None = setting(None, "clearance", "m")
    max_detour: float | None = setting(None, "clearance", "x shortest")
    cost_weight: float | None = setting(None, "cost", "m per m at cost 252")
    footprint_search: str = setting("auto", "footprint")
    pose_resolution: float | None = setting(None, "footprint", "m")
    heading_bins: int = setting(72, "footprint")
    pose_budget: int = setting(200_000, "footprint", "expansions")
    footprint_fit: bool = setting(True, "footprint")
    turn_in_place: str = setting("ends", "footprint")
    rotation_penalty: float = setting(1.0, "footprint", "m per rad")

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise SettingsError(f"objective must be one of {', '.join(map(repr, OBJECTIVES))}, got {self.objective!r}")
        lam = self.energy_weight
        if self.objective == "weighted":
            if lam is None:
                raise SettingsError("the 'weighted' objective needs energy_weight (lambda, s/J), a finite number >= 0")
            if isinstance(lam, bool) or not isinstance(lam, (int, float)) or not math.isfinite(lam) or lam < 0:
                raise SettingsError(f"setting energy_weight must be a finite number >= 0 s/J, got {lam!r}")
        elif lam is not None:
            raise SettingsError(f"energy_weight is the 'weighted' objective's (--objective weighted, objective="
                                f"'weighted'); the objective is {self.objective!r}")
        from ...planners.registry import PLANNERS, planner_info  # a light table: it imports no planner

        if not isinstance(self.planner, str) or self.planner not in PLANNERS:
            raise SettingsError(
                f"unknown planner {self.planner!r} for the certified method; choose one of {', '.join(sorted(PLANNERS))}")
        for name in ("start_margin", "rrt_iterations", "rrt_max_iterations", "planner_budget"):
            if getattr(self, name) is not None:
                require_settings(self, positive=(name,))
        require_settings(self, positive=("tube", "margin", "knot_spacing", "corner_offset", "samples_per_piece"),
                         at_least_two=("n_samples",), non_negative=("max_retries", "fit_turn_radius"))
        self._check_preference()
        if self.footprint_search not in FOOTPRINT_SEARCHES:
            raise SettingsError(f"footprint_search must be one of {', '.join(map(repr, FOOTPRINT_SEARCHES))}, "
                                f"got {self.footprint_search!r}")
        if self.pose_resolution is not None:
            require_settings(self, positive=("pose_resolution",))
        require_settings(self, positive=("pose_budget",))
        if self.turn_in_place not in TURNS_IN_PLACE:
            raise SettingsError(f"turn_in_place must be one of {', '.join(map(repr, TURNS_IN_PLACE))}, "
                                f"got {self.turn_in_place!r}")
        require_settings(self, non_negative=("rotation_penalty",))
        if not isinstance(self.footprint_fit, bool):
            raise SettingsError(f"footprint_fit must be true or false, got {self.footprint_fit!r}")
        if isinstance(self.heading_bins, bool) or not isinstance(self.heading_bins, int) or self.heading_bins < 8:
            raise SettingsError(f"heading_bins must be a whole number >= 8, got {self.heading_bins!r}")
        info = planner_info(self.planner)
        if self.planner_budget is not None and not info.budget_is_time and not float(self.planner_budget).is_integer():
            raise SettingsError(f"planner_budget of {self.planner} counts {info.budget_unit}: a whole number, "
                                f"got {self.planner_budget!r}")

    def _check_preference(self) -> None:
        """``prefer_clearance``, ``cost_weight`` and ``max_detour``: finite numbers in range, with what they need."""
        for name, low in (("prefer_clearance", 0.0), ("max_detour", 1.0), ("cost_weight", 0.0)):
            value = getattr(self, name)
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < low:
                raise SettingsError(f"{name} must be a finite number >= {low:g}, got {value!r}")
        if self.prefer_clearance is not None and self.cost_weight is not None:
            raise SettingsError("prefer_clearance and cost_weight are two soft terms of one fit: give one of them")
        name = "prefer_clearance" if self.prefer_clearance is not None else "cost_weight"
        if getattr(self, name) is None:
            if self.max_detour is not None:
                raise SettingsError("max_detour is the budget of a preferred clearance or a costmap's cost: give "
                                    "prefer_clearance (--prefer-clearance P) or cost_weight (--cost-weight W) too")
            return
        if self.planner != "visibility":
            raise SettingsError(f"{name} needs the exact front-end (planner 'visibility'), whose shortest "
                                f"length sets its budget; the planner is {self.planner!r}")
        if self.objective != "length":
            raise SettingsError(f"{name} works with the 'length' objective; the objective is "
                                f"{self.objective!r}")

    def check_scenario(self, scenario: Any) -> None:
        """Refuse a scenario these settings cannot plan (a SettingsError saying why): ``cost_weight``
        needs a costmap's costs (:func:`costs_of`)."""
        if self.cost_weight is not None and costs_of(scenario) is None:
            raise SettingsError(NO_COSTMAP)

    @property
    def detour(self) -> float:
        """F, the budget of the preferred clearance (``max_detour``, or :data:`DEFAULT_MAX_DETOUR`)."""
        return DEFAULT_MAX_DETOUR if self.max_detour is None else float(self.max_detour)

    @property
    def prices_energy(self) -> bool:
        """The objective weighs the drive energy: the plan reports it."""
        return self.objective in ("energy", "weighted")

    def check_robot(self, robot: Any) -> None:
        """Refuse a robot this method cannot plan for with these settings (a SettingsError saying why)."""
        if self.prefer_clearance is not None and self.prefer_clearance < robot.clearance:
            raise SettingsError(
                f"prefer_clearance {self.prefer_clearance:g} m is below the robot's clearance {robot.clearance:g} m "
                "(its radius plus padding, the hard bound): the preferred clearance must be at least that")
        if getattr(robot, "footprint", None) is not None:
            for name, ok in (("planner", self.planner == "visibility"), ("objective", self.objective == "length"),
                             ("prefer_clearance", self.prefer_clearance is None),
                             ("cost_weight", self.cost_weight is None)):
                if not ok:
                    raise SettingsError(f"{name} {getattr(self, name)!r} is not planned for a footprint yet: a footprint's "
                                        "plan is the shortest route its body takes (the exact covering disc's or the "
                                        "search over poses), the 'length' objective")
        if self.objective != "length" and robot.v_max is None:
            raise SettingsError(
                f"the {self.objective!r} objective needs v_max > 0, the robot's speed limit (--v-max, v_max=, or "
                "robot: v_max), and optionally a_lat_max and omega_max")

    def budget_plan(self, planner: str) -> BudgetPlan:
        """How the front-end runs ``planner``, from its record: an anytime planner's budget
        (``rrt_iterations`` doubled up to ``rrt_max_iterations``, the record's ``front_end_budget``
        by default), any other's ``planner_budget`` once."""
        from ...planners.registry import planner_info

        info = planner_info(planner)
        limit = {"time_limit": self.rrt_time_limit} if info.takes_time_limit and self.rrt_time_limit else {}
        if info.front_end_budget is None:
            return BudgetPlan(self.planner_budget, self.planner_budget, limit)
        given = self.rrt_iterations if self.rrt_iterations is not None else self.planner_budget
        first: float = info.front_end_budget[0] if given is None else given
        ceiling: float = (self.rrt_max_iterations if self.rrt_max_iterations is not None
                          else info.front_end_budget[1] if given is None else first)
        return BudgetPlan(first, max(first, ceiling), limit)

    @staticmethod
    def held_budget(planner: str, budget: float) -> dict[str, Any]:
        """The settings that run ``planner`` once at ``budget`` (no doubling): for a comparison."""
        from ...planners.registry import planner_info

        if planner_info(planner).front_end_budget is None:
            return {"planner": planner, "planner_budget": budget}
        return {"planner": planner, "rrt_iterations": int(budget), "rrt_max_iterations": int(budget)}

    def start_margin_for(self, diagonal: float, clearance: float) -> float:
        """The rounded start's margin, metres (see ``start_margin``)."""
        if self.start_margin is not None:
            return self.start_margin * diagonal
        if clearance > 0.0:
            return min(self.margin * diagonal, START_MARGIN_OF_CLEARANCE * clearance)
        return self.margin * diagonal
