"""The checker's grid index gives exactly the brute-force answers.

The reference is the all-pairs numpy code in :mod:`splinepath.geometry`, which
the checker used before it had an index; the kernels must agree with it
bitwise (the same formulas, fewer pairs), on random worlds of every density
and scale and on the points where rounding bites: corners, edges, cell
borders.
"""

from __future__ import annotations

import numpy as np
import pytest

from splinepath import CollisionChecker, Rectangle, Scenario
from splinepath import geometry as g


def random_world(rng: np.random.Generator, m: int, size: float, *, big: bool = False) -> Scenario:
    """``m`` random rectangles, some past the border, in a ``size`` square."""
    side = (0.3 if big else 0.6 / np.sqrt(max(m, 1))) * size
    xy = rng.uniform(-0.1, 1.0, (m, 2)) * size
    wh = rng.uniform(0.05, 1.0, (m, 2)) * side
    rects = [Rectangle(x, y, x + w, y + h) for (x, y), (w, h) in zip(xy, wh)]
    free = [(x, y) for x, y in rng.uniform(0, size, (200, 2))
            if not any(r.x0 <= x <= r.x1 and r.y0 <= y <= r.y1 for r in rects)]
    return Scenario("random", (0.0, 0.0, size, size), free[0], free[1], tuple(rects))


