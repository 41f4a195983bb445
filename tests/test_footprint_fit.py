"""Issue 25: the footprint's fit (methods.certified.footprint_fit): shorter, certified, its own certificate."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import box

import splinepath as sp
from splinepath.curves.spline import PathSpline
from splinepath.errors import SettingsError
from splinepath.methods.certified.footprint_fit import (
    FitOutcome,
    _FootprintObjective,
    _outline_points,
    _polygon_signed_distance,
    fit_footprint,
)
from splinepath.methods.certified.objectives import sample_parameters
from splinepath.verify.footprint import certify_footprint, curve_heading
from splinepath.world.collision import CollisionChecker
from splinepath.motion.footprint import Footprint

RECT = [[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]  # 0.9 x 0.5 m
NOTCH = [[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.0, -0.25], [0.0, 0.0], [0.45, 0.0]]  # concave


def slot(width: float) -> sp.Scenario:
    return sp.Scenario((0, 0, 4, 4), (2.0, 0.8), (2.0, 3.2),
                       [sp.Rectangle(0, 1.9, 2 - width / 2, 2.1), sp.Rectangle(2 + width / 2, 1.9, 4, 2.1)])


def wiggly(start: tuple[float, float], goal: tuple[float, float], amplitude: float, n: int = 13,
           waves: float = 2.0) -> sp.PathSpline:
    """A spline from start to goal that wiggles sideways (the search's arcs, exaggerated)."""
    a, b = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
    u = np.linspace(0.0, 1.0, n)
    d = b - a
    normal = np.array([-d[1], d[0]]) / np.hypot(*d)
    pts = a + u[:, None] * d + (amplitude * np.sin(waves * math.pi * u))[:, None] * normal
    return sp.PathSpline(pts)


def oracle(sc: sp.Scenario, curve: sp.PathSpline, fp: Footprint, **yaws: float) -> float:
    """Shapely: the footprint posed every millimetre along the motion (turns included), its distance
    to the obstacles and the domain's outside."""
    from splinepath.verify.footprint import motion_poses

    walls = shapely.union_all([shapely.box(*o.bounds) for o in sc.obstacles]
                              + [box(-1e3, -1e3, 1e3, 1e3).difference(box(*sc.domain))])
    poses = motion_poses(curve, step=1e-3, **yaws)
    return float(shapely.distance(shapely.polygons(fp.posed(*poses.T)), walls).min())


YAWS = {"start_yaw": 0.0, "goal_yaw": math.pi}


def test_the_fit_through_a_slot_certifies_and_is_shorter_than_the_seed() -> None:
    sc = slot(0.62)
    checker = CollisionChecker(sc)
    seed = wiggly(sc.start, sc.goal, 0.04)
    assert certify_footprint(seed, checker, RECT, **YAWS).collision_free  # the seed is a valid one
    fit = fit_footprint(seed, checker, RECT, **YAWS)
    assert fit.outcome is FitOutcome.FITTED and fit.collision_free
    assert fit.length < fit.seed_length - 1e-3
    assert fit.length == pytest.approx(fit.curve.length(), rel=1e-12)
    assert fit.length >= 2.4 - 1e-9  # the straight line: the shortest there is
    again = certify_footprint(fit.curve, checker, RECT, **YAWS, tol=fit.certificate.tol)  # the curve's own
    assert again.status is fit.certificate.status and again.min_clearance_lower == fit.certificate.min_clearance_lower
    assert oracle(sc, fit.curve, Footprint(RECT), **YAWS) > 0.0


def test_the_fit_keeps_the_ends_and_their_headings() -> None:
    sc = slot(0.62)
    checker = CollisionChecker(sc)
    seed = wiggly(sc.start, sc.goal, 0.04)
    h0, h1 = curve_heading(seed, [0.0, seed.duration])
    # start_yaw far from the seed's start heading: the seed's heading is kept (the seed's turn in
    # place); goal_yaw within the snap of the seed's arrival heading: the curve arrives at it exactly
    near = float(h1) + math.radians(4.0)
    fit = fit_footprint(seed, checker, RECT, start_yaw=0.0, goal_yaw=near)
    assert fit.collision_free
    c = fit.curve
    assert np.array_equal(c(0.0), np.asarray(sc.start)) and np.allclose(c(c.duration), sc.goal, atol=1e-12)
    g0, g1 = curve_heading(c, [0.0, c.duration])
    assert math.remainder(float(g0 - h0), 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert math.remainder(float(g1) - near, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    # without yaws the ends are free: natural ends (no curvature there)
    free = fit_footprint(seed, checker, RECT)
    assert free.collision_free
    assert np.allclose(free.curve(np.array([0.0, free.curve.duration]), 2), 0.0, atol=1e-9)


def test_a_seed_already_shortest_comes_back_no_longer() -> None:
    """The straight line through the slot: nothing is shorter; the result is not longer (the seed
    itself, certified, unless a fit as short certified too)."""
    sc = slot(0.62)
    checker = CollisionChecker(sc)
    seed = sp.PathSpline(np.array([sc.start, (2.0, 1.6), (2.0, 2.4), sc.goal]))
    fit = fit_footprint(seed, checker, RECT, **YAWS)
    assert fit.collision_free and fit.length <= fit.seed_length
    assert fit.outcome in (FitOutcome.SEED, FitOutcome.FITTED)
    if fit.outcome is FitOutcome.SEED:
        assert fit.curve is seed and math.isnan(fit.margin)


def test_the_same_input_gives_the_same_curve() -> None:
    sc = slot(0.62)
    checker = CollisionChecker(sc)
    seed = wiggly(sc.start, sc.goal, 0.04)
    a = fit_footprint(seed, checker, RECT, **YAWS)
    b = fit_footprint(seed, CollisionChecker(sc), RECT, **YAWS)
    assert np.array_equal(a.curve.knots, b.curve.knots) and np.array_equal(a.curve.breakpoints, b.curve.breakpoints)
    assert a.certificate == b.certificate and a.nfev == b.nfev


def test_a_body_that_cannot_be_kept_off_gets_the_seeds_failing_certificate() -> None:
    sc = sp.Scenario((0, 0, 4, 4), (2.0, 0.8), (2.0, 3.2), [sp.Rectangle(0, 1.9, 4, 2.1)])  # a wall, no slot
    checker = CollisionChecker(sc)
    seed = wiggly(sc.start, sc.goal, 0.04)
    fit = fit_footprint(seed, checker, RECT, **YAWS)
    assert fit.outcome is FitOutcome.UNCERTIFIED and not fit.collision_free
    assert fit.curve is seed and fit.length == fit.seed_length
    assert fit.certificate.status.value == "collision" and fit.certificate.witness is not None


def test_an_obstacle_inside_the_footprint_is_pushed_out() -> None:
    """A 0.1 m box the body would swallow whole (its outline clear): the corners' term sees it."""
    sc = sp.Scenario((0, 0, 4, 4), (0.6, 2.12), (3.4, 2.12), [sp.Rectangle(1.95, 1.95, 2.05, 2.05)])
    checker = CollisionChecker(sc)
    seed = sp.PathSpline(np.array([[0.6, 2.12], [1.5, 2.12], [2.5, 2.12], [3.4, 2.12]]))
    cert = certify_footprint(seed, checker, RECT)
    assert cert.status.value == "collision" and cert.witness is not None and cert.witness.clearance == 0.0
    fit = fit_footprint(seed, checker, RECT)
    assert fit.outcome is FitOutcome.FITTED and fit.collision_free
    assert oracle(sc, fit.curve, Footprint(RECT)) > 0.0


@pytest.mark.parametrize("shape", [RECT, NOTCH])
def test_the_polygon_signed_distance_is_shapelys_and_its_gradient_too(shape: list[list[float]]) -> None:
    fp = Footprint(shape)
    poly = shapely.Polygon(fp.points)
    q = np.random.default_rng(3).uniform(-0.7, 0.7, (400, 2))
    d, g = _polygon_signed_distance(fp.points, q)
    ref = shapely.distance(shapely.points(q), poly.exterior) * np.where(shapely.contains_xy(poly, q[:, 0], q[:, 1]), -1, 1)
    assert np.allclose(d, ref, atol=1e-12)
    h = 1e-7
    for k in range(2):
        e = np.zeros(2)
        e[k] = h
        num = (_polygon_signed_distance(fp.points, q + e)[0] - _polygon_signed_distance(fp.points, q - e)[0]) / (2 * h)
        smooth = np.abs(np.abs(d) - 0.0) > 1e-4  # away from the outline (where the sign flips)
        assert np.allclose(g[smooth, k], num[smooth], atol=1e-5)


def test_the_objectives_gradient_is_its_derivative() -> None:
    """The analytic chain (samples, headings, outline points and corners, the basis) against
    central differences, with both penalties active and both ends clamped."""
    sc = slot(0.62)
    checker = CollisionChecker(sc)
    fp = Footprint(RECT)
    seed = wiggly(sc.start, sc.goal, 0.1, n=9)
    knots = np.asarray(seed.knots)
    t = np.asarray(seed.breakpoints)
    from scipy.spatial import cKDTree

    corners = checker.corners()
    obj = _FootprintObjective(knots, t, checker, fp, samples=sample_parameters(t, 12),
                              tangents=np.array([[0.0, 1.0], [0.1, 1.0]]), clamped=(True, True),
                              outline=_outline_points(fp, 0.2), corners=corners, corner_tree=cKDTree(corners),
                              target=0.05, mu=10.0)
    z = knots[1:-1].ravel() + np.random.default_rng(0).normal(0.0, 0.01, knots[1:-1].size)
    f, g = obj(z)
    assert f > 2.4 + 1e-3  # the penalties are active
    h = 1e-6
    num = np.array([(obj(z + h * e)[0] - obj(z - h * e)[0]) / (2 * h) for e in np.eye(z.size)])
    assert np.allclose(g, num, rtol=1e-5, atol=1e-5)


def test_bad_settings_are_refused_with_a_sentence() -> None:
    sc = slot(0.62)
    checker = CollisionChecker(sc)
    seed = wiggly(sc.start, sc.goal, 0.04)
    with pytest.raises(SettingsError, match="margin"):
        fit_footprint(seed, checker, RECT, margin=-1.0)
    with pytest.raises(SettingsError, match="max_rounds"):
        fit_footprint(seed, checker, RECT, max_rounds=0)
    with pytest.raises(SettingsError, match="PathSpline"):
        fit_footprint(np.zeros((3, 2)), checker, RECT)  # type: ignore[arg-type]


def test_with_a_turn_radius_the_fit_brings_a_path_of_arcs_under_it() -> None:
    """A C2 spline through samples of straight-arc-straight-arc (radius R) overshoots 1/R where the
    curvature jumps; the fit with ``min_turn_radius`` ends certified under it, both ends' headings
    kept, hardly longer."""
    import math

    from splinepath.curves.cubic import heading_tangent
    from splinepath.planners.se2.pose_kernels import arc_poses
    from splinepath.verify.curvature import certify_curvature

    radius = 4.0
    car = [[3.2, 0.9], [-0.8, 0.9], [-0.8, -0.9], [3.2, -0.9]]
    pose, pts = (5.0, 5.0, 0.0), [(5.0, 5.0, 0.0)]
    for kappa, length in ((0.0, 3.0), (1 / radius, radius * math.pi / 2), (0.0, 2.0), (-1 / radius, radius * math.pi / 3)):
        arc = arc_poses(*pose, kappa, length, max(2, int(length / 0.1)))
        pts += [tuple(q) for q in arc]
        pose = tuple(arc[-1])
    p = np.array(pts)
    idx = np.unique(np.r_[np.arange(0, len(p), 4), len(p) - 1])
    seed = PathSpline(p[idx, :2], start_tangent=heading_tangent(p[0, 2]), end_tangent=heading_tangent(p[-1, 2]))
    assert not certify_curvature(seed, radius).met
    checker = CollisionChecker(sp.Scenario((0, 0, 30, 30), tuple(p[0, :2]), tuple(p[-1, :2]), []))
    fit = fit_footprint(seed, checker, car, start_yaw=float(p[0, 2]), goal_yaw=float(p[-1, 2]), snap=math.pi,
                        min_turn_radius=radius)
    assert fit.outcome is FitOutcome.FITTED and fit.collision_free
    assert certify_curvature(fit.curve, radius).met
    assert fit.length <= 1.01 * seed.length()
    ends = fit.curve.yaw(np.array([0.0, fit.curve.duration]))
    np.testing.assert_allclose(ends, [p[0, 2], math.remainder(p[-1, 2], 2 * math.pi)], atol=1e-9)
