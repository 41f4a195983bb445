"""The paper's method's stages, in order, each timed.

1. RRT* finds p_RRT* (K points), through the planners' registry;
2. dilution, eq. (4), keeps U of them (:mod:`.dilution`);
3. VCT-PSO (:mod:`.vct_pso`) shifts the U - 2 inner knots to minimize Cr,
   eq. (8), over the spline samples s_j of eq. (5) with the penalties of
   eqs. (6) and (7) (:mod:`.objective`);
4. the continuous spline is certified (or not) by the same certificate as
   every method's (:func:`~splinepath.verify.certificate.certify`), and, with a
   robot's ``min_turn_radius``, its curvature (it is not aimed for: the
   paper's objective knows no turn radius).
"""

from __future__ import annotations

import numpy as np

from ...curves.spline import PathSpline
from ...errors import NoPathFound
from ...planners.base import PlannerStatus
from ...planners.registry import PLANNERS
from ...results import FrontEnd, OptimizeResult
from ...verify.certificate import certify
from ...verify.curvature import certify_curvature
from ..base import MethodInput, MethodOutput, timed
from .dilution import dilute
from .objective import CrObjective, shift_bounds
from .settings import PaperSettings
from .vct_pso import vct_pso


def run(p: MethodInput) -> MethodOutput:
    """The paper's method on ``p`` (see the module's docstring)."""
    cfg: PaperSettings = p.settings
    own = {} if cfg.rrt_time_limit is None else {"time_limit": cfg.rrt_time_limit}
    res, t_rrt = timed(PLANNERS["rrt_star"], p.checker, p.scenario.start, p.scenario.goal, rng=p.rng,
                       budget=cfg.rrt_iterations, **own)
    if res.status is not PlannerStatus.FOUND:
        raise NoPathFound(res.reason)
    rrt = res.record
    fe = FrontEnd("rrt_star", rrt.path, rrt.length, rrt.path, 0.0, {}, t_rrt)
    times = {"rrt": t_rrt}

    width, _ = p.scenario.extent
    delta = 0.05 * width if cfg.corner_delta is None else cfg.corner_delta
    diluted, times["dilution"] = timed(dilute, rrt.path, p.checker.corners(), delta=delta, order=cfg.dilution_order)
    (opt, knots), times["optimize"] = timed(_shift_knots, diluted, rrt.length, p, cfg)
    spline = PathSpline(knots)
    cert, times["verify"] = timed(certify, spline, p.checker)
    curvature = None
    if p.robot.min_turn_radius:
        curvature, times["verify_curvature"] = timed(certify_curvature, spline, p.robot.min_turn_radius)
    return MethodOutput(front_end=fe, rrt=rrt, seed_path=diluted, knots=knots, spline=spline, certificate=cert,
                        optimization=opt, curvature=curvature, cr=float(opt.fun), timings=times)


def _shift_knots(
    diluted: np.ndarray, rrt_length: float, p: MethodInput, cfg: PaperSettings
) -> tuple[OptimizeResult, np.ndarray]:
    """VCT-PSO over the shifts of the inner knots (eq. 8); the best Cr's record and its knots."""
    objective = CrObjective(diluted, rrt_length, p.checker, n_samples=cfg.n_samples,
                            delta_domain=cfg.delta_domain, delta_obstacle=cfg.delta_obstacle)
    if not objective.dimension:
        cr0 = float(objective(np.zeros((1, 0)))[0])
        return OptimizeResult(np.zeros(0), cr0, 0, 1, np.full(cfg.n_iter, cr0)), diluted.copy()
    opt = vct_pso(
        objective,
        shift_bounds(objective.n_free, p.scenario.extent, fraction=cfg.shift_fraction),
        n_particles=cfg.n_particles, n_iter=cfg.n_iter, w=cfg.w, c1=cfg.c1, c2=cfg.c2, rc=cfg.rc, rng=p.rng,
    )
    return opt, objective.knots(opt.x[None])[0]
