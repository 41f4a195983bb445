"""certificate.py: the continuous collision certificate, against exact geometry and dense sampling."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import event, given, settings
from hypothesis import strategies as st

from splinepath import CertificateStatus, CollisionChecker, PathSpline, Scenario, certify

from .conftest import make_scenario, points_clearance, points_in_collision

# An arch through (0.1, 0.5), (0.5, 0.7), (0.9, 0.5): by symmetry its apex is the middle knot (0.5, 0.7).
ARCH = np.array([[0.1, 0.5], [0.5, 0.7], [0.9, 0.5]])
GAP = 1e-4


def thin_wall(bottom: float) -> Scenario:
    """A 2 mm wall hanging from the top border down to ``bottom``, right above the arch's apex."""
    return make_scenario([(0.499, bottom, 0.501, 1.0)], start=(0.1, 0.5), goal=(0.9, 0.5))


def test_the_arch_apex_is_where_we_think() -> None:
    sp = PathSpline(ARCH)
    t_mid = sp.breakpoints[1]
    np.testing.assert_allclose(sp(np.array([t_mid])), [[0.5, 0.7]], atol=1e-15)
    assert abs(sp(np.array([t_mid]), 1)[0, 1]) < 1e-12


def test_catches_a_dip_into_a_wall_between_two_samples() -> None:
    sc = thin_wall(0.7 - GAP)  # the apex reaches 0.1 mm into the wall
    ck = CollisionChecker(sc)
    sp = PathSpline(ARCH)
    samples = sp.sample(100)  # J = 100: no sample falls in the 2 mm of the wall
    assert ck.points_valid(samples).all()
    assert not points_in_collision(sc, samples).any()
    cert = certify(sp, ck)
    assert cert.status is CertificateStatus.COLLISION
    assert not cert.collision_free
    assert cert.witness is not None
    s, x, y = cert.witness
    np.testing.assert_allclose(sp(np.array([s]))[0], [x, y], atol=1e-12)  # the witness lies on the curve
    assert points_in_collision(sc, np.array([[x, y]]))[0]  # and in the wall, by shapely
    assert cert.min_clearance == 0.0 and cert.min_clearance_lower <= 0.0


def test_certifies_a_curve_passing_close_by_and_brackets_its_clearance() -> None:
    sc = thin_wall(0.7 + GAP)  # the apex passes 0.1 mm below the wall
    ck = CollisionChecker(sc)
    cert = certify(PathSpline(ARCH), ck)
    assert cert.status is CertificateStatus.CERTIFIED and cert.collision_free
    assert cert.witness is None
    assert cert.tol == pytest.approx(1e-7 * np.sqrt(2))  # the default, scaled to the domain
    assert cert.min_clearance == pytest.approx(GAP, abs=cert.tol)
    assert cert.min_clearance_lower <= GAP + 1e-15 <= cert.min_clearance + 2e-15
    assert cert.min_clearance - cert.min_clearance_lower <= cert.tol + 1e-15
    assert cert.required_clearance == 0.0 and cert.n_intervals > 0


def test_a_tighter_tolerance_brackets_tighter() -> None:
    ck = CollisionChecker(thin_wall(0.7 + GAP))
    loose = certify(PathSpline(ARCH), ck, tol=1e-5)
    tight = certify(PathSpline(ARCH), ck, tol=1e-10)
    assert loose.status is tight.status is CertificateStatus.CERTIFIED
    assert tight.min_clearance - tight.min_clearance_lower <= 1e-10 + 1e-15
    assert tight.n_intervals > loose.n_intervals
    assert tight.min_clearance_lower <= GAP + 1e-15 <= tight.min_clearance + 2e-15


def test_clearance_is_the_required_clearance() -> None:
    sc = thin_wall(0.7 + GAP)
    ok = certify(PathSpline(ARCH), CollisionChecker(sc, clearance=GAP / 2))
    assert ok.status is CertificateStatus.CERTIFIED and ok.required_clearance == GAP / 2
    assert ok.min_clearance == pytest.approx(GAP, abs=ok.tol)
    bad = certify(PathSpline(ARCH), CollisionChecker(sc, clearance=2 * GAP))
    assert bad.status is CertificateStatus.COLLISION
    assert bad.witness is not None
    _, x, y = bad.witness
    assert points_clearance(sc, np.array([[x, y]]))[0] <= 2 * GAP


