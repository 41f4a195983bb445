"""The certified method's stages, in order: front-end, fit (with its curvature proof), each timed.

1. the front-end (:mod:`.front_end`): any registered planner's path; by
   default the exact shortest path keeping the clearance, or a proof that
   none exists (:class:`~splinepath.errors.NoPathExists`);
2. the fit (:mod:`.fit`): with an exact path, the C2 spline through it a
   margin off the obstacles, its bends rounded at the turn radius
   (:mod:`.rounding`), when the certificate accepts it; otherwise (and for
   the other front-ends) the knots of a C2 spline seeded from the
   front-end's polyline are fitted by L-BFGS under the objective
   (:mod:`.objectives`) and a clearance penalty, and the fit retries with
   denser samples and a wider margin until the certificate holds;
3. with a robot's ``min_turn_radius``, the curvature certificate
   (:mod:`splinepath.verify.curvature`); the fit aims 5 % above the radius,
   and higher while the proof fails on a curve that keeps the clearance.

A car (``model: car``) is planned by :mod:`.car_plan`; a robot with a polygon ``footprint`` by
:mod:`.footprint_plan`: the
covering disc's plan (this one's) or the search over poses, and the
swept-area certificate.

A query asked again of a checker whose front-end answer is the same gets
its kept curve once the certificate proves it in the world as it now is
(:data:`KEPT_FITS`): a robot replanning on a map that changed away from
its path.

With a preferred clearance (``prefer_clearance``) the fit is the preference's
(:mod:`.prefer`): the route keeping it, found by the same front-end at that
clearance, and the fit of its objective within the length budget. Its curve
is not kept (the route keeping it may change with the world). With a
costmap's cost (``cost_weight``) the fit is the cost's (:mod:`.cost`): the
plain plan, then the fit of the cost's objective from the shortest path,
within the same budget; its curve is not kept either.
"""

from __future__ import annotations

import dataclasses
import math
import time
import weakref
from collections import OrderedDict
from collections.abc import Hashable

import numpy as np

from ...curves.cubic import heading_tangent
from ...motion.robot import RobotModel
from ...results import FrontEnd, OptimizeResult
from ...verify.curvature import CurvatureCertificate, certify_curvature
from ...world.collision import CHANGE_HOOKS, ChangesSince, CollisionChecker, WorldChange
from ..base import MethodInput, MethodOutput, timed
from .fit import FitSpec, smooth_certified
from .front_end import find_front_end
from .objectives import EnergyTerm, energy_term, surrogate_value
from .cost import CostPlan, costs_field
from .prefer import Preference
from .rounding import SmoothingResult, certify_timed
from .settings import CertifiedSettings
from ..._types import FloatArray


#: the fit aims this factor above a turn radius it must prove, then 1.2 times higher per failed proof
TURN_AIM = 1.05
#: fits at most, while the curvature proof fails on a curve that keeps the clearance
TURN_TRIES = 3


