"""Every checker query agrees with an independent exact oracle (shapely) for every shape kind.

Worlds mix rectangles, circles and concave polygons (some with holes, either
orientation); probes include obstacle corners, points on edges, and
segments along edges. Boolean answers are compared away from exact ties
(within 1e-9 of the threshold, where rounding may decide either way).
"""

from __future__ import annotations

import ast
import pathlib

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from splinepath import CollisionChecker, Scenario
from splinepath.world.collision import PreparedWorld

from .conftest import obstacle_distance, obstacle_signed_distance, random_mixed_world

TIE = 1e-9


def probes(rng: np.random.Generator, sc: Scenario, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    size = sc.extent[0]
    pts = rng.uniform(-0.05, 1.05, (n, 2)) * size
    corners = sc.corners
    k = min(corners.shape[0], n // 4)
    pts[:k] = corners[:k]
    a = rng.uniform(-0.05, 1.05, (n, 2)) * size
    b = a + rng.normal(0.0, 0.1, (n, 2)) * size
    q = n // 8
    b[:q] = a[:q] + rng.normal(0.0, 0.4, (q, 2)) * size  # long
    b[q : 2 * q, 0] = a[q : 2 * q, 0]  # vertical
    b[2 * q : 3 * q] = a[2 * q : 3 * q]  # a point
    m = min(corners.shape[0] - 1, q)
    a[3 * q : 3 * q + m] = corners[:m]  # corner to the next corner: along edges
    b[3 * q : 3 * q + m] = corners[1 : m + 1]
    return pts, a, b


def oracle(sc: Scenario, c: float, pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> dict[str, np.ndarray]:
    xmin, ymin, xmax, ymax = sc.domain

    def inner(p: np.ndarray) -> np.ndarray:
        return np.minimum(np.minimum(p[:, 0] - xmin, xmax - p[:, 0]), np.minimum(p[:, 1] - ymin, ymax - p[:, 1]))

    pg = shapely.points(pts)
    sg = shapely.linestrings(np.stack([a, b], axis=1))
    dp = np.full(len(pts), np.inf)
    ds = np.full(len(a), np.inf)
    sd = np.full(len(pts), np.inf)
    # GEOS divides by a segment's squared length, which underflows to 0 for segments shorter than
    # ~1e-160 (hypothesis finds them): the distance is still right, only the warning is noise.
    with np.errstate(divide="ignore", invalid="ignore"):
        for ob in sc.obstacles:
            dp = np.minimum(dp, obstacle_distance(ob, pg))
            ds = np.minimum(ds, obstacle_distance(ob, sg))
            sd = np.minimum(sd, obstacle_signed_distance(ob, pts))
    return {
        "clearance_of_points": np.minimum(inner(pts), dp),
        "clearance_of_segments": np.minimum(np.minimum(inner(a), inner(b)), ds),
        "obstacle_distance_points": dp,
        "obstacle_distance_segments": ds,
        "signed_distance": np.minimum(sd, inner(pts)),
        "inner_points": inner(pts),
        "inner_segments": np.minimum(inner(a), inner(b)),
    }


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("clearance", [0.0, 0.013])
def test_every_query_matches_shapely_on_mixed_worlds(seed: int, clearance: float) -> None:
    rng = np.random.default_rng(seed)
    sc = random_mixed_world(rng, [3, 9, 30, 60, 150, 400][seed])
    ch = CollisionChecker(sc, clearance=clearance)
    pts, a, b = probes(rng, sc, 400)
    ref = oracle(sc, clearance, pts, a, b)
    np.testing.assert_allclose(ch.clearance_of_points(pts), ref["clearance_of_points"], atol=1e-12)
    np.testing.assert_allclose(ch.clearance_of_segments(a, b), ref["clearance_of_segments"], atol=1e-12)
    # validity, away from ties
    valid_p = (ref["obstacle_distance_points"] > clearance) & (ref["inner_points"] >= clearance)
    far_p = np.abs(ref["obstacle_distance_points"] - clearance) > TIE
    np.testing.assert_array_equal(ch.points_valid(pts)[far_p], valid_p[far_p])
    valid_s = (ref["obstacle_distance_segments"] > clearance) & (ref["inner_segments"] >= clearance)
    far_s = np.abs(ref["obstacle_distance_segments"] - clearance) > TIE
    np.testing.assert_array_equal(ch.segments_valid(a, b)[far_s], valid_s[far_s])
    # signed distance to the nearest obstacle or border side
    sd, grad = ch.signed_distance(pts)
    np.testing.assert_allclose(sd, ref["signed_distance"], atol=1e-12)
    assert np.allclose(np.hypot(grad[:, 0], grad[:, 1])[np.abs(sd) > 1e-9], 1.0)


@pytest.mark.parametrize("seed", range(3))
def test_signed_distance_gradient_matches_finite_differences(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    sc = random_mixed_world(rng, 20)
    ch = CollisionChecker(sc)
    pts = rng.uniform(0.05, 0.95, (300, 2))
    sd, grad = ch.signed_distance(pts)
    h = 1e-7
    fd = np.column_stack([
        (ch.signed_distance(pts + [h, 0])[0] - ch.signed_distance(pts - [h, 0])[0]) / (2 * h),
        (ch.signed_distance(pts + [0, h])[0] - ch.signed_distance(pts - [0, h])[0]) / (2 * h),
    ])
    # Away from the medial axis (where the nearest obstacle switches) the gradient is smooth.
    smooth = np.abs(np.hypot(*fd.T) - 1.0) < 1e-4
    assert smooth.mean() > 0.8
    np.testing.assert_allclose(grad[smooth], fd[smooth], atol=1e-4)


@pytest.mark.parametrize("clearance", [0.0, 0.02])
def test_penetration_is_the_depth_in_each_grown_obstacle_summed(clearance: float) -> None:
    rng = np.random.default_rng(7)
    sc = random_mixed_world(rng, 12)
    ch = CollisionChecker(sc, clearance=clearance)
    pts = rng.uniform(0.0, 1.0, (500, 2))
    depth = np.stack([np.maximum(clearance - obstacle_signed_distance(ob, pts), 0.0) for ob in sc.obstacles])
    np.testing.assert_allclose(ch.obstacle_penetration_sum(pts), depth.sum(axis=0), atol=1e-12)
    np.testing.assert_allclose(ch.obstacle_penetration_max(pts), depth.max(axis=0), atol=1e-12)


def test_proximity_lists_each_obstacle_once_per_point() -> None:
    rng = np.random.default_rng(3)
    sc = random_mixed_world(rng, 30)
    ch = CollisionChecker(sc)
    pts = rng.uniform(0.0, 1.0, (200, 2))
    prox = ch.proximity(pts, 0.05, border=False)
    pairs = set(zip(prox.point.tolist(), prox.obstacle.tolist()))
    assert len(pairs) == prox.point.size
    for j, i in list(pairs)[:100]:
        ref = obstacle_signed_distance(sc.obstacles[i], pts[j : j + 1])[0]
        d = prox.distance[(prox.point == j) & (prox.obstacle == i)][0]
        assert d == pytest.approx(ref, abs=1e-12) and d < 0.05
    # and nothing within the reach is missing
    for i, ob in enumerate(sc.obstacles):
        near = np.flatnonzero(obstacle_signed_distance(ob, pts) < 0.05 - 1e-12)
        assert {(int(j), i) for j in near} <= pairs


@given(
    x=st.floats(-0.1, 1.1), y=st.floats(-0.1, 1.1),
    dx=st.floats(-0.5, 0.5), dy=st.floats(-0.5, 0.5),
    clearance=st.sampled_from([0.0, 0.01, 0.05]),
)
def test_random_points_and_segments_agree_with_shapely(x: float, y: float, dx: float, dy: float, clearance: float) -> None:
    if 0.0 < abs(dx) + abs(dy) < 1e-12:  # shapely's own distance divides by the tiny length
        dx = dy = 0.0
    ch = _HYPOTHESIS_WORLD.checker(clearance)
    sc = _HYPOTHESIS_WORLD.scenario
    p = np.array([[x, y]])
    a, b = p, p + [dx, dy]
    ref = oracle(sc, clearance, p, a, b)
    assert ch.clearance_of_points(p)[0] == pytest.approx(ref["clearance_of_points"][0], abs=1e-12)
    assert ch.clearance_of_segments(a, b)[0] == pytest.approx(ref["clearance_of_segments"][0], abs=1e-12)
    if abs(ref["obstacle_distance_segments"][0] - clearance) > TIE and abs(ref["inner_segments"][0] - clearance) > TIE:
        expect = ref["obstacle_distance_segments"][0] > clearance and ref["inner_segments"][0] >= clearance
        assert ch.segments_valid(a, b)[0] == expect


_HYPOTHESIS_WORLD = PreparedWorld(random_mixed_world(np.random.default_rng(11), 24))


@pytest.mark.parametrize("seed", range(4))
def test_segments_grazing_box_corners_match_every_box(seed: int) -> None:
    """The kernels pass over boxes proven far from a segment's bounding box or line: segments that
    graze a corner at the clearance (1 +- 1e-9 of it), long, short and axis-parallel, get the
    answers of the exact distance to every box (numpy, no index)."""
    from splinepath.geometry.box import segment_rect_distance

    rng = np.random.default_rng(seed)
    lo = rng.uniform(0.0, 0.95, (300, 2))
    rects = np.hstack([lo, lo + rng.uniform(0.005, 0.05, (300, 2))])
    sc = Scenario([0, 0, 1, 1], [0.01, 0.01], [0.99, 0.99],
                  [{"type": "rectangle", "bounds": [float(v) for v in r]} for r in rects])
    c = 0.02
    ch = CollisionChecker(sc, clearance=c)
    pick = rects[rng.integers(0, 300, 600)]
    corner = np.column_stack([pick[np.arange(600), rng.integers(0, 2, 600) * 2],
                              pick[np.arange(600), 1 + rng.integers(0, 2, 600) * 2]])  # any of the four
    ang = rng.uniform(0.0, 2.0 * np.pi, 600)
    ang[:100] = np.round(ang[:100] / (0.5 * np.pi)) * 0.5 * np.pi  # axis-parallel
    u = np.column_stack([np.cos(ang), np.sin(ang)])
    touch = corner + c * (1.0 + rng.choice([-1e-9, 1e-9], 600))[:, None] * np.column_stack([-u[:, 1], u[:, 0]])
    span = rng.choice([0.001, 0.05, 0.6], 600)[:, None]
    a, b = touch - span * rng.random((600, 1)) * u, touch + span * rng.random((600, 1)) * u
    dist = segment_rect_distance(a, b, rects).min(axis=1)
    inner = np.minimum(np.minimum(a, 1 - a).min(axis=1), np.minimum(b, 1 - b).min(axis=1))
    np.testing.assert_array_equal(ch.segments_valid(a, b), (dist > c) & (inner >= c))
    np.testing.assert_allclose(ch.clearance_of_segments(a, b), np.minimum(dist, inner), rtol=0, atol=1e-15)


def test_square_clearance_grows_rectangles_into_rectangles_only() -> None:
    sc = Scenario([0, 0, 1, 1], [0.05, 0.05], [0.95, 0.95], [
        {"type": "rectangle", "bounds": [0.4, 0.4, 0.6, 0.6]},
        {"type": "circle", "center": [0.2, 0.8], "radius": 0.05},
    ])
    sq = CollisionChecker(sc, clearance=0.05, clearance_shape="square")
    disc = CollisionChecker(sc, clearance=0.05)
    corner = np.array([[0.64, 0.64]])  # 0.057 from the box's corner, inside its square growth
    assert disc.points_valid(corner)[0] and not sq.points_valid(corner)[0]
    near_circle = np.array([[0.2, 0.8 - 0.099]])  # 0.049 from the circle: too close for both
    assert not disc.points_valid(near_circle)[0] and not sq.points_valid(near_circle)[0]
    diag = np.array([[0.2 + 0.07, 0.8 + 0.07]])  # 0.049 out, Euclidean for circles in both models
    assert not sq.points_valid(diag)[0]


def test_prepared_world_hands_out_one_checker_per_clearance() -> None:
    world = PreparedWorld(random_mixed_world(np.random.default_rng(5), 10))
    assert world.checker(0.01) is world.checker(0.01)
    assert world.checker(0.01) is not world.checker(0.02)
    assert world.checker(0.01).euclidean() is world.checker(0.0)


SHAPE_KINDS = {"Rectangle", "Circle", "Polygon"}
#: the world model (its folder), the kernels behind the checker, the package's face, and the figures that draw shapes
FAMILY_MODULES = {"world", "geometry", "__init__.py", "io/plotting.py", "io/figures.py", "io/files.py"}


def test_no_module_outside_the_world_model_names_a_shape_kind() -> None:
    """Planners, smoothing, shortening, the certificate, metrics, penalties and the pipeline see a checker."""
    root = pathlib.Path(__file__).resolve().parents[1] / "src" / "splinepath"
    offenders = []
    for path in root.rglob("*.py"):
        rel = path.relative_to(root)
        if rel.parts[0] in FAMILY_MODULES or str(rel) in FAMILY_MODULES:
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            ours = isinstance(node, ast.ImportFrom) and (node.level > 0 or (node.module or "").startswith("splinepath"))
            if ours and any(a.name in SHAPE_KINDS for a in node.names):  # type: ignore[union-attr]
                offenders.append(f"{rel} imports {[a.name for a in node.names if a.name in SHAPE_KINDS]}")
            internal = isinstance(node, ast.ImportFrom) and node.level > 0 and node.module
            if internal and node.module.split(".")[0] == "geometry" and rel.parts[0] != "world":  # type: ignore[union-attr]
                offenders.append(f"{rel} imports {node.module}")  # type: ignore[union-attr]
            if isinstance(node, ast.Attribute) and node.attr == "rects":
                offenders.append(f"{rel} reads .rects")
    assert not offenders, offenders