def test_the_domain_border_counts() -> None:
    sc = make_scenario([], start=(0.1, 0.5), goal=(0.9, 0.5))
    up = np.array([[0.1, 0.5], [0.5, 1.0 + GAP], [0.9, 0.5]])  # the apex leaves the domain by 0.1 mm
    assert certify(PathSpline(up), CollisionChecker(sc)).status is CertificateStatus.COLLISION
    inside = np.array([[0.1, 0.5], [0.5, 1.0 - GAP], [0.9, 0.5]])
    cert = certify(PathSpline(inside), CollisionChecker(sc))
    assert cert.status is CertificateStatus.CERTIFIED
    assert cert.min_clearance == pytest.approx(GAP, abs=cert.tol)
    assert certify(PathSpline(inside), CollisionChecker(sc, clearance=2 * GAP)).status is CertificateStatus.COLLISION


def test_touching_an_obstacle_is_a_collision() -> None:
    sc = make_scenario([(0.4, 0.5, 0.6, 0.6)], start=(0.1, 0.5), goal=(0.9, 0.5))
    line = PathSpline(np.array([[0.1, 0.5], [0.9, 0.5]]))  # slides along the obstacle's bottom edge
    cert = certify(line, CollisionChecker(sc))
    assert cert.status is CertificateStatus.COLLISION


def test_witness_at_the_very_end_of_the_curve() -> None:
    # dyadic numbers: only the goal itself is at exactly the clearance (0.0625) from the obstacle
    sc = make_scenario([(0.5625, 0.375, 0.75, 0.625)], start=(0.125, 0.5), goal=(0.5, 0.5))
    line = PathSpline(np.array([[0.125, 0.5], [0.3125, 0.5], [0.5, 0.5]]))
    cert = certify(line, CollisionChecker(sc, clearance=0.0625))
    assert cert.status is CertificateStatus.COLLISION
    assert cert.witness == (line.duration, 0.5, 0.5)


def test_out_of_resolution_is_undecided_never_certified() -> None:
    ck = CollisionChecker(thin_wall(0.7 + GAP))
    coarse = certify(PathSpline(ARCH), ck, initial_splits=1, max_rounds=2)
    assert coarse.status is CertificateStatus.UNDECIDED and not coarse.collision_free
    assert coarse.witness is None
    assert coarse.min_clearance_lower <= 0.0  # nothing proven
    fine = certify(PathSpline(ARCH), ck, initial_splits=1, max_rounds=48)
    assert fine.status is CertificateStatus.CERTIFIED


# -- against dense sampling, on random curves ----------------------------------
# small obstacles (one of them touching the border), so that random curves both hit and miss
WORLD = make_scenario(
    [(0.2, 0.2, 0.3, 0.3), (0.6, 0.55, 0.7, 0.62), (0.4, 0.75, 0.45, 1.0)], start=(0.1, 0.1), goal=(0.9, 0.9)
)
coord = st.floats(0.02, 0.98, allow_nan=False)


