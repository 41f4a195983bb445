"""Issue 25: the search over poses (hybrid A*) for a polygon footprint, and its certified curve."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, box

import splinepath as sp
from splinepath.planners.base import PlannerStatus
from splinepath.planners.exact.visibility import tangent_search
from splinepath.planners.se2.hybrid_astar import PoseSearch, pose_search
from splinepath.verify.footprint import certify_footprint
from splinepath.world.collision import CollisionChecker
from splinepath.motion.footprint import Footprint

RECT = [[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]  # 0.9 x 0.5 m


def polygons(geom: shapely.Geometry) -> list[sp.Polygon]:
    return [sp.Polygon([tuple(v) for v in np.asarray(p.exterior.coords)[:-1]],
                       tuple(tuple(map(tuple, np.asarray(h.coords)[:-1])) for h in p.interiors))
            for p in getattr(geom, "geoms", [geom])]


def aisle() -> tuple[sp.Scenario, float]:
    """A 0.6 m aisle: 2 m straight, a 60 degree bend on a 3 m radius, 2.5 m straight."""
    th = np.linspace(0, math.pi / 3, 61)
    arc = np.column_stack([2 + 3 * np.sin(th), 4 - 3 * np.cos(th)])
    end = arc[-1] + 2.5 * np.array([math.cos(math.pi / 3), math.sin(math.pi / 3)])
    line = LineString(np.vstack([[0.0, 1.0], arc, end]))
    free = line.buffer(0.3, cap_style="flat", quad_segs=32)
    goal = tuple(np.asarray(line.interpolate(line.length - 0.6).coords)[0])
    sc = sp.Scenario((0, 0, 6.5, 6.5), (0.6, 1.0), goal, polygons(box(0, 0, 6.5, 6.5).difference(free)))
    return sc, line.length - 1.2  # the centreline from start to goal


def two_routes(long_route: bool = True) -> sp.Scenario:
    """A short route of 0.6 m corridors with two right angles, a long straight 1.4 m corridor."""
    short = shapely.union_all([box(2, 3.7, 4.3, 4.3), box(3.7, 3.7, 4.3, 5.3), box(3.7, 4.7, 8, 5.3)])
    walls = box(2, 0, 8, 6).difference(short)
    if long_route:
        walls = walls.difference(box(2, 0.3, 8, 1.7))
    return sp.Scenario((0, 0, 10, 6), (1.0, 3.2), (9.0, 3.2), polygons(walls))


def slot(width: float) -> sp.Scenario:
    return sp.Scenario((0, 0, 4, 4), (2.0, 0.8), (2.0, 3.2),
                       [sp.Rectangle(0, 1.9, 2 - width / 2, 2.1), sp.Rectangle(2 + width / 2, 1.9, 4, 2.1)])


def oracle_distance(sc: sp.Scenario, poses: np.ndarray, fp: Footprint) -> float:
    """Shapely: the smallest distance from the footprint at every pose to the obstacles and the
    domain's outside."""
    walls = shapely.union_all([o._shapely if isinstance(o, sp.Polygon) else shapely.box(*o.bounds) for o in sc.obstacles]
                              + [box(-1e3, -1e3, 1e3, 1e3).difference(box(*sc.domain))])
    return float(shapely.distance(shapely.polygons(fp.posed(*poses.T)), walls).min())


def assert_certified(sc: sp.Scenario, found: PoseSearch, **yaws: float) -> None:
    checker = CollisionChecker(sc)
    assert found.found, found.reason
    assert np.array_equal(found.path[0], sc.start) and np.array_equal(found.path[-1], sc.goal)
    assert oracle_distance(sc, found.poses, Footprint(RECT)) > 0.0  # every pose of the motion clear
    cert = certify_footprint(found.curve(), checker, RECT, **yaws)
    assert cert.collision_free, cert


def test_a_narrow_bent_aisle_the_covering_disc_cannot_pass() -> None:
    sc, centreline = aisle()
    checker = CollisionChecker(sc)
    assert tangent_search(checker.with_clearance(Footprint(RECT).radius), sc.start, sc.goal).status is PlannerStatus.NO_PATH
    found = pose_search(checker, RECT, sc.start, sc.goal, start_yaw=0.0)
    assert_certified(sc, found, start_yaw=0.0)
    assert found.inscribed_length <= found.length <= centreline


def test_two_routes_the_body_takes_the_long_one() -> None:
    sc = two_routes()
    checker = CollisionChecker(sc)
    disc = tangent_search(checker.with_clearance(0.25), sc.start, sc.goal)
    assert disc.points[:, 1].max() > 3.7  # the inscribed disc's shortest path: the short route
    found = pose_search(checker, RECT, sc.start, sc.goal)
    assert_certified(sc, found)
    assert found.path[:, 1].max() < 3.7 and found.path[:, 1].min() < 1.7  # the long corridor
    assert found.length > disc.length


