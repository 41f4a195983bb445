"""spline.py: eq. (5), a natural C2 cubic spline through the knots, chord-length parameterized."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline
from shapely import STRtree, linestrings, points

from splinepath import PathSpline
from splinepath.verify.metrics import knot_jumps
from splinepath.curves.spline import (
    chord_parameters,
    natural_moments,
    polyline_length,
    sample_splines,
    solve_tridiagonal,
)


def random_knots(rng: np.random.Generator, u: int) -> np.ndarray:
    """U knots that wander through the unit square with steps of at least 0.05 m."""
    steps = rng.uniform(0.05, 0.3, u - 1)[:, None] * np.c_[np.cos(a := rng.uniform(0, 2 * np.pi, u - 1)), np.sin(a)]
    return np.vstack([rng.uniform(0.2, 0.8, (1, 2)), rng.uniform(0.2, 0.8, (1, 2)) + np.cumsum(steps, axis=0)])


KNOTS = np.array([[0.1, 0.1], [0.3, 0.5], [0.5, 0.4], [0.6, 0.8], [0.9, 0.9]])


def test_passes_through_its_knots() -> None:
    sp = PathSpline(KNOTS)
    np.testing.assert_allclose(sp(sp.breakpoints), KNOTS, rtol=0, atol=1e-14)
    samples = sp.sample(100)
    np.testing.assert_array_equal(samples[0], KNOTS[0])
    np.testing.assert_allclose(samples[-1], KNOTS[-1], atol=1e-14)


def test_chord_length_parameterization() -> None:
    sp = PathSpline(KNOTS)
    chords = np.hypot(*np.diff(KNOTS, axis=0).T)
    np.testing.assert_allclose(sp.breakpoints, np.r_[0.0, np.cumsum(chords)], rtol=1e-15)
    assert sp.duration == pytest.approx(polyline_length(KNOTS), rel=1e-15)
    np.testing.assert_allclose(chord_parameters(KNOTS[None])[0], sp.breakpoints, rtol=1e-15)


def test_natural_end_conditions() -> None:
    sp = PathSpline(KNOTS)
    np.testing.assert_allclose(sp(np.array([0.0, sp.duration]), 2), 0.0, atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_first_and_second_derivatives_are_continuous_at_knots(seed: int) -> None:
    rng = np.random.default_rng(seed)
    sp = PathSpline(random_knots(rng, int(rng.integers(3, 12))))
    j1, j2 = knot_jumps(sp)
    assert j1 < 1e-12 and j2 < 1e-10
    # direct evaluation just left and right of every interior knot
    t = sp.breakpoints[1:-1]
    eps = 1e-7
    d3 = np.abs(sp(np.r_[t - eps, t + eps], 3)).max()
    for order in (0, 1, 2):
        left, right = sp(t - eps, order), sp(t + eps, order)
        # a C2 spline changes its order-th derivative by at most 2 eps max|next derivative| across a knot
        nxt = np.abs(sp(np.linspace(0, sp.duration, 5001), order + 1)).max() if order < 2 else d3
        assert np.abs(right - left).max() <= 2 * eps * nxt * 1.01 + 1e-9
    # the third derivative does jump (a cubic spline is C2, not C3): the check above can see a jump
    jump3 = np.abs(sp(t + eps, 3) - sp(t - eps, 3)).max()
    assert jump3 > 1e-3


def test_sample_splines_agrees_with_scipy_natural_cubic_spline() -> None:
    rng = np.random.default_rng(42)
    for u in (2, 3, 4, 7, 12):
        batch = np.stack([random_knots(rng, u) for _ in range(16)])
        ours = sample_splines(batch, 100)
        assert ours.shape == (16, 100, 2)
        for k, knots in enumerate(batch):
            np.testing.assert_allclose(ours[k], PathSpline(knots).sample(100), rtol=0, atol=1e-12)
            t = chord_parameters(knots)
            ref = CubicSpline(t, knots, bc_type="natural")(np.linspace(0, t[-1], 100))
            np.testing.assert_allclose(ours[k], ref, rtol=0, atol=1e-12)


@given(seed=st.integers(0, 2**32 - 1), u=st.integers(2, 10), j=st.integers(2, 300))
def test_sample_splines_property(seed: int, u: int, j: int) -> None:
    knots = random_knots(np.random.default_rng(seed), u)
    np.testing.assert_allclose(sample_splines(knots[None], j)[0], PathSpline(knots).sample(j), rtol=0, atol=1e-12)


def test_natural_moments_match_scipy_second_derivatives() -> None:
    knots = KNOTS
    t = chord_parameters(knots[None])
    m = natural_moments(t, knots[None])[0]
    np.testing.assert_allclose(m, PathSpline(knots)(t[0], 2), atol=1e-10)


def test_length_agrees_with_a_dense_polyline() -> None:
    # seeds 1 and 5 make sharp turns where the speed nearly vanishes (one Gauss rule per piece
    # was off there by 1e-4 relative)
    for seed in range(6):
        sp = PathSpline(random_knots(np.random.default_rng(seed), 8))
        dense = polyline_length(sp.sample(200_001))
        assert sp.length() == pytest.approx(dense, rel=1e-9)
        # the curve is at least as long as the chord polygon through its knots
        assert sp.length() >= polyline_length(sp.knots) - 1e-12


def test_straight_line_has_zero_curvature_and_exact_length() -> None:
    # collinear, unevenly spaced knots: the natural spline is the segment itself
    s = np.array([0.0, 0.1, 0.15, 0.5, 0.9, 1.0])
    knots = np.c_[0.2 + 0.6 * s, 0.1 + 0.8 * s]
    sp = PathSpline(knots)
    ss = np.linspace(0, sp.duration, 1001)
    np.testing.assert_allclose(sp.curvature(ss), 0.0, atol=1e-9)
    assert sp.length() == pytest.approx(1.0, rel=1e-12)  # |(0.6, 0.8)| = 1
    # and it stays on the line
    p = sp(ss)
    np.testing.assert_allclose(0.8 * (p[:, 0] - 0.2) - 0.6 * (p[:, 1] - 0.1), 0.0, atol=1e-12)


def test_two_knots_give_a_segment() -> None:
    sp = PathSpline(np.array([[0.0, 0.0], [3.0, 4.0]]))
    assert sp.length() == pytest.approx(5.0, rel=1e-14)
    np.testing.assert_allclose(sp(np.array([2.5])), [[1.5, 2.0]], atol=1e-14)
    np.testing.assert_allclose(sample_splines(sp.knots[None], 11)[0], np.linspace([0, 0], [3, 4], 11), atol=1e-14)


@pytest.mark.parametrize("radius", [0.25, 2.0])
def test_curvature_of_a_known_arc(radius: float) -> None:
    # 61 knots on a counter-clockwise half circle: away from the natural ends, kappa = 1 / R
    th = np.linspace(0.0, np.pi, 61)
    sp = PathSpline(radius * np.c_[np.cos(th), np.sin(th)])
    s = np.linspace(0.3 * sp.duration, 0.7 * sp.duration, 200)
    np.testing.assert_allclose(sp.curvature(s), 1.0 / radius, rtol=1e-3)
    # clockwise: the same magnitude, negative sign
    cw = PathSpline(radius * np.c_[np.cos(th), -np.sin(th)])
    np.testing.assert_allclose(cw.curvature(s), -1.0 / radius, rtol=1e-3)
    # the length of a half circle
    assert sp.length() == pytest.approx(np.pi * radius, rel=1e-5)


def test_curvature_matches_the_turning_rate_of_the_tangent() -> None:
    sp = PathSpline(KNOTS)
    s = np.linspace(0, sp.duration, 200_001)
    d1 = sp(s, 1)
    theta = np.unwrap(np.arctan2(d1[:, 1], d1[:, 0]))
    arc = np.r_[0.0, np.cumsum(np.hypot(*np.diff(sp(s), axis=0).T))]
    numeric = np.gradient(theta, arc)
    np.testing.assert_allclose(sp.curvature(s)[100:-100], numeric[100:-100], rtol=1e-3, atol=1e-3)


def test_knots_are_read_only_copies() -> None:
    knots = KNOTS.copy()
    sp = PathSpline(knots)
    knots[1] = [5.0, 5.0]
    np.testing.assert_array_equal(sp.knots[1], [0.3, 0.5])
    with pytest.raises(ValueError):
        sp.knots[0, 0] = 1.0


@pytest.mark.parametrize("shape", [(1, 2), (4, 3), (4,)])
def test_bad_knots_raise(shape: tuple[int, ...]) -> None:
    with pytest.raises(ValueError, match="knots must have shape"):
        PathSpline(np.zeros(shape))


# --- arc length, headings, the toppra interface, basis_matrix (issue 11) ---

from scipy.integrate import quad  # noqa: E402

from splinepath.curves.spline import basis_matrix, heading_tangent  # noqa: E402


def _quad_length(sp: PathSpline, a: float, b: float) -> float:
    pieces = [a, *[t for t in sp.breakpoints if a < t < b], b]
    return sum(
        quad(lambda u: float(np.hypot(*sp(u, 1))), lo, hi, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
        for lo, hi in zip(pieces[:-1], pieces[1:])
    )


@pytest.mark.parametrize("seed", range(3))
def test_sample_by_length_is_exact_to_1e_9_of_the_length(seed: int) -> None:
    rng = np.random.default_rng(seed)
    sp = PathSpline(random_knots(rng, 7), start_tangent=heading_tangent(rng.uniform(-3, 3)) if seed else None)
    total = sp.length()
    smp = sp.sample_by_length(0.01)
    assert smp.s[0] == 0.0 and smp.s[-1] == pytest.approx(total, rel=1e-15)
    assert np.diff(smp.s).max() <= 0.01 + 1e-15
    for j in rng.choice(smp.s.size, 6, replace=False):
        assert abs(_quad_length(sp, 0.0, float(smp.param[j])) - smp.s[j]) <= 1e-9 * total
    np.testing.assert_allclose(smp.xy, sp(smp.param), atol=0)
    np.testing.assert_allclose(smp.curvature, sp.curvature(smp.param), rtol=1e-12, atol=1e-12)


def test_at_length_on_a_circle_gives_the_angle() -> None:
    th = np.linspace(0, np.pi, 40)
    sp = PathSpline(2.0 * np.c_[np.cos(th), np.sin(th)])
    smp = sp.at_length(np.array([0.0, 0.5 * sp.length(), sp.length()]))
    np.testing.assert_allclose(smp.xy[1], [0.0, 2.0], atol=1e-6)
    np.testing.assert_allclose(smp.yaw[1], np.pi, atol=1e-5)
    assert smp.curvature[1] == pytest.approx(0.5, abs=1e-3)


def test_no_silent_extrapolation() -> None:
    sp = PathSpline(KNOTS)
    end, total = sp.duration, sp.length()
    np.testing.assert_array_equal(sp(end * (1 + 1e-13)), KNOTS[-1])
    np.testing.assert_array_equal(sp(np.array([-1e-13])), KNOTS[:1])
    for bad in (-1e-3, end + 1e-3):
        with pytest.raises(ValueError, match="outside"):
            sp(bad)
    with pytest.raises(ValueError, match="outside"):
        sp.at_length(total + 1e-3)
    np.testing.assert_allclose(sp.at_length(total * (1 + 1e-13)).xy[0], KNOTS[-1], atol=1e-12)


def test_clamped_ends_honour_the_headings() -> None:
    for y0, y1, speed in ((0.3, -2.5, 1.0), (3.0, 1.2, 0.4)):
        sp = PathSpline(KNOTS, start_tangent=heading_tangent(y0, speed), end_tangent=heading_tangent(y1, speed))
        np.testing.assert_allclose(sp.yaw(np.array([0.0, sp.duration])), [y0, y1], atol=1e-12)
        smp = sp.at_length(np.array([0.0, sp.length()]))
        np.testing.assert_allclose(smp.yaw, [y0, y1], atol=1e-12)
        np.testing.assert_allclose(sp(sp.breakpoints), KNOTS, atol=1e-14)
        j1, j2 = knot_jumps(sp)
        assert j1 < 1e-12 and j2 < 1e-10
    one = PathSpline(KNOTS, start_tangent=heading_tangent(0.3))
    assert np.abs(one(one.duration, 2)).max() < 1e-12  # the other end stays natural
    with pytest.raises(ValueError):
        PathSpline(KNOTS, start_tangent=np.zeros(2))


@pytest.mark.parametrize("clamped", [(False, False), (True, False), (False, True), (True, True)])
def test_basis_matrix_is_the_linear_map_of_the_clamped_spline(clamped: tuple[bool, bool]) -> None:
    t = chord_parameters(KNOTS)
    s = np.linspace(0.0, t[-1], 37)
    t0, t1 = heading_tangent(-2.0), heading_tangent(1.0, 0.5)
    sp = PathSpline(KNOTS, t, start_tangent=t0 if clamped[0] else None, end_tangent=t1 if clamped[1] else None)
    x = np.vstack([KNOTS] + [t0[None]] * clamped[0] + [t1[None]] * clamped[1])
    for order in range(4):
        b = basis_matrix(t, s, order, clamped=clamped)
        assert b.shape == (s.size, KNOTS.shape[0] + sum(clamped))
        np.testing.assert_allclose(b @ x, sp(s, order), rtol=0, atol=1e-11)


def _scipy_spline(t: np.ndarray, knots: np.ndarray, start: np.ndarray | None, end: np.ndarray | None) -> CubicSpline:
    """The oracle: scipy's CubicSpline with the end conditions PathSpline documents."""
    bc = ((2, np.zeros(2)) if start is None else (1, start), (2, np.zeros(2)) if end is None else (1, end))
    return CubicSpline(t, knots, bc_type=bc)


