"""objective.py: penalties of eqs. (6) and (7) and Cr of eq. (8), for a whole swarm at once."""

from __future__ import annotations

import numpy as np
import pytest

from splinepath import CollisionChecker, PathSpline, Scenario
from splinepath.methods.paper.objective import (
    DELTA_DOMAIN,
    DELTA_OBSTACLE,
    CrObjective,
    domain_penalty,
    obstacle_penalty,
    shift_bounds,
)
from splinepath.curves.spline import polyline_length

from .conftest import make_scenario

# over the wall of ``wall_world`` (0.45..0.55 x 0..0.7) with 0.1 m to spare
OVER_WALL = np.array([[0.1, 0.1], [0.3, 0.8], [0.7, 0.8], [0.9, 0.1]])


def test_paper_weights() -> None:
    assert DELTA_DOMAIN == 1e15 and DELTA_OBSTACLE == 1e10


def test_shift_bounds_follow_the_domain() -> None:
    b = shift_bounds(3, (1.0, 1.0))
    assert b.shape == (6, 2)
    np.testing.assert_allclose(b, [[-0.1, 0.1]] * 6)  # the paper's [-0.1, 0.1] on its 1 m square
    b = shift_bounds(2, (4.0, 2.0), fraction=0.05)
    np.testing.assert_allclose(b, [[-0.2, 0.2], [-0.1, 0.1], [-0.2, 0.2], [-0.1, 0.1]])


def test_penalties_are_zero_for_a_valid_curve(wall_checker: CollisionChecker) -> None:
    samples = PathSpline(OVER_WALL).sample(100)[None]
    assert wall_checker.points_valid(samples[0]).all()
    assert domain_penalty(samples, wall_checker)[0] == 0.0
    assert obstacle_penalty(samples, wall_checker)[0] == 0.0


def test_obstacle_penalty_is_summed_depth_and_grows_with_penetration(wall_checker: CollisionChecker) -> None:
    # a horizontal line of samples at height y crossing the wall (0.45 <= x <= 0.55, y <= 0.7)
    x = np.linspace(0.3, 0.7, 41)  # samples every 0.01 m; 11 of them in [0.45, 0.55]
    pens = []
    ys = (0.75, 0.7, 0.69, 0.68, 0.67, 0.66, 0.65, 0.6, 0.5)
    for y in ys:
        s = np.c_[x, np.full_like(x, y)][None]
        pens.append(obstacle_penalty(s, wall_checker)[0])
    assert pens[0] == 0.0 and pens[1] == 0.0  # above, and on the wall's top edge: depth 0 (eq. 7)
    # deeper below the top edge, larger; once the depth exceeds half the wall's thickness
    # (0.05 m), the nearest edge is a side and the penalty stops growing
    assert all(b > a for a, b in zip(pens[1:7], pens[2:7]))
    assert pens[6] == pytest.approx(pens[7]) == pytest.approx(pens[8])
    # eq. (7): each sample inside adds its distance to the nearest edge
    y = 0.67
    inside = x[(x >= 0.45 - 1e-12) & (x <= 0.55 + 1e-12)]
    expected = np.minimum(np.minimum(inside - 0.45, 0.55 - inside), np.minimum(y - 0.0, 0.7 - y)).clip(0).sum()
    assert pens[4] == pytest.approx(expected, rel=1e-12)


def test_domain_penalty_grows_with_the_excess(wall_checker: CollisionChecker) -> None:
    base = np.c_[np.linspace(0.1, 0.3, 10), np.full(10, 0.9)]
    values = []
    for e in (0.0, 0.01, 0.05, 0.2):
        s = base.copy()
        s[3, 1] = 1.0 + e  # one sample above the top border by e
        s[6, 0] = -e  # another left of the left border by e
        values.append(domain_penalty(s[None], wall_checker)[0])
    np.testing.assert_allclose(values, [0.0, 0.02, 0.1, 0.4], atol=1e-14)
    # beyond a corner the excess is Euclidean, so it keeps growing (the paper's min-of-sides would not)
    corner = np.array([[[-0.3, -0.4]]])
    assert domain_penalty(corner, wall_checker)[0] == pytest.approx(0.5)


def test_penalties_are_vectorized_over_the_swarm(wall_checker: CollisionChecker) -> None:
    rng = np.random.default_rng(0)
    swarm = rng.uniform(-0.2, 1.2, (7, 30, 2))
    both = np.c_[domain_penalty(swarm, wall_checker), obstacle_penalty(swarm, wall_checker)]
    rows = np.array(
        [[domain_penalty(s[None], wall_checker)[0], obstacle_penalty(s[None], wall_checker)[0]] for s in swarm]
    )
    np.testing.assert_array_equal(both, rows)
    assert (both > 0).any(axis=0).all() and (both == 0).any()  # both penalties occur, and not everywhere


def test_cr_is_length_over_reference_for_a_valid_curve(wall_checker: CollisionChecker) -> None:
    ref = 2.0
    obj = CrObjective(OVER_WALL, ref, wall_checker, n_samples=100)
    shifts = np.zeros((1, obj.dimension))
    samples = PathSpline(OVER_WALL).sample(100)
    assert obj(shifts)[0] == pytest.approx(polyline_length(samples) / ref, rel=1e-12)
    # a valid shifted curve too
    sh = np.array([[0.02, -0.03, -0.01, 0.04]])
    knots = obj.knots(sh)[0]
    assert CollisionChecker(wall_checker.scenario).points_valid(PathSpline(knots).sample(100)).all()
    assert obj(sh)[0] == pytest.approx(polyline_length(PathSpline(knots).sample(100)) / ref, rel=1e-12)


