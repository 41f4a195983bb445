"""Issue 26: Reeds–Shepp and Dubins shortest paths (``planners/se2/reeds_shepp.py``) against OMPL's
state spaces (live when ``ompl`` imports, else the saved table ``data/car_lengths_ompl.csv``), and
without OMPL: the sampled motion reaches the goal, its length is its segments', its curvature is
at most 1/R, its heading is the car's, and the distances obey the symmetries and lower bounds."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from splinepath.planners.se2.reeds_shepp import dubins, dubins_lengths, reeds_shepp, reeds_shepp_lengths

TABLE = Path(__file__).parent / "data" / "car_lengths_ompl.csv"


def table() -> np.ndarray:
    return np.loadtxt(TABLE, delimiter=",", skiprows=2)


def random_pairs(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = np.column_stack([rng.uniform(-6, 6, n), rng.uniform(-6, 6, n), rng.uniform(-math.pi, math.pi, n)])
    g = np.column_stack([rng.uniform(-6, 6, n), rng.uniform(-6, 6, n), rng.uniform(-math.pi, math.pi, n)])
    g[: n // 3, :2] = s[: n // 3, :2] + rng.uniform(-2.0, 2.0, (n // 3, 2))  # near pairs: the C|C words
    return s, g


def test_lengths_equal_the_saved_ompl_table() -> None:
    t = table()
    assert len(t) >= 200
    for radius in np.unique(t[:, 6]):
        rows = t[t[:, 6] == radius]
        np.testing.assert_allclose(reeds_shepp_lengths(rows[:, :3], rows[:, 3:6], radius), rows[:, 7], rtol=1e-9,
                                   atol=1e-9)
        np.testing.assert_allclose(dubins_lengths(rows[:, :3], rows[:, 3:6], radius), rows[:, 8], rtol=1e-9, atol=1e-9)


def test_lengths_equal_ompls_on_random_poses() -> None:
    ob = pytest.importorskip("ompl.base")
    s, g = random_pairs(240, 7)
    for space, ours in ((ob.ReedsSheppStateSpace(1.7), reeds_shepp_lengths), (ob.DubinsStateSpace(1.7), dubins_lengths)):
        a, b = space.allocState(), space.allocState()
        ref = []
        for p, q in zip(s, g):
            a.setX(p[0]), a.setY(p[1]), a.setYaw(p[2])
            b.setX(q[0]), b.setY(q[1]), b.setYaw(q[2])
            ref.append(space.distance(a, b))
        np.testing.assert_allclose(ours(s, g, 1.7), ref, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("fn", [reeds_shepp, dubins])
def test_the_sampled_motion_reaches_the_goal_along_its_segments(fn) -> None:
    s, g = random_pairs(60, 3)
    radius = 1.3
    for p, q in zip(s, g):
        path = fn(p, q, radius)
        poses, dirs = path.sample(0.02)
        assert np.allclose(poses[0], p)
        assert np.array_equal(poses[-1, :2], q[:2])
        assert math.remainder(poses[-1, 2] - q[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
        # before the goal is written in: the closed forms end there up to rounding
        assert np.hypot(*(poses[-2, :2] - q[:2])) <= 0.02 + 1e-9
        assert path.length == pytest.approx(sum(abs(v) for v in path.lengths), rel=1e-12)
        chords = np.hypot(*np.diff(poses[:, :2], axis=0).T)
        assert chords.max() <= 0.02 + 1e-9
        assert chords.sum() <= path.length + 1e-9  # chords of the arcs
        assert chords.sum() >= path.length * (1 - 1e-4)
        # the heading: the motion's tangent forward, tangent + pi in reverse; the turn <= arc / R
        mid = chords > 1e-9
        tangent = np.arctan2(*np.diff(poses[:, :2], axis=0)[:, ::-1].T)
        heading = 0.5 * (poses[:-1, 2] + poses[1:, 2]) + np.where(dirs[1:] < 0, math.pi, 0.0)
        off = np.abs(np.remainder(tangent - heading + math.pi, 2 * math.pi) - math.pi)
        assert off[mid].max() < 1e-6
        # the chord of an arc of radius >= R turning by a is 2 R' sin(a / 2) >= 2 R sin(a / 2)
        most = 2 * np.arcsin(np.minimum(1.0, chords / (2 * radius)))
        assert (np.abs(np.diff(poses[:, 2]))[mid] <= most[mid] * (1 + 1e-6) + 1e-12).all()
        assert set(path.kinds) <= {-1, 0, 1} and len(path.kinds) <= 5
        if fn is dubins:
            assert all(v > 0 for v in path.lengths) and path.cusps == 0


def test_distances_obey_the_symmetries_and_lower_bounds() -> None:
    s, g = random_pairs(200, 11)
    r = 2.0
    rs, du = reeds_shepp_lengths(s, g, r), dubins_lengths(s, g, r)
    straight = np.hypot(*(g[:, :2] - s[:, :2]).T)
    assert (rs >= straight - 1e-9).all() and (du >= rs - 1e-9).all()
    turn = np.abs(np.remainder(g[:, 2] - s[:, 2] + math.pi, 2 * math.pi) - math.pi)
    assert (rs >= r * turn - 1e-9).all()  # the heading turns at most 1/R a metre
    np.testing.assert_allclose(reeds_shepp_lengths(g, s, r), rs, rtol=1e-9)  # reversible: the same both ways
    mirror = np.array([1.0, -1.0, -1.0])
    np.testing.assert_allclose(reeds_shepp_lengths(s * mirror, g * mirror, r), rs, rtol=1e-9)
    np.testing.assert_allclose(dubins_lengths(s * mirror, g * mirror, r), du, rtol=1e-9)
    # a rigid motion of both poses changes nothing; the radius scales
    c, sn, shift = math.cos(0.7), math.sin(0.7), np.array([3.0, -1.0])

    def moved(p: np.ndarray) -> np.ndarray:
        xy = p[:, :2] @ np.array([[c, sn], [-sn, c]]) + shift
        return np.column_stack([xy, p[:, 2] + 0.7])

    np.testing.assert_allclose(reeds_shepp_lengths(moved(s), moved(g), r), rs, rtol=1e-9)
    twice = np.array([2.0, 2.0, 1.0])
    np.testing.assert_allclose(reeds_shepp_lengths(s * twice, g * twice, 2 * r), 2 * rs, rtol=1e-9)


def test_known_words() -> None:
    r = 1.0
    ahead = reeds_shepp((0, 0, 0), (5, 0, 0), r)
    assert ahead.word == "S+" and ahead.length == pytest.approx(5.0)
    behind = reeds_shepp((0, 0, 0), (-5, 0, 0), r)
    assert behind.word == "S-" and behind.cusps == 0
    assert dubins((0, 0, 0), (-5, 0, 0), r).length > 5.0 + 2 * math.pi - 1e-9  # it must turn round
    quarter = reeds_shepp((0, 0, 0), (1, 1, math.pi / 2), r)
    assert quarter.word == "L+" and quarter.length == pytest.approx(math.pi / 2)
    side = reeds_shepp((0, 0, 0), (0, 1.5, 0), 4.0)  # sideways: a cusp is needed
    assert side.cusps >= 1
    assert reeds_shepp((1, 2, 3), (1, 2, 3), r).length == 0.0


def test_bad_input_is_refused() -> None:
    with pytest.raises(ValueError, match="turn radius"):
        reeds_shepp((0, 0, 0), (1, 0, 0), 0.0)
    with pytest.raises(ValueError, match="finite"):
        reeds_shepp_lengths([[0, 0, math.nan]], [[1, 0, 0]], 1.0)
    with pytest.raises(ValueError, match="step"):
        reeds_shepp((0, 0, 0), (1, 0, 0), 1.0).sample(0.0)
