"""motion/: the robot model, the time-optimal velocity profile, trajectories and their outputs (issue 11)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from splinepath import PathSpline
from splinepath.errors import MotionError, TurnTooTight
from splinepath.motion import (
    TURTLEBOT3_BURGER,
    ProfileMethod,
    RobotModel,
    durations_table,
    forward_backward,
    motion_dict,
    nav_path_dict,
    robot_from_dict,
    toppra_profile,
    trajectory_csv,
    trajectory_of,
    velocity_profile,
)
from splinepath.curves.spline import heading_tangent

WAVE = np.array([[0.0, 0.0], [2.0, 1.0], [4.0, -1.0], [6.0, 2.0], [8.0, 0.0]])
LINE = np.array([[0.0, 0.0], [1.0, 0.0]])
FULL = RobotModel(v_max=1.0, a_max=0.5, a_lat_max=0.3, omega_max=0.8, track_width=0.3, wheel_v_max=0.9)


def test_straight_line_durations_are_the_textbook_ones() -> None:
    line = PathSpline(LINE)
    # trapezoid: 0.5 s up to 0.5 m/s over 0.125 m, 1.5 s cruising, 0.5 s down
    assert trajectory_of(line, RobotModel(v_max=0.5, a_max=1.0)).duration == pytest.approx(2.5, rel=1e-12)
    # triangle: never reaches v_max; 2 sqrt(L / a)
    assert trajectory_of(line, RobotModel(v_max=5.0, a_max=1.0)).duration == pytest.approx(2.0, rel=1e-3)
    # no acceleration limit: L / v_max (the speed jumps from rest), to the profile's tolerance, on any grid
    for ds in (0.2, 0.005, 1e-4):
        p = velocity_profile(line, RobotModel(v_max=0.25), ds=ds)
        assert 4.0 <= p.duration <= 4.0 * (1 + 1e-4) and p.duration_lower_bound == pytest.approx(4.0, rel=1e-12)
    # a start speed
    tr = trajectory_of(line, RobotModel(v_max=0.5, a_max=1.0, start_speed=0.5, end_speed=0.5))
    assert tr.duration == pytest.approx(2.0, rel=1e-12)
    assert tr.profile.v[0] == tr.profile.v[-1] == 0.5


def test_forward_backward_is_the_pointwise_min_of_both_envelopes() -> None:
    cap = np.array([9.0, 9.0, 0.5, 9.0, 9.0, 9.0])
    x = forward_backward(0.5 * np.arange(6), cap, a_max=1.0, x_start=0.0, x_end=0.0)
    np.testing.assert_allclose(x, [0.0, 1.0, 0.5, 1.5, 1.0, 0.0])
    # on a non-uniform grid, the same envelopes
    y = forward_backward(np.array([0.0, 0.1, 1.0, 1.2]), np.full(4, 9.0), a_max=1.0, x_start=0.0, x_end=0.0)
    np.testing.assert_allclose(y, [0.0, 0.2, 0.4, 0.0])


@pytest.mark.parametrize("robot", [FULL, RobotModel(v_max=0.22, omega_max=2.84), RobotModel(v_max=2.0, a_max=3.0, a_lat_max=1.0)])
def test_the_profile_never_exceeds_a_limit_at_dense_samples(robot: RobotModel) -> None:
    tr = trajectory_of(PathSpline(WAVE), robot, ds=0.02)
    st = tr.at(np.linspace(0.0, tr.duration, 20001))
    tol = 1e-9
    assert st.v.max() <= robot.v_max * (1 + tol)
    if robot.a_max is not None:
        assert np.abs(st.a).max() <= robot.a_max * (1 + tol)
    k = np.abs(st.curvature)
    if robot.a_lat_max is not None:
        assert (st.v**2 * k).max() <= robot.a_lat_max * (1 + tol)
    if robot.omega_max is not None:
        assert np.abs(st.omega).max() <= robot.omega_max * (1 + tol)
    if robot.wheel_v_max is not None and robot.track_width is not None:
        wheels = np.abs(st.v[:, None] + np.outer(st.omega, [-0.5, 0.5]) * robot.track_width)
        assert wheels.max() <= robot.wheel_v_max * (1 + tol)
    # the samples are consistent: s(t) increases and ds/dt = v (but for the jumps of a robot without a_max)
    assert (np.diff(st.s) >= 0).all()
    mid = 0.5 * (st.v[1:] + st.v[:-1])
    smooth = slice(None) if robot.a_max is not None else slice(2, -2)
    np.testing.assert_allclose(np.diff(st.s)[smooth], (mid * np.diff(st.t))[smooth], atol=1e-6)
    assert st.v[0] == robot.start_speed and st.v[-1] == pytest.approx(robot.end_speed, abs=1e-9)


@pytest.mark.parametrize("seed", range(3))
def test_random_paths_keep_every_limit(seed: int) -> None:
    rng = np.random.default_rng(seed)
    knots = np.cumsum(rng.uniform(-1.0, 1.0, (8, 2)), axis=0)
    tr = trajectory_of(PathSpline(knots), FULL, ds=0.01)
    st = tr.at(np.linspace(0.0, tr.duration, 20001))
    k = np.abs(st.curvature)
    tol = 1 + 1e-9
    assert st.v.max() <= FULL.v_max * tol and np.abs(st.a).max() <= FULL.a_max * tol
    assert (st.v**2 * k).max() <= FULL.a_lat_max * tol
    assert np.abs(st.omega).max() <= FULL.omega_max * tol
    assert (st.v * (1 + 0.5 * FULL.track_width * k)).max() <= FULL.wheel_v_max * tol


def test_the_profile_is_tight_somewhere() -> None:
    """Time-optimal: at every sample one limit binds (the speed cap or the acceleration)."""
    tr = trajectory_of(PathSpline(WAVE), FULL, ds=0.02)
    p = tr.profile
    on_cap = p.v >= p.v_cap * (1 - 1e-9)
    accel = np.abs(p.a) >= FULL.a_max * (1 - 1e-9)
    binding = on_cap.copy()
    binding[:-1] |= accel
    binding[1:] |= accel
    assert binding.all()


def test_agrees_with_toppra_on_the_same_limits() -> None:
    pytest.importorskip("toppra")
    sp = PathSpline(WAVE)
    ours = velocity_profile(sp, FULL, ds=0.02)
    theirs = toppra_profile(sp, FULL, ds=0.02)
    assert ours.method is ProfileMethod.FORWARD_BACKWARD and theirs.method is ProfileMethod.TOPPRA
    assert theirs.duration == pytest.approx(ours.duration, rel=5e-3)
    np.testing.assert_allclose(theirs.v, ours.v, atol=0.02)


def test_speed_dependent_limits_go_to_toppra_and_slow_the_motion() -> None:
    pytest.importorskip("toppra")
    sp = PathSpline(WAVE)
    base = velocity_profile(sp, FULL, ds=0.02)
    slow = RobotModel(v_max=1.0, a_max=0.5, a_lat_max=0.3, omega_max=0.8, alpha_max=0.2)
    p = velocity_profile(sp, slow, ds=0.02)
    assert p.method is ProfileMethod.TOPPRA and p.duration > base.duration
    # alpha = a kappa + v^2 dkappa/ds at both ends of every interval: TOPP-RA keeps it in the spline's
    # parameter; in the arc-length profile it holds to the grid's resolution
    par = p.param
    d1, d2, d3 = sp(par, 1), sp(par, 2), sp(par, 3)
    speed = np.hypot(*d1.T)
    c12 = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    c13 = d1[:, 0] * d3[:, 1] - d1[:, 1] * d3[:, 0]
    kappa = c12 / speed**3
    dkappa = (c13 / speed**3 - 3 * c12 * (d1 * d2).sum(axis=1) / speed**5) / speed
    for end in (slice(None, -1), slice(1, None)):
        alpha = p.a * kappa[end] + p.v[end] ** 2 * dkappa[end]
        assert np.abs(alpha).max() <= 0.2 * 1.1
    assert np.abs(alpha).max() >= 0.2 * 0.95  # and it binds
    wheels = RobotModel(v_max=1.0, a_max=0.5, track_width=0.3, wheel_v_max=0.9, wheel_a_max=0.3)
    pw = velocity_profile(sp, wheels, ds=0.02)
    assert pw.method is ProfileMethod.TOPPRA and pw.duration > base.duration


def test_stream_is_at_a_fixed_rate_and_ends_at_the_goal() -> None:
    tr = trajectory_of(PathSpline(WAVE), FULL, ds=0.02)
    st = tr.stream(10.0)
    np.testing.assert_allclose(np.diff(st.t)[:-1], 0.1, atol=1e-12)
    assert st.t[-1] == tr.duration and 0 < st.t[-1] - st.t[-2] <= 0.1
    np.testing.assert_allclose(st.xy[-1], WAVE[-1], atol=1e-9)
    with pytest.raises(MotionError):
        tr.stream(0.0)
    with pytest.raises(MotionError):
        tr.at(tr.duration + 1.0)


def test_headings_follow_the_clamped_ends() -> None:
    sp = PathSpline(WAVE, start_tangent=heading_tangent(math.pi / 2), end_tangent=heading_tangent(-math.pi / 2))
    st = trajectory_of(sp, FULL).stream(20.0)
    assert st.yaw[0] == pytest.approx(math.pi / 2, abs=1e-12)
    assert st.yaw[-1] == pytest.approx(-math.pi / 2, abs=1e-12)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"v_max": 0.0}, "v_max must be a finite number > 0"),
        ({"v_max": -1.0}, "v_max"),
        ({"v_max": 1.0, "a_max": -2.0}, "a_max"),
        ({"v_max": 1.0, "omega_max": float("nan")}, "omega_max"),
        ({"v_max": 1.0, "radius": -0.1}, "radius"),
        ({"v_max": 1.0, "start_speed": 2.0}, "start_speed 2 m/s is above v_max"),
        ({"v_max": 1.0, "wheel_v_max": 0.5}, "track_width"),
    ],
)
def test_bad_robots_are_one_sentence(kwargs: dict[str, float], match: str) -> None:
    with pytest.raises(MotionError, match=match):
        RobotModel(**kwargs)


def test_impossible_combinations_are_refused() -> None:
    sp = PathSpline(WAVE, start_tangent=heading_tangent(0.0))
    curvy = PathSpline(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]))
    k0 = abs(float(curvy.curvature(np.array([0.5 * curvy.duration]))[0]))
    with pytest.raises(TurnTooTight, match="min_turn_radius"):
        trajectory_of(curvy, RobotModel(v_max=1.0, min_turn_radius=2.0 / k0))
    # a start speed the yaw-rate limit forbids where the path starts curving
    start_curved = PathSpline(WAVE, start_tangent=heading_tangent(1.5))
    k_start = abs(float(start_curved.curvature(np.array([0.0]))[0]))
    with pytest.raises(MotionError, match="start_speed"):
        trajectory_of(start_curved, RobotModel(v_max=1.0, omega_max=0.5 * k_start, start_speed=1.0))
    assert trajectory_of(sp, FULL).duration > 0
    with pytest.raises(MotionError, match="zero length"):
        trajectory_of(PathSpline(np.array([[1.0, 1.0], [1.0, 1.0]])), FULL)


def test_robot_from_dict() -> None:
    assert robot_from_dict({"v_max": 0.22, "omega_max": 2.84}) == TURTLEBOT3_BURGER
    for bad, match in (([1], "mapping"), ({"v_max": 1, "speed": 2}, "unknown key"), ({"a_max": 0}, "a_max")):
        with pytest.raises(MotionError, match=match):
            robot_from_dict(bad)
    # a robot need not be timed: without v_max it has no trajectory, and a plan refuses its drive limits
    assert not robot_from_dict({"radius": 0.1}).timed
    from splinepath.errors import SettingsError
    from splinepath.pipeline import check_options

    with pytest.raises(SettingsError, match="a_max is a drive field.*needs --v-max"):
        check_options(a_max=1.0)


def test_exports() -> None:
    tr = trajectory_of(PathSpline(WAVE), FULL, ds=0.02)
    st = tr.stream(5.0)
    nav = nav_path_dict(st, frame_id="odom")
    assert nav["header"]["frame_id"] == "odom" and len(nav["poses"]) == st.t.size
    q = nav["poses"][3]["pose"]["orientation"]
    assert q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2 + q["w"] ** 2 == pytest.approx(1.0)
    assert 2 * math.atan2(q["z"], q["w"]) == pytest.approx(st.yaw[3])
    stamp = nav["poses"][-1]["header"]["stamp"]
    assert stamp["sec"] + 1e-9 * stamp["nanosec"] == pytest.approx(tr.duration, abs=1e-9)
    csv = trajectory_csv(st).splitlines()
    assert csv[0] == "t,x,y,yaw,v,omega,a" and len(csv) == st.t.size + 1
    assert [float(v) for v in csv[-1].split(",")][:3] == pytest.approx([tr.duration, 8.0, 0.0], abs=1e-6)
    data = json.loads(json.dumps(motion_dict(tr, rate=5.0, pose_ds=0.5)))
    assert data["poses"][0] == pytest.approx([0.0, 0.0, math.atan2(*tr.spline(0.0, 1)[::-1])])
    assert data["trajectory"]["duration_s"] == tr.duration and len(data["trajectory"]["samples"]["t"]) == st.t.size


def test_durations_table() -> None:
    def fake(name: str, method: str, knots: np.ndarray) -> SimpleNamespace:
        return SimpleNamespace(scenario=SimpleNamespace(name=name), method=method, spline=PathSpline(knots))

    results = [fake("one", "certified", LINE), fake("one", "paper", 2 * LINE), fake("two", "paper", WAVE)]
    md = durations_table(results, TURTLEBOT3_BURGER).splitlines()
    assert md[0].startswith("| scenario | paper duration (s)")
    # 2 m at 0.22 m/s (the speed jumps from rest and back to it); paper first
    paper_s, paper_m = md[2].split(" | ")[1:3]
    assert float(paper_s) == pytest.approx(2.0 / 0.22, abs=1e-3 + 1e-4 * 2.0 / 0.22) and paper_m == "2.0000"
    assert md[3].endswith("| - | - | 0 |")
    csv = durations_table(results, TURTLEBOT3_BURGER, fmt="csv")
    row = csv.splitlines()[1].split(",")
    assert row[0] == "one" and row[2:4] == ["2.0000", "1"] and row[5:7] == ["1.0000", "1"]
    for got, want in ((row[1], 2.0 / 0.22), (row[4], 1.0 / 0.22)):  # within the profile's rtol, at 3 decimals
        assert float(got) == pytest.approx(want, abs=1e-3 + 1e-4 * want)


def test_plots_and_animation(tmp_path: Path) -> None:
    from splinepath.io.motion_plots import animate, plot_path_by_speed, plot_speed
    from splinepath.io.plotting import new_figure

    tr = trajectory_of(PathSpline(WAVE), RobotModel(v_max=1.0, a_max=0.5, radius=0.3), ds=0.05)
    _, (a, b) = new_figure(1, 2)
    plot_speed(tr, a)
    plot_path_by_speed(tr, b)
    gif = tmp_path / "drive.gif"
    assert animate(tr, gif, max_frames=4, dpi=40) == 4
    assert gif.read_bytes()[:6] == b"GIF89a"
