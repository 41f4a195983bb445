"""``plan()``: the stages wired together, a :class:`PlanResult` out.

Stages of the paper's method (``method="paper"``):

1. RRT* finds p_RRT* (K points);
2. dilution, eq. (4), keeps U of them;
3. VCT-PSO shifts the U - 2 inner knots to minimize Cr, eq. (8), over the
   spline samples s_j of eq. (5) with the penalties of eqs. (6) and (7);
4. the continuous spline is certified (or not) by :func:`certify`.

Stages of the certified method (``method="certified"``, the default):

1. the front-end (:mod:`splinepath.frontend`): by default the exact shortest
   path keeping the clearance, or a proof that none exists
   (:class:`~splinepath.errors.NoPathExists`); with ``planner="rrt_star"``
   (or any registered planner) that planner's polyline, shortcut and pulled
   taut through the bend points near it (:mod:`splinepath.shortening`);
2. with the exact path, the C2 spline through it a margin off the obstacles,
   its bends rounded at the turn radius (:mod:`splinepath.rounding`), when
   the certificate accepts it; otherwise (and for the other front-ends) the
   knots of a C2 spline seeded from the front-end's polyline (a margin off the
   corners) are fitted by L-BFGS to minimize length under a clearance penalty
   (:mod:`splinepath.smoothing`);
3. the same certificate; the fit retries with denser samples and a wider
   margin until the certificate holds.
"""

from __future__ import annotations

import dataclasses
import math
import secrets
import sys
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray
from threadpoolctl import ThreadpoolController

from .verify.certificate import Certificate, certify
from .world.collision import CollisionChecker, PreparedWorld
from .verify.curvature import CurvatureCertificate, certify_curvature
from .methods.certified.front_end import FRONT_ENDS, FrontEnd, polyline_front_end, visibility_front_end
from .errors import GoalInCollision, NoPathExists, NoPathFound, ScenarioError, SettingsError, StartInCollision
from .verify.metrics import PathMetrics, path_metrics
from .methods.paper.objective import (
    DELTA_DOMAIN,
    DELTA_OBSTACLE,
    CrObjective,
    domain_penalty,
    obstacle_penalty,
    shift_bounds,
)
from .results import OptimizeResult, PlanStatus
from .world.scenario import CLEARANCE_SHAPES, DEFAULT_CLEARANCE_SHAPE, Scenario
from .methods.certified.fit import EnergyTerm, SmoothingResult, smooth_certified, surrogate_value
from .curves.spline import PathSpline, heading_tangent, polyline_length
from .world.validation import require_settings as _require
from .request import require_scenario, validate_plan_args

if TYPE_CHECKING:
    from .motion.energy import DriveModel
    from .planners.sampling.rrt_star import RRTStarResult

FloatArray = NDArray[np.float64]

METHODS = ("certified", "paper")
DEFAULT_METHOD = "certified"


@dataclass(frozen=True)
class PaperSettings:
    """Tuning of the paper's method; defaults are the paper's values (Table 1, sec. 3).

    Attributes
    ----------
    rrt_iterations : int
        RRT* samples (scaled defaults of :func:`rrt_star` otherwise).
    rrt_time_limit : float or None, seconds
    dilution_order : int
        n of eq. (4).
    corner_delta : float or None, metres
        Delta of eq. (4); default 0.05 x the domain's width (0.05 m on the paper's square).
    n_samples : int
        J of eq. (5).
    shift_fraction : float
        Shifts lie in +-fraction x the domain's width (x) and height (y): 0.1
        gives the paper's [-0.1, 0.1] on its 1 m square.
    n_particles, n_iter, w, c1, c2, rc :
        VCT-PSO, Table 1.
    delta_domain, delta_obstacle : float
        Weights of eqs. (6) and (7).
    """

    rrt_iterations: int = 2000
    rrt_time_limit: float | None = None
    dilution_order: int = 3
    corner_delta: float | None = None
    n_samples: int = 100
    shift_fraction: float = 0.1
    n_particles: int = 50
    n_iter: int = 100
    w: float = 0.72
    c1: float = 1.19
    c2: float = 1.19
    rc: int = 5
    delta_domain: float = DELTA_DOMAIN
    delta_obstacle: float = DELTA_OBSTACLE

    def __post_init__(self) -> None:
        _require(self, positive=("rrt_iterations", "dilution_order", "n_particles"),
                 at_least_two=("n_samples",), non_negative=("n_iter", "rc", "shift_fraction",
                 "w", "c1", "c2", "delta_domain", "delta_obstacle"))
        if self.corner_delta is not None:
            _require(self, non_negative=("corner_delta",))


