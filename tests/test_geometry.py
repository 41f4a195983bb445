"""geometry.py: batched point/segment queries against closed rectangles, checked against shapely."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from splinepath import geometry as g


def _random_cases(rng: np.random.Generator, n: int, grid: int | None = None):
    """n segments and n non-empty rectangles in [-0.2, 1.2]^2 (on a grid when given)."""
    if grid is None:
        a = rng.uniform(-0.2, 1.2, (n, 2))
        b = rng.uniform(-0.2, 1.2, (n, 2))
        c = np.sort(rng.uniform(0.0, 1.0, (n, 2, 2)), axis=1)
    else:
        a = rng.integers(0, grid + 1, (n, 2)) / grid
        b = rng.integers(0, grid + 1, (n, 2)) / grid
        c = np.sort(rng.integers(0, grid + 1, (n, 2, 2)) / grid, axis=1)
        # degenerate segments and axis-parallel ones come up often on a grid
    rects = np.stack([c[:, 0, 0], c[:, 0, 1], c[:, 1, 0], c[:, 1, 1]], axis=1)
    rects = rects[(rects[:, 2] > rects[:, 0]) & (rects[:, 3] > rects[:, 1])]
    return a, b, rects


def _shapely_segments(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    deg = (a == b).all(axis=1)
    return np.where(deg, shapely.points(a), shapely.linestrings(np.stack([a, b], axis=1)))


def _shapely_boxes(rects: np.ndarray) -> np.ndarray:
    return shapely.box(rects[:, 0], rects[:, 1], rects[:, 2], rects[:, 3])


# -- points -------------------------------------------------------------------
def test_point_rect_distance_matches_shapely() -> None:
    rng = np.random.default_rng(1)
    pts = rng.uniform(-0.5, 1.5, (300, 2))
    _, _, rects = _random_cases(rng, 80)
    mine = g.point_rect_distance(pts, rects)
    ref = shapely.distance(shapely.points(pts)[:, None], _shapely_boxes(rects)[None, :])
    assert mine.shape == (300, rects.shape[0])
    np.testing.assert_allclose(mine, ref, rtol=0, atol=1e-14)
    # closed rectangles: a point on an edge or a corner is at distance 0
    on = np.array([[0.0, 0.5], [1.0, 1.0], [0.5, 0.0]])
    np.testing.assert_array_equal(g.point_rect_distance(on, np.array([[0.0, 0.0, 1.0, 1.0]])), 0.0)


def test_point_rect_penetration_is_depth_to_nearest_edge() -> None:
    rect = np.array([[0.0, 0.0, 1.0, 0.5]])
    pts = np.array([[0.5, 0.25], [0.1, 0.25], [0.5, 0.45], [0.0, 0.25], [2.0, 0.25], [0.95, 0.02]])
    depth = g.point_rect_penetration(pts, rect)[:, 0]
    np.testing.assert_allclose(depth, [0.25, 0.1, 0.05, 0.0, 0.0, 0.02], atol=1e-15)


def test_point_rect_penetration_grows_with_depth() -> None:
    rect = np.array([[0.4, 0.0, 0.6, 1.0]])
    x = np.linspace(0.4, 0.5, 11)
    depth = g.point_rect_penetration(np.c_[x, np.full_like(x, 0.5)], rect)[:, 0]
    np.testing.assert_allclose(depth, x - 0.4, atol=1e-15)
    assert (np.diff(depth) > 0).all()


# -- segments -----------------------------------------------------------------
def test_segment_crossing_a_thin_wall_between_valid_points_is_caught() -> None:
    wall = np.array([[0.45, 0.0, 0.55, 0.7]])  # 0.1 m thick
    a = np.array([[0.1, 0.1], [0.1, 0.69], [0.1, 0.71], [0.44, 0.1]])
    b = np.array([[0.9, 0.1], [0.9, 0.69], [0.9, 0.71], [0.44, 0.9]])
    # every end point is outside the wall ...
    assert (g.point_rect_distance(np.vstack([a, b]), wall) > 0).all()
    # ... but the first two segments go straight through it
    np.testing.assert_array_equal(g.segment_rect_intersects(a, b, wall)[:, 0], [True, True, False, False])
    d = g.segment_rect_distance(a, b, wall)[:, 0]
    np.testing.assert_allclose(d, [0.0, 0.0, 0.01, 0.01], atol=1e-15)


def test_segment_rect_intersects_shape_and_all_pairs() -> None:
    a = np.array([[0.0, 0.0], [0.0, 2.0], [5.0, 5.0]])
    b = np.array([[2.0, 2.0], [2.0, 0.0], [6.0, 6.0]])
    rects = np.array([[0.9, 0.9, 1.1, 1.1], [1.5, 0.0, 2.0, 0.4]])
    hit = g.segment_rect_intersects(a, b, rects)
    assert hit.shape == (3, 2) and hit.dtype == bool
    np.testing.assert_array_equal(hit, [[True, False], [True, True], [False, False]])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_segment_rect_intersects_and_distance_match_shapely_on_random_cases(seed: int) -> None:
    rng = np.random.default_rng(seed)
    a, b, rects = _random_cases(rng, 300)
    segs = _shapely_segments(a, b)[:, None]
    boxes = _shapely_boxes(rects)[None, :]
    np.testing.assert_array_equal(g.segment_rect_intersects(a, b, rects), shapely.intersects(segs, boxes))
    np.testing.assert_allclose(
        g.segment_rect_distance(a, b, rects), shapely.distance(segs, boxes), rtol=0, atol=1e-14
    )


@pytest.mark.parametrize("grid", [4, 8, 16])
def test_touching_cases_on_a_dyadic_grid_match_shapely_exactly(grid: int) -> None:
    """On a dyadic grid every touch is exact in floating point: closed sets must count it."""
    rng = np.random.default_rng(grid)
    a, b, rects = _random_cases(rng, 250, grid=grid)
    segs = _shapely_segments(a, b)[:, None]
    boxes = _shapely_boxes(rects)[None, :]
    ref = shapely.intersects(segs, boxes)
    touching = ref & (shapely.relate_pattern(segs, boxes, "F********"))  # boundaries only
    assert touching.sum() > 100  # the grid does produce many exact touches
    np.testing.assert_array_equal(g.segment_rect_intersects(a, b, rects), ref)
    np.testing.assert_allclose(
        g.segment_rect_distance(a, b, rects), shapely.distance(segs, boxes), rtol=0, atol=1e-15
    )


def test_decimal_ties_disagree_with_shapely_only_within_rounding() -> None:
    """With coordinates like 0.1 a touch is not exact in binary: any disagreement is a near-touch."""
    rng = np.random.default_rng(7)
    a, b, rects = _random_cases(rng, 300, grid=10)
    segs = _shapely_segments(a, b)[:, None]
    boxes = _shapely_boxes(rects)[None, :]
    mine = g.segment_rect_intersects(a, b, rects)
    ref = shapely.intersects(segs, boxes)
    differ = mine != ref
    assert differ.mean() < 1e-3
    gap = np.asarray(shapely.distance(segs, boxes))[differ]
    assert (gap < 1e-14).all()


finite = st.floats(-1.0, 2.0, allow_nan=False, allow_infinity=False)


@given(
    ax=finite, ay=finite, bx=finite, by=finite,
    x0=finite, y0=finite, w=st.floats(1e-3, 1.0), h=st.floats(1e-3, 1.0),
    axis=st.sampled_from(["free", "horizontal", "vertical", "point"]),
)
def test_segment_rect_property_against_shapely(
    ax: float, ay: float, bx: float, by: float, x0: float, y0: float, w: float, h: float, axis: str
) -> None:
    if axis == "horizontal":
        by = ay
    elif axis == "vertical":
        bx = ax
    elif axis == "point":
        bx, by = ax, ay
    a = np.array([[ax, ay]])
    b = np.array([[bx, by]])
    rect = np.array([[x0, y0, x0 + w, y0 + h]])
    seg = _shapely_segments(a, b)[0]
    box = shapely.box(*rect[0])
    ref_d = float(shapely.distance(seg, box))
    d = float(g.segment_rect_distance(a, b, rect)[0, 0])
    assert d == pytest.approx(ref_d, abs=1e-12)
    hit = bool(g.segment_rect_intersects(a, b, rect)[0, 0])
    # two-sided: clearly apart -> no hit; clearly into the interior -> hit
    if ref_d > 1e-12:
        assert not hit
    inner = shapely.box(x0 + 1e-9, y0 + 1e-9, x0 + w - 1e-9, y0 + h - 1e-9)
    if shapely.intersects(seg, inner):
        assert hit


def test_point_segment_distance_degenerate_segment() -> None:
    a = np.array([[1.0, 1.0], [0.0, 0.0]])
    b = np.array([[1.0, 1.0], [2.0, 0.0]])
    pts = np.array([[1.0, 2.0], [3.0, 0.0], [1.0, -1.0]])
    d = g.point_segment_distances(pts, a, b)
    assert d.shape == (2, 3)
    np.testing.assert_allclose(d, [[1.0, np.hypot(2, 1), 2.0], [2.0, 1.0, 1.0]], atol=1e-15)
