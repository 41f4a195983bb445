"""The velocity profile is exact for the curve, not for a grid (issue 23).

Its duration agrees with an independent dense forward-backward profile at
every acceleration limit, none included; it does not move with the grid; a
limit removed never makes the drive slower; and it never exceeds a cap at
dense samples of the continuous curve.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from splinepath import PathSpline
from splinepath.motion import RobotModel, velocity_profile
from splinepath.motion.caps import curvature_bounds
from splinepath.motion.profile import PROFILE_RTOL


def dense_duration(spline: PathSpline, robot: RobotModel, n: int = 60_001) -> float:
    """An independent profile: caps at ``n`` equal arc-length samples, the two envelopes by cumulative minima.

    Without ``a_max`` the speed follows the cap exactly (it may jump): the time is the integral of
    ``1 / cap``. It reads the curvature at the samples only, so it is (slightly) optimistic.
    """
    length = spline.length()
    s = np.linspace(0.0, length, n)
    k = np.abs(spline.at_length(s).curvature)
    cap = np.full(n, robot.v_max)
    with np.errstate(divide="ignore"):
        if robot.a_lat_max is not None:
            cap = np.minimum(cap, np.sqrt(robot.a_lat_max / k))
        if robot.omega_max is not None:
            cap = np.minimum(cap, robot.omega_max / k)
    if robot.a_max is None:
        f = 1.0 / cap
        return float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(s)))
    x = cap**2
    x[0], x[-1] = min(x[0], robot.start_speed**2), min(x[-1], robot.end_speed**2)
    ramp = 2.0 * robot.a_max * s
    fw = ramp + np.minimum.accumulate(x - ramp)
    bw = np.minimum.accumulate((x + ramp)[::-1])[::-1] - ramp
    v = np.sqrt(np.maximum(np.minimum(np.minimum(fw, bw), x), 0.0))
    return float(np.sum(2.0 * np.diff(s) / (v[1:] + v[:-1])))


def _curve(seed: int) -> PathSpline:
    rng = np.random.default_rng(seed)
    steps = rng.uniform(0.3, 1.0, 6)[:, None] * np.c_[np.cos(a := rng.uniform(-1.2, 1.2, 6).cumsum()), np.sin(a)]
    return PathSpline(np.vstack([[0.0, 0.0], steps.cumsum(axis=0)]))


robots = st.builds(
    RobotModel,
    v_max=st.floats(0.1, 2.0),
    a_max=st.one_of(st.none(), st.floats(0.05, 100.0)),
    a_lat_max=st.one_of(st.none(), st.floats(0.05, 2.0)),
    omega_max=st.one_of(st.none(), st.floats(0.2, 3.0)),
)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), robot=robots)
def test_agrees_with_an_independent_dense_profile(seed: int, robot: RobotModel) -> None:
    spline = _curve(seed)
    p = velocity_profile(spline, robot)
    assert p.duration_lower_bound <= p.duration <= p.duration_lower_bound * (1 + PROFILE_RTOL) * (1 + 1e-12)
    assert p.duration == pytest.approx(dense_duration(spline, robot), rel=1e-3)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), robot=robots)
def test_converges_as_the_grid_is_refined(seed: int, robot: RobotModel) -> None:
    spline = _curve(seed)
    durations = [velocity_profile(spline, robot, ds=ds).duration for ds in (0.2, 0.02, 0.002)]
    assert max(durations) <= min(durations) * (1 + 2 * PROFILE_RTOL)
    finer = velocity_profile(spline, robot, rtol=1e-6)
    assert finer.duration <= min(durations) * (1 + 1e-6) and finer.duration >= max(durations) / (1 + PROFILE_RTOL)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), a_max=st.floats(0.05, 1000.0))
def test_removing_a_limit_never_slows_the_drive(seed: int, a_max: float) -> None:
    spline = _curve(seed)
    free = velocity_profile(spline, RobotModel(v_max=0.5, omega_max=1.0)).duration
    limited = velocity_profile(spline, RobotModel(v_max=0.5, omega_max=1.0, a_max=a_max)).duration
    assert free <= limited * (1 + PROFILE_RTOL)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), robot=robots)
def test_keeps_every_cap_between_the_grid_points(seed: int, robot: RobotModel) -> None:
    spline = _curve(seed)
    p = velocity_profile(spline, robot, ds=0.05)
    s = np.linspace(0.0, p.length, 100_001)
    i = np.clip(np.searchsorted(p.s, s, side="right") - 1, 0, p.s.size - 2)
    lam = (s - p.s[i]) / np.diff(p.s)[i]
    v = np.sqrt((1 - lam) * p.v[i] ** 2 + lam * p.v[i + 1] ** 2)  # v^2 is linear between grid points
    k = np.abs(spline.at_length(s).curvature)
    tol = 1 + 1e-9
    assert v.max() <= robot.v_max * tol
    if robot.a_lat_max is not None:
        assert (v**2 * k).max() <= robot.a_lat_max * tol
    if robot.omega_max is not None:
        assert (v * k).max() <= robot.omega_max * tol


@pytest.mark.parametrize("seed", range(5))
def test_curvature_bounds_hold_and_tighten(seed: int) -> None:
    spline = _curve(seed)
    t = spline.breakpoints
    gaps = []
    for pieces in (4, 64):
        u = np.concatenate([np.linspace(a, b, pieces + 1)[:-1] for a, b in zip(t[:-1], t[1:])] + [t[-1:]])
        b = curvature_bounds(spline, u[:-1], u[1:])
        inner = u[:-1, None] + np.diff(u)[:, None] * np.linspace(0, 1, 41)[None, :]
        k = np.abs(spline.curvature(inner.ravel())).reshape(inner.shape)
        assert (k.max(axis=1) <= b.k_hi).all() and (k.min(axis=1) >= b.k_lo).all()
        gaps.append(np.max((b.k_hi - k.max(axis=1)) / np.maximum(k.max(axis=1), 1e-9)))
    assert gaps[1] < gaps[0] / 8 and gaps[1] < 2e-2  # 16 x finer: the worst interval at least 8 x tighter


def test_scenario_3_turtlebot_is_never_slower_without_a_limit() -> None:
    """The issue's case: no a_max took 19.148 s, a_max 1 17.307 s, a_max 100 16.145 s; dense 16.139 s."""
    import splinepath as sp

    spline = sp.plan(sp.load_scenario("3"), seed=1).spline
    times = {a: velocity_profile(spline, RobotModel(v_max=0.22, omega_max=2.84, a_max=a)).duration
             for a in (None, 100.0, 1.0)}
    assert times[None] <= times[100.0] <= times[1.0]
    free = RobotModel(v_max=0.22, omega_max=2.84)
    assert times[None] == pytest.approx(dense_duration(spline, free, n=400_001), rel=1e-3)
    # and not with the grid: 5 / 1 / 0.2 mm first steps give one duration
    grid = [velocity_profile(spline, free, ds=ds).duration for ds in (0.005, 0.001, 0.0002)]
    assert max(grid) <= min(grid) * (1 + 2 * PROFILE_RTOL)


def test_a_grid_step_too_fine_is_one_sentence() -> None:
    from splinepath.errors import MotionError

    with pytest.raises(MotionError, match="larger ds"):
        velocity_profile(_curve(0), RobotModel(v_max=1.0), ds=1e-12)