#: the rounded start's margin by default, at most this share of the clearance (see CertifiedSettings)
START_MARGIN_OF_CLEARANCE = 0.005


@dataclass(frozen=True)
class CertifiedSettings:
    """Tuning of the certified method; lengths are fractions of the domain's diagonal.

    Attributes
    ----------
    rrt_iterations : int
        First RRT* budget; doubled after each failure up to ``rrt_max_iterations``.
    rrt_max_iterations : int
    rrt_time_limit : float or None, seconds
        Per RRT* attempt.
    tube : float
        Obstacle corners within ``tube x diagonal`` of the shortcut RRT* path
        may become bends of the taut path.
    margin : float
        Clearance margin the fit aims for, ``x diagonal`` (doubled on failed
        certificates).
    start_margin : float or None
        Margin the rounded exact path (the certified curve when it needs no
        fit) keeps off the obstacles, ``x diagonal``, at most ``margin``. Its
        length is the optimum's plus about this much per radian turned. None:
        ``margin``, or ``START_MARGIN_OF_CLEARANCE`` (0.5 %) of the clearance
        where that is less: a robot's size, not the world's (on a 60 m map with
        a 0.2 m radius, 1e-4 x diagonal cost 0.1-0.26 % on random queries, 1 mm
        0.04-0.07 %; worlds planned without a clearance keep ``margin``, whose
        certificate proves a smaller gap more slowly).
    knot_spacing : float
        Largest knot spacing along a straight stretch, ``x diagonal``.
    corner_offset : float
        Distance of the knots that flank each bend, ``x diagonal``.
    samples_per_piece : int
        Samples per spline piece in the fit.
    n_samples : int
        J: samples of the returned curve in ``path`` and in Cr.
    max_retries : int
        Certification rounds after the first.
    min_turn_radius : float
        Curvature above ``1 / (min_turn_radius x diagonal)`` is penalized in
        the fit (default 0.003: a 4 mm radius on the paper's 1 m square, which
        costs about 0.1 % of length there); 0 gives the shortest curve, whose
        turns at obstacle corners are then as tight as tens of micrometres.
    planner : str
        The front-end (:mod:`splinepath.frontend`): ``"visibility"`` (default)
        the exact shortest path keeping the clearance, or a proof that none
        exists; ``"rrt_star"`` RRT* (the ``rrt_*`` settings, its budget
        doubled until it finds a path); or any other planner of
        :data:`splinepath.planners.PLANNERS` (``astar``, ``theta_star``,
        ``prm_star``, ``rrt``, ``potential_field``, ``chomp``, ``trajopt``).
        A planner's polyline is shortcut and pulled taut before the fit.
    planner_budget : int or float, optional
        That planner's ``budget`` (its documented default when None): an
        iteration or sample count, or for OMPL's planners a time cap in
        seconds; RRT*'s is the ``rrt_iterations`` setting.
    turn_radius : float or None, metres
        A minimum turning radius to prove on the whole curve (curvature at most
        ``1 / turn_radius``, :mod:`splinepath.curvature`); the fit aims 5 %
        above it. When the bound is not proven the status says so
        (``curvature_bound_not_achieved``, exit 3). None: no bound proven.
    objective : {"length", "time", "energy", "weighted"}
        What the fit minimizes: the length (default), or a smooth surrogate of
        the driving time under ``v_max``, ``a_lat_max``, ``omega_max`` (m/s,
        m/s^2, rad/s; the speed a curvature allows, integrated along the
        curve): wider, faster turns. The exact time-optimal profile is then
        computed on the result (:mod:`splinepath.motion`). ``"energy"``: a
        smooth surrogate of the drive energy of that profile under the
        ``drive_*`` model (rolling resistance along the length, plus the
        kinetic energy braked away into the curvature-limited speeds;
        :mod:`splinepath.smoothing`). ``"weighted"``: the paper's criterion,
        duration + ``energy_weight`` x energy (both surrogates).
    v_max, a_lat_max, omega_max : float or None
        The limits of the ``"time"``, ``"energy"`` and ``"weighted"`` objectives.
    energy_weight : float or None, seconds per joule
        lambda of the ``"weighted"`` objective, finite and >= 0 (0 is the
        ``"time"`` objective); only that objective takes it.
    drive_mass, drive_rolling_resistance, drive_efficiency, drive_regeneration :
        The drive of the ``"energy"`` and ``"weighted"`` objectives
        (:class:`~splinepath.motion.energy.DriveModel`: kg, C_rr, in (0, 1],
        bool); default a TurtleBot3-sized 1 kg, 0.01, 80 %, no regeneration.
    start_yaw, goal_yaw : float or None, radians
        Headings the curve leaves the start and reaches the goal with (its end
        tangents clamped to them); free (natural ends) when None.
    """

    rrt_iterations: int = 1000
    rrt_max_iterations: int = 32000
    rrt_time_limit: float | None = None
    tube: float = 0.1
    margin: float = 1e-4
    start_margin: float | None = None
    knot_spacing: float = 0.2
    corner_offset: float = 0.01
    samples_per_piece: int = 32
    n_samples: int = 100
    max_retries: int = 6
    min_turn_radius: float = 0.003
    planner: str = "visibility"
    planner_budget: float | None = None
    start_yaw: float | None = None
    goal_yaw: float | None = None
    turn_radius: float | None = None
    objective: str = "length"
    v_max: float | None = None
    a_lat_max: float | None = None
    omega_max: float | None = None
    energy_weight: float | None = None
    drive_mass: float = 1.0
    drive_rolling_resistance: float = 0.01
    drive_efficiency: float = 0.8
    drive_regeneration: bool = False

    def __post_init__(self) -> None:
        if self.objective not in OBJECTIVES:
            raise SettingsError(f"objective must be one of {', '.join(map(repr, OBJECTIVES))}, got {self.objective!r}")
        if self.objective != "length" and not (
            isinstance(self.v_max, (int, float)) and not isinstance(self.v_max, bool) and self.v_max > 0
        ):
            raise SettingsError(
                f"the {self.objective!r} objective needs v_max > 0 (and optionally a_lat_max, omega_max)")
        _check_criterion(self)
        if self.planner not in FRONT_ENDS:
            from .planners import PLANNERS  # the registry imports every planner: only when one is asked for

            if self.planner not in PLANNERS:
                raise SettingsError(
                    f"unknown planner {self.planner!r} for the certified method; choose one of "
                    f"{', '.join(sorted({*FRONT_ENDS, *PLANNERS}))}"
                )
        if self.start_margin is not None:
            _require(self, positive=("start_margin",))
        _require(self, positive=("rrt_iterations", "rrt_max_iterations", "tube", "margin",
                 "knot_spacing", "corner_offset", "samples_per_piece"), at_least_two=("n_samples",),
                 non_negative=("max_retries", "min_turn_radius"))

    @property
    def drive(self) -> DriveModel:
        """The drive model of the energy objectives (``drive_*`` settings)."""
        from .motion.energy import DriveModel

        return DriveModel(mass=self.drive_mass, rolling_resistance=self.drive_rolling_resistance,
                          efficiency=self.drive_efficiency, regeneration=bool(self.drive_regeneration))


