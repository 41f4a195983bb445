"""Result objects and status enums: everything a computation returns is data.

:class:`PlanResult` is what :func:`splinepath.plan` returns, whichever method
ran; :class:`FrontEnd` the path a method started from; :class:`OptimizeResult`
what a population optimizer returns (shaped like scipy's).
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any


from .curves.arcs import polyline_length
from ._types import FloatArray

if TYPE_CHECKING:
    from .curves.arcs import ArcPath
    from .curves.spline import PathSpline
    from .curves.stretches import Stretches
    from .motion.energy import Energy
    from .motion.trajectory import Trajectory
    from .planners.sampling.rrt_star import RRTStarResult
    from .request import PlanRequest
    from .verify.certificate import Certificate
    from .verify.clearance import ClearanceProfile
    from .verify.cost import CostIntegral
    from .verify.curvature import CurvatureCertificate
    from .verify.footprint import FootprintCertificate
    from .verify.metrics import PathMetrics
    from .motion.footprint import Footprint
    from .world.collision import CollisionChecker
    from .world.scenario import Scenario



class PlanStatus(str, enum.Enum):
    """Outcome of :func:`splinepath.plan`."""

    #: the continuous curve is certified free of obstacles and inside the domain
    COLLISION_FREE = "collision_free"
    #: a curve was found, but some point of it violates a constraint
    IN_COLLISION = "in_collision"
    #: the certificate could not decide within its resolution (treated as unsafe)
    UNCERTIFIED = "uncertified"
    #: certified collision-free, but the curvature bound asked for is not proven (min_turn_radius)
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


@dataclass(frozen=True)
class FrontEnd:
    """The path a method started from.

    Attributes
    ----------
    planner : str
        The registry's name of the planner that found it.
    path : ndarray, shape (P, 2)
        The path it found: for ``"visibility"`` the exact shortest path
        (tangent points, arcs sampled on their circles); for ``"rrt_star"``
        p_RRT*; a planner's polyline otherwise.
    length : float, metres
        Its length (for ``"visibility"``: the exact shortest length).
    seed : ndarray, shape (S, 2)
        The valid polyline that seeds the knots (taut, a margin off the corners).
    margin : float, metres
        How far the seed keeps out beyond the clearance at the bends.
    info : dict
        Search figures (expansions, checks, circles), as JSON scalars.
    time_s : float
    tangent : ArcPath or None
        An exact planner's path as arcs and segments (the fit starts from it,
        :mod:`splinepath.methods.certified.rounding`); None otherwise.
    """

    planner: str
    path: FloatArray
    length: float
    seed: FloatArray
    margin: float
    info: dict[str, Any] = field(default_factory=dict)
    time_s: float = 0.0
    tangent: ArcPath | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class PreferredClearance:
    """What a preferred clearance asked for and got (:mod:`splinepath.methods.certified.prefer`).

    Attributes
    ----------
    prefer : float, metres
        P, the preferred clearance.
    max_detour : float
        F: the curve is at most ``budget`` long.
    shortest : float, metres
        L*_R, the exact shortest length keeping the required clearance R.
    budget : float, metres
        ``F x L*_R``.
    prefer_length : float or None, metres
        The shortest route keeping P: the exact shortest path at P, plus the straight steps that
        take an end closer than P to an obstacle out to P; None when there is none.
    prefer_exists : bool
        The exact shortest path keeping P from the start to the goal (both ends at least P from
        obstacles) exists and fits the budget: the curve then keeps P everywhere.
    route : str
        Which curve won: ``"prefer"`` (the shortest path keeping P, rounded), ``"prefer_fit"`` (the
        fit of the objective from the route keeping P), ``"required_fit"`` (from the shortest path
        keeping R), ``"required"`` (the plain plan: no curve of the objective was certified within
        the budget).
    length : float, metres
        The curve's length.
    shortfall : float, metres
        ``S``, the objective's shortfall integral on the curve.
    below_prefer : float or None, metres
        An upper bound of the length of the curve closer than P to an obstacle, from the clearance
        profile's proven lower bounds (0 for the route ``"prefer"``, whose curve is certified at P).
    """

    prefer: float
    max_detour: float
    shortest: float
    budget: float
    prefer_length: float | None
    prefer_exists: bool
    route: str
    length: float
    shortfall: float
    below_prefer: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The JSON record (its fields, by name)."""
        return {f: getattr(self, f) for f in self.__dataclass_fields__}


