"""The curvature certificate: proven bounds hold at every point, violations come with a witness."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from splinepath import bundled, plan
from splinepath.verify.curvature import CurvatureStatus, certify_curvature
from splinepath.results import PlanStatus
from splinepath.curves.spline import PathSpline


def dense_max_curvature(spline: PathSpline, n: int = 200_001) -> float:
    return float(np.abs(spline.curvature(np.linspace(0.0, spline.duration, n))).max())


@given(
    pts=st.lists(st.tuples(st.floats(0, 1), st.floats(0, 1)), min_size=3, max_size=7, unique=True),
    factor=st.floats(0.5, 1.5),
)
# a near-cusp (the curve runs down to y = 0 and back): its Bernstein coefficients, all tiny,
# rounded to >= 0 where the curvature broke the bound, and "met" was claimed (found by this test)
@example(pts=[(0.0, 0.6875), (0.017578125, 0.0), (0.0, 0.5)], factor=1.5)
def test_against_dense_sampling(pts: list[tuple[float, float]], factor: float) -> None:
    knots = np.asarray(pts)
    if (np.hypot(*np.diff(knots, axis=0).T) < 1e-3).any():
        return  # near-coincident knots: a cusp-like curve, nothing to learn
    spline = PathSpline(knots)
    kmax = dense_max_curvature(spline)
    if not (np.isfinite(kmax) and 0.0 < kmax < 1e6):
        return  # a straight line, or a cusp where the curve stops and turns back
    rho = factor / kmax
    cert = certify_curvature(spline, rho)
    if cert.status is CurvatureStatus.MET:
        assert kmax * rho <= 1.0 + 1e-6  # never claims a bound the curve breaks
    elif cert.status is CurvatureStatus.VIOLATED:
        assert cert.witness is not None
        assert abs(spline.curvature(np.array([cert.witness[0]]))[0]) * rho > 1.0 - 1e-9
    if factor < 0.999:
        assert cert.status is not CurvatureStatus.VIOLATED  # no false witness
    if factor > 1.01:
        assert cert.status is not CurvatureStatus.MET  # never passed off as met


def test_a_one_percent_overshoot_between_samples_is_caught() -> None:
    ang = np.linspace(0.0, np.pi, 9)
    spline = PathSpline(np.column_stack([np.cos(ang), np.sin(ang)]))
    kmax = dense_max_curvature(spline)
    assert certify_curvature(spline, 0.99 / kmax).met
    bad = certify_curvature(spline, 1.01 / kmax)
    assert bad.status is CurvatureStatus.VIOLATED and bad.max_curvature * (1.01 / kmax) > 1.0


@pytest.mark.parametrize("radius", [0.05, 0.1])
def test_plan_proves_the_turning_radius_it_is_asked_for(radius: float) -> None:
    res = plan(bundled(1), seed=1, turn_radius=radius)
    assert res.collision_free and res.curvature is not None and res.curvature.met
    assert res.status is PlanStatus.COLLISION_FREE and res.certified
    assert dense_max_curvature(res.spline) * radius <= 1.0 + 1e-9


def test_a_bound_the_corridor_cannot_allow_is_never_passed_off_as_met() -> None:
    res = plan(bundled(3), seed=1, turn_radius=0.3)  # corridors 0.1 m wide
    assert not res.certified
    assert res.status is not PlanStatus.COLLISION_FREE
    if res.collision_free:
        assert res.status is PlanStatus.CURVATURE_NOT_MET and not res.curvature.met  # type: ignore[union-attr]


def test_the_curvature_rate_of_a_clothoid_is_its_sharpness() -> None:
    """A spline through a clothoid's points (kappa = s: d kappa / ds = 1 per m^2) reports about 1;
    through an arc's, about 0."""
    from scipy.special import fresnel

    from splinepath.verify.curvature import max_curvature_rate

    s = np.linspace(0.0, 2.0, 81)
    sy, cx = fresnel(s / np.sqrt(np.pi))
    from splinepath.curves.cubic import heading_tangent

    # both ends clamped to the clothoid's headings (a natural end would force kappa to 0 there)
    clothoid = PathSpline(np.sqrt(np.pi) * np.column_stack([cx, sy]), start_tangent=heading_tangent(0.0),
                          end_tangent=heading_tangent(2.0))
    assert max_curvature_rate(clothoid, samples=16) == pytest.approx(1.0, rel=0.25)
    a = np.linspace(0.0, 1.0, 41) ** 2  # knots ever farther apart: the speed varies, the curvature does not
    arc = PathSpline(np.column_stack([np.cos(a), np.sin(a)]), start_tangent=heading_tangent(math.pi / 2),
                     end_tangent=heading_tangent(1.0 + math.pi / 2))
    assert max_curvature_rate(arc) < 0.05
    assert certify_curvature(clothoid, 0.4).max_curvature_rate == pytest.approx(max_curvature_rate(clothoid))
