"""The certified method for a polygon footprint: a route the body takes, its curve, the swept area proven.

The robot (its ``footprint``, :class:`~splinepath.motion.footprint.Footprint`) drives forward
along the curve, heading its tangent, and turns in place at the start (from ``start_yaw``) and at
the goal (to ``goal_yaw``). Stages:

1. **The discs' bounds.** The exact shortest path of the disc inscribed in the footprint is a
   lower bound on any path of the body (and "no path exists", exit 4, when it has none: proven);
   the disc that covers the footprint (its largest radius) passes wherever any heading would.
2. **The route.** With ``footprint_search="auto"`` (default), where the covering disc passes and
   its exact path is at most :data:`COVER_DETOUR` times the inscribed disc's, the plan is the disc
   method's own (:func:`splinepath.methods.certified.method.run`) for that disc: its curve keeps
   the covering radius, so every heading is clear. Otherwise (and with ``"poses"``) the search over
   poses (:func:`~splinepath.planners.se2.hybrid_astar.pose_search`: x, y and heading, every
   motion checked through the checker), whose C2 curve is kept when it is shorter; it is complete
   at its resolution and says "no path at resolution (dxy, dtheta)" (exit 5) otherwise.
3. **The fit** (:func:`~.footprint_fit.fit_footprint`, ``footprint_fit``, default on): the search's
   curve, and the covering disc's where it is more than :data:`FIT_GAP` over the inscribed disc's
   length, shortened toward the shortest the body allows, its swept area kept off the obstacles;
   certified, never longer than a certified seed (with ``min_turn_radius`` it also brings the
   curvature under ``1 / R``, proven on the whole curve: a spline through the search's arcs
   overshoots it by about a quarter where they meet).
4. **The certificate** of the whole motion, turns included
   (:func:`~splinepath.verify.footprint.certify_footprint`): every point of the footprint keeps
   the robot's ``padding`` from every obstacle and stays in the domain. The plan's
   ``certificate`` is its summary; ``footprint`` (:class:`~splinepath.results.FootprintMotion`)
   holds it whole.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from typing import Any, NamedTuple, NoReturn

import numpy as np

from ...curves.spline import PathSpline
from ...errors import GoalInCollision, NoPathExists, NoPathFound, StartInCollision
from ...planners.base import PlannerStatus
from ...results import FootprintMotion, FrontEnd, OptimizeResult
from ...verify.certificate import Certificate
from ...verify.curvature import certify_curvature
from ...verify.footprint import FootprintCertificate, certify_footprint
from ...motion.footprint import Footprint
from ..._types import FloatArray
from ..base import MethodInput, MethodOutput


class Yaws(NamedTuple):
    """The headings turned from at the start and to at the goal, in place (None: the curve's own)."""

    start_yaw: float | None
    goal_yaw: float | None


#: the covering disc's curve is fitted closer to the body when it is more than this fraction over the
#: inscribed disc's length (a lower bound on the body's)
FIT_GAP = 2e-3

#: the covering disc's route is taken when it is at most this factor longer than the inscribed disc's
COVER_DETOUR = 1.05


def summary(cert: FootprintCertificate) -> Certificate:
    """The swept-area certificate as the plan's :class:`~splinepath.verify.certificate.Certificate`
    (status, bounds; the witness the footprint's point nearest the obstacle, at the pose's parameter)."""
    w = cert.witness
    return Certificate(status=cert.status, required_clearance=cert.required_clearance, min_clearance=cert.min_clearance,
                       min_clearance_lower=cert.min_clearance_lower,
                       witness=None if w is None else (w.s, w.point[0], w.point[1]), n_intervals=cert.n_intervals,
                       tol=cert.tol)


def run_footprint(p: MethodInput, disc_run: Callable[[MethodInput], MethodOutput]) -> MethodOutput:
    """The plan of ``p.robot.footprint`` (see the module's docstring); ``disc_run`` plans for a disc."""
    fp = p.robot.footprint
    assert fp is not None
    cfg = p.settings
    checker = p.checker
    s, g = p.scenario.start, p.scenario.goal
    yaws = Yaws(p.robot.start_yaw, p.robot.goal_yaw)
    turn = p.robot.min_turn_radius or None
    times: dict[str, float] = {}
    from ...planners.exact.visibility import tangent_search

    t0 = time.perf_counter()
    c = checker.clearance
    cover_checker = checker.with_clearance(c + fp.radius)
    ends = np.asarray([s, g], dtype=float)
    cover = tangent_search(cover_checker, s, g) if cover_checker.points_valid(ends).all() else None
    covering = cover.length if cover is not None and cover.status is PlannerStatus.FOUND else math.inf
    inner = checker.with_clearance(c + fp.inscribed_radius)
    inscribed = tangent_search(inner, s, g).length if inner.points_valid(ends).all() else math.nan
    times["front_end_discs"] = time.perf_counter() - t0

    best: tuple[MethodOutput, FootprintCertificate, str] | None = None
    if math.isfinite(covering):
        take = cfg.footprint_search == "auto" and (not math.isfinite(inscribed) or covering <= COVER_DETOUR * inscribed)
        if take:
            best = _covering(p, cover_checker, disc_run, fp, yaws, inscribed)
    search: dict[str, Any] = {}
    if best is None or not best[1].collision_free:
        t0 = time.perf_counter()
        from ...planners.se2.hybrid_astar import pose_search

        found = pose_search(checker, fp, s, g, start_yaw=yaws.start_yaw, goal_yaw=yaws.goal_yaw,
                            resolution=cfg.pose_resolution, heading_bins=cfg.heading_bins,
                            max_expansions=cfg.pose_budget, max_curvature=None if turn is None else 1.0 / turn,
                            turn_in_place=cfg.turn_in_place, rotation_penalty=cfg.rotation_penalty)
        times["front_end"] = time.perf_counter() - t0
        search = {"status": found.status.value, "reason": found.reason, "expansions": found.expansions,
                  "resolution": [float(v) for v in found.resolution], "length": found.length,
                  "time_s": found.time_s}
        if found.found:
            searched = _searched(p, found, fp, yaws, times)
            if best is None or (searched[1].collision_free and (
                    not best[1].collision_free or searched[0].spline.length() < best[0].spline.length())):
                best = searched
        elif best is None and math.isfinite(covering) and cfg.footprint_search == "auto":
            best = _covering(p, cover_checker, disc_run, fp, yaws, inscribed)  # the long way round, rather than none
        elif best is None:
            hint = ("; with turn_in_place='anywhere' (--set turn_in_place=anywhere) the robot may also turn on the "
                    "spot mid-path"
                    if cfg.turn_in_place == "ends" and found.status is PlannerStatus.NO_PATH_AT_RESOLUTION else "")
            _refuse(found.status, found.reason + hint)
    assert best is not None
    out, cert, route = best
    motion = FootprintMotion(footprint=fp, start_yaw=yaws.start_yaw, goal_yaw=yaws.goal_yaw, certificate=cert,
                             route=route, inscribed_length=float(inscribed), covering_length=float(covering),
                             search=search)
    timings = {**times, **out.timings}
    return dataclasses.replace(out, certificate=summary(cert), footprint=motion, timings=timings)


def _refuse(status: PlannerStatus, reason: str) -> NoReturn:
    """The search's failure as the plan's error (exit codes: 1 an end, 4 proven, 5 at resolution or budget)."""
    if status is PlannerStatus.INVALID_START:
        raise StartInCollision(reason)
    if status is PlannerStatus.INVALID_GOAL:
        raise GoalInCollision(reason)
    if status is PlannerStatus.NO_PATH:
        raise NoPathExists(reason)
    raise NoPathFound(reason)


def _covering(p: MethodInput, cover_checker: Any, disc_run: Callable[[MethodInput], MethodOutput], fp: Footprint,
              yaws: Yaws, inscribed: float) -> tuple[MethodOutput, FootprintCertificate, str]:
    """The disc method's plan for the covering disc, and the footprint's certificate of it; fitted
    closer to the body when it is more than :data:`FIT_GAP` over the inscribed disc's length."""
    robot = p.robot.replace(footprint=None, start_yaw=None, goal_yaw=None)  # the turns are in place
    out = disc_run(dataclasses.replace(p, checker=cover_checker, robot=robot))
    assert isinstance(out.spline, PathSpline)  # the disc method's curve is one drive
    if _fits(p) and out.spline.length() > (1.0 + FIT_GAP) * inscribed:
        fitted, cert = _fitted(p, out.front_end, out.seed_path, out.spline, fp, yaws, dict(out.timings))
        return fitted, cert, "covering_disc"
    t0 = time.perf_counter()
    cert = certify_footprint(out.spline, p.checker, fp, start_yaw=yaws.start_yaw, goal_yaw=yaws.goal_yaw)
    return dataclasses.replace(out, timings={**out.timings, "verify_footprint": time.perf_counter() - t0}), cert, \
        "covering_disc"


def _fits(p: MethodInput) -> bool:
    """The curve is shortened for the body (``footprint_fit``; with a turn radius the fit also brings
    the curvature under it, which a spline through the search's arcs overshoots where they meet)."""
    return bool(p.settings.footprint_fit)


def _fitted(p: MethodInput, fe: FrontEnd, seed_path: FloatArray, seed: PathSpline, fp: Footprint, yaws: Yaws,
            timings: dict[str, float]) -> tuple[MethodOutput, FootprintCertificate]:
    """The ``seed`` curve shortened for the body (:func:`~.footprint_fit.fit_footprint`: certified,
    never longer than a certified seed, the seed with its own certificate when nothing fitted does)."""
    from .footprint_fit import fit_footprint

    turn = p.robot.min_turn_radius or None
    fit = fit_footprint(seed, p.checker, fp, start_yaw=yaws.start_yaw, goal_yaw=yaws.goal_yaw, min_turn_radius=turn)
    curvature = None
    if turn is not None:
        t0 = time.perf_counter()
        curvature = certify_curvature(fit.curve, turn)
        timings = {**timings, "verify_curvature": time.perf_counter() - t0}
    knots = np.asarray(fit.curve.knots, dtype=float)
    opt = OptimizeResult(x=knots[1:-1].ravel(), fun=fit.length / fe.length, nit=fit.rounds, nfev=fit.nfev,
                         history=np.array([fit.seed_length, fit.length]) / fe.length,
                         success=fit.certificate.collision_free,
                         message=f"footprint fit: {fit.outcome.value}, swept-area certificate "
                                 f"{fit.certificate.status.value}")
    out = MethodOutput(front_end=fe, rrt=None, seed_path=seed_path, knots=knots, spline=fit.curve,
                       certificate=summary(fit.certificate), optimization=opt, curvature=curvature, cr=None,
                       timings={**timings, "optimize_footprint": fit.fit_s, "verify_footprint": fit.certify_s})
    return out, fit.certificate


def _searched(p: MethodInput, found: Any, fp: Footprint, yaws: Yaws,
              times: dict[str, float]) -> tuple[MethodOutput, FootprintCertificate, str]:
    """The search's curve, fitted (:func:`_fitted`) or certified as it is (and its curvature, with a
    turn radius)."""
    t0 = time.perf_counter()
    curves = found.curves()
    times["optimize"] = time.perf_counter() - t0
    spline = curves[0]
    knots = np.vstack([curves[0].knots] + [c.knots[1:] for c in curves[1:]])
    fe = FrontEnd(planner="pose_search", path=np.asarray(found.path, dtype=float), length=float(found.length),
                  seed=knots, margin=0.0,
                  info={"expansions": int(found.expansions), "resolution": [float(v) for v in found.resolution],
                        "inscribed_length": float(found.inscribed_length), "drives": len(curves)},
                  time_s=float(found.time_s))
    if len(curves) > 1:
        out, cert = _drives(p, fe, curves, fp, yaws, times)
        return out, cert, "pose_search"
    if _fits(p):
        fitted, cert = _fitted(p, fe, knots, spline, fp, yaws, dict(times))
        return fitted, cert, "pose_search"
    t0 = time.perf_counter()
    cert = certify_footprint(spline, p.checker, fp, start_yaw=yaws.start_yaw, goal_yaw=yaws.goal_yaw)
    times["verify_footprint"] = time.perf_counter() - t0
    curvature = None
    turn = p.robot.min_turn_radius or None
    if turn is not None:
        t0 = time.perf_counter()
        curvature = certify_curvature(spline, turn)
        times["verify_curvature"] = time.perf_counter() - t0
    length = float(spline.length())
    opt = OptimizeResult(x=knots[1:-1].ravel(), fun=length / fe.length, nit=0, nfev=0,
                         history=np.array([length / fe.length]), success=cert.collision_free,
                         message=f"swept-area certificate: {cert.status.value}")
    out = MethodOutput(front_end=fe, rrt=None, seed_path=knots, knots=knots, spline=spline, certificate=summary(cert),
                       optimization=opt, curvature=curvature, cr=None, timings=dict(times))
    return out, cert, "pose_search"


@dataclasses.dataclass
class FitTally:
    """The fit's work over several drives: seconds fitting and certifying, rounds, objective evaluations."""

    fit_s: float = 0.0
    certify_s: float = 0.0
    rounds: int = 0
    nfev: int = 0


def fit_or_certify(p: MethodInput, seed: PathSpline, body: Footprint, tally: FitTally, *, start_yaw: float | None,
                   goal_yaw: float | None, **fit: Any) -> tuple[PathSpline, FootprintCertificate]:
    """``seed`` fitted for ``body`` (``footprint_fit``: :func:`~.footprint_fit.fit_footprint`, ``fit`` more
    of its arguments) or certified as it is, with its turns in place; its work added to ``tally``."""
    if p.settings.footprint_fit:
        from .footprint_fit import fit_footprint

        done = fit_footprint(seed, p.checker, body, start_yaw=start_yaw, goal_yaw=goal_yaw, **fit)
        tally.fit_s += done.fit_s
        tally.certify_s += done.certify_s
        tally.rounds += done.rounds
        tally.nfev += done.nfev
        return done.curve, done.certificate
    t0 = time.perf_counter()
    cert = certify_footprint(seed, p.checker, body, start_yaw=start_yaw, goal_yaw=goal_yaw)
    tally.certify_s += time.perf_counter() - t0
    return seed, cert


def _drives(p: MethodInput, fe: FrontEnd, seeds: list[PathSpline], fp: Footprint, yaws: Yaws,
            times: dict[str, float]) -> tuple[MethodOutput, FootprintCertificate]:
    """A route that turns in place mid-path: each drive fitted (or certified as it is) in turn, with the
    turn before it from the heading the last one arrived with; the motion's certificate is theirs
    together (:func:`~splinepath.verify.footprint.joined_certificate`)."""
    from ...curves.stretches import Stretches
    from ...verify.footprint import joined_certificate

    turn = p.robot.min_turn_radius or None
    curves: list[PathSpline] = []
    certs: list[FootprintCertificate] = []
    tally = FitTally()
    before = yaws.start_yaw
    for i, seed in enumerate(seeds):
        goal_yaw = yaws.goal_yaw if i == len(seeds) - 1 else None
        curve, cert = fit_or_certify(p, seed, fp, tally, start_yaw=before, goal_yaw=goal_yaw, min_turn_radius=turn)
        curves.append(curve)
        certs.append(cert)
        before = float(curve.yaw(curve.duration))  # the heading it arrives with, the next turn's start
    motion = Stretches(tuple(curves))
    cert = joined_certificate(certs, motion.offsets, motion.directions)
    curvature = None
    if turn is not None:
        t0 = time.perf_counter()
        curvature = _joined_curvature([certify_curvature(c, turn) for c in curves], motion.offsets)
        times["verify_curvature"] = time.perf_counter() - t0
    length = motion.length()
    seed_length = sum(c.length() for c in seeds)
    opt = OptimizeResult(x=motion.knots[1:-1].ravel(), fun=length / fe.length, nit=tally.rounds, nfev=tally.nfev,
                         history=np.array([seed_length, length]) / fe.length, success=cert.collision_free,
                         message=f"{len(curves)} drives, turning in place between them; swept-area certificate "
                                 f"{cert.status.value}")
    out = MethodOutput(front_end=fe, rrt=None, seed_path=fe.seed, knots=motion.knots, spline=motion,
                       certificate=summary(cert), optimization=opt, curvature=curvature, cr=None,
                       timings={**times, **({"optimize_footprint": tally.fit_s} if _fits(p) else {}),
                                "verify_footprint": tally.certify_s})
    return out, cert


def _joined_curvature(certs: list[Any], offsets: FloatArray) -> Any:
    """One curvature certificate of several drives: met when every drive's is; the largest curvature,
    and its witness at the motion's parameter."""
    import dataclasses as dc

    from ...verify.curvature import CurvatureStatus

    def word(statuses: list[Any]) -> Any:
        return next((s for s in (CurvatureStatus.VIOLATED, CurvatureStatus.UNDECIDED) if s in statuses),
                    CurvatureStatus.MET)

    def moved(w: Any, i: int) -> Any:
        return None if w is None else (float(offsets[i]) + w[0], w[1], w[2])

    worst = max(range(len(certs)), key=lambda i: (not certs[i].met, certs[i].max_curvature))
    rates = [i for i, c in enumerate(certs) if c.rate_witness is not None]
    rate_status = None if certs[0].rate_limit is None else word([c.rate_status for c in certs])
    return dc.replace(certs[worst], status=word([c.status for c in certs]), n_intervals=sum(c.n_intervals for c in certs),
                      witness=moved(certs[worst].witness, worst),
                      max_curvature_rate=max(c.max_curvature_rate for c in certs), rate_status=rate_status,
                      rate_witness=moved(certs[rates[0]].rate_witness, rates[0]) if rates else None)