@pytest.mark.parametrize("clamped", [(False, False), (True, False), (False, True), (True, True)])
@pytest.mark.parametrize("u", [2, 3, 5, 17])
def test_pieces_and_values_are_scipys_cubic_spline(clamped: tuple[bool, bool], u: int) -> None:
    # PathSpline solves and evaluates its own pieces (planning imports no scipy.interpolate);
    # they are scipy's to the last bit, so a seed plans the same path as when it wrapped scipy
    rng = np.random.default_rng(100 * u + 2 * clamped[0] + clamped[1])
    for trial in range(4):
        knots = random_knots(rng, u)
        t = chord_parameters(knots) if trial % 2 else np.r_[0.0, np.cumsum(rng.uniform(0.01, 2.0, u - 1))]
        t0 = heading_tangent(rng.uniform(-3, 3), rng.uniform(0.1, 3)) if clamped[0] else None
        t1 = heading_tangent(rng.uniform(-3, 3), rng.uniform(0.1, 3)) if clamped[1] else None
        sp = PathSpline(knots, t, start_tangent=t0, end_tangent=t1)
        ref = _scipy_spline(t, knots, t0, t1)
        np.testing.assert_array_equal(sp.breakpoints, ref.x)
        np.testing.assert_array_equal(sp.coefficients, ref.c)
        s = np.r_[t, rng.uniform(0.0, t[-1], 200), np.linspace(0.0, t[-1], 57)]
        for order in range(5):
            np.testing.assert_array_equal(sp(s, order), ref(s, order))
            np.testing.assert_array_equal(sp(float(s[3]), order), ref(float(s[3]), order))
        grid = s[: s.size // 5 * 5].reshape(-1, 5)
        np.testing.assert_array_equal(sp(grid, 1), ref(grid, 1))
        assert sp(grid, 1).shape == grid.shape + (2,)
        if t0 is not None:
            np.testing.assert_allclose(sp(0.0, 1), t0, rtol=1e-14, atol=1e-15)
        if t1 is not None:
            np.testing.assert_allclose(sp(sp.duration, 1), t1, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("clamped", [(False, False), (True, False), (False, True), (True, True)])
def test_basis_matrix_columns_are_scipys_splines_of_unit_inputs(clamped: tuple[bool, bool]) -> None:
    t = np.r_[0.0, np.cumsum(np.random.default_rng(7).uniform(0.05, 0.5, 8))]
    u = t.size
    s = np.r_[t, np.linspace(0.0, t[-1], 41)]

    def bc(is_clamped: bool, value: float, n: int) -> tuple[int, np.ndarray]:
        return (1, np.full(n, value)) if is_clamped else (2, np.zeros(n))

    for order in range(4):
        cols = [CubicSpline(t, np.eye(u), bc_type=(bc(clamped[0], 0.0, u), bc(clamped[1], 0.0, u)))(s, order)]
        zeros = np.zeros((u, 1))
        if clamped[0]:
            cols.append(CubicSpline(t, zeros, bc_type=((1, np.ones(1)), bc(clamped[1], 0.0, 1)))(s, order))
        if clamped[1]:
            cols.append(CubicSpline(t, zeros, bc_type=(bc(clamped[0], 0.0, 1), (1, np.ones(1))))(s, order))
        np.testing.assert_array_equal(basis_matrix(t, s, order, clamped=clamped), np.concatenate(cols, axis=-1))


@pytest.mark.parametrize("kind", ["random", "spline", "scaled"])
def test_tridiagonal_solve_is_lapacks_gtsv_to_the_last_bit(kind: str) -> None:
    # the spline's own solve (planning imports no scipy.linalg) against the routine it
    # transcribes, scipy.linalg.solve_banded with (1, 1): the elimination swaps rows in about half
    # of the random and scaled systems' rows, in a quarter of the spline-like ones' (pieces of very
    # different lengths), and in nearly every system at least once
    from scipy.linalg import solve_banded

    rng = np.random.default_rng({"random": 1, "spline": 2, "scaled": 3}[kind])
    swapped = 0
    for _ in range(300):
        n = int(rng.integers(2, 40))
        if kind == "random":
            a = rng.normal(size=(3, n))
        elif kind == "scaled":
            a = rng.uniform(0.01, 1.0, (3, n)) * 10.0 ** rng.uniform(-4, 4, (3, n))
        else:  # rows of a natural spline's system, pieces of very different lengths
            dx = rng.uniform(1e-3, 1.0, n) ** 3
            a = np.zeros((3, n))
            a[1] = 2 * (dx + np.roll(dx, 1))
            a[0, 1:], a[2, :-1] = dx[:-1], dx[1:]
        b = rng.normal(size=(n, int(rng.choice([1, 2, 5]))))
        swapped += int(np.sum(np.abs(a[1, :-1]) < np.abs(a[2, :-1])))  # a first-step swap, at least
        want = solve_banded((1, 1), a.copy(), b.copy())
        got = solve_tridiagonal(a[2, :-1], a[1], a[0, 1:], b)
        np.testing.assert_array_equal(got.view(np.int64), want.view(np.int64))
        np.testing.assert_array_equal(solve_tridiagonal(a[2, :-1], a[1], a[0, 1:], b[:, 0]), want[:, 0])
    assert swapped > 100


def test_tridiagonal_solve_refuses_a_singular_system() -> None:
    with pytest.raises(np.linalg.LinAlgError, match="singular"):
        solve_tridiagonal(np.array([1.0]), np.array([0.0, 1.0]), np.array([0.0]), np.ones(2))
    with pytest.raises(np.linalg.LinAlgError, match="singular"):
        solve_tridiagonal(np.array([1.0]), np.array([1.0, 1.0]), np.array([1.0]), np.ones(2))


def test_usable_by_toppra_as_it_is() -> None:
    sp = PathSpline(KNOTS)
    np.testing.assert_array_equal(sp.path_interval, [0.0, sp.duration])
    assert sp.dof == 2 and sp(0.1, 1).shape == (2,) and sp(np.array([0.1, 0.2]), 2).shape == (2, 2)
    ta = pytest.importorskip("toppra")
    vlim = np.array([[-1.0, 1.0], [-1.0, 1.0]])
    algo = ta.algorithm.TOPPRA(
        [ta.constraint.JointVelocityConstraint(vlim), ta.constraint.JointAccelerationConstraint(vlim)],
        sp, gridpoints=np.linspace(0.0, sp.duration, 101), solver_wrapper="seidel",
    )
    traj = algo.compute_trajectory(0.0, 0.0)
    assert traj is not None and traj.duration > 0


def test_dense_samples_keep_their_chords_close_to_the_curve() -> None:
    rng = np.random.default_rng(3)
    for knots in (rng.uniform(0.0, 1.0, size=(12, 2)), np.array([[0.0, 0.0], [0.5, 0.001], [1.0, 0.0]]),
                  np.cumsum(rng.normal(size=(60, 2)) * 0.01, axis=0)):
        spline = PathSpline(knots)
        for max_sag, max_gap in ((1e-5, 1e-3), (1e-4, 1e-2)):
            pts = spline.dense(max_gap=max_gap, max_sag=max_sag)
            assert pts.shape[0] >= 2000
            np.testing.assert_array_equal(pts[0], knots[0])
            np.testing.assert_allclose(pts[-1], knots[-1], atol=1e-12)
            gaps = np.hypot(*np.diff(pts, axis=0).T)
            assert gaps.max() <= 1.05 * max_gap
            # The curve lies within about max_sag of the polyline of the samples (the density is
            # integrated, not bounded: 1.10 x at most on the bundled scenarios' curves).
            curve = spline(np.linspace(0.0, spline.duration, 20_001))
            chords = STRtree(linestrings(np.stack([pts[:-1], pts[1:]], axis=1)))
            far = float(chords.query_nearest(points(curve), return_distance=True)[1].max())
            assert far <= 1.25 * max_sag