@dataclass(frozen=True)
class CostmapCost:
    """What a costmap's soft cost asked for and got (:mod:`splinepath.methods.certified.cost`).

    Attributes
    ----------
    weight : float
        W: the fit minimized ``L + W * integral c(s) ds``, with ``c = min(cost, 252) / 252``.
    max_detour : float
        F: the curve is at most ``budget`` long.
    shortest : float, metres
        L*_R, the exact shortest length keeping the required clearance R.
    budget : float, metres
        ``F x L*_R`` (or the plain plan's length where that is longer).
    route : str
        ``"cost_fit"`` (the fit of the cost's objective, from the shortest path keeping R) or
        ``"plain"`` (the plain plan: W = 0, or no curve of the objective certified within the budget
        and below the plain plan's objective).
    length : float, metres
        The curve's length.
    cost : CostIntegral
        Proven bounds of ``integral c(s) ds`` along the curve, for ``c`` constant on each cell
        (:func:`splinepath.verify.cost.cost_integral`), metres.
    plain_length : float, metres
        The plain plan's length (the plan without the cost).
    plain_cost : CostIntegral
        The same bounds along the plain plan's curve.
    """

    weight: float
    max_detour: float
    shortest: float
    budget: float
    route: str
    length: float
    cost: CostIntegral
    plain_length: float
    plain_cost: CostIntegral

    def to_dict(self) -> dict[str, Any]:
        """The JSON record (its fields, by name; the integrals as ``{"lower", "upper", "intervals"}``)."""
        out: dict[str, Any] = {f: getattr(self, f) for f in self.__dataclass_fields__}
        out["cost"], out["plain_cost"] = self.cost.to_dict(), self.plain_cost.to_dict()
        return out


@dataclass(frozen=True)
class FootprintMotion:
    """A polygon footprint's plan (:mod:`splinepath.methods.certified.footprint_plan`): the robot
    drives the curve forward, heading its tangent, turning in place at the ends.

    Attributes
    ----------
    footprint : Footprint
    start_yaw, goal_yaw : float or None, radians
        The headings turned from at the start and to at the goal, in place (None: the curve's own).
    certificate : FootprintCertificate
        The swept-area certificate of the whole motion, turns included
        (:func:`~splinepath.verify.footprint.certify_footprint`).
    route : {"covering_disc", "pose_search", "car_search"}
        Where the curve came from: the exact shortest path of the disc that covers the footprint
        (any heading is then clear), the search over poses (x, y, heading), or a car's search
        (x, y, heading, direction: :mod:`splinepath.methods.certified.car_plan`).
    inscribed_length : float, metres
        The exact shortest length of the disc inscribed in the footprint: a lower bound on any
        path of the body.
    covering_length : float, metres
        The exact shortest length of the covering disc (inf: it has no path, or does not fit at an end).
    search : dict
        The search over poses when it ran: ``status``, ``reason``, ``expansions``, ``resolution``
        ``[dxy m, dtheta rad]``, ``length``, ``time_s``; empty when it did not.
    """

    footprint: Footprint
    start_yaw: float | None
    goal_yaw: float | None
    certificate: FootprintCertificate
    route: str
    inscribed_length: float
    covering_length: float
    search: dict[str, Any] = field(default_factory=dict)

    @property
    def lower_bound(self) -> tuple[float, str]:
        """The lower bound the plan's length is read against, and what it is: a car's free-space
        Reeds–Shepp (Dubins) shortest length at its turn radius, else the inscribed disc's exact
        shortest path (metres)."""
        if self.route == "car_search":
            return float(self.search.get("free_length", float("nan"))), "the free-space Reeds-Shepp shortest"
        return float(self.inscribed_length), "the inscribed disc's shortest"


def _clearance_profile(curve: PathSpline | Stretches, checker: CollisionChecker, prefer: float | None) -> ClearanceProfile:
    """:func:`~splinepath.verify.clearance.clearance_profile` of one curve, or of several drives in
    turn (their intervals joined, each join once)."""
    import numpy as np

    from .curves.stretches import Stretches
    from .verify.clearance import clearance_profile

    if not isinstance(curve, Stretches):
        return clearance_profile(curve, checker, prefer=prefer)
    parts = [clearance_profile(c, checker, prefer=prefer) for c in curve.curves]
    starts = curve.length_offsets
    below = None if prefer is None else sum(float(p.below_prefer or 0.0) for p in parts)
    return dataclasses.replace(parts[0], s=np.concatenate([parts[0].s] + [p.s[1:] + starts[i + 1]
                                                                         for i, p in enumerate(parts[1:])]),
                               distance=np.concatenate([parts[0].distance] + [p.distance[1:] for p in parts[1:]]),
                               lower=np.concatenate([p.lower for p in parts]), below_prefer=below,
                               tol=max(p.tol for p in parts))