def run(p: MethodInput) -> MethodOutput:
    """The certified method on ``p`` (see the module's docstring); a polygon footprint's plan is
    :mod:`.footprint_plan`'s."""
    if p.robot.is_car:
        from .car_plan import run_car

        return run_car(p)
    if p.robot.footprint is not None:
        from .footprint_plan import run_footprint

        return run_footprint(p, run)
    cfg: CertifiedSettings = p.settings
    diag = p.scenario.diagonal
    regular = cfg.fit_turn_radius * diag
    turn = p.robot.min_turn_radius or None
    fe, rrt, times = find_front_end(
        p.checker, p.scenario.start, p.scenario.goal, planner=cfg.planner, budget=cfg.budget_plan(cfg.planner),
        rng=p.rng, margin=cfg.margin * diag, tube=cfg.tube * diag, turn_radius=max(regular, turn or 0.0))
    pref = None
    if cfg.prefer_clearance is not None:
        pref = Preference(fe, p.checker, cfg, p.scenario.start, p.scenario.goal)
        times["front_end_prefer"] = pref.time_s
    costing = None
    if cfg.cost_weight is not None:
        costing = CostPlan(fe, p.checker, cfg, costs_field(p.scenario), p.scenario.start, p.scenario.goal)
    t0 = time.perf_counter()
    aim = TURN_AIM
    curvature: CurvatureCertificate | None = None
    verify = verify_curvature = 0.0
    key = None if pref is not None or costing is not None else _fit_key(fe, cfg, p.robot)
    kept = _kept_fit(p.checker, key)
    route = ""
    for _ in range(0 if kept is not None else TURN_TRIES if turn is not None else 1):
        fit_radius = regular if turn is None else max(regular, aim * turn)
        strict = turn is not None
        soft = pref if pref is not None else costing
        if soft is None:
            sm = fit_objective(fe, p.checker, cfg, p.robot, fit_radius, turn_strict=strict)
        else:
            def fit_along(front: FrontEnd, checker: CollisionChecker) -> SmoothingResult:
                return fit_objective(front, checker, cfg, p.robot, fit_radius, turn_strict=strict)

            sm, route = soft.fit(fit_spec(fe, p.checker, cfg, p.robot, fit_radius, turn_strict=strict), fit_along)
        verify += sm.verify_s
        if turn is None:
            break
        curvature, dt = timed(certify_curvature, sm.spline, turn)
        verify_curvature += dt
        if curvature.met or not sm.certificate.collision_free:
            break
        aim *= 1.2
    if kept is not None:
        sm, curvature = kept
        verify = sm.verify_s
    else:
        _keep_fit(p.checker, key, sm, curvature)
    times.update(optimize=time.perf_counter() - t0 - verify - verify_curvature, verify=verify)
    cost = None if costing is None else costing.record(sm, route)
    if costing is not None:
        times["cost_integral"] = costing.time_s
    if turn is not None:
        times["verify_curvature"] = verify_curvature
    knots = np.asarray(sm.spline.knots)
    opt = OptimizeResult(
        x=knots[1:-1].ravel(),
        fun=float(sm.history[-1]) / fe.length,
        nit=sm.n_rounds,
        nfev=sm.nfev,
        history=sm.history / fe.length,
        success=sm.certificate.collision_free,
        message=f"certificate: {sm.certificate.status.value}, margin {sm.margin:.3g} m"
                + (", the curve kept from an earlier query" if kept is not None else ""),
    )
    return MethodOutput(front_end=fe, rrt=rrt, seed_path=fe.seed, knots=knots, spline=sm.spline,
                        certificate=sm.certificate, optimization=opt, curvature=curvature, cr=None, timings=times,
                        preference=None if pref is None else pref.record(sm, route), cost=cost)


def fit_spec(
    fe: FrontEnd, checker: CollisionChecker, cfg: CertifiedSettings, robot: RobotModel, fit_radius: float, *,
    turn_strict: bool = False,
) -> FitSpec:
    """The fit's problem for ``fe``'s path in ``checker`` (see :func:`fit_objective`), in metres."""
    diag = checker.diagonal
    start_yaw, goal_yaw = robot.start_yaw, robot.goal_yaw
    return FitSpec(
        spacing=cfg.knot_spacing * diag, corner_offset=cfg.corner_offset * diag, margin=cfg.margin * diag,
        per_piece=cfg.samples_per_piece, max_retries=cfg.max_retries, min_turn_radius=fit_radius,
        start_tangent=None if start_yaw is None else heading_tangent(start_yaw),
        end_tangent=None if goal_yaw is None else heading_tangent(goal_yaw),
        seed_margin=fe.margin, start_margin=cfg.start_margin_for(diag, checker.clearance), curvature_strict=turn_strict,
    )


#: the fits each checker keeps (the most recent queries'): a query asked again, whose front-end
#: answer is the same (the exact search's kept answer, after a change that leaves it shortest),
#: gets its curve again once the certificate proves it in the world as it now is
KEPT_FITS = 8
_FITS: weakref.WeakKeyDictionary[CollisionChecker, OrderedDict[Hashable, tuple[int, SmoothingResult,
                                                                         CurvatureCertificate | None]]] = (
    weakref.WeakKeyDictionary()
)
#: per checker, the changes on record: (the version after it, the change)
_CHANGES: weakref.WeakKeyDictionary[CollisionChecker, list[tuple[int, WorldChange]]] = weakref.WeakKeyDictionary()
#: changes each checker keeps the record of (a kept fit older than them is certified again)
KEPT_CHANGES = 32


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    if _FITS.get(checker):
        record = _CHANGES.setdefault(checker, [])
        record.append((checker.prepared.version, change))
        del record[:-KEPT_CHANGES]


CHANGE_HOOKS.append(_world_changed)


