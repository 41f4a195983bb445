"""Grid A* and Theta* on small worlds: valid paths, honest failures, repeatability, optimality on the grid."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from splinepath import CollisionChecker
from splinepath.world.maps import OccupancyMap, scenario_from_map
from splinepath.planners.exact.optimum import shortest_path
from splinepath.planners import PlannerResult, PlannerStatus, grid_astar, theta_star

from .conftest import make_scenario

PLANNERS = [grid_astar, theta_star]


def wall_map() -> OccupancyMap:
    """A 40 x 30 map at 0.1 m: a wall with a gap, a pillar, some speckle."""
    occ = np.zeros((30, 40), dtype=bool)
    occ[0:22, 18:21] = True  # wall from the bottom, gap above row 22
    occ[24:27, 8:11] = True  # pillar
    occ[5, 30] = occ[12, 33] = occ[20, 27] = True
    return OccupancyMap(occupied=occ, unknown=np.zeros_like(occ), resolution=0.1, origin=(-1.0, 0.5))


def check_valid(res: PlannerResult, checker: CollisionChecker, start: tuple[float, float],
                goal: tuple[float, float]) -> None:
    assert res.status is PlannerStatus.FOUND and res.found and "shortest" in res.reason
    p = res.path
    assert p.shape[1] == 2 and len(p) >= 2
    assert tuple(p[0]) == start and tuple(p[-1]) == goal
    assert checker.segments_valid(p[:-1], p[1:]).all()
    assert res.length == pytest.approx(float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1))))


@pytest.mark.parametrize("clearance", [0.0, 0.08])
def test_paths_on_a_map_are_valid_and_theta_is_not_longer(clearance: float) -> None:
    m = wall_map()
    start, goal = (-0.75, 0.75), (2.85, 1.05)
    checker = CollisionChecker(scenario_from_map(m, start, goal), clearance=clearance)
    a = grid_astar(checker, start, goal, resolution=m.resolution)
    t = theta_star(checker, start, goal, resolution=m.resolution)
    for res in (a, t):
        check_valid(res, checker, start, goal)
        assert res.info["grid_shape"] == m.shape and res.info["resolution"] == m.resolution
        assert res.iterations > 0 and res.info["segment_checks"] > 0
    assert t.length <= a.length + 1e-12
    assert len(t.path) < len(a.path)
    if clearance == 0.0:
        opt = shortest_path(checker.scenario).length
        assert opt <= t.length + 1e-9
        # here: Theta* 1.021 x the any-angle optimum, A* 1.044 x
        assert t.length < 1.03 * opt < a.length


def test_same_result_twice() -> None:
    m = wall_map()
    start, goal = (-0.75, 0.75), (2.85, 1.05)
    checker = CollisionChecker(scenario_from_map(m, start, goal))
    for planner in PLANNERS:
        r1 = planner(checker, start, goal, resolution=0.1, rng=1)
        r2 = planner(checker, start, goal, resolution=0.1, rng=2)
        assert np.array_equal(r1.path, r2.path)
        assert (r1.length, r1.iterations, r1.info) == (r2.length, r2.iterations, r2.info)


def test_sealed_goal_is_no_path_at_resolution_never_found() -> None:
    occ = np.zeros((20, 20), dtype=bool)
    occ[12:19, 12] = occ[12:19, 18] = occ[12, 12:19] = occ[18, 12:19] = True  # a closed box
    m = OccupancyMap(occupied=occ, unknown=np.zeros_like(occ), resolution=0.05, origin=(0.0, 0.0))
    start, goal = (0.1, 0.1), (0.775, 0.775)
    checker = CollisionChecker(scenario_from_map(m, start, goal))
    for planner in PLANNERS:
        res = planner(checker, start, goal, resolution=0.05)
        # no proof: a finer grid might pass where this one does not
        assert res.status is PlannerStatus.NO_PATH_AT_RESOLUTION and not res.found
        assert "no path" in res.reason and res.path.shape == (0, 2) and math.isinf(res.length)
        assert res.iterations > 100  # it searched the whole outside


def test_invalid_ends_and_budget() -> None:
    checker = CollisionChecker(make_scenario([(0.45, 0.0, 0.55, 0.7)]), clearance=0.05)
    for planner in PLANNERS:
        res = planner(checker, (0.42, 0.3), (0.9, 0.9))
        assert res.status is PlannerStatus.INVALID_START and "start" in res.reason
        res = planner(checker, (0.1, 0.1), (0.6, 0.3))
        assert res.status is PlannerStatus.INVALID_GOAL and "goal" in res.reason
        res = planner(checker, (0.1, 0.1), (0.9, 0.1), budget=5)
        assert res.status is PlannerStatus.BUDGET_EXHAUSTED and res.iterations == 5
        with pytest.raises(ValueError, match="resolution"):
            planner(checker, (0.1, 0.1), (0.9, 0.1), resolution=0.0)


def test_open_world_theta_goes_straight() -> None:
    checker = CollisionChecker(make_scenario([]))
    res = theta_star(checker, (0.1, 0.13), (0.87, 0.9))
    assert len(res.path) == 2 and res.length == pytest.approx(math.hypot(0.77, 0.77))
    a = grid_astar(checker, (0.1, 0.13), (0.87, 0.9))
    check_valid(a, checker, (0.1, 0.13), (0.87, 0.9))


def test_astar_is_shortest_on_its_graph() -> None:
    """Grid A*'s length equals Dijkstra's on the same graph, built by brute force with the checker."""
    rects = [(0.2, 0.0, 0.3, 0.6), (0.5, 0.35, 0.62, 1.0), (0.72, 0.1, 0.8, 0.5)]
    start, goal = (0.07, 0.11), (0.93, 0.52)
    checker = CollisionChecker(make_scenario(rects, start=start, goal=goal), clearance=0.01)
    res_m = 0.05
    n = 20
    ix, iy = np.meshgrid(np.arange(n), np.arange(n))
    centres = np.stack([(ix.ravel() + 0.5) * res_m, (iy.ravel() + 0.5) * res_m], axis=1)
    pts = np.vstack([centres, [start], [goal]])
    ok = checker.points_valid(pts)
    rows, cols, w = [], [], []
    for i in range(n * n):
        for j in range(n * n):
            d = np.abs(centres[i] - centres[j]) / res_m
            if i != j and d.max() < 1.5:
                rows.append(i)
                cols.append(j)
    for end, k in ((start, n * n), (goal, n * n + 1)):
        cx, cy = int(end[0] // res_m), int(end[1] // res_m)
        for bx in range(cx - 1, cx + 2):
            for by in range(cy - 1, cy + 2):
                if 0 <= bx < n and 0 <= by < n:
                    rows += [k, by * n + bx]
                    cols += [by * n + bx, k]
    r, c = np.array(rows), np.array(cols)
    keep = ok[r] & ok[c]
    r, c = r[keep], c[keep]
    valid = checker.segments_valid(pts[r], pts[c])
    r, c = r[valid], c[valid]
    w = np.linalg.norm(pts[r] - pts[c], axis=1)
    graph = coo_matrix((w, (r, c)), shape=(len(pts), len(pts))).tocsr()
    best = dijkstra(graph, indices=n * n)[n * n + 1]
    res = grid_astar(checker, start, goal, resolution=res_m)
    check_valid(res, checker, start, goal)
    assert res.length == pytest.approx(best, rel=1e-12)
    t = theta_star(checker, start, goal, resolution=res_m)
    check_valid(t, checker, start, goal)
    assert t.length <= res.length


def test_random_maps_agree_on_reachability() -> None:
    """Both planners search the same graph: found or not alike, every found path valid."""
    rng = np.random.default_rng(7)
    outcomes = set()
    for _ in range(6):
        occ = rng.random((24, 24)) < 0.3
        occ[0, 0] = occ[-1, -1] = False
        m = OccupancyMap(occupied=occ, unknown=np.zeros_like(occ), resolution=0.25, origin=(0.0, 0.0))
        start, goal = (0.125, 0.125), (5.875, 5.875)
        checker = CollisionChecker(scenario_from_map(m, start, goal))
        a = grid_astar(checker, start, goal, resolution=0.25)
        t = theta_star(checker, start, goal, resolution=0.25)
        assert a.status is t.status
        outcomes.add(a.status)
        if a.found:
            check_valid(a, checker, start, goal)
            check_valid(t, checker, start, goal)
            assert t.length <= a.length + 1e-9
    assert outcomes == {PlannerStatus.FOUND, PlannerStatus.NO_PATH_AT_RESOLUTION}
