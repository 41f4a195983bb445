"""metrics.py: continuity at the knots, and the figures of a path."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from splinepath import CollisionChecker, PathSpline, Scenario
from splinepath.verify.metrics import knot_jumps, path_metrics

KNOTS = np.array([[0.1, 0.1], [0.3, 0.5], [0.5, 0.4], [0.6, 0.8], [0.9, 0.9]])


def test_knot_jumps_of_a_cubic_spline_are_rounding_level() -> None:
    j1, j2 = knot_jumps(PathSpline(KNOTS))
    assert 0.0 <= j1 < 1e-13 and 0.0 <= j2 < 1e-12


def test_knot_jumps_see_a_second_derivative_that_jumps() -> None:
    # PCHIP is C1 but not C2: knot_jumps must report it (and read the same coefficient layout)
    t = PathSpline(KNOTS).breakpoints
    pchip = PchipInterpolator(t, KNOTS)
    fake = SimpleNamespace(breakpoints=np.asarray(pchip.x), coefficients=np.asarray(pchip.c))
    j1, j2 = knot_jumps(fake)  # type: ignore[arg-type]
    assert j1 < 1e-13
    assert j2 > 1e-2


def test_knot_jumps_see_a_kink() -> None:
    # piecewise linear, written as cubic pieces: the first derivative jumps at the middle knot
    t = np.array([0.0, 1.0, 2.0])
    c = np.zeros((4, 2, 2))
    c[2, 0] = [1.0, 0.0]  # slope of piece 0
    c[2, 1] = [0.0, 1.0]  # slope of piece 1
    c[3, 1] = [1.0, 0.0]  # piece 1 starts at (1, 0)
    j1, _ = knot_jumps(SimpleNamespace(breakpoints=t, coefficients=c))  # type: ignore[arg-type]
    assert j1 == pytest.approx(1.0)


def test_two_knots_have_no_interior_jumps() -> None:
    assert knot_jumps(PathSpline(np.array([[0.0, 0.0], [1.0, 1.0]]))) == (0.0, 0.0)


def test_path_metrics_of_a_straight_line(wall_world: Scenario) -> None:
    sp = PathSpline(np.array([[0.1, 0.8], [0.5, 0.8], [0.9, 0.8]]))
    m = path_metrics(sp, CollisionChecker(wall_world))
    assert m.length == pytest.approx(0.8, rel=1e-12)
    assert m.max_curvature < 1e-9
    assert m.integrated_squared_curvature < 1e-15
    assert m.min_clearance == pytest.approx(0.1, abs=1e-12)  # 0.1 above the wall, and from x = 0.9 to the border
    assert m.max_penetration == 0.0
    # a min clearance handed in (from the certificate) is reported as is
    assert path_metrics(sp, CollisionChecker(wall_world), min_clearance=0.0123).min_clearance == 0.0123


def test_path_metrics_of_a_circle_arc(open_world: Scenario) -> None:
    r = 0.3
    th = np.linspace(0.0, np.pi, 81)
    sp = PathSpline(np.c_[0.5 + r * np.cos(th), 0.4 + r * np.sin(th)])  # x in [0.2, 0.8], y in [0.4, 0.7]
    m = path_metrics(sp, CollisionChecker(open_world))
    assert m.length == pytest.approx(np.pi * r, rel=1e-6)
    # integral of kappa^2 ds over a half circle: pi r / r^2 (the natural ends take a little off)
    assert m.integrated_squared_curvature == pytest.approx(np.pi / r, rel=0.02)
    # the natural ends force kappa = 0 there, and the spline overshoots 1 / r next to them
    assert 1 / r < m.max_curvature < 1.5 / r
    assert m.min_clearance == pytest.approx(0.2, abs=1e-12)  # the ends, 0.2 from the side borders
    assert m.max_jump_d1 < 1e-13 and m.max_jump_d2 < 1e-12


def test_path_metrics_penetration(wall_world: Scenario) -> None:
    sp = PathSpline(np.array([[0.1, 0.5], [0.5, 0.5], [0.9, 0.5]]))  # straight through the wall
    m = path_metrics(sp, CollisionChecker(wall_world))
    assert m.max_penetration == pytest.approx(0.05, abs=1e-3)  # half the wall's thickness
    assert m.min_clearance == -m.max_penetration  # signed: negative inside