@dataclass(frozen=True)
class PlanResult:
    """Every stage's output of one :func:`splinepath.plan` run.

    Attributes
    ----------
    scenario : Scenario
    method : str
    seed : int
    clearance : float, metres
    clearance_shape : {"disc", "square"}
    status : PlanStatus
    front_end : FrontEnd
        The path found first: the paper's method and the certified
        method's ``planner="rrt_star"`` use RRT*; the certified default the
        exact shortest path (:mod:`splinepath.methods.certified.front_end`).
    rrt : RRTStarResult or None
        ``rrt.path`` is p_RRT*, shape (K, 2); None when RRT* did not run.
    seed_path : ndarray, shape (U, 2)
        The polyline the knots were seeded from: the paper's diluted path (the
        points eq. (4) keeps), or the certified front-end's seed a margin off the
        corners. (``diluted_path`` is its name of earlier versions.)
    knots : ndarray, shape (U, 2)
        Spline knots after optimizing.
    spline : PathSpline
    path : ndarray, shape (J, 2)
        The samples s_j of eq. (5).
    dense_path : ndarray, shape (N, 2)
        The continuous curve at N >= 2000 points, ends included.
    cr : float or None
        The paper's objective (8) of the returned knots, where the paper's method
        ran; None for a method that does not minimize it.
    optimization : OptimizeResult
        ``history``: paper, the best Cr after each VCT-PSO iteration;
        certified, the fit's objective over the front-end's length after each fit.
    certificate : Certificate
    metrics : PathMetrics
    timings_s : dict of str to float, seconds
        Each stage's own time, and ``total``.
    settings : object
        The method's settings (``request.settings``).
    checker : CollisionChecker
        The checker of the world and clearance the plan kept.
    curvature : CurvatureCertificate or None
        The proof (or not) of the robot's ``min_turn_radius``, when it has one.
    request : PlanRequest or None
        What ran, in full: method, seed, robot, settings, and where each value came from.
    trajectory : Trajectory or None
        The robot driving the curve at its time-optimal speed, when the robot has ``v_max``.
    energy : Energy or None
        The drive energy of that motion, when a drive field or an energy objective asked for it.
    motion_warning : str or None
        Why there is no trajectory although the robot is timed (the curve turns
        tighter than its ``min_turn_radius``).
    preference : PreferredClearance or None
        What a preferred clearance (``prefer_clearance``) asked for and got.
    cost : CostmapCost or None
        What a costmap's soft cost (``cost_weight``) asked for and got.
    profile : ClearanceProfile or None
        The clearance profile, when the plan computed it (with a preferred clearance); read
        :attr:`clearance_profile`, which computes it otherwise (once).
    footprint : FootprintMotion or None
        A polygon robot's motion and its swept-area certificate; ``certificate`` is then that
        certificate's summary (its witness the footprint's point nearest the obstacle).
    """

    scenario: Scenario
    method: str
    seed: int
    clearance: float
    clearance_shape: str
    status: PlanStatus
    front_end: FrontEnd
    rrt: RRTStarResult | None
    seed_path: FloatArray
    knots: FloatArray
    spline: PathSpline | Stretches
    path: FloatArray
    dense_path: FloatArray
    cr: float | None
    optimization: OptimizeResult
    certificate: Certificate
    metrics: PathMetrics
    timings_s: dict[str, float]
    settings: Any = field(repr=False)
    checker: CollisionChecker = field(repr=False, compare=False)
    curvature: CurvatureCertificate | None = None
    request: PlanRequest | None = field(default=None, repr=False, compare=False)
    trajectory: Trajectory | None = field(default=None, repr=False, compare=False)
    energy: Energy | None = field(default=None, repr=False, compare=False)
    motion_warning: str | None = None
    preference: PreferredClearance | None = None
    cost: CostmapCost | None = None
    profile: ClearanceProfile | None = field(default=None, repr=False, compare=False)
    footprint: FootprintMotion | None = None

    @property
    def clearance_profile(self) -> ClearanceProfile:
        """The distance to the nearest obstacle along the curve, with a proven lower bound on each
        interval of arc length (:func:`splinepath.verify.clearance.clearance_profile`; its
        ``below_prefer`` bounds the length closer than the preferred clearance, when one was asked for)."""
        profile = self.profile
        if profile is None:  # computed once, on first use (a cache: the result stays as it was made)
            prefer = None if self.preference is None else self.preference.prefer
            profile = _clearance_profile(self.spline, self.checker, prefer)
            object.__setattr__(self, "profile", profile)
        return profile

    @property
    def collision_free(self) -> bool:
        """True only when the continuous curve is certified to keep the clearance (never from samples alone)."""
        return self.certificate.collision_free

    @property
    def certified(self) -> bool:
        """Every property asked for is proven: the clearance and, when asked, the curvature bound."""
        return self.status is PlanStatus.COLLISION_FREE

    @property
    def diluted_path(self) -> FloatArray:
        """:attr:`seed_path`, by its name of earlier versions (the paper's diluted path)."""
        return self.seed_path

    @property
    def lengths(self) -> dict[str, float]:
        """Lengths in metres: the front-end's path (and p_RRT* when RRT* ran), the seed path
        (``diluted`` too, its earlier name), the continuous spline, and the J-sample chord sum."""
        out = {"front_end": self.front_end.length}
        if self.rrt is not None:
            out["rrt"] = self.rrt.length
        seed = polyline_length(self.seed_path)
        out.update(seed=seed, diluted=seed, spline=self.metrics.length, samples=polyline_length(self.path))
        return out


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