def test_knots_move_inner_points_only(wall_checker: CollisionChecker) -> None:
    obj = CrObjective(OVER_WALL, 1.0, wall_checker)
    assert obj.n_free == 2 and obj.dimension == 4
    k = obj.knots(np.array([[0.01, 0.02, 0.03, 0.04], [0.0, 0.0, 0.0, 0.0]]))
    assert k.shape == (2, 4, 2)
    np.testing.assert_array_equal(k[:, 0], OVER_WALL[[0, 0]])
    np.testing.assert_array_equal(k[:, -1], OVER_WALL[[-1, -1]])
    np.testing.assert_allclose(k[0, 1:3], OVER_WALL[1:3] + [[0.01, 0.02], [0.03, 0.04]])
    np.testing.assert_array_equal(k[1], OVER_WALL)
    assert obj.samples(np.zeros((3, 4))).shape == (3, 100, 2)


def test_cr_grows_as_the_curve_sinks_into_the_wall(wall_checker: CollisionChecker) -> None:
    base = np.array([[0.1, 0.1], [0.5, 0.8], [0.9, 0.1]])
    obj = CrObjective(base, 1.5, wall_checker, n_samples=100)
    dys = np.array([0.0, -0.05, -0.1, -0.11, -0.12, -0.13])  # apex from 0.8 down to 0.67
    cr = obj(np.c_[np.zeros_like(dys), dys])
    lengths = np.array([polyline_length(s) for s in obj.samples(np.c_[np.zeros_like(dys), dys])])
    valid = wall_checker.points_valid(obj.samples(np.c_[np.zeros_like(dys), dys]).reshape(-1, 2)).reshape(6, -1).all(1)
    np.testing.assert_array_equal(valid, [True, True, False, False, False, False])
    np.testing.assert_allclose(cr[:2], lengths[:2] / 1.5, rtol=1e-12)  # clear of the wall: no penalty
    # in the wall the penalty dominates and grows with the depth
    assert 1e6 < cr[2] < cr[3] < cr[4] < cr[5]
    pen = obstacle_penalty(obj.samples(np.c_[np.zeros_like(dys), dys]), wall_checker)
    np.testing.assert_allclose(cr, (lengths + DELTA_OBSTACLE * pen) / 1.5, rtol=1e-12)


def test_domain_violation_outweighs_obstacle_violation() -> None:
    sc = make_scenario([(0.4, 0.4, 0.6, 0.6)], start=(0.1, 0.5), goal=(0.9, 0.5))
    ck = CollisionChecker(sc)
    base = np.array([[0.1, 0.5], [0.5, 0.5], [0.9, 0.5]])
    obj = CrObjective(base, 1.0, ck)
    # straight through the middle of the obstacle vs. a centimetre outside the domain
    through = obj(np.array([[0.0, 0.0]]))[0]
    sc2 = make_scenario([], start=(0.1, 0.98), goal=(0.9, 0.98))
    obj2 = CrObjective(np.array([[0.1, 0.98], [0.5, 0.98], [0.9, 0.98]]), 1.0, CollisionChecker(sc2))
    out = obj2(np.array([[0.0, 0.03]]))[0]  # the arc rises 1 cm above the top border
    assert out > through > 1e8


def test_penalties_respect_clearance(wall_world: Scenario) -> None:
    line = np.c_[np.linspace(0.3, 0.7, 41), np.full(41, 0.72)][None]  # 2 cm above the wall
    assert obstacle_penalty(line, CollisionChecker(wall_world))[0] == 0.0
    x = np.linspace(0.3, 0.7, 41)
    # Euclidean 5 cm (the default): depth 0.05 - distance to the wall [0.45, 0.55] x [0, 0.7]
    pen = obstacle_penalty(line, CollisionChecker(wall_world, clearance=0.05))[0]
    dist = np.hypot(np.maximum(np.maximum(0.45 - x, x - 0.55), 0.0), 0.02)
    assert pen == pytest.approx(np.maximum(0.05 - dist, 0.0).sum(), rel=1e-9)
    # square 5 cm: inside the wall grown into [0.4, 0.6] x [0, 0.75], depth to its nearest side
    pen = obstacle_penalty(line, CollisionChecker(wall_world, clearance=0.05, clearance_shape="square"))[0]
    grown = np.minimum(np.minimum(x - 0.4, 0.6 - x), 0.03)
    assert pen == pytest.approx(np.maximum(grown, 0.0).sum(), rel=1e-9)
    near_border = np.array([[[0.5, 0.97]]])
    assert domain_penalty(near_border, CollisionChecker(wall_world))[0] == 0.0
    assert domain_penalty(near_border, CollisionChecker(wall_world, clearance=0.05))[0] == pytest.approx(0.02)


def test_two_knots_have_nothing_to_move(wall_checker: CollisionChecker) -> None:
    # U = 2 (p_RRT* diluted to start and goal): the objective still evaluates, Cr = 1 for a free line
    line = np.array([[0.1, 0.8], [0.9, 0.8]])
    obj = CrObjective(line, polyline_length(line), wall_checker)
    assert obj.n_free == 0 and obj.dimension == 0
    assert obj.knots(np.zeros((3, 0))).shape == (3, 2, 2)
    np.testing.assert_allclose(obj(np.zeros((1, 0))), [1.0], rtol=1e-12)


def test_one_flat_row_of_shifts_is_one_particle(wall_checker: CollisionChecker) -> None:
    obj = CrObjective(OVER_WALL, 1.0, wall_checker)
    flat = np.array([0.01, 0.02, 0.03, 0.04])
    np.testing.assert_array_equal(obj.knots(flat), obj.knots(flat[None]))
