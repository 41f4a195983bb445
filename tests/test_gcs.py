"""Drake's GCS as a peer planner: exact free boxes, IRIS elsewhere, its curve judged by our certificate.

The decomposition, the checker's convex pieces and the cubic pieces need no
Drake; the planner's tests skip without pydrake (the ``gcs`` extra).
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
import shapely

from splinepath import CollisionChecker, Scenario, SplinepathError
from splinepath.errors import SettingsError
from splinepath.verify.certificate import CertificateStatus, certify
from splinepath.curves.piecewise import PiecewiseCubic
from splinepath.planners import PlannerStatus, get_planner
from splinepath.planners.peers.gcs import box_adjacency, free_boxes, world_boxes

from .conftest import GOAL_BOX, make_scenario


@pytest.fixture
def drake() -> None:
    pytest.importorskip("pydrake")


def boxes_area(boxes: np.ndarray) -> float:
    return float(((boxes[:, 2] - boxes[:, 0]) * (boxes[:, 3] - boxes[:, 1])).sum())


def union(boxes: np.ndarray) -> shapely.Geometry:
    return shapely.union_all([shapely.box(*b) for b in boxes]) if len(boxes) else shapely.Polygon()


def mixed_world() -> Scenario:
    return Scenario(
        [0, 0, 1, 1], [0.1, 0.5], [0.9, 0.5],
        [
            {"type": "rectangle", "bounds": [0.25, 0.3, 0.32, 0.56]},
            {"type": "circle", "center": [0.5, 0.46], "radius": 0.08},
            {"type": "polygon", "vertices": [[0.65, 0.42], [0.78, 0.5], [0.66, 0.58]]},
            {"type": "polygon", "vertices": [[0.4, 0.7], [0.6, 0.7], [0.6, 0.9], [0.55, 0.9], [0.55, 0.75],
                                             [0.4, 0.75]]},  # concave: an L
        ],
        name="mixed",
    )


# -- the exact decomposition (no Drake) ------------------------------------------
@pytest.mark.parametrize("seed", range(6))
def test_free_boxes_cut_the_free_space_exactly(seed: int) -> None:
    rng = np.random.default_rng(seed)
    lo = rng.uniform(-0.1, 0.9, (8, 2))
    ob = np.hstack([lo, lo + rng.uniform(0.02, 0.35, (8, 2))])
    ob[0] = [0.3, 0.3, 0.5, 0.5]
    ob[1] = [0.5, 0.5, 0.7, 0.7]  # touching ob[0] at a corner only
    dom = np.array([0.0, 0.0, 1.0, 1.0])
    boxes = free_boxes(dom, ob)
    blocked = union(ob).intersection(shapely.box(*dom))
    assert boxes_area(boxes) == pytest.approx(1.0 - blocked.area, abs=1e-12)
    assert all(shapely.box(*b).intersection(blocked).area < 1e-14 for b in boxes)  # interiors miss obstacles
    assert union(boxes).area == pytest.approx(boxes_area(boxes), abs=1e-12)  # and each other
    assert (boxes[:, :2] >= dom[:2]).all() and (boxes[:, 2:] <= dom[2:]).all()


def test_world_boxes_keep_the_square_clearance_and_skip_other_worlds() -> None:
    sc = make_scenario([(0.2, 0.0, 0.3, 0.7), (0.6, 0.3, 0.7, 1.0)])
    c = 0.05
    boxes = world_boxes(CollisionChecker(sc, clearance=c, clearance_shape="square"))
    assert boxes is not None
    grown = np.array([[0.15, -0.05, 0.35, 0.75], [0.55, 0.25, 0.75, 1.05]])
    dom = np.array([c, c, 1 - c, 1 - c])
    assert boxes_area(boxes) == pytest.approx(shapely.box(*dom).difference(union(grown)).area, abs=1e-12)
    # every box point is valid: its corners pushed a hair inside are
    inner = np.vstack([boxes[:, :2] + 1e-9, boxes[:, 2:] - 1e-9, (boxes[:, :2] + boxes[:, 2:]) / 2])
    assert CollisionChecker(sc, clearance=c - 1e-8, clearance_shape="square").points_valid(inner).all()
    assert world_boxes(CollisionChecker(sc, clearance=c)) is None  # a Euclidean clearance rounds corners
    assert world_boxes(CollisionChecker(mixed_world())) is None


def test_boxes_join_across_faces_not_corners() -> None:
    b = np.array([[0, 0, 1, 1], [1, 0, 2, 0.5], [1, 1, 2, 2], [0, 1, 0.5, 2.0]])
    assert sorted(map(tuple, box_adjacency(b).tolist())) == [(0, 1), (0, 3)]


def test_convex_pieces_describe_exactly_the_valid_points() -> None:
    rng = np.random.default_rng(4)
    pts = rng.uniform(0, 1, (3000, 2))
    for clearance, shape in ((0.0, "disc"), (0.03, "disc"), (0.03, "square")):
        checker = CollisionChecker(mixed_world(), clearance=clearance, clearance_shape=shape)
        p = checker.convex_pieces()
        assert all(shapely.Polygon(q).is_valid and shapely.Polygon(q).convex_hull.area == pytest.approx(
            shapely.Polygon(q).area) for q in p.polygons)
        geoms = shapely.points(pts)
        ok = (pts >= p.domain[:2]).all(axis=1) & (pts <= p.domain[2:]).all(axis=1)
        for b in p.boxes:
            ok &= shapely.distance(geoms, shapely.box(*b)) > p.box_grow
        for cx, cy, r in p.discs:
            ok &= np.hypot(pts[:, 0] - cx, pts[:, 1] - cy) > r + p.grow
        for q in p.polygons:
            ok &= shapely.distance(geoms, shapely.Polygon(q)) > p.grow
        assert np.array_equal(ok, checker.points_valid(pts)), (clearance, shape)


# -- the cubic pieces the certificate judges (no Drake) -------------------------------
def test_bezier_pieces_are_the_bezier_curve_and_the_certificate_reads_them() -> None:
    cp = np.array([[[0.1, 0.5], [0.3, 0.9], [0.5, 0.9], [0.6, 0.6]],
                   [[0.6, 0.6], [0.7, 0.3], [0.8, 0.4], [0.9, 0.5]]])
    curve = PiecewiseCubic.from_bezier(cp, np.array([0.0, 2.0, 2.5]))
    u = np.linspace(0, 1, 7)[:, None]
    bern = (1 - u) ** 3 * cp[1, 0] + 3 * u * (1 - u) ** 2 * cp[1, 1] + 3 * u**2 * (1 - u) * cp[1, 2] + u**3 * cp[1, 3]
    assert np.allclose(curve(2.0 + 0.5 * u[:, 0]), bern, atol=1e-14)
    assert np.array_equal(curve.knots, [[0.1, 0.5], [0.6, 0.6], [0.9, 0.5]])
    dense = curve(np.linspace(0, 2.5, 20001))
    assert curve.length() == pytest.approx(np.hypot(*np.diff(dense, axis=0).T).sum(), rel=1e-6)
    poly = curve.polyline(1e-4)
    assert np.array_equal(poly[0], cp[0, 0]) and np.array_equal(poly[-1], cp[1, 3])
    free = make_scenario([], start=(0.1, 0.5), goal=(0.9, 0.5))
    assert certify(curve, CollisionChecker(free)).status is CertificateStatus.CERTIFIED
    # the control polygon misses this box; the curve does not (the box holds curve(0.7))
    x, y = curve(0.7)
    hit = make_scenario([(x - 0.01, y - 0.01, x + 0.01, y + 0.01)], start=(0.1, 0.5), goal=(0.9, 0.5))
    assert certify(curve, CollisionChecker(hit)).status is CertificateStatus.COLLISION


# -- the planner ------------------------------------------------------------------
def test_a_rectangle_world_is_found_on_exact_boxes_and_certified(drake: None) -> None:
    sc = make_scenario([(0.4, 0.0, 0.5, 0.7), (0.7, 0.3, 0.8, 1.0)], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(sc)
    res = get_planner("gcs")(checker, sc.start, sc.goal, rng=0)
    assert res.status is PlannerStatus.FOUND, res.reason
    assert res.info["regions"] == "boxes" and res.info["coverage"] == 1.0 and res.info["solver"]
    assert res.certificate is not None and res.certificate.status is CertificateStatus.CERTIFIED
    assert res.curve is not None and certify(res.curve, checker).collision_free
    assert np.array_equal(res.path[0], sc.start) and np.array_equal(res.path[-1], sc.goal)
    assert checker.segments_valid(res.path[:-1], res.path[1:]).all()
    from splinepath import shortest_path

    assert res.info["curve_length"] == pytest.approx(shortest_path(sc).length, rel=0.01)


def test_a_mixed_world_runs_on_iris_regions_and_says_what_they_cover(drake: None) -> None:
    sc = mixed_world()
    checker = CollisionChecker(sc, clearance=0.01)
    res = get_planner("gcs")(checker, sc.start, sc.goal, rng=1, budget=20)
    assert res.info["regions"] == "iris" and 0 < res.info["n_regions"] <= 20
    assert 0.0 < res.info["coverage"] <= 1.0
    assert res.status in (PlannerStatus.FOUND, PlannerStatus.DIVERGED), res.reason
    if res.found:
        assert res.certificate is not None and res.certificate.collision_free
        assert checker.segments_valid(res.path[:-1], res.path[1:]).all()


@pytest.mark.parametrize("clearance,shape", [(0.0, "disc"), (0.005, "disc"), (0.005, "square")])
def test_a_sealed_goal_is_never_found(drake: None, clearance: float, shape: str) -> None:
    sealed = make_scenario(GOAL_BOX, start=(0.1, 0.1), goal=(0.8, 0.8))
    res = get_planner("gcs")(CollisionChecker(sealed, clearance=clearance, clearance_shape=shape),
                             sealed.start, sealed.goal, rng=0, budget=6)
    assert res.status is not PlannerStatus.FOUND and res.reason
    if shape == "square" or clearance == 0.0:  # the exact decomposition proves it
        assert res.status is PlannerStatus.NO_PATH
    else:
        assert res.status is PlannerStatus.BUDGET_EXHAUSTED


@pytest.mark.parametrize("world", ["boxes", "iris"])
def test_same_input_same_path(drake: None, world: str) -> None:
    sc = make_scenario([(0.4, 0.0, 0.5, 0.7)], start=(0.1, 0.5), goal=(0.9, 0.5)) if world == "boxes" else mixed_world()
    checker = CollisionChecker(sc, clearance=0.0 if world == "boxes" else 0.01)
    a = get_planner("gcs")(checker, sc.start, sc.goal, rng=7, budget=12)
    b = get_planner("gcs")(checker, sc.start, sc.goal, rng=7, budget=12)
    assert a.status is b.status and a.info["regions"] == world
    assert np.array_equal(a.path, b.path)


def test_invalid_ends_are_reported(drake: None) -> None:
    sc = make_scenario([(0.4, 0.4, 0.6, 0.6)])
    res = get_planner("gcs")(CollisionChecker(sc), (0.5, 0.5), sc.goal)
    assert res.status is PlannerStatus.INVALID_START


def test_without_drake_it_says_which_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [n for n in sys.modules if n == "pydrake" or n.startswith("pydrake.")] + ["pydrake"]:
        monkeypatch.setitem(sys.modules, name, None)  # as if not installed
    sc = make_scenario([])
    with pytest.raises(SplinepathError, match=r"pip install -e '\.\[gcs\]'"):
        get_planner("gcs")(CollisionChecker(sc), sc.start, sc.goal)


def test_grown_polygons_hold_the_exact_grown_set_and_little_more() -> None:
    from splinepath.planners.peers.gcs import grown_polygon

    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.2, 0.6]])
    for d in (0.01, 0.3):
        exact = shapely.Polygon(tri).buffer(d, quad_segs=256)
        outer = shapely.Polygon(grown_polygon(tri, d)).convex_hull
        assert outer.buffer(1e-12).contains(exact)
        assert shapely.hausdorff_distance(outer.exterior, exact.exterior) <= 0.02 * d + 1e-9


def test_its_polyline_seeds_the_certified_fit(drake: None) -> None:
    from splinepath import bundled, plan

    res = plan(bundled(4), seed=0, planner="gcs")
    assert res.collision_free


# -- given regions (a navigation mesh's faces) -----------------------------------
def test_given_regions_are_used_checked_and_joined(drake: None) -> None:
    sc = make_scenario([(0.4, 0.0, 0.6, 0.6)], start=(0.1, 0.3), goal=(0.9, 0.3))
    checker = CollisionChecker(sc)
    # three convex pieces around the box: left, over it, right (each overlapping the next)
    left = [(0.01, 0.01), (0.39, 0.01), (0.39, 0.99), (0.01, 0.99)]
    top = [(0.3, 0.61), (0.7, 0.61), (0.7, 0.99), (0.3, 0.99)]
    right = [(0.61, 0.01), (0.99, 0.01), (0.99, 0.99), (0.61, 0.99)]
    res = get_planner("gcs")(checker, sc.start, sc.goal, rng=0, regions=[left, top, right])
    assert res.status is PlannerStatus.FOUND, res.reason
    assert res.info["regions"] == "given" and res.info["n_regions"] == 3
    assert res.certificate is not None and res.certificate.status is CertificateStatus.CERTIFIED
    assert checker.segments_valid(res.path[:-1], res.path[1:]).all()
    # without the piece over the box the regions do not join: not found, and never "no path"
    res = get_planner("gcs")(checker, sc.start, sc.goal, rng=0, regions=[left, right])
    assert res.status is PlannerStatus.BUDGET_EXHAUSTED
    res = get_planner("gcs")(checker, (0.5, 0.8), sc.goal, rng=0, regions=[left, right])
    assert res.status is PlannerStatus.BUDGET_EXHAUSTED and "start lies in none" in res.reason


@pytest.mark.parametrize("region,match", [
    ([(0.01, 0.01), (0.99, 0.01), (0.99, 0.99), (0.01, 0.99)], "region 0 of gcs is not free"),
    ([(0.45, 0.45), (0.55, 0.45), (0.55, 0.55)], "region 0 of gcs is not free"),  # wholly inside the box
    ([(0.0, 0.0), (0.3, 0.0), (0.1, 0.1), (0.3, 0.3), (0.0, 0.3)], "not a convex polygon"),
    ([(0.0, 0.0), (0.3, 0.0)], r"an \(n >= 3, 2\) array"),
])
def test_bad_given_regions_are_refused_by_name(drake: None, region: list[tuple[float, float]], match: str) -> None:
    sc = make_scenario([(0.4, 0.4, 0.6, 0.6)], start=(0.1, 0.1), goal=(0.2, 0.2))
    with pytest.raises(SettingsError, match=match):
        get_planner("gcs")(CollisionChecker(sc), sc.start, sc.goal, rng=0, regions=[region])