#: what the certified fit may minimize (:attr:`CertifiedSettings.objective`)
OBJECTIVES = ("length", "time", "energy", "weighted")


def _check_criterion(cfg: CertifiedSettings) -> None:
    """The energy weight and the drive model of ``cfg``, or a SettingsError naming the bad one."""
    lam = cfg.energy_weight
    if cfg.objective == "weighted":
        if lam is None:
            raise SettingsError("the 'weighted' objective needs energy_weight (lambda, s/J), a finite number >= 0")
        if isinstance(lam, bool) or not isinstance(lam, (int, float)) or not math.isfinite(lam) or lam < 0:
            raise SettingsError(f"setting energy_weight must be a finite number >= 0 s/J, got {lam!r}")
    elif lam is not None:
        raise SettingsError(f"energy_weight is the 'weighted' objective's; the objective is {cfg.objective!r}")
    if not isinstance(cfg.drive_regeneration, (bool, np.bool_)):
        raise SettingsError(f"setting drive_regeneration must be True or False, got {cfg.drive_regeneration!r}")
    _require(cfg, positive=("drive_mass", "drive_efficiency"), non_negative=("drive_rolling_resistance",))
    if cfg.drive_efficiency > 1:
        raise SettingsError(f"setting drive_efficiency must be at most 1, got {cfg.drive_efficiency!r}")


def energy_term(cfg: CertifiedSettings, diagonal: float) -> EnergyTerm | None:
    """The energy surrogate's part of the fit's objective for ``cfg`` (None for length and time).

    ``"weighted"``: lambda ``v_max`` metres per joule (the time surrogate is in
    metres, time ``v_max``). ``"energy"``: one over the energy of a metre of
    straight driving plus that of one stop from ``v_max`` over the diagonal,
    so that the objective is in metres and the penalties keep their weight.
    """
    if cfg.objective not in ("energy", "weighted"):
        return None
    from .motion.energy import G

    d = cfg.drive
    v_max = float(cfg.v_max or 0.0)
    if cfg.objective == "weighted":
        weight = float(cfg.energy_weight or 0.0) * v_max
    else:
        per_metre = (d.mass * G * d.rolling_resistance + 0.5 * d.mass * v_max**2 / diagonal) / d.efficiency
        weight = 1.0 / per_metre
    return EnergyTerm(v_max, float(cfg.a_lat_max or 0.0), float(cfg.omega_max or 0.0), d.mass,
                      d.rolling_resistance, d.efficiency, bool(d.regeneration), weight)