def probes(rng: np.random.Generator, sc: Scenario, checker: CollisionChecker, n: int) -> tuple[np.ndarray, ...]:
    """Points and segments, with corners, edge points and cell borders among them."""
    size = sc.extent[0]
    pts = rng.uniform(-0.1, 1.1, (n, 2)) * size
    special = [sc.corners]
    if sc.rects.size:
        r = sc.rects
        special.append(np.stack([0.5 * (r[:, 0] + r[:, 2]), r[:, 1]], axis=1))  # bottom-edge midpoints
        special.append(np.stack([r[:, 2], 0.5 * (r[:, 1] + r[:, 3])], axis=1))  # right-edge midpoints
    ox, oy, cw, ch = checker.grid.frame
    k = np.arange(checker.grid.nx + 1)
    special.append(np.stack([ox + k * cw, np.full(k.size, 0.37 * size)], axis=1))  # on cell borders
    special = np.concatenate(special)[: n // 2]
    pts[: special.shape[0]] = special
    a = rng.uniform(-0.1, 1.1, (n, 2)) * size
    b = a + rng.normal(0.0, 0.05, (n, 2)) * size
    q = n // 8
    b[:q] = a[:q] + rng.normal(0.0, 0.4, (q, 2)) * size  # long segments
    b[q : 2 * q, 0] = a[q : 2 * q, 0]  # vertical
    b[2 * q : 3 * q, 1] = a[2 * q : 3 * q, 1]  # horizontal
    b[3 * q : 4 * q] = a[3 * q : 4 * q]  # degenerate: a point
    a[4 * q : 4 * q + special.shape[0] // 2] = special[: special.shape[0] // 2]  # from corners
    if sc.rects.size:  # along obstacle edges, corner to corner
        r = sc.rects[: q]
        a[5 * q : 5 * q + r.shape[0]] = r[:, [0, 1]]
        b[5 * q : 5 * q + r.shape[0]] = r[:, [2, 1]]
    return pts, a, b


def brute(sc: Scenario, c: float, pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> dict[str, np.ndarray]:
    rects, dom = sc.rects, sc.domain
    out = {}
    ok = g.box_inner_distance(pts, dom) >= c
    if rects.size:
        ok &= (g.point_rect_distance(pts, rects) > c).all(axis=1)
    out["points_valid"] = ok
    ok = (g.box_inner_distance(a, dom) >= c) & (g.box_inner_distance(b, dom) >= c)
    if rects.size:
        if c == 0.0:
            ok &= ~g.segment_rect_intersects(a, b, rects).any(axis=1)
        else:
            ok &= ~(g.segment_rect_distance(a, b, rects) <= c).any(axis=1)
    out["segments_valid"] = ok
    cl = g.box_inner_distance(pts, dom)
    if rects.size:
        cl = np.minimum(cl, g.point_rect_distance(pts, rects).min(axis=1))
    out["clearance_of_points"] = cl
    cl = np.minimum(g.box_inner_distance(a, dom), g.box_inner_distance(b, dom))
    if rects.size:
        cl = np.minimum(cl, g.segment_rect_distance(a, b, rects).min(axis=1))
    out["clearance_of_segments"] = cl
    grown = rects + np.array([-c, -c, c, c]) if c else rects
    out["obstacle_penetration"] = g.point_rect_penetration(pts, grown)
    xmin, ymin, xmax, ymax = dom
    out["domain_excess"] = g.box_outside_distance(pts, (xmin + c, ymin + c, xmax - c, ymax - c))
    return out


CASES = [
    (m, size, c, big, seed)
    for seed, (m, size, big) in enumerate(
        [(0, 1.0, False), (1, 1.0, True), (5, 1.0, True), (17, 1.0, True), (40, 10.0, False),
         (300, 1.0, False), (300, 1000.0, False), (1200, 1.0, False), (60, 0.01, True)]
    )
    for c in (0.0, 0.013)
]


@pytest.mark.parametrize(("m", "size", "clearance_frac", "big", "seed"), CASES)
def test_every_query_equals_brute_force(m: int, size: float, clearance_frac: float, big: bool, seed: int) -> None:
    rng = np.random.default_rng(seed)
    sc = random_world(rng, m, size, big=big)
    c = clearance_frac * size
    checker = CollisionChecker(sc, clearance=c)
    pts, a, b = probes(rng, sc, checker, 1500)
    ref = brute(sc, c, pts, a, b)
    np.testing.assert_array_equal(checker.points_valid(pts), ref["points_valid"])
    np.testing.assert_array_equal(checker.segments_valid(a, b), ref["segments_valid"])
    np.testing.assert_array_equal(checker.clearance_of_points(pts), ref["clearance_of_points"])
    np.testing.assert_array_equal(checker.clearance_of_segments(a, b), ref["clearance_of_segments"])
    np.testing.assert_array_equal(checker.obstacle_penetration(pts), ref["obstacle_penetration"])
    np.testing.assert_array_equal(checker.domain_excess(pts), ref["domain_excess"])
    np.testing.assert_allclose(
        checker.obstacle_penetration_sum(pts), ref["obstacle_penetration"].sum(axis=1), rtol=1e-14, atol=0
    )
    deepest = ref["obstacle_penetration"].max(axis=1) if m else np.zeros(pts.shape[0])
    np.testing.assert_array_equal(checker.obstacle_penetration_max(pts), deepest)


def test_each_rectangle_is_listed_in_every_cell_it_touches() -> None:
    rng = np.random.default_rng(7)
    sc = random_world(rng, 500, 1.0)
    pad = 0.02
    grid = g.build_grid(sc.rects, sc.domain, pad=pad)
    ox, oy, cw, ch = grid.frame
    assert grid.nx * grid.ny > 1
    for cy in range(grid.ny):
        for cx in range(grid.nx):
            c = cy * grid.nx + cx
            listed = set(grid.items[grid.start[c] : grid.start[c + 1]].tolist())
            x0, y0 = ox + cx * cw, oy + cy * ch
            r = sc.rects
            touches = (r[:, 0] - pad <= x0 + cw) & (r[:, 2] + pad >= x0) & (r[:, 1] - pad <= y0 + ch) & (
                r[:, 3] + pad >= y0
            )
            assert set(np.flatnonzero(touches).tolist()) <= listed
            assert sorted(listed) == list(grid.items[grid.start[c] : grid.start[c + 1]])


def test_grid_resolution_follows_the_obstacle_count() -> None:
    rng = np.random.default_rng(3)
    assert CollisionChecker(random_world(rng, 10, 1.0)).grid.nx == 1
    many = CollisionChecker(random_world(rng, 2000, 1.0)).grid
    assert many.nx * many.ny >= 1000
    # listings stay proportional to the count (walls spanning many cells coarsen the grid)
    walls = Scenario(
        "walls", (0.0, 0.0, 1.0, 1.0), (0.001, 0.001), (0.999, 0.999),
        tuple(Rectangle(0.0, y, 1.0, y + 0.0005) for y in np.linspace(0.01, 0.99, 400)),
    )
    grid = CollisionChecker(walls).grid
    assert grid.items.size <= 8 * 400 + grid.nx * grid.ny


def test_world_without_obstacles_and_points_far_outside() -> None:
    sc = Scenario("open", (0.0, 0.0, 1.0, 1.0), (0.1, 0.1), (0.9, 0.9))
    checker = CollisionChecker(sc)
    far = np.array([[-1e6, 0.5], [0.5, 1e9], [0.5, 0.5]])
    np.testing.assert_array_equal(checker.points_valid(far), [False, False, True])
    np.testing.assert_array_equal(checker.clearance_of_points(far), g.box_inner_distance(far, sc.domain))
    assert checker.obstacle_penetration(far).shape == (3, 0)
    np.testing.assert_array_equal(checker.obstacle_penetration_sum(far), 0.0)
