"""The certified method for a car (``model: car``): forward and reverse stretches joined at cusps.

A car cannot turn in place. It reaches its goal pose by driving forward and (with ``reverse``) in
reverse, its path's curvature at most ``1 / min_turn_radius``; where it changes direction (a cusp)
it stops, and its heading goes on: the two stretches meet with the same tangent line and opposite
directions. Stages:

1. **The search** (:func:`~splinepath.planners.se2.car_search.car_search`): hybrid A* over (x, y,
   heading, direction) for the footprint, Reeds–Shepp (Dubins) shots to the goal pose, every motion
   proven clear through the checker; "no path exists" (exit 4) only by the inscribed disc's exact
   proof, otherwise "no path at resolution" (exit 5).
   The search turns no tighter than ``R (1 + slack)`` (:data:`SEARCH_SLACK`, widened until every
   stretch fits): its stretches are shortest between their end poses at that radius, so a curve
   under ``1 / R`` joins them.
2. **The stretches**: each a C2 cubic spline through its poses, its end tangents clamped to the
   search's headings there (so that at a cusp both sides share the tangent line), fitted
   (:func:`~.footprint_fit.fit_footprint` with ``min_turn_radius``; in reverse with the footprint
   turned by pi, the drive's own frame): a spline through the search's arcs overshoots their
   curvature where they meet, and the fit brings it under ``1 / R`` while keeping the swept area
   off the obstacles.
3. **The certificates**, per stretch: the swept area
   (:func:`~splinepath.verify.footprint.certify_stretches`) and the curvature
   (:func:`~splinepath.verify.curvature.certify_curvature`); the plan's are theirs together.

The motion is a :class:`~splinepath.curves.stretches.Stretches` with the stretches' directions; the
trajectory stops at every cusp.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from ...curves.cubic import heading_tangent
from ...curves.spline import PathSpline
from ...curves.stretches import Stretches
from ...errors import SettingsError
from ...results import FootprintMotion, FrontEnd, OptimizeResult
from ...verify.curvature import certify_curvature
from ...verify.footprint import FootprintCertificate, drive_footprint, joined_certificate
from ..base import MethodInput, MethodOutput
from .footprint_plan import FitTally, _joined_curvature, _refuse, fit_or_certify, summary

#: a stretch's spline passes through every this many of its search poses (its ends always)
KNOT_EVERY = 4
#: the search turns no tighter than R times 1 + each of these in turn, until every stretch fits under
#: R: a stretch of the search's at R itself is the shortest between its end poses, so no curve
#: under a smaller curvature may join them (the fit needs the slack; the least that fits is kept)
SEARCH_SLACK = (0.005, 0.01, 0.02, 0.05, 0.1)
#: the fit's knots along a stretch, at most this many turn radii apart
KNOT_SPACING = 1.0 / 16.0
#: the fit's penalty weights (see :func:`~.footprint_fit.fit_footprint`): the last one makes the
#: curvature's hinge hard against the length
FIT_MU = (1e2, 1e4, 1e6)
#: the fit's curvature aim below 1 / R
FIT_TURN_MARGIN = 0.01


def run_car(p: MethodInput) -> MethodOutput:
    """The plan of a car (see the module's docstring)."""
    robot, cfg = p.robot, p.settings
    fp = robot.footprint
    assert fp is not None and robot.min_turn_radius and robot.start_yaw is not None and robot.goal_yaw is not None
    if cfg.turn_in_place != "ends":
        raise SettingsError("a car does not turn in place: turn_in_place is a differential drive's setting")
    radius = float(robot.min_turn_radius)
    s, g = p.scenario.start, p.scenario.goal
    times: dict[str, float] = {}
    from ...planners.se2.car_search import car_search

    from ...planners.se2.reeds_shepp import dubins_lengths, reeds_shepp_lengths

    ends = np.array([[s[0], s[1], robot.start_yaw]]), np.array([[g[0], g[1], robot.goal_yaw]])
    forward_only = robot.reverse is False
    bound = float((dubins_lengths if forward_only else reeds_shepp_lengths)(*ends, radius)[0])
    times["front_end"] = 0.0
    tally = FitTally()  # the fit's work, every search's stretches
    for slack in SEARCH_SLACK:  # the search a little wider than R, so that its stretches fit under R
        t0 = time.perf_counter()
        found = car_search(p.checker, fp, tuple(ends[0][0]), tuple(ends[1][0]), min_turn_radius=radius * (1.0 + slack),
                           reverse=not forward_only,
                           reverse_penalty=1.0 if robot.reverse_penalty is None else float(robot.reverse_penalty),
                           cusp_penalty=float(robot.cusp_penalty or 0.0), resolution=cfg.pose_resolution,
                           heading_bins=cfg.heading_bins, max_expansions=cfg.pose_budget)
        times["front_end"] += time.perf_counter() - t0
        if not found.found:
            _refuse(found.status, found.reason)
        curves, certs, turning = _stretches(p, found.stretches, fp, radius, tally)
        motion = Stretches(tuple(curves), tuple(int(d) for _, d in found.stretches))
        cert = joined_certificate(certs, motion.offsets, motion.directions)
        curvature = _joined_curvature(turning, motion.offsets)
        if cert.collision_free and curvature.met:
            break
    record: dict[str, Any] = {"status": found.status.value, "reason": found.reason, "expansions": found.expansions,
                              "resolution": [float(v) for v in found.resolution], "length": found.length,
                              "cost": found.cost, "search_turn_radius": radius * (1.0 + slack),
                              "free_length": bound, "time_s": found.time_s, "cusps": [float(v) for v in found.cusps]}
    seed = np.vstack([found.stretches[0][0][:, :2]] + [q[1:, :2] for q, _ in found.stretches[1:]])
    fe = FrontEnd(planner="car_search", path=np.asarray(found.path, dtype=float), length=float(found.length),
                  seed=seed, margin=0.0,
                  info={"expansions": int(found.expansions), "resolution": [float(v) for v in found.resolution],
                        "free_length": bound,
                        "inscribed_length": float(found.inscribed_length) if math.isfinite(found.inscribed_length) else None,
                        "cost": float(found.cost), "stretches": len(curves),
                        "search_turn_radius": radius * (1.0 + slack)},
                  time_s=float(found.time_s))
    length = motion.length()
    opt = OptimizeResult(x=motion.knots[1:-1].ravel(), fun=length / fe.length, nit=tally.rounds, nfev=tally.nfev,
                         history=np.array([fe.length, length]) / fe.length, success=cert.collision_free,
                         message=f"{len(curves)} stretches, {len(found.cusps)} cusps; swept area {cert.status.value}, "
                                 f"curvature {curvature.status.value}")
    foot = FootprintMotion(footprint=fp, start_yaw=robot.start_yaw, goal_yaw=robot.goal_yaw, certificate=cert,
                           route="car_search", inscribed_length=float(found.inscribed_length),
                           covering_length=math.nan, search=record)
    return MethodOutput(front_end=fe, rrt=None, seed_path=seed, knots=motion.knots, spline=motion,
                        certificate=summary(cert), optimization=opt, curvature=curvature, cr=None,
                        timings={**times, "optimize_footprint": tally.fit_s,
                                                "verify_footprint": tally.certify_s}, footprint=foot)


def _stretches(p: MethodInput, stretches: Any, fp: Any, radius: float,
               tally: FitTally) -> tuple[list[PathSpline], list[FootprintCertificate], list[Any]]:
    """Each stretch's curve (fitted when ``footprint_fit``; the fit's work into ``tally``), its
    swept-area and its curvature certificates."""
    rate = p.robot.max_curvature_rate
    curves: list[PathSpline] = []
    certs: list[FootprintCertificate] = []
    turning: list[Any] = []
    for poses, direction in stretches:
        frame = 0.0 if direction > 0 else math.pi  # the robot heads the tangent turned by this
        a, b = float(poses[0, 2]) - frame, float(poses[-1, 2]) - frame  # the tangent's headings at the ends
        pts = np.asarray(poses[:, :2], dtype=float)
        keep = np.concatenate([[True], np.hypot(*np.diff(pts, axis=0).T) > 1e-12])
        pts = pts[keep]
        idx = np.unique(np.concatenate([np.arange(0, len(pts), KNOT_EVERY), [len(pts) - 1]]))
        seed = PathSpline(pts[idx], start_tangent=heading_tangent(a), end_tangent=heading_tangent(b))
        curve, cert = fit_or_certify(p, seed, drive_footprint(fp, int(direction)), tally, start_yaw=a, goal_yaw=b,
                                     snap=math.pi, min_turn_radius=radius, mu_schedule=FIT_MU,
                                     turn_margin=FIT_TURN_MARGIN, max_curvature_rate=rate,
                                     spacing=min(KNOT_SPACING * radius, max(fp.inscribed_radius, 0.15)))
        curves.append(curve)
        certs.append(cert)
        turning.append(_steering(curve, radius, rate))
    return curves, certs, turning


def _steering(curve: PathSpline, radius: float, rate: float | None) -> Any:
    """The curvature certificate of a stretch: ``1 / radius``, and the steering rate limit ``rate``
    (1/m^2) when one is asked for (:func:`~splinepath.verify.curvature.certify_curvature_rate`)."""
    import dataclasses

    from ...verify.curvature import certify_curvature_rate

    cert = certify_curvature(curve, radius)
    if rate is None:
        return cert
    status, witness, n = certify_curvature_rate(curve, rate)
    return dataclasses.replace(cert, rate_limit=float(rate), rate_status=status, rate_witness=witness,
                               n_intervals=cert.n_intervals + n)