def _only_far_additions(checker: CollisionChecker, since: int, sm: SmoothingResult) -> bool:
    """Have the changes since version ``since``, taken together, only added obstacles whose boxes
    keep farther from the curve than its certified minimum clearance (so its certificate holds as
    it is: no distance to the curve went below that minimum, no obstacle of its world was removed;
    one added since and removed again counts for nothing)? Each curve interval's proven box
    (:meth:`~splinepath.curves.spline.PathSpline.boxes`) against each added box."""
    record = [c for c in _CHANGES.get(checker, []) if c[0] > since]
    if not record or record[0][0] != since + 1:
        return False  # a change not on record
    changes = ChangesSince()
    for _, change in record:
        changes.fold(change)
    if changes.removed:
        return False  # an obstacle of the curve's world removed or moved: certified again
    if not changes.added:
        return True
    added = changes.added_boxes()
    spline = sm.spline
    t = np.asarray(spline.breakpoints, dtype=float)
    u = np.linspace(0.0, 1.0, 5)
    knots = (t[:-1, None] + np.diff(t)[:, None] * u[None, :]).ravel()
    lo, hi = knots.reshape(-1, 5)[:, :-1].ravel(), knots.reshape(-1, 5)[:, 1:].ravel()
    boxes = spline.boxes(lo, hi)  # (N, 4), each holding the curve on its interval
    gap_x = np.maximum(np.maximum(added[None, :, 0] - boxes[:, None, 2], boxes[:, None, 0] - added[None, :, 2]), 0.0)
    gap_y = np.maximum(np.maximum(added[None, :, 1] - boxes[:, None, 3], boxes[:, None, 1] - added[None, :, 3]), 0.0)
    reach = sm.certificate.min_clearance * (math.sqrt(2.0) if checker.clearance_shape == "square" else 1.0)
    return bool((np.hypot(gap_x, gap_y) > reach * (1.0 + 1e-9) + 1e-12 * checker.diagonal).all())


def forget_fits(checker: CollisionChecker) -> None:
    """Drop ``checker``'s kept fits: its next plans fit their curves again."""
    _FITS.pop(checker, None)


def _fit_key(fe: FrontEnd, cfg: CertifiedSettings, robot: RobotModel) -> Hashable | None:
    """What a fit depends on besides the world: the front-end's path (its seed polyline and length),
    the settings and the robot; None when they do not hash (the fit is then not kept)."""
    key = (cfg, robot, float(fe.length), np.ascontiguousarray(fe.seed, dtype=float).tobytes())
    try:
        hash(key)
    except TypeError:
        return None
    return key


def _kept_fit(checker: CollisionChecker, key: Hashable | None) -> tuple[SmoothingResult, CurvatureCertificate | None] | None:
    """The kept fit of ``key``: as it was when the world is unchanged since, else certified again
    (None when it no longer certifies, or none is kept)."""
    kept = _FITS.get(checker)
    entry = kept.get(key) if kept is not None and key is not None else None
    if entry is None:
        return None
    version, sm, curvature = entry
    if version == checker.prepared.version or _only_far_additions(checker, version, sm):
        return dataclasses.replace(sm, n_rounds=0, nfev=0, verify_s=0.0), curvature
    cert, dt = certify_timed(sm.spline, checker, initial_splits=2)  # as the rounded start's (dense knots)
    if cert.status is not sm.certificate.status:
        return None
    sm = dataclasses.replace(sm, certificate=cert, n_rounds=0, nfev=0, verify_s=dt)
    _keep_fit(checker, key, sm, curvature)
    return sm, curvature


def _keep_fit(checker: CollisionChecker, key: Hashable | None, sm: SmoothingResult,
              curvature: CurvatureCertificate | None) -> None:
    if key is None or not sm.certificate.collision_free:
        return
    kept = _FITS.setdefault(checker, OrderedDict())
    kept[key] = (checker.prepared.version, sm, curvature)
    kept.move_to_end(key)
    while len(kept) > KEPT_FITS:
        kept.popitem(last=False)


def fit_objective(
    fe: FrontEnd, checker: CollisionChecker, cfg: CertifiedSettings, robot: RobotModel, fit_radius: float, *,
    turn_strict: bool = False,
) -> SmoothingResult:
    """The certified fit of ``cfg.objective`` along the front-end's path, for ``robot`` (its limits,
    drive and end headings), its curvature penalized above ``1 / fit_radius``.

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
        float(robot.v_max or 0.0), float(robot.a_lat_max or 0.0), float(robot.omega_max or 0.0))
    energy = energy_term(cfg.objective, cfg.energy_weight, robot, diag)
    if energy is not None and energy.weight == 0.0:  # weighted with lambda = 0: the time objective
        energy = None
    spec = fit_spec(fe, checker, cfg, robot, fit_radius, turn_strict=turn_strict)

    def fit(time_limits: tuple[float, float, float] | None, term: EnergyTerm | None,
            seed_knots: FloatArray | None = None) -> SmoothingResult:
        return smooth_certified(fe.seed, checker, spec, tangent=fe.tangent, seed_knots=seed_knots,
                                time_limits=time_limits, energy=term)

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
                               history=np.concatenate([warm.history, polished.history]),
                               verify_s=warm.verify_s + polished.verify_s)