def test_a_right_angle_between_narrow_corridors_has_no_path_at_the_resolution() -> None:
    """Two small rooms joined by 0.6 m corridors meeting at a right angle: the inscribed disc
    passes, the body cannot; the search says so at its resolution, and claims no proof."""
    free = shapely.union_all([box(0, 0, 1.3, 1.3), box(1.3, 0.35, 2.3, 0.95), box(1.7, 0.95, 2.3, 2.7),
                              box(1.2, 2.7, 4, 4)])
    sc = sp.Scenario((0, 0, 4, 4), (0.65, 0.65), (2.6, 3.35), polygons(box(0, 0, 4, 4).difference(free)))
    checker = CollisionChecker(sc)
    assert tangent_search(checker.with_clearance(0.25), sc.start, sc.goal).status is PlannerStatus.FOUND
    none = pose_search(checker, RECT, sc.start, sc.goal, resolution=0.1, heading_bins=36)
    assert none.status is PlannerStatus.NO_PATH_AT_RESOLUTION and "resolution (0.1 m, 10 deg)" in none.reason


def test_slots_a_062_passes_turning_in_place_a_045_is_proven_shut() -> None:
    sc = slot(0.62)
    found = pose_search(CollisionChecker(sc), RECT, sc.start, sc.goal, start_yaw=0.0, goal_yaw=math.pi)
    assert_certified(sc, found, start_yaw=0.0, goal_yaw=math.pi)
    assert found.poses[0, 2] == 0.0 and math.isclose(math.remainder(found.poses[-1, 2] - math.pi, 2 * math.pi), 0.0,
                                                    abs_tol=1e-9)
    turns = np.flatnonzero(np.hypot(*np.diff(found.path, axis=0).T) == 0.0)
    assert turns.size >= 2  # a run of poses at the start and at the goal: the turns in place
    shut = slot(0.45)
    none = pose_search(CollisionChecker(shut), RECT, shut.start, shut.goal)
    assert none.status is PlannerStatus.NO_PATH and "inscribed" in none.reason


def test_the_same_query_gives_the_same_path() -> None:
    sc = slot(0.7)
    a = pose_search(CollisionChecker(sc), RECT, sc.start, sc.goal)
    b = pose_search(CollisionChecker(sc), RECT, sc.start, sc.goal)
    assert np.array_equal(a.poses, b.poses)


def test_ends_the_body_cannot_take_and_a_budget() -> None:
    sc = slot(0.7)
    checker = CollisionChecker(sc)
    near_wall = pose_search(checker, RECT, (0.5, 1.7), sc.goal)  # 0.2 m from the wall: no heading fits
    assert near_wall.status is PlannerStatus.INVALID_START
    assert pose_search(checker, RECT, (0.4, 0.8), sc.goal, start_yaw=0.0).status is PlannerStatus.INVALID_START  # its tail out
    assert pose_search(checker, RECT, sc.start, (3.7, 3.2), goal_yaw=0.0).status is PlannerStatus.INVALID_GOAL
    assert pose_search(checker, RECT, sc.start, sc.goal, max_expansions=1).status is PlannerStatus.BUDGET_EXHAUSTED
    with pytest.raises(ValueError, match="no path"):
        near_wall.curve()


def test_an_end_that_fits_with_less_than_the_margin_is_not_called_invalid() -> None:
    """The footprint 2 mm from a wall at the start's (goal's) yaw keeps the clearance but not the
    search's margin (half a move's sample step more): "no path at resolution", never "the footprint
    comes within 0 m" (which the fuzz benchmark found the search saying of ends the body fits at);
    1 mm into the wall it is invalid."""
    for gap, fits in ((0.002, True), (-0.001, False)):
        wall = sp.Rectangle(0.0, 1.25 + gap, 4.0, 2.0)  # the body's side, y = 1.25 at heading 0, below it
        sc = sp.Scenario((0, 0, 4, 2), (1.0, 1.0), (3.0, 0.9), [wall])
        checker = CollisionChecker(sc)
        found = pose_search(checker, RECT, sc.start, sc.goal, start_yaw=0.0)
        assert found.status is (PlannerStatus.NO_PATH_AT_RESOLUTION if fits else PlannerStatus.INVALID_START), found.reason
        if fits:
            assert "margin" in found.reason and "keeps 0 m" in found.reason
        back = pose_search(checker, RECT, sc.goal, sc.start, goal_yaw=0.0)
        assert back.status is (PlannerStatus.NO_PATH_AT_RESOLUTION if fits else PlannerStatus.INVALID_GOAL), back.reason
    # no yaw given, a 0.504 m corridor: the body fits heading along it, with 2 mm a side, less than the margin
    sc = sp.Scenario((0, 0, 4, 2), (2.0, 1.0), (3.5, 1.0),
                     [sp.Rectangle(1.0, 0.0, 3.0, 1.0 - 0.252), sp.Rectangle(1.0, 1.252, 3.0, 2.0)])
    found = pose_search(CollisionChecker(sc), RECT, sc.start, sc.goal)
    assert found.status is PlannerStatus.NO_PATH_AT_RESOLUTION and "none of its headings" in found.reason