Settings = PaperSettings | CertifiedSettings


@dataclass(frozen=True)
class PlanResult:
    """Every stage's output of one :func:`plan` run.

    Attributes
    ----------
    scenario : Scenario
    method : str
    seed : int
    clearance : float, metres
    clearance_shape : {"disc", "square"}
    status : PlanStatus
    front_end : FrontEnd
        The corridor found first: the paper's method and the certified
        method's ``planner="rrt_star"`` use RRT*; the certified default the
        exact shortest path (:mod:`splinepath.frontend`).
    rrt : RRTStarResult or None
        ``rrt.path`` is p_RRT*, shape (K, 2); None when RRT* did not run.
    diluted_path : ndarray, shape (U, 2)
        Paper: the points eq. (4) keeps. Certified: the seed polyline of the
        knots (the front-end's path, a margin off the corners).
    knots : ndarray, shape (U, 2)
        Spline knots after optimizing.
    spline : PathSpline
    path : ndarray, shape (J, 2)
        The samples s_j of eq. (5).
    dense_path : ndarray, shape (N, 2)
        The continuous curve at N >= 2000 points, ends included.
    cr : float
        Objective (8) of the returned knots.
    optimization : OptimizeResult
        ``history``: paper, the best Cr after each VCT-PSO iteration;
        certified, the fit's objective over the RRT* length after each fit.
    certificate : Certificate
    metrics : PathMetrics
    timings_s : dict of str to float, seconds
    settings : PaperSettings or CertifiedSettings
    checker : CollisionChecker
        The checker of the world and clearance the plan kept.
    """

    scenario: Scenario
    method: str
    seed: int
    clearance: float
    clearance_shape: str
    status: PlanStatus
    front_end: FrontEnd
    rrt: RRTStarResult | None
    diluted_path: FloatArray
    knots: FloatArray
    spline: PathSpline
    path: FloatArray
    dense_path: FloatArray
    cr: float
    optimization: OptimizeResult
    certificate: Certificate
    metrics: PathMetrics
    timings_s: dict[str, float]
    settings: Settings = field(repr=False)
    checker: CollisionChecker = field(repr=False, compare=False)
    curvature: CurvatureCertificate | None = None

    @property
    def collision_free(self) -> bool:
        """True only when the continuous curve is certified to keep the clearance (never from samples alone)."""
        return self.certificate.collision_free

    @property
    def certified(self) -> bool:
        """Every property asked for is proven: the clearance and, when asked, the curvature bound."""
        return self.status is PlanStatus.COLLISION_FREE

    @property
    def lengths(self) -> dict[str, float]:
        """Lengths in metres: the front-end's path (and p_RRT* when RRT* ran), the diluted (seed)
        path, the continuous spline, and the J-sample chord sum."""
        out = {"front_end": self.front_end.length}
        if self.rrt is not None:
            out["rrt"] = self.rrt.length
        out.update(diluted=polyline_length(self.diluted_path), spline=self.metrics.length,
                   samples=polyline_length(self.path))
        return out


def make_settings(method: str, overrides: dict[str, Any]) -> Settings:
    """The settings of ``method`` with ``overrides`` applied; unknown names raise ValueError."""
    if method not in METHODS:
        raise SettingsError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    cls: type[Settings] = PaperSettings if method == "paper" else CertifiedSettings
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(overrides) - names)
    if unknown:
        raise SettingsError(
            f"unknown setting(s) {', '.join(unknown)} for method {method!r}; "
            f"known: {', '.join(sorted(names))}"
        )
    return cls(**overrides)


def make_checker(
    scenario: Scenario, clearance: float, shape: str, world: PreparedWorld | None = None
) -> CollisionChecker:
    """The checker that keeps ``clearance`` of the given model (``"disc"``: Euclidean;
    ``"square"``: rectangles grown into larger rectangles), from ``world`` when given."""
    if shape not in CLEARANCE_SHAPES:
        raise SettingsError(f"unknown clearance shape {shape!r}; choose one of {', '.join(CLEARANCE_SHAPES)}")
    if world is not None:
        same = world.scenario.obstacles is scenario.obstacles or world.scenario.obstacles == scenario.obstacles
        if world.scenario.domain != scenario.domain or not same:
            raise SettingsError("the prepared world was made from another scenario's domain or obstacles")
        return world.checker(clearance, shape)
    return CollisionChecker(scenario, clearance=clearance, clearance_shape=shape)


