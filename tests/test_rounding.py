"""The rounded start of the certified fit: the exact path a margin off the obstacles, bends rounded."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import splinepath as sp
from splinepath.verify.certificate import certify
from splinepath.verify.check import check_result
from splinepath.world.collision import CollisionChecker
from splinepath.methods.certified.front_end import curvature_allowance
from splinepath.io import result_to_dict
from splinepath.methods.certified.rounding import _farthest_center, bends, rounded_knots, rounded_path
from splinepath.curves.spline import PathSpline
from splinepath.planners.exact.visibility import tangent_search

UNIT = (0.0, 0.0, 1.0, 1.0)
DIAG = math.sqrt(2.0)


def _corner_world() -> sp.Scenario:
    return sp.Scenario(UNIT, (0.1, 0.1), (0.9, 0.3), [sp.Rectangle(0.4, 0.0, 0.6, 0.5)])


def test_an_isolated_bend_gains_the_curvature_allowance() -> None:
    sc = _corner_world()
    path = tangent_search(CollisionChecker(sc), sc.start, sc.goal)
    for rho in (0.0, 0.004, 0.02):
        rounded = rounded_path(path, margin=1e-12, radius=rho)
        assert rounded is not None
        # The allowance is exact for far neighbours; here they are 0.2-0.45 m away (1.2 % off at 0.02 m).
        allowance = curvature_allowance(path, rho)
        assert abs(rounded.length - path.length - allowance) <= 0.02 * allowance + 1e-9
    # The margin keeps the path off the corners: longer by about margin x turning.
    turning = sum(abs(a.sweep) for a in bends(path))
    off = rounded_path(path, margin=1e-3, radius=0.0)
    assert off is not None and path.length + 0.99e-3 * turning < off.length < path.length + 1.01e-3 * turning


@pytest.mark.parametrize("clearance", [0.0, 0.01])
def test_the_spline_through_the_knots_follows_the_rounded_path_and_certifies(clearance: float) -> None:
    sc = _corner_world()
    checker = CollisionChecker(sc, clearance=clearance)
    path = tangent_search(checker, sc.start, sc.goal)
    m = 1e-4 * DIAG
    for rho in (0.0, 0.003 * DIAG):
        rounded = rounded_path(path, margin=m, radius=rho)
        assert rounded is not None
        spline = PathSpline(rounded_knots(rounded, spacing=0.2 * DIAG, growth=2.0))
        cert = certify(spline, checker)
        assert cert.collision_free
        # Within a tenth of the margin of the rounded path, which keeps the margin exactly.
        assert cert.min_clearance_lower - checker.clearance > 0.9 * m
        assert spline.length() == pytest.approx(rounded.length, rel=1e-5)
        # The spline overshoots the curvature of the tightest arc by about 14 %.
        kmax = float(np.abs(spline.curvature(np.linspace(0.0, spline.duration, 100_001))).max())
        assert 1.0 < kmax * min(arc[1] for arc in rounded.arcs) < 1.2


def test_the_circle_holding_a_group_reaches_least_far_out() -> None:
    centers = np.array([[0.0, 0.0], [1.0, 0.0]])
    room = np.array([1.0, 1.0])  # radius minus each disc's radius
    c = _farthest_center(centers, room, np.array([0.0, 1.0]))
    assert c is not None
    np.testing.assert_allclose(c, [0.5, math.sqrt(0.75)], atol=1e-12)
    assert _farthest_center(centers, np.array([0.4, 0.4]), np.array([0.0, 1.0])) is None


@pytest.mark.parametrize("name", [1, 3, 5])
def test_bundled_plans_need_no_fit_and_keep_the_length_targets(name: int) -> None:
    sc = sp.bundled(name)
    best = tangent_search(CollisionChecker(sc), sc.start, sc.goal)
    zero = sp.plan(sc, seed=0, fit_turn_radius=0.0)
    assert zero.collision_free and zero.optimization.nfev == 0
    assert zero.metrics.length <= 1.0005 * best.length
    default = sp.plan(sc, seed=0)
    assert default.collision_free and default.optimization.nfev == 0
    allowance = default.front_end.info["allowance"]
    assert allowance == pytest.approx(curvature_allowance(best, 0.003 * sc.diagonal))
    assert default.metrics.length <= 1.001 * (best.length + allowance)
    assert default.metrics.max_curvature * 0.003 * sc.diagonal <= 1.0


def test_a_slit_narrower_than_the_margin_certifies_close_to_the_optimum() -> None:
    # A slit of free width 1e-4 x diagonal entered and left at an angle: the margin shrinks with the
    # free room beside each bend (the fuzz's worst worlds were such slits, up to 1.296 x).
    w = 1e-4 * DIAG
    sc = sp.Scenario(UNIT, (0.1, 0.2), (0.9, 0.8), [
        sp.Rectangle(0.45, 0.0, 0.55, 0.5 - w / 2), sp.Rectangle(0.45, 0.5 + w / 2, 0.55, 1.0)])
    result = sp.plan(sc, seed=0)
    assert result.collision_free
    report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(result))))
    assert report.ok, report.problems
    best = tangent_search(result.checker, sc.start, sc.goal)
    assert result.metrics.length <= 1.005 * (best.length + result.front_end.info["allowance"])
    zero = sp.plan(sc, seed=0, fit_turn_radius=0.0)
    assert zero.collision_free and zero.metrics.length <= 1.0005 * best.length


def _assert_rounded_start_alone(sc: sp.Scenario) -> None:
    """The plan is the rounded start at the full radius: no fit, curvature under 1 / radius, short."""
    result = sp.plan(sc, seed=0)
    assert result.collision_free and result.optimization.nfev == 0
    radius = 0.003 * sc.diagonal
    assert result.metrics.max_curvature * radius <= 1.0
    best = tangent_search(result.checker, sc.start, sc.goal)
    assert result.metrics.length <= 1.001 * (best.length + result.front_end.info["allowance"])
    report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(result))))
    assert report.ok, report.problems


def test_an_s_bend_tighter_than_two_radii_rounds_at_the_full_radius() -> None:
    # Under one corner and over the next, 1 mm apart (10 000-obstacle world 4's bends 22-23): rounded
    # at their apexes the two circles overlap, so each touches its corner off the apex, toward the other.
    sc = sp.Scenario(UNIT, (0.1, 0.7), (0.9, 0.3), [
        sp.Polygon([(0.4995, 0.5), (0.6, 1.0), (0.2, 1.0)]), sp.Polygon([(0.5005, 0.5), (0.4, 0.0), (0.8, 0.0)])])
    path = tangent_search(CollisionChecker(sc), sc.start, sc.goal)
    assert [a.sweep > 0 for a in bends(path)] == [True, False]
    rho = 1.15 * 0.003 * DIAG
    rounded = rounded_path(path, margin=1e-6, radius=rho)
    assert rounded is not None and all(arc[1] == rho for arc in rounded.arcs)
    _assert_rounded_start_alone(sc)


def test_a_path_a_margin_from_an_obstacle_it_passes_keeps_the_full_radius() -> None:
    # The path runs along a wall's face under a disc 8e-5 m above it (10 000-obstacle world 1 passes
    # one 5e-5 m off): the margin pushes the rounded path into the disc. Less margin there is the
    # repair; a tighter turn (and the fit, 4.9 s there) is not needed.
    gap = 8e-5
    sc = sp.Scenario(UNIT, (0.05, 0.45), (0.95, 0.45), [
        sp.Rectangle(0.3, 0.0, 0.7, 0.5), sp.Circle((0.5, 0.5 + gap + 0.01), 0.01)])
    _assert_rounded_start_alone(sc)


def test_close_bends_of_small_turns_are_rounded_apart() -> None:
    # Two corners 8 mm apart turning 0.05 and 0.18 rad: rounded at 4.9 mm each, their roundings do not
    # meet. One circle holding both (the grouping of bends under two radii apart) bulged 2 mm out and
    # added 0.4 mm, 180 x the allowance (10 000-obstacle world 12: 2 cm off the path, into an obstacle).
    sc = sp.Scenario(UNIT, (0.05, 0.45), (0.95, 0.45), [sp.Polygon([(0.4, 0.0), (0.5, 0.5), (0.508, 0.5005), (0.6, 0.0)])])
    path = tangent_search(CollisionChecker(sc), sc.start, sc.goal)
    assert len(bends(path)) == 2
    rho = 1.15 * 0.003 * DIAG
    rounded = rounded_path(path, margin=1e-9, radius=rho)
    assert rounded is not None and len(rounded.arcs) == 2
    # the allowance is a lower bound of what any curve turning no tighter than rho adds: within 5 % of it here
    allowance = curvature_allowance(path, rho)
    assert allowance <= rounded.length - path.length <= 1.05 * allowance
    _assert_rounded_start_alone(sc)


@pytest.mark.parametrize("seed", [22, 24])
def test_dense_forests_certify_from_the_rounded_start(seed: int) -> None:
    # 1 000 mixed shapes in a 10 m square: the fit ran on 5 of seeds 0-24 (0.7-3.5 s), here on none.
    from splinepath.world.generate import forest

    _assert_rounded_start_alone(forest(seed=seed, n=1000, coverage=0.12))


@pytest.mark.parametrize("name,rho", [("1", 0.1), ("1", 0.05), ("3", 0.05), ("5", 0.03)])
def test_the_curvature_allowance_is_a_lower_bound(name: str, rho: float) -> None:
    # Scenario 1 at R = 0.1 m: the curve was "0.97388 x it plus the curvature allowance" (the two
    # bends round each wall end, 0.1 m apart, counted as one hairpin); a lower bound keeps it >= 1.
    result = sp.plan(sp.load_scenario(name), seed=1, min_turn_radius=rho)
    assert result.curvature is not None and result.curvature.met
    allowance = result.front_end.info["allowance"]
    assert 0 < allowance <= result.metrics.length - result.front_end.length


def test_the_allowance_is_said_only_of_a_curve_that_keeps_its_radius() -> None:
    import dataclasses

    from splinepath.io.summary import plan_summary as summary_line
    from splinepath.verify.curvature import CurvatureStatus

    result = sp.plan(sp.load_scenario("1"), seed=1, min_turn_radius=0.1)
    assert "x it plus the curvature allowance" in summary_line(result)
    assert result.curvature is not None
    violated = dataclasses.replace(result, curvature=dataclasses.replace(result.curvature, status=CurvatureStatus.VIOLATED))
    line = summary_line(violated)
    assert "x the shortest path" in line and "allowance" not in line


def _random_rectangles(n: int, size: float, seed: int) -> sp.Scenario:
    """``benchmarks/scale.py``'s random_world: ``n`` rectangles covering 12 % of a square, ends at opposite corners."""
    rng = np.random.default_rng(seed)
    side = math.sqrt(0.12 * size * size / n)
    aspect = np.exp(rng.uniform(-math.log(3), math.log(3), n))
    w, h = side * np.sqrt(aspect), side / np.sqrt(aspect)
    x, y = rng.uniform(0, size, n) - w / 2, rng.uniform(0, size, n) - h / 2
    start, goal = (0.05 * size, 0.05 * size), (0.95 * size, 0.95 * size)
    keep = np.ones(n, dtype=bool)
    for px, py in (start, goal):
        keep &= ~((x - 0.02 * size <= px) & (px <= x + w + 0.02 * size) & (y - 0.02 * size <= py) & (py <= y + h + 0.02 * size))
    rects = [sp.Rectangle(float(a), float(b), float(a + c), float(b + d)) for a, b, c, d in zip(x[keep], y[keep], w[keep], h[keep])]
    return sp.Scenario((0.0, 0.0, size, size), start, goal, rects)


def test_a_rounded_start_certified_with_a_tighter_bend_is_the_result_without_a_fit() -> None:
    # 2 000 rectangles (seed 0): the rounded start certifies only with a bend rounded under the fit's
    # radius, where the room is tight. It is the plan: the fit, over the whole curve, had cost 0.5 s
    # there for a curve 0.05 % longer (on the navigation mesh's long queries, 0.4-2 s each).
    sc = _random_rectangles(2000, 10.0, seed=0)
    result = sp.plan(sc, seed=0)
    assert result.collision_free and result.optimization.nfev == 0 and result.optimization.nit == 0
    radius = 0.003 * sc.diagonal
    assert result.metrics.max_curvature * radius > 1.0  # the case at hand: a bend tighter than the radius
    assert result.metrics.length <= 1.0005 * (result.front_end.length + result.front_end.info["allowance"])
    report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(result))))
    assert report.ok, report.problems
