"""``plan()``: the stages wired together, a :class:`PlanResult` out.

Stages of the paper's method (``method="paper"``):

1. RRT* finds p_RRT* (K points);
2. dilution, eq. (4), keeps U of them;
3. VCT-PSO shifts the U - 2 inner knots to minimize Cr, eq. (8), over the
   spline samples s_j of eq. (5) with the penalties of eqs. (6) and (7);
4. the continuous spline is certified (or not) by :func:`certify`.
"""

from __future__ import annotations

import dataclasses
import math
import secrets
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .certificate import Certificate, certify
from .collision import CollisionChecker
from .dilution import dilute
from .errors import GoalInCollision, StartInCollision
from .metrics import PathMetrics, path_metrics
from .objective import DELTA_DOMAIN, DELTA_OBSTACLE, CrObjective, shift_bounds
from .optimizers import vct_pso
from .planners import Problem, rrt_star
from .results import OptimizeResult, PlanStatus, RRTStarResult
from .scenario import Scenario
from .spline import PathSpline, polyline_length

FloatArray = NDArray[np.float64]

METHODS = ("paper",)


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


@dataclass(frozen=True)
class PlanResult:
    """Every stage's output of one :func:`plan` run.

    Attributes
    ----------
    scenario : Scenario
    method : str
    seed : int
    clearance : float, metres
    status : PlanStatus
    rrt : RRTStarResult
        ``rrt.path`` is p_RRT*, shape (K, 2).
    diluted_path : ndarray, shape (U, 2)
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
        ``history`` is the best Cr after each iteration.
    certificate : Certificate
    metrics : PathMetrics
    timings_s : dict of str to float, seconds
    settings : PaperSettings
    """

    scenario: Scenario
    method: str
    seed: int
    clearance: float
    status: PlanStatus
    rrt: RRTStarResult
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
    settings: PaperSettings = field(repr=False)

    @property
    def collision_free(self) -> bool:
        """True only when the continuous curve is certified (never from samples alone)."""
        return self.status is PlanStatus.COLLISION_FREE

    @property
    def lengths(self) -> dict[str, float]:
        """Lengths in metres: p_RRT*, diluted path, continuous spline, and the J-sample chord sum."""
        return {
            "rrt": self.rrt.length,
            "diluted": polyline_length(self.diluted_path),
            "spline": self.metrics.length,
            "samples": polyline_length(self.path),
        }


def _settings(overrides: dict[str, Any]) -> PaperSettings:
    names = {f.name for f in dataclasses.fields(PaperSettings)}
    unknown = sorted(set(overrides) - names)
    if unknown:
        raise ValueError(f"unknown setting(s) {', '.join(unknown)}; known: {', '.join(sorted(names))}")
    return PaperSettings(**overrides)


def _check_endpoints(scenario: Scenario, checker: CollisionChecker) -> None:
    for label, p, err in (
        ("start", scenario.start, StartInCollision),
        ("goal", scenario.goal, GoalInCollision),
    ):
        if not checker.points_valid(np.asarray([p]))[0]:
            raise err(
                f"{label} {list(p)} is within the clearance {checker.clearance} of an obstacle "
                "or of the domain's border"
            )


def dense_sample_count(length: float, diagonal: float) -> int:
    """Dense samples for a curve: at least 2000, and a gap of at most 0.1 % of the diagonal."""
    return max(2000, math.ceil(length / (1e-3 * diagonal)) + 1)


def plan(
    scenario: Scenario,
    *,
    method: str = "paper",
    seed: int | None = None,
    clearance: float = 0.0,
    **settings: Any,
) -> PlanResult:
    """Plan a smooth path for ``scenario``.

    Parameters
    ----------
    scenario : Scenario
    method : {"paper"}
        ``"paper"``: the paper's method (RRT*, dilution, VCT-PSO over Cr with
        penalties at the J samples), then an honest continuous certificate.
    seed : int, optional
        Seeds every random choice; the same seed gives the same plan. A fresh
        seed is drawn (and recorded in the result) when None.
    clearance : float, metres
        Robot radius / safety margin kept from obstacles and the border.
    **settings
        Fields of :class:`PaperSettings`.

    Returns
    -------
    PlanResult

    Raises
    ------
    StartInCollision, GoalInCollision
        The start or goal is not valid for the clearance.
    NoPathFound
        RRT* found no path within its budget.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    cfg = _settings(settings)
    seed = secrets.randbits(32) if seed is None else int(seed)
    rng = np.random.default_rng(seed)
    t_total = time.perf_counter()
    checker = CollisionChecker(scenario, clearance=clearance)
    _check_endpoints(scenario, checker)
    timings: dict[str, float] = {}

    t0 = time.perf_counter()
    rrt = rrt_star(
        Problem.from_scenario(scenario),
        checker,
        max_iter=cfg.rrt_iterations,
        time_limit=cfg.rrt_time_limit,
        rng=rng,
    )
    timings["rrt"] = time.perf_counter() - t0

    t0 = time.perf_counter()
    width, height = scenario.extent
    delta = 0.05 * width if cfg.corner_delta is None else cfg.corner_delta
    diluted = dilute(rrt.path, scenario.corners, delta=delta, order=cfg.dilution_order)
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

    samples = spline.sample(cfg.n_samples)
    length = spline.length()
    dense = spline.sample(dense_sample_count(length, scenario.diagonal))
    metrics = path_metrics(spline, checker, min_clearance=cert.min_clearance)
    if cert.collision_free:
        status = PlanStatus.COLLISION_FREE
    elif cert.witness is not None:
        status = PlanStatus.IN_COLLISION
    else:
        status = PlanStatus.UNCERTIFIED
    timings["total"] = time.perf_counter() - t_total
    return PlanResult(
        scenario=scenario,
        method=method,
        seed=seed,
        clearance=float(clearance),
        status=status,
        rrt=rrt,
        diluted_path=diluted,
        knots=knots,
        spline=spline,
        path=samples,
        dense_path=dense,
        cr=float(opt.fun),
        optimization=opt,
        certificate=cert,
        metrics=metrics,
        timings_s=timings,
        settings=cfg,
    )
