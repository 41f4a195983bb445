"""The certified method: shortening, the spline fit and its gradients, certified results."""

from __future__ import annotations

import numpy as np
import pytest

from splinepath import CollisionChecker, bundled, plan
from splinepath.planners.exact.optimum import shortest_path
from splinepath.planners import Problem, rrt_star
from splinepath.methods.certified.shortening import shortcut, taut_path
from splinepath.methods.certified.fit import FitObjective, initial_knots, smooth_certified
from splinepath.curves.spline import chord_parameters, polyline_length

from .conftest import WALL, make_scenario


def _numeric_grad(f, z, eps=1e-7):  # type: ignore[no-untyped-def]
    g = np.zeros_like(z)
    for i in range(z.size):
        e = np.zeros_like(z)
        e[i] = eps
        g[i] = (f(z + e)[0] - f(z - e)[0]) / (2 * eps)
    return g


def test_fit_gradient_matches_finite_differences() -> None:
    sc = make_scenario([WALL], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(sc, clearance=0.01)
    poly = np.array([[0.1, 0.5], [0.44, 0.72], [0.56, 0.72], [0.9, 0.5]])
    knots = initial_knots(poly, spacing=0.1, corner_offset=0.03)
    t = chord_parameters(knots)
    fit = FitObjective(knots, t, checker, samples=np.linspace(0, t[-1], 400), target=0.02, mu=1e3)
    rng = np.random.default_rng(0)
    z = knots[1:-1].ravel() + rng.normal(0, 0.01, knots[1:-1].size)
    f, g = fit(z)
    assert np.isfinite(f)
    np.testing.assert_allclose(g, _numeric_grad(fit, z), rtol=1e-4, atol=1e-5)


def test_shortcut_and_taut_path_shorten_and_stay_valid() -> None:
    sc = bundled(1)
    checker = CollisionChecker(sc)
    rrt = rrt_star(Problem.from_scenario(sc), checker, rng=2, max_iter=1200)
    short = shortcut(rrt.path, checker)
    taut = taut_path(short, checker, tube=0.14, margin=1e-4)
    for p in (short, taut):
        assert np.array_equal(p[0], rrt.path[0]) and np.array_equal(p[-1], rrt.path[-1])
        assert checker.segments_valid(p[:-1], p[1:]).all()
    assert polyline_length(taut) <= polyline_length(short) <= rrt.length + 1e-12
    # The taut path bends at obstacle corners: it is the optimum up to the corner margin.
    assert polyline_length(taut) == pytest.approx(shortest_path(sc).length, rel=1e-3)


def test_smooth_certified_is_certified_and_near_the_taut_length() -> None:
    sc = make_scenario([WALL], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(sc)
    taut = np.array([[0.1, 0.5], [0.45 - 1e-4, 0.7 + 1e-4], [0.55 + 1e-4, 0.7 + 1e-4], [0.9, 0.5]])
    assert checker.segments_valid(taut[:-1], taut[1:]).all()
    res = smooth_certified(taut, checker, spacing=0.14, corner_offset=0.028, margin=1.4e-4)
    assert res.certificate.collision_free
    assert res.certificate.min_clearance_lower > 0
    assert res.spline.length() <= 1.003 * shortest_path(sc).length


def test_plan_certified_is_certified_and_within_three_per_mille() -> None:
    sc = bundled(6)
    res = plan(sc, seed=5)
    assert res.method == "certified"
    assert res.collision_free and res.certificate.status.value == "certified"
    assert res.metrics.max_penetration == 0.0
    assert res.metrics.length <= 1.003 * shortest_path(sc).length
    assert res.metrics.max_jump_d1 < 1e-9 and res.metrics.max_jump_d2 < 1e-9


@pytest.mark.parametrize("shape", ["square", "disc"])
def test_plan_certified_keeps_the_clearance(shape: str) -> None:
    sc = bundled(6)
    res = plan(sc, seed=1, clearance=0.02, clearance_shape=shape)
    assert res.collision_free
    if shape == "disc":
        assert res.certificate.required_clearance == 0.02
        assert res.certificate.min_clearance_lower > 0.02
    else:  # certified in the world whose obstacles are grown by 0.02 into rectangles
        assert res.certificate.min_clearance_lower > 0.0
        inflated = CollisionChecker(sc, clearance=0.02, clearance_shape="square")
        assert inflated.points_valid(res.dense_path).all()
        assert inflated.segments_valid(res.dense_path[:-1], res.dense_path[1:]).all()
    assert res.metrics.min_clearance > 0.02
    opt = shortest_path(sc, clearance=0.02, shape=shape)
    assert opt.length <= res.metrics.length <= 1.003 * opt.length_upper


def test_certified_plan_repeats_for_one_seed() -> None:
    a = plan(bundled(4), seed=11)
    b = plan(bundled(4), seed=11)
    np.testing.assert_array_equal(a.knots, b.knots)
    np.testing.assert_array_equal(a.dense_path, b.dense_path)


def test_fit_gradient_with_curvature_limit_matches_finite_differences() -> None:
    sc = make_scenario([WALL], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(sc)
    poly = np.array([[0.1, 0.5], [0.44, 0.72], [0.56, 0.72], [0.9, 0.5]])
    knots = initial_knots(poly, spacing=0.1, corner_offset=0.03)
    t = chord_parameters(knots)
    fit = FitObjective(knots, t, checker, samples=np.linspace(0, t[-1], 300), target=0.01, mu=1e2, min_turn_radius=0.05)
    z = knots[1:-1].ravel() + np.random.default_rng(1).normal(0, 0.005, knots[1:-1].size)
    f, g = fit(z)
    np.testing.assert_allclose(g, _numeric_grad(fit, z), rtol=1e-4, atol=1e-5)


def test_clearance_penalty_sums_one_term_per_obstacle_and_border_side() -> None:
    from splinepath.methods.certified.fit import clearance_penalty

    from .conftest import obstacle_signed_distance, random_mixed_world

    rng = np.random.default_rng(7)
    sc = random_mixed_world(rng, 12)
    checker = CollisionChecker(sc, clearance=0.01)
    s = rng.random((300, 2)) * 1.1 - 0.05
    target, mu = 0.03, 10.0
    sd = [obstacle_signed_distance(ob, s) for ob in sc.obstacles]
    sd += [s[:, 0], 1.0 - s[:, 0], s[:, 1], 1.0 - s[:, 1]]
    v = np.maximum(target - np.stack(sd), 0.0)
    f, g = clearance_penalty(s, checker, target=target, mu=mu)
    assert f == pytest.approx(mu * (v * v).sum(), rel=1e-12)
    h = 1e-7
    for axis in (0, 1):
        step = np.zeros(2)
        step[axis] = h
        for j in rng.choice(300, 20, replace=False):
            fp = clearance_penalty(s[j : j + 1] + step, checker, target=target, mu=mu)[0]
            fm = clearance_penalty(s[j : j + 1] - step, checker, target=target, mu=mu)[0]
            assert g[j, axis] == pytest.approx((fp - fm) / (2 * h), rel=1e-4, abs=1e-4)


@pytest.mark.parametrize(("start_yaw", "goal_yaw"), [(np.pi / 2, 0.0), (None, -np.pi / 4), (0.3, None)])
def test_headings_are_honoured_and_the_curve_still_certified(start_yaw: float | None, goal_yaw: float | None) -> None:
    sc = bundled(1)
    res = plan(sc, seed=1, start_yaw=start_yaw, goal_yaw=goal_yaw)
    assert res.collision_free
    d1 = res.spline(np.array([0.0, res.spline.duration]), 1)
    yaw = np.arctan2(d1[:, 1], d1[:, 0])
    for got, want in zip(yaw, (start_yaw, goal_yaw)):
        if want is not None:
            assert abs(np.angle(np.exp(1j * (got - want)))) < 1e-9
    free = plan(sc, seed=1)
    assert res.metrics.length >= free.metrics.length * (1 - 1e-4)  # a constraint shortens it by no more than the fit's tolerance


def test_time_objective_gradient_matches_finite_differences() -> None:
    sc = make_scenario([WALL], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(sc, clearance=0.01)
    poly = np.array([[0.1, 0.5], [0.44, 0.72], [0.56, 0.72], [0.9, 0.5]])
    knots = initial_knots(poly, spacing=0.1, corner_offset=0.03)
    t = chord_parameters(knots)
    fit = FitObjective(knots, t, checker, samples=np.linspace(0, t[-1], 300), target=0.02, mu=1e2,
               time_limits=(0.22, 0.5, 2.84))
    z = knots[1:-1].ravel() + np.random.default_rng(2).normal(0, 0.005, knots[1:-1].size)
    f, g = fit(z)
    np.testing.assert_allclose(g, _numeric_grad(fit, z), rtol=1e-4, atol=1e-5)


def test_the_time_objective_drives_faster_and_stays_certified() -> None:
    from splinepath.motion import trajectory_of
    from splinepath.motion.robot import TURTLEBOT3_BURGER as tb

    sc = bundled(1)
    short = plan(sc, seed=1)
    fast = plan(sc, seed=1, objective="time", v_max=tb.v_max, omega_max=tb.omega_max)
    assert fast.collision_free and short.collision_free
    assert trajectory_of(fast, tb).duration < 0.9 * trajectory_of(short, tb).duration  # wider, faster turns
    assert fast.metrics.length > short.metrics.length  # at the price of a little length
    with pytest.raises(ValueError, match="needs v_max"):
        plan(sc, seed=1, objective="time")
