"""collision.py: the validity checker, exact for segments, against an independent shapely oracle."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from splinepath import CollisionChecker, Scenario

from .conftest import make_scenario, points_clearance, points_in_collision, polyline_collides


def test_wall_crossed_between_two_valid_points_is_a_collision(wall_checker: CollisionChecker) -> None:
    a = np.array([[0.4, 0.3], [0.1, 0.65]])
    b = np.array([[0.6, 0.3], [0.9, 0.69]])
    assert wall_checker.points_valid(np.vstack([a, b])).all()
    np.testing.assert_array_equal(wall_checker.segments_valid(a, b), [False, False])
    # the same segments just over the top of the wall are free
    over_a = np.array([[0.4, 0.75], [0.1, 0.72]])
    over_b = np.array([[0.6, 0.75], [0.9, 0.71]])
    np.testing.assert_array_equal(wall_checker.segments_valid(over_a, over_b), [True, True])


def test_segment_checks_are_batched(wall_checker: CollisionChecker) -> None:
    rng = np.random.default_rng(3)
    a = rng.uniform(0, 1, (500, 2))
    b = rng.uniform(0, 1, (500, 2))
    batch = wall_checker.segments_valid(a, b)
    one = np.array([wall_checker.segments_valid(a[i], b[i])[0] for i in range(0, 500, 25)])
    assert batch.shape == (500,)
    np.testing.assert_array_equal(batch[::25], one)


def test_points_on_obstacle_boundary_are_invalid_on_domain_border_valid(wall_checker: CollisionChecker) -> None:
    pts = np.array([[0.45, 0.3], [0.55, 0.7], [0.5, 0.7], [0.0, 0.5], [1.0, 1.0], [0.3, 0.0]])
    np.testing.assert_array_equal(wall_checker.points_valid(pts), [False, False, False, True, True, True])


@pytest.mark.parametrize(
    "point", [(-1e-9, 0.5), (1.0 + 1e-9, 0.5), (0.5, -0.2), (0.5, 1.3), (np.inf, 0.5), (2.0, 2.0)]
)
def test_points_outside_the_domain_are_invalid(wall_checker: CollisionChecker, point: tuple[float, float]) -> None:
    assert not wall_checker.points_valid(np.array([point]))[0]
    inside = np.array([[0.2, 0.5]])
    assert not wall_checker.segments_valid(inside, np.array([point]))[0]
    assert wall_checker.clearance_of_points(np.array([point]))[0] < 0


def test_segment_along_the_border_is_valid_unless_an_obstacle_touches_the_border(
    wall_checker: CollisionChecker,
) -> None:
    # WALL touches the bottom border: sliding along y = 0 past it is a collision
    assert not wall_checker.segments_valid(np.array([[0.1, 0.0]]), np.array([[0.9, 0.0]]))[0]
    # along the left border there is nothing in the way
    assert wall_checker.segments_valid(np.array([[0.0, 0.0]]), np.array([[0.0, 1.0]]))[0]
    # along the top border, too
    assert wall_checker.segments_valid(np.array([[0.0, 1.0]]), np.array([[1.0, 1.0]]))[0]


def test_obstacles_touching_at_a_corner_block_a_segment_through_the_corner() -> None:
    sc = make_scenario([(0.25, 0.25, 0.5, 0.5), (0.5, 0.5, 0.75, 0.75)], start=(0.1, 0.9), goal=(0.9, 0.1))
    ck = CollisionChecker(sc)
    a, b = np.array([[0.375, 0.625]]), np.array([[0.625, 0.375]])
    assert ck.points_valid(np.vstack([a, b])).all()
    assert not ck.segments_valid(a, b)[0]  # it only touches the shared corner (0.5, 0.5)
    assert polyline_collides(sc, np.vstack([a, b]))
    # there is no gap at a touching corner: shifted a hair either way, the segment enters one of them
    for off in (1e-6, -1e-6):
        a2, b2 = a + [off, off], b + [off, off]
        assert not ck.segments_valid(a2, b2)[0]
        assert polyline_collides(sc, np.vstack([a2, b2]))
    # stopping short of the corner, it is free
    assert ck.segments_valid(a, np.array([[0.49, 0.51]]))[0]


def test_overlapping_and_edge_touching_obstacles() -> None:
    # two rectangles sharing the edge x = 0.5, and a third overlapping both
    sc = make_scenario(
        [(0.25, 0.0, 0.5, 0.5), (0.5, 0.0, 0.75, 0.5), (0.4, 0.4, 0.6, 0.6)], start=(0.1, 0.9), goal=(0.9, 0.9)
    )
    ck = CollisionChecker(sc)
    # down the shared edge: a collision although it is on the boundary of both
    assert not ck.segments_valid(np.array([[0.5, 0.0]]), np.array([[0.5, 0.3]]))[0]
    pts = np.array([[0.5, 0.45], [0.45, 0.55], [0.5, 0.61], [0.24, 0.1], [0.76, 0.1]])
    np.testing.assert_array_equal(ck.points_valid(pts), [False, False, True, True, True])
    # clearance inside the union is 0, agreeing with shapely
    np.testing.assert_allclose(ck.clearance_of_points(pts), points_clearance(sc, pts), atol=1e-14)
    # a segment under the overlap strip at y = 0.605 is free, at y = 0.6 it touches
    assert ck.segments_valid(np.array([[0.1, 0.605]]), np.array([[0.9, 0.605]]))[0]
    assert not ck.segments_valid(np.array([[0.1, 0.6]]), np.array([[0.9, 0.6]]))[0]


def test_clearance_semantics(wall_world: Scenario) -> None:
    # dyadic numbers, so that "exactly at distance c" is exact in floating point
    c = 0.0625
    dy = make_scenario([(0.5, 0.0, 0.625, 0.75)], start=(0.125, 0.125), goal=(0.875, 0.125))
    ck = CollisionChecker(dy, clearance=c)
    # obstacles are grown by c (closed): at distance exactly c a point is invalid
    np.testing.assert_array_equal(
        ck.points_valid(np.array([[0.4375, 0.25], [0.4375 - 1e-9, 0.25], [0.5625, 0.8125], [0.5625, 0.8125 + 1e-9]])),
        [False, True, False, True],
    )
    # the domain is shrunk by c: at distance exactly c from the border a point is still valid
    np.testing.assert_array_equal(
        ck.points_valid(np.array([[0.0625, 0.875], [0.0625 - 1e-9, 0.875], [0.25, 0.96]])), [True, False, False]
    )
    # a segment exactly at distance c above the obstacle touches the grown obstacle
    assert not ck.segments_valid(np.array([[0.25, 0.8125]]), np.array([[0.875, 0.8125]]))[0]
    assert ck.segments_valid(np.array([[0.25, 0.8125 + 1e-9]]), np.array([[0.875, 0.8125 + 1e-9]]))[0]
    c = 0.05
    ck = CollisionChecker(wall_world, clearance=c)
    # a segment passing 0.03 m above the wall: free without clearance, a collision with 0.05
    a, b = np.array([[0.2, 0.73]]), np.array([[0.8, 0.73]])
    assert CollisionChecker(wall_world).segments_valid(a, b)[0]
    assert not ck.segments_valid(a, b)[0]
    assert CollisionChecker(wall_world, clearance=0.029).segments_valid(a, b)[0]
    # a segment passing the wall's corner diagonally at a Euclidean distance just above c
    corner = np.array([0.55, 0.7])
    n = np.array([1.0, 1.0]) / np.sqrt(2)
    p = corner + n * (c + 1e-6)
    t = np.array([1.0, -1.0]) / np.sqrt(2)
    a, b = (p - 0.1 * t)[None], (p + 0.1 * t)[None]
    assert ck.segments_valid(a, b)[0]
    p = corner + n * (c - 1e-6)
    assert not ck.segments_valid((p - 0.1 * t)[None], (p + 0.1 * t)[None])[0]


@pytest.mark.parametrize("clearance", [0.0, 0.02])
def test_segments_valid_agrees_with_shapely(two_walls_world: Scenario, clearance: float) -> None:
    ck = CollisionChecker(two_walls_world, clearance=clearance)
    rng = np.random.default_rng(11)
    a = rng.uniform(-0.05, 1.05, (400, 2))
    b = a + rng.normal(0, 0.2, (400, 2))
    mine = ck.segments_valid(a, b)
    ref = np.array([not polyline_collides(two_walls_world, np.vstack([a[i], b[i]]), clearance) for i in range(400)])
    assert 50 < mine.sum() < 350  # both outcomes occur
    np.testing.assert_array_equal(mine, ref)
    # point validity agrees with the oracle, too
    np.testing.assert_array_equal(ck.points_valid(a), ~points_in_collision(two_walls_world, a, clearance))


def test_clearance_of_points_and_segments_match_shapely(two_walls_world: Scenario) -> None:
    ck = CollisionChecker(two_walls_world)
    rng = np.random.default_rng(5)
    a = rng.uniform(0, 1, (300, 2))
    b = np.clip(a + rng.normal(0, 0.15, (300, 2)), 0, 1)
    np.testing.assert_allclose(ck.clearance_of_points(a), points_clearance(two_walls_world, a), atol=1e-14)
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    obst = np.min([shapely.distance(shapely.box(*ob.bounds), lines) for ob in two_walls_world.obstacles], axis=0)
    border = np.minimum(points_clearance(make_scenario(), a), points_clearance(make_scenario(), b))
    np.testing.assert_allclose(ck.clearance_of_segments(a, b), np.minimum(obst, border), atol=1e-14)


def test_penetration_and_domain_excess_with_clearance(wall_world: Scenario) -> None:
    ck = CollisionChecker(wall_world, clearance=0.02)
    pen = ck.obstacle_penetration_sum(np.array([[0.5, 0.3], [0.44, 0.3], [0.42, 0.3], [0.5, 0.71]]))
    np.testing.assert_allclose(pen, [0.07, 0.01, 0.0, 0.01], atol=1e-14)
    ex = ck.domain_excess(np.array([[0.5, 0.5], [0.01, 0.5], [-0.1, 0.5], [1.1, 1.1]]))
    np.testing.assert_allclose(ex, [0.0, 0.01, 0.12, np.hypot(0.12, 0.12)], atol=1e-14)


def test_world_without_obstacles(open_world: Scenario) -> None:
    ck = CollisionChecker(open_world)
    assert ck.n_obstacles == 0
    assert ck.segments_valid(np.array([[0.0, 0.0]]), np.array([[1.0, 1.0]]))[0]
    assert ck.obstacle_penetration_sum(np.array([[0.5, 0.5]])).tolist() == [0.0]
    np.testing.assert_allclose(ck.clearance_of_points(np.array([[0.5, 0.2]])), [0.2])


@pytest.mark.parametrize("bad", [-0.1, float("nan"), float("inf")])
def test_bad_clearance_raises(wall_world: Scenario, bad: float) -> None:
    with pytest.raises(ValueError, match="clearance must be a finite number >= 0"):
        CollisionChecker(wall_world, clearance=bad)


@pytest.mark.parametrize("clearance", [0.0, 0.015])
@pytest.mark.parametrize("seed", [0, 1])
def test_many_obstacles_some_beyond_the_border_agree_with_shapely(seed: int, clearance: float) -> None:
    """Many small, overlapping obstacles, some sticking out of an off-origin, non-square domain."""
    rng = np.random.default_rng(seed)
    domain = (-1.0, 2.0, 3.0, 4.0)  # 4 m x 2 m
    lo = rng.uniform([-1.3, 1.7], [3.0, 4.0], (60, 2))
    size = rng.uniform(0.02, 0.4, (60, 2))
    rects = [tuple(float(v) for v in r) for r in np.c_[lo, lo + size]]
    pts = rng.uniform([-1.0, 2.0], [3.0, 4.0], (2000, 2))
    # a start and a goal among the random points that are outside every obstacle
    free = pts[~np.array([any(r[0] <= x <= r[2] and r[1] <= y <= r[3] for r in rects) for x, y in pts])]
    sc = make_scenario(rects, start=tuple(free[0]), goal=tuple(free[1]), domain=domain)  # type: ignore[arg-type]
    ck = CollisionChecker(sc, clearance=clearance)
    a = pts[:300]
    b = a + rng.normal(0, 0.3, (300, 2))
    segs = ck.segments_valid(a, b)
    ref = np.array([not polyline_collides(sc, np.vstack([a[i], b[i]]), clearance) for i in range(300)])
    assert 20 < segs.sum() < 280
    np.testing.assert_array_equal(segs, ref)
    np.testing.assert_array_equal(ck.points_valid(pts), ~points_in_collision(sc, pts, clearance))
    np.testing.assert_allclose(ck.clearance_of_points(pts), points_clearance(sc, pts), atol=1e-13)
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    obst = np.min([shapely.distance(shapely.box(*r), lines) for r in rects], axis=0)
    xmin, ymin, xmax, ymax = domain
    border = np.minimum(
        np.minimum(np.minimum(a[:, 0] - xmin, xmax - a[:, 0]), np.minimum(a[:, 1] - ymin, ymax - a[:, 1])),
        np.minimum(np.minimum(b[:, 0] - xmin, xmax - b[:, 0]), np.minimum(b[:, 1] - ymin, ymax - b[:, 1])),
    )
    np.testing.assert_allclose(ck.clearance_of_segments(a, b), np.minimum(obst, border), atol=1e-13)