def _check_endpoints(scenario: Scenario, checker: CollisionChecker, clearance: float) -> None:
    if scenario.start == scenario.goal:
        raise ScenarioError(f"start and goal are the same point {list(scenario.start)}: nothing to plan")
    for label, p, err in (
        ("start", scenario.start, StartInCollision),
        ("goal", scenario.goal, GoalInCollision),
    ):
        point = np.asarray([p], dtype=float)
        if not checker.points_valid(point)[0]:
            near = checker.nearest_obstacles(p, clearance * (1 + 1e-12) + 1e-300)
            what = ", ".join(
                "the domain's border" if i < 0 else f"obstacle {i} ({scenario.obstacles[i].kind})"
                for i in near[:3]
            ) or "an obstacle"
            raise err(f"{label} {list(p)} is within the clearance {clearance} of {what}")
        # On the border itself a curve cannot be proven to stay inside
        # (it may leave tangentially): the ends must lie strictly inside.
        if checker.clearance_of_points(point)[0] <= checker.clearance:
            where = "on the domain's border" if clearance == 0 else f"exactly {clearance} from the border"
            raise err(f"{label} {list(p)} lies {where}; move it strictly inside")


@dataclass(frozen=True)
class _Stages:
    diluted: FloatArray
    knots: FloatArray
    spline: PathSpline
    certificate: Certificate
    optimization: OptimizeResult
    timings: dict[str, float]
    curvature: CurvatureCertificate | None = None