def test_an_obstacle_inside_the_footprint_at_the_start_and_on_the_way() -> None:
    """A 4 cm box inside the body at heading 0 (clear of its outline): the start turned that way
    is refused; free, the search turns away from it, and no pose of its motion holds or touches
    it (the outline's edges are tested after the start: the box cannot get inside unseen)."""
    sc = sp.Scenario((0, 0, 4, 4), (1.0, 2.0), (3.0, 2.0), [sp.Rectangle(1.33, 1.98, 1.37, 2.02)])
    checker = CollisionChecker(sc)
    assert pose_search(checker, RECT, sc.start, sc.goal, start_yaw=0.0).status is PlannerStatus.INVALID_START
    found = pose_search(checker, RECT, sc.start, sc.goal)
    assert found.found, found.reason
    assert oracle_distance(sc, found.poses, Footprint(RECT)) > 0.0
    assert not checker.polygons_holding(Footprint(RECT).posed(*found.poses.T)).any()


def test_the_compiled_edge_test_is_the_exact_one() -> None:
    """The field's quick answers (pose_kernels.pose_clear) against every edge's exact segment query,
    at random poses about a slotted wall; with the field's tiles computed as asked."""
    from splinepath.planners.se2 import pose_kernels as pk
    from splinepath.planners.se2.clearance_tiles import field_for, fill
    from splinepath.world.collision import scratch_for

    sc = slot(0.62)
    fp = Footprint(RECT)
    margin = CollisionChecker(sc).with_clearance(0.01)
    field = field_for(margin, 0.03)
    world = margin.compiled()
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(0, 4, 3000), rng.uniform(1, 3, 3000), rng.uniform(-4, 4, 3000)])
    got = []
    for x, y, th in poses:
        while (r := pk.pose_clear(x, y, th, fp.points[:, 0].copy(), fp.points[:, 1].copy(), fp.radius,
                                  fp.inscribed_radius, field, world, scratch_for(world))) < 0:
            fill(margin, field, -1 - r)
        got.append(r == 1)
    polys = fp.posed(*poses.T)
    edges = margin.segments_valid(polys.reshape(-1, 2), np.roll(polys, -1, axis=1).reshape(-1, 2)).reshape(-1, 4)
    assert np.array_equal(np.array(got), edges.all(axis=1))
    assert 0.1 < np.mean(got) < 0.9  # both answers met


def test_the_kept_clearance_field_answers_as_a_new_one() -> None:
    """The search's field, kept per checker (a later query reads the tiles an earlier one
    computed), gives the same poses as one computed afresh; and its own remainder is IEEE's."""
    from splinepath.planners.se2 import clearance_tiles, pose_kernels

    sc = two_routes()
    checker = CollisionChecker(sc)
    first = pose_search(checker, RECT, sc.start, sc.goal)
    again = pose_search(checker, RECT, sc.start, sc.goal)  # every tile kept
    clearance_tiles._FIELDS.clear()
    fresh = pose_search(checker, RECT, sc.start, sc.goal)
    assert first.found and np.array_equal(first.poses, again.poses) and np.array_equal(first.poses, fresh.poses)
    assert first.expansions == again.expansions == fresh.expansions
    clearance_tiles._FIELDS.clear()
    coarse = clearance_tiles.MAX_POINTS
    try:
        clearance_tiles.MAX_POINTS = 4000  # a field 5 x coarser: the exact query asked more, the same verdicts
        wide = pose_search(checker, RECT, sc.start, sc.goal)
        assert next(iter(clearance_tiles._FIELDS[checker.with_clearance(
            checker.clearance + 0.25 * first.resolution[0])].values()))[1].h > first.resolution[0]
    finally:
        clearance_tiles.MAX_POINTS = coarse
        clearance_tiles._FIELDS.clear()
    assert np.array_equal(wide.poses, first.poses)
    for x in (-7.0, -3.2, 0.1, 3.15, 3.2, 9.5, 1e3):
        assert pose_kernels.remainder(x, 2 * math.pi) == math.remainder(x, 2 * math.pi)