@settings(max_examples=50)
@given(
    knots=st.lists(st.tuples(coord, coord), min_size=2, max_size=5, unique=True),
    clearance=st.sampled_from([0.0, 0.02]),
)
def test_agrees_with_dense_sampling(knots: list[tuple[float, float]], clearance: float) -> None:
    k = np.array(knots)
    if (np.hypot(*np.diff(k, axis=0).T) < 1e-3).any():
        return  # nearly coincident knots make a degenerate curve
    sp = PathSpline(k)
    ck = CollisionChecker(WORLD, clearance=clearance)
    cert = certify(sp, ck)
    event(f"{cert.status.value}, clearance {clearance}")
    n = 20_001
    s = np.linspace(0.0, sp.duration, n)
    dense = sp(s)
    bad = points_in_collision(WORLD, dense, clearance)
    if bad.any():
        assert cert.status is CertificateStatus.COLLISION
    if cert.status is CertificateStatus.CERTIFIED:
        assert not bad.any()
        dense_min = float(points_clearance(WORLD, dense).min())
        # between two dense samples the curve moves at most max|c'| * ds, and clearance is 1-Lipschitz
        gap = float(np.hypot(*sp(s, 1).T).max()) * (s[1] - s[0])
        assert cert.min_clearance_lower - 1e-12 <= dense_min <= cert.min_clearance + gap
        assert cert.min_clearance <= dense_min + cert.tol + 1e-12
        assert cert.min_clearance_lower > clearance
    if cert.status is CertificateStatus.COLLISION:
        assert cert.witness is not None
        w_s, x, y = cert.witness
        np.testing.assert_allclose(sp(np.array([w_s]))[0], [x, y], atol=1e-12)
        assert points_in_collision(WORLD, np.array([[x, y]]), clearance + 1e-12)[0]
    if cert.status is CertificateStatus.UNDECIDED:
        assert not bad.any() and not cert.collision_free


def test_random_curves_cover_both_outcomes() -> None:
    """The property above is only worth something if random curves both collide and pass."""
    rng = np.random.default_rng(0)
    outcomes = set()
    for _ in range(40):
        k = rng.uniform(0.02, 0.98, (int(rng.integers(2, 6)), 2))
        outcomes.add(certify(PathSpline(k), CollisionChecker(WORLD)).status)
    assert {CertificateStatus.CERTIFIED, CertificateStatus.COLLISION} <= outcomes


def test_a_curve_running_exactly_at_the_clearance_is_undecided_within_the_budget() -> None:
    # A straight curve along the border: every interval stays open; the
    # certificate must stop at its interval budget and never call it safe.
    from splinepath import PathSpline, certify
    from splinepath.verify.certificate import CertificateStatus

    sc = make_scenario(start=(0.1, 0.2), goal=(0.9, 0.2))
    line = PathSpline(np.array([[0.1, 0.0], [0.5, 0.0], [0.9, 0.0]]))
    cert = certify(line, CollisionChecker(sc), max_intervals=1 << 12)
    assert cert.status is CertificateStatus.UNDECIDED
    assert not cert.collision_free


#: the certificate's shortcuts, each undone: (the module's name, its plain value)
_PLAIN = {
    # chords whose ends' clearances already close their interval skip the exact query
    "every chord exact": ("CHEAP_CHORDS", False),
    # the ends shared by neighbouring intervals, and those kept over a halving, are asked once
    "every end asked": ("_end_values", lambda checker, iv, ends, known: (checker.clearance_of_points(ends),
                                                                          checker.points_valid(ends))),
}


@pytest.mark.parametrize("plain", list(_PLAIN))
@settings(max_examples=40, deadline=None)
@given(
    knots=st.lists(st.tuples(coord, coord), min_size=2, max_size=8, unique=True),
    clearance=st.sampled_from([0.0, 0.005, 0.02]),
    splits=st.sampled_from([2, 32]),
)
def test_the_certificates_shortcuts_leave_it_unchanged(
        plain: str, knots: list[tuple[float, float]], clearance: float, splits: int) -> None:
    """Each of the certificate's shortcuts (``_PLAIN``) gives the certificate it gives without
    (status, both bounds, witness, intervals)."""
    from splinepath.verify import certificate as cm

    k = np.array(knots)
    if (np.hypot(*np.diff(k, axis=0).T) < 1e-3).any():
        return
    sp = PathSpline(k)
    ck = CollisionChecker(WORLD, clearance=clearance)
    fast = certify(sp, ck, initial_splits=splits)
    name, value = _PLAIN[plain]
    saved = getattr(cm, name)
    setattr(cm, name, value)
    try:
        exact = certify(sp, ck, initial_splits=splits)
    finally:
        setattr(cm, name, saved)
    event(fast.status.value)
    assert fast == exact