def _paper_stages(
    scenario: Scenario, checker: CollisionChecker, rrt: RRTStarResult, cfg: PaperSettings,
    rng: np.random.Generator,
) -> _Stages:
    from .methods.paper.dilution import dilute  # the paper's method's own stages, imported when it runs
    from .methods.paper.vct_pso import vct_pso

    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    width, _ = scenario.extent
    delta = 0.05 * width if cfg.corner_delta is None else cfg.corner_delta
    diluted = dilute(rrt.path, checker.corners(), delta=delta, order=cfg.dilution_order)
    timings["dilution"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    objective = CrObjective(
        diluted,
        rrt.length,
        checker,
        n_samples=cfg.n_samples,
        delta_domain=cfg.delta_domain,
        delta_obstacle=cfg.delta_obstacle,
    )
    if objective.dimension:
        opt = vct_pso(
            objective,
            shift_bounds(objective.n_free, scenario.extent, fraction=cfg.shift_fraction),
            n_particles=cfg.n_particles,
            n_iter=cfg.n_iter,
            w=cfg.w,
            c1=cfg.c1,
            c2=cfg.c2,
            rc=cfg.rc,
            rng=rng,
        )
        knots = objective.knots(opt.x[None])[0]
    else:
        cr0 = float(objective(np.zeros((1, 0)))[0])
        opt = OptimizeResult(np.zeros(0), cr0, 0, 1, np.full(cfg.n_iter, cr0))
        knots = diluted.copy()
    timings["optimize"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    spline = PathSpline(knots)
    cert = certify(spline, checker)
    timings["verify"] = time.perf_counter() - t0
    return _Stages(diluted, knots, spline, cert, opt, timings)


def _certified_front_end(
    scenario: Scenario, checker: CollisionChecker, cfg: CertifiedSettings, rng: np.random.Generator,
    timings: dict[str, float],
) -> tuple[FrontEnd, RRTStarResult | None]:
    diag = scenario.diagonal
    t0 = time.perf_counter()
    if cfg.planner == "visibility":
        radius = max(cfg.min_turn_radius * diag, cfg.turn_radius or 0.0)
        fe = visibility_front_end(checker, scenario.start, scenario.goal, margin=cfg.margin * diag, turn_radius=radius)
        timings["front_end"] = time.perf_counter() - t0
        return fe, None
    rrt: RRTStarResult | None = None
    if cfg.planner == "rrt_star":
        rrt = _rrt_with_retries(scenario, checker, cfg, rng)
        timings["rrt"] = time.perf_counter() - t0
        path, info = rrt.path, {"iterations": rrt.n_iter, "nodes": rrt.n_nodes}
    else:  # any planner of the registry (splinepath.planners.PLANNERS)
        from .planners import PlannerStatus, get_planner

        budget: float | None = cfg.planner_budget
        if budget is not None and float(budget).is_integer() and not cfg.planner.startswith("ompl_"):
            budget = int(budget)  # an iteration or sample count (OMPL's is seconds)
        res = get_planner(cfg.planner)(checker, scenario.start, scenario.goal, rng=rng, budget=budget)
        timings["planner"] = time.perf_counter() - t0
        if res.status is PlannerStatus.NO_PATH:
            raise NoPathExists(f"planner {cfg.planner} proved there is no path: {res.reason}")
        if res.status is not PlannerStatus.FOUND:
            raise NoPathFound(f"planner {cfg.planner} gave no path ({res.status.value}): {res.reason}")
        path, info = res.path, {"iterations": res.iterations, "status": res.status.value}
    from .methods.certified.shortening import shortcut, taut_path  # a polyline front-end's, not the exact one's

    t1 = time.perf_counter()
    short = shortcut(path, checker)
    taut = taut_path(short, checker, tube=cfg.tube * diag, margin=cfg.margin * diag)
    timings["shortening"] = time.perf_counter() - t1
    timings["front_end"] = time.perf_counter() - t0
    return polyline_front_end(cfg.planner, path, taut, cfg.margin * diag, timings["front_end"], info), rrt


def _certified_stages(
    scenario: Scenario, checker: CollisionChecker, fe: FrontEnd, cfg: CertifiedSettings,
    timings: dict[str, float],
) -> _Stages:
    diag = scenario.diagonal
    t0 = time.perf_counter()
    radius = cfg.min_turn_radius * diag
    aim = 1.05
    curvature: CurvatureCertificate | None = None
    # With a turning radius to prove, the fit aims a little above it, and higher while the
    # proof fails on a curve that keeps the clearance (three tries).
    for _ in range(3 if cfg.turn_radius is not None else 1):
        fit_radius = radius if cfg.turn_radius is None else max(radius, aim * cfg.turn_radius)
        sm = _fit_objective(fe, checker, cfg, fit_radius, timings)
        if cfg.turn_radius is None:
            break
        t1 = time.perf_counter()
        curvature = certify_curvature(sm.spline, cfg.turn_radius)
        timings["verify_curvature"] = timings.get("verify_curvature", 0.0) + time.perf_counter() - t1
        if curvature.met or not sm.certificate.collision_free:
            break
        aim *= 1.2
    timings["optimize"] = (
        time.perf_counter() - t0 - timings.get("verify", 0.0) - timings.get("verify_curvature", 0.0)
    )
    knots = np.asarray(sm.spline.knots)
    opt = OptimizeResult(
        x=knots[1:-1].ravel(),
        fun=float(sm.history[-1]) / fe.length,
        nit=sm.n_rounds,
        nfev=sm.nfev,
        history=sm.history / fe.length,
        success=sm.certificate.collision_free,
        message=f"certificate: {sm.certificate.status.value}, margin {sm.margin:.3g} m",
    )
    return _Stages(fe.seed, knots, sm.spline, sm.certificate, opt, timings, curvature)


def _start_margin(cfg: CertifiedSettings, diag: float, clearance: float) -> float:
    """The rounded start's margin, metres (see :class:`CertifiedSettings`' ``start_margin``)."""
    if cfg.start_margin is not None:
        return cfg.start_margin * diag
    if clearance > 0.0:
        return min(cfg.margin * diag, START_MARGIN_OF_CLEARANCE * clearance)
    return cfg.margin * diag


def _fit_objective(
    fe: FrontEnd, checker: CollisionChecker, cfg: CertifiedSettings, fit_radius: float,
    timings: dict[str, float],
) -> SmoothingResult:
    """The certified fit of ``cfg.objective``.

    The energy surrogate saturates in a tight turn (once the robot nearly stops
    there, widening it a little saves almost nothing), so from the shortest
    curve's tight corners its gradient would only tighten them further. The
    ``"energy"`` and ``"weighted"`` objectives therefore start from the time
    objective's curve (wider turns) and minimize their own objective from
    there; of the two curves the one with the lower objective that keeps the
    clearance is returned (its certificate as it is).
    """
    diag = checker.diagonal
    limits = None if cfg.objective == "length" else (
        float(cfg.v_max or 0.0), float(cfg.a_lat_max or 0.0), float(cfg.omega_max or 0.0))
    energy = energy_term(cfg, diag)
    if energy is not None and energy.weight == 0.0:  # weighted with lambda = 0: the time objective
        energy = None

    def fit(time_limits: tuple[float, float, float] | None, term: EnergyTerm | None,
            seed_knots: FloatArray | None = None) -> SmoothingResult:
        return smooth_certified(
            fe.seed,
            checker,
            spacing=cfg.knot_spacing * diag,
            corner_offset=cfg.corner_offset * diag,
            margin=cfg.margin * diag,
            per_piece=cfg.samples_per_piece,
            max_retries=cfg.max_retries,
            min_turn_radius=fit_radius,
            timings=timings,
            start_tangent=None if cfg.start_yaw is None else heading_tangent(cfg.start_yaw),
            end_tangent=None if cfg.goal_yaw is None else heading_tangent(cfg.goal_yaw),
            time_limits=time_limits,
            energy=term,
            seed_knots=seed_knots,
            tangent=fe.tangent,
            seed_margin=fe.margin,
            start_margin=_start_margin(cfg, diag, checker.clearance),
            curvature_strict=cfg.turn_radius is not None,
        )

    if energy is None:
        return fit(limits, None)
    own_limits = limits if cfg.objective == "weighted" else None
    warm = fit(limits, None)
    polished = fit(own_limits, energy, seed_knots=np.asarray(warm.spline.knots))

    def value(sm: SmoothingResult) -> float:
        return surrogate_value(sm.spline, per_piece=cfg.samples_per_piece, eps_kappa=1e-6 / diag,
                               time_limits=own_limits, energy=energy)

    best = polished
    if warm.certificate.collision_free and (not polished.certificate.collision_free or value(warm) < value(polished)):
        best = warm
    return dataclasses.replace(best, n_rounds=warm.n_rounds + polished.n_rounds, nfev=warm.nfev + polished.nfev,
                               history=np.concatenate([warm.history, polished.history]))


def _rrt_with_retries(
    scenario: Scenario, checker: CollisionChecker, cfg: Settings, rng: np.random.Generator
) -> RRTStarResult:
    """RRT* with the method's budget; the certified method doubles it until a path is found."""
    from .planners import Problem, rrt_star

    problem = Problem.from_scenario(scenario)
    budget = cfg.rrt_iterations
    ceiling = cfg.rrt_max_iterations if isinstance(cfg, CertifiedSettings) else budget
    while True:
        try:
            return rrt_star(problem, checker, max_iter=budget, time_limit=cfg.rrt_time_limit, rng=rng)
        except NoPathFound:
            if budget >= ceiling:
                raise
            budget = min(2 * budget, ceiling)




_BLAS: list[tuple[int, ThreadpoolController]] = []


def _blas_controller() -> ThreadpoolController:
    """threadpoolctl's view of the loaded BLAS libraries, found once (scanning them costs ~1 ms a
    plan) and again whenever modules were imported since (a library may have come with them)."""
    if not _BLAS or _BLAS[0][0] != len(sys.modules):
        _BLAS[:] = [(len(sys.modules), ThreadpoolController())]
    return _BLAS[0][1]


def plan(
    scenario: Scenario,
    *,
    method: str = DEFAULT_METHOD,
    seed: int | None = None,
    clearance: float = 0.0,
    clearance_shape: str = DEFAULT_CLEARANCE_SHAPE,
    world: PreparedWorld | None = None,
    **settings: Any,
) -> PlanResult:
    """Plan a smooth path for ``scenario``.

    Parameters
    ----------
    scenario : Scenario
    method : {"certified", "paper"}
        ``"certified"`` (default): a C2 spline fitted along the exact shortest
        path (or another front-end, the ``planner`` setting), certified
        collision-free on the continuous curve.
        ``"paper"``: the paper's method (RRT*, dilution, VCT-PSO over Cr with
        penalties at the J samples), then the same honest certificate, which
        this method often fails.
    seed : int, optional
        Seeds every random choice; the same seed gives the same plan. A fresh
        seed is drawn (and recorded in the result) when None.
    clearance : float, metres
        Robot radius / safety margin kept from obstacles and the border.
    clearance_shape : {"disc", "square"}
        ``"disc"`` (default): the Euclidean distance to every obstacle and to
        the border stays above ``clearance`` (a disc robot of that radius).
        ``"square"``: every rectangle grown by ``clearance`` into a larger
        rectangle (square corners, as a grid inflation does; circles and
        polygons keep the Euclidean distance) and the domain shrunk by it.
    world : PreparedWorld, optional
        The scenario's obstacles already lowered (:func:`splinepath.prepare`),
        to plan many start/goal pairs on one world without rebuilding it.
    **settings
        Fields of :class:`PaperSettings` or :class:`CertifiedSettings`.

    Returns
    -------
    PlanResult

    Raises
    ------
    StartInCollision, GoalInCollision
        The start or goal is not valid for the clearance.
    NoPathExists
        Proven: the start and the goal lie in different free regions (exit 4).
    NoPathFound
        A sampling front-end (RRT*, ...) found no path within its budget (exit 5).
    InputTypeError, SettingsError, PrecisionError
        An argument of the wrong type or out of its range, or coordinates too
        large for the domain's size (:mod:`splinepath.validation`).
    """
    require_scenario(scenario)
    # A prepared world made from these very obstacles and domain has had them checked by an earlier plan.
    own = world is not None and world.scenario.obstacles is scenario.obstacles and world.scenario.domain == scenario.domain
    scenario, method, seed, clearance, clearance_shape, settings = validate_plan_args(
        scenario, method, seed, clearance, clearance_shape, settings,
        obstacles_checked=own and world is not None and world.precision_checked)
    if own and world is not None:
        world.precision_checked = True
    # The work is many small matrix products, for which BLAS threads only
    # add overhead (5x slower on two cores): run them single-threaded.
    with _blas_controller().limit(limits=1, user_api="blas"):
        return _plan(scenario, method, seed, clearance, clearance_shape, world, settings)


def _plan(
    scenario: Scenario,
    method: str,
    seed: int | None,
    clearance: float,
    clearance_shape: str,
    world: PreparedWorld | None,
    settings: dict[str, Any],
) -> PlanResult:
    cfg = make_settings(method, settings)
    seed = secrets.randbits(32) if seed is None else int(seed)
    rng = np.random.default_rng(seed)
    t_total = time.perf_counter()
    checker = make_checker(scenario, clearance, clearance_shape, world)
    _check_endpoints(scenario, checker, clearance)

    timings: dict[str, float] = {}
    rrt: RRTStarResult | None
    if isinstance(cfg, PaperSettings):
        t0 = time.perf_counter()
        rrt = _rrt_with_retries(scenario, checker, cfg, rng)
        timings["rrt"] = time.perf_counter() - t0
        fe = polyline_front_end("rrt_star", rrt.path, rrt.path, 0.0, timings["rrt"])
        stages = _paper_stages(scenario, checker, rrt, cfg, rng)
    else:
        fe, rrt = _certified_front_end(scenario, checker, cfg, rng, timings)
        stages = _certified_stages(scenario, checker, fe, cfg, timings)
    spline, cert = stages.spline, stages.certificate
    samples = spline.sample(cfg.n_samples)
    # Chords of the dense path stay within a small fraction of the certified
    # clearance of the curve, so that a chord-based check sees what we certified.
    sag = 1e-6 * scenario.diagonal
    if cert.collision_free:
        spare = cert.min_clearance_lower - cert.required_clearance
        sag = max(min(0.05 * spare, sag), 1e-9 * scenario.diagonal)
    dense = spline.dense(max_gap=1e-3 * scenario.diagonal, max_sag=sag)
    if checker.clearance_shape == "disc":
        metrics = path_metrics(spline, checker, min_clearance=cert.min_clearance)
    else:
        # Square clearance: Euclidean clearance to the real obstacles (the
        # certificate bounds the square one), penetration into the grown ones.
        metrics = path_metrics(spline, checker.euclidean(), penetration_checker=checker)
    curvature = stages.curvature
    if cert.collision_free:
        status = PlanStatus.COLLISION_FREE if curvature is None or curvature.met else PlanStatus.CURVATURE_NOT_MET
    elif cert.witness is not None:
        status = PlanStatus.IN_COLLISION
    else:
        status = PlanStatus.UNCERTIFIED
    if isinstance(cfg, PaperSettings):
        cr = float(stages.optimization.fun)
    else:
        # Cr of eq. (8) for the returned curve, penalties included.
        seg = np.diff(samples, axis=0)
        penalty = 0.0
        if not cert.collision_free:  # a certified curve has no sample to penalize
            penalty = float(
                DELTA_DOMAIN * domain_penalty(samples[None], checker)[0]
                + DELTA_OBSTACLE * obstacle_penalty(samples[None], checker)[0]
            )
        cr = (float(np.hypot(seg[:, 0], seg[:, 1]).sum()) + penalty) / fe.length
    timings.update(stages.timings)
    timings["total"] = time.perf_counter() - t_total
    return PlanResult(
        scenario=scenario,
        method=method,
        seed=seed,
        clearance=float(clearance),
        clearance_shape=clearance_shape,
        status=status,
        front_end=fe,
        rrt=rrt,
        diluted_path=stages.diluted,
        knots=stages.knots,
        spline=spline,
        path=samples,
        dense_path=dense,
        cr=cr,
        optimization=stages.optimization,
        certificate=cert,
        metrics=metrics,
        timings_s=timings,
        settings=cfg,
        checker=checker,
        curvature=curvature,
    )
