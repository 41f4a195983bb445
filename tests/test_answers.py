"""Issue 24: kept answers of the exact search (given again only when they provably hold) and the
free cells that prove two ends connected."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import splinepath as sp
from splinepath.planners.base import PlannerStatus
from splinepath.planners.exact import answers, free_cells
from splinepath.planners.exact.visibility import RELATIVE_TOLERANCE, tangent_search
from splinepath.world.collision import CollisionChecker, prepare

UNIT = (0.0, 0.0, 1.0, 1.0)
START, GOAL = (0.03, 0.03), (0.97, 0.97)


def _boxes(rng: np.random.Generator, n: int, size: float = 0.03) -> list[sp.Rectangle]:
    out = []
    while len(out) < n:
        x, y = rng.uniform(0.05, 0.92, 2)
        if math.dist((x, y), START) > 0.08 and math.dist((x, y), GOAL) > 0.08:
            w, h = rng.uniform(0.3 * size, size, 2)
            out.append(sp.Rectangle(float(x), float(y), float(x + w), float(y + h)))
    return out


def test_segment_box_distances_are_shapelys() -> None:
    shapely = pytest.importorskip("shapely")
    rng = np.random.default_rng(0)
    a, b = rng.uniform(-1, 2, (300, 2)), rng.uniform(-1, 2, (300, 2))
    b[:20] = a[:20]  # points
    b[20:40, 0] = a[20:40, 0]  # vertical
    lo = rng.uniform(-0.5, 1.0, (40, 2))
    boxes = np.column_stack([lo, lo + rng.uniform(0.0, 0.8, (40, 2))])
    got = answers._segment_box_distance(a, b, boxes)
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    want = shapely.distance(lines[:, None], shapely.box(*boxes.T)[None, :])
    np.testing.assert_allclose(got, want, atol=1e-12)
    assert (got == 0).any() and (got > 0).any()


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000),
       edits=st.lists(st.sampled_from(["add", "add far", "remove", "move", "restore"]), min_size=1, max_size=6),
       clearance=st.sampled_from([0.0, 0.008]))
def test_a_kept_answer_is_the_search_of_the_world_as_it_is(seed: int, edits: list[str], clearance: float) -> None:
    """After each edit the query is asked again of the prepared world's checker: its answer (kept
    or searched) has the length of a search on a fresh checker of the same obstacles."""
    rng = np.random.default_rng(seed)
    world = prepare(sp.Scenario(UNIT, START, GOAL, _boxes(rng, 30)))
    checker = world.checker(clearance)
    first = tangent_search(checker, START, GOAL)
    assert tangent_search(checker, START, GOAL).expansions == 0  # asked again: kept
    shape_of: dict[int, Any] = {}
    removed: list[int] = []
    for edit in edits:
        ids = world.ids
        if edit == "restore" and removed:  # an obstacle removed earlier, back as it was (its id again)
            k = removed.pop()
            assert world.update(add=[shape_of[k]]) == [k]
        elif edit.startswith("add") or edit == "restore" or not ids:
            shape = _boxes(rng, 1, 0.01 if edit == "add far" else 0.08)[0]
            world.update(add=[shape])
        elif edit == "remove":
            k = int(rng.choice(ids))
            shape_of[k] = world.obstacle(k)
            removed.append(k)
            world.update(remove=[k])
        else:
            world.update(replace={int(rng.choice(ids)): _boxes(rng, 1)[0]})
        got = tangent_search(checker, START, GOAL)
        fresh = tangent_search(CollisionChecker(sp.Scenario(UNIT, START, GOAL, list(world.scenario.obstacles)),
                                                clearance=clearance), START, GOAL)
        assert got.status is fresh.status
        if fresh.status is PlannerStatus.FOUND:
            assert got.length == pytest.approx(fresh.length, rel=1e-9)
    assert first.status is not PlannerStatus.BUDGET_EXHAUSTED


def test_an_obstacle_added_away_from_the_path_keeps_it_and_one_across_it_does_not() -> None:
    rng = np.random.default_rng(3)
    world = prepare(sp.Scenario(UNIT, START, GOAL, _boxes(rng, 30)))
    checker = world.checker(0.005)
    path = tangent_search(checker, START, GOAL)
    mid = path.points[len(path.points) // 2]
    far = min(([x, y] for x in np.linspace(0.1, 0.9, 9) for y in np.linspace(0.1, 0.9, 9)),
              key=lambda p: -float(np.min(np.hypot(*(path.points - np.asarray(p)).T))))
    world.update(add=[sp.Rectangle(far[0] - 0.003, far[1] - 0.003, far[0] + 0.003, far[1] + 0.003)])
    kept = tangent_search(checker, START, GOAL)
    assert kept.expansions == 0 and kept.length == path.length
    world.update(add=[sp.Rectangle(mid[0] - 0.01, mid[1] - 0.01, mid[0] + 0.01, mid[1] + 0.01)])
    again = tangent_search(checker, START, GOAL)
    assert again.expansions > 0 and again.length > path.length


def test_no_path_is_kept_after_additions_and_searched_again_after_a_removal() -> None:
    walls = [sp.Rectangle(0.5, 0.0, 0.52, 0.6), sp.Rectangle(0.5, 0.6, 0.52, 1.0)]
    world = prepare(sp.Scenario(UNIT, START, GOAL, walls))
    checker = world.checker(0.0)
    assert tangent_search(checker, START, GOAL).status is PlannerStatus.NO_PATH
    world.update(add=[sp.Rectangle(0.2, 0.2, 0.25, 0.25)])
    assert tangent_search(checker, START, GOAL).expansions == 0
    world.update(remove=[1])
    found = tangent_search(checker, START, GOAL)
    assert found.status is PlannerStatus.FOUND and found.expansions > 0


def _large_world(seed: int) -> sp.Scenario:
    """More than SHELL_MIN_CIRCLES circles (the free cells serve such worlds), with a sealed box."""
    rng = np.random.default_rng(seed)
    shapes: list[sp.Rectangle] = _boxes(rng, 180, 0.02)
    x0, y0 = 0.6, 0.2  # a closed room of four walls
    shapes += [sp.Rectangle(x0, y0, x0 + 0.2, y0 + 0.01), sp.Rectangle(x0, y0 + 0.19, x0 + 0.2, y0 + 0.2),
               sp.Rectangle(x0, y0, x0 + 0.01, y0 + 0.2), sp.Rectangle(x0 + 0.19, y0, x0 + 0.2, y0 + 0.2)]
    shapes = [s for s in shapes if not (x0 + 0.01 < s.x0 < x0 + 0.19 and y0 + 0.01 < s.y0 < y0 + 0.19)]
    return sp.Scenario(UNIT, START, GOAL, shapes)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_free_cells_keep_the_threshold_and_never_link_a_sealed_room(seed: int) -> None:
    sc = _large_world(seed)
    checker = CollisionChecker(sc, clearance=0.004)
    req = checker.clearance + 0.5 * RELATIVE_TOLERANCE * checker.diagonal
    cells = free_cells.free_cells(checker, req, 1 << 14)
    assert cells is not None and cells.free.mean() > 0.3
    rng = np.random.default_rng(seed)
    fi, fj = np.nonzero(cells.free)
    pick = rng.choice(fi.size, 3000)
    pts = np.column_stack([cells.origin[0] + (fi[pick] + rng.uniform(0, 1, 3000)) * cells.side,
                           cells.origin[1] + (fj[pick] + rng.uniform(0, 1, 3000)) * cells.side])
    assert (checker.clearance_of_points(pts) >= req).all(), "a point of a free cell is closer than the threshold"
    inside = np.array([0.7, 0.3])  # in the sealed room
    outside = np.array([0.3, 0.7])
    free_cells._FREE.clear()
    linked_in = free_cells.linked(checker, req, np.asarray(START), inside)
    assert not linked_in
    search = tangent_search(checker, START, tuple(inside))
    assert search.status is PlannerStatus.NO_PATH
    if checker.points_valid(outside[None])[0] and free_cells.linked(checker, req, np.asarray(START), outside):
        assert tangent_search(checker, START, tuple(outside)).status is PlannerStatus.FOUND


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([(1, 1), (1, 37), (23, 1), (40, 53)]), st.floats(0.2, 0.8))
def test_free_cells_labels_are_scipys(seed: int, shape: tuple[int, int], density: float) -> None:
    """The compiled labelling numbers the 4-connected components as scipy.ndimage.label does."""
    ndimage = pytest.importorskip("scipy.ndimage")
    free = np.random.default_rng(seed).uniform(size=shape) < density
    labels, n = free_cells._label4(free)
    want, n_want = ndimage.label(free)
    assert n == n_want
    np.testing.assert_array_equal(labels, want)
    merged = free_cells._merged(n, np.array([1, 3], dtype=np.int64)[: 2 * (n >= 3)],
                                np.array([2, 1], dtype=np.int64)[: 2 * (n >= 3)])
    assert merged[0] == 0 and (n < 3 or merged[1] == merged[2] == merged[3] == 1)
    assert (merged[1:] > 0).all()


def test_free_cells_after_updates_are_those_of_a_fresh_world() -> None:
    sc = _large_world(4)
    world = prepare(sc)
    checker = world.checker(0.004)
    req = checker.clearance + 0.5 * RELATIVE_TOLERANCE * checker.diagonal
    free_cells.free_cells(checker, req)
    rng = np.random.default_rng(4)
    for _ in range(3):
        world.update(add=_boxes(rng, 2, 0.05), remove=[int(rng.choice(world.ids))])
    patched = free_cells.free_cells(checker, req)
    fresh = free_cells.free_cells(CollisionChecker(world.scenario, clearance=0.004), req)
    assert patched is not None and fresh is not None
    np.testing.assert_array_equal(patched.free, fresh.free)
    # the room's walls are not all removed in every seed; whatever the world, the labels agree on
    # which free cells are one component
    a, b = patched.labels(checker), fresh.labels(checker)
    assert np.array_equal(a > 0, b > 0)
    assert len(set(zip(a[a > 0].tolist(), b[b > 0].tolist()))) == len(np.unique(a[a > 0]))


def test_a_replan_keeps_its_curve_while_the_world_changes_away_from_it() -> None:
    """The same query replanned: after an obstacle added far from the path the kept curve is
    certified again (no fit); one across it makes a new front-end and a new fit, as from scratch."""
    rng = np.random.default_rng(5)
    world = prepare(sp.Scenario(UNIT, START, GOAL, _boxes(rng, 30)))
    query = sp.Scenario(UNIT, START, GOAL)
    first = sp.plan(query, seed=0, clearance=0.005, world=world)
    assert "kept" not in first.optimization.message
    pts = first.dense_path
    far = max(([x, y] for x in np.linspace(0.1, 0.9, 9) for y in np.linspace(0.1, 0.9, 9)),
              key=lambda p: float(np.min(np.hypot(*(pts - np.asarray(p)).T))))
    world.update(add=[sp.Rectangle(far[0] - 0.003, far[1] - 0.003, far[0] + 0.003, far[1] + 0.003)])
    kept = sp.plan(query, seed=0, clearance=0.005, world=world)
    assert "kept" in kept.optimization.message and kept.certificate.collision_free
    np.testing.assert_array_equal(kept.spline.knots, first.spline.knots)
    # farther from the curve than its minimum clearance: the certificate holds as it was, unchecked
    assert kept.timings_s["verify"] == 0.0 and kept.certificate == first.certificate
    mid = pts[len(pts) // 2]
    world.update(add=[sp.Rectangle(mid[0] - 0.01, mid[1] - 0.01, mid[0] + 0.01, mid[1] + 0.01)])
    moved = sp.plan(query, seed=0, clearance=0.005, world=world)
    fresh = sp.plan(sp.Scenario(UNIT, START, GOAL, list(world.scenario.obstacles)), seed=0, clearance=0.005)
    assert "kept" not in moved.optimization.message and moved.certificate.collision_free
    assert moved.front_end.length == pytest.approx(fresh.front_end.length, rel=1e-9)
    assert moved.front_end.length > first.front_end.length


def test_a_kept_path_is_not_given_again_past_a_square_corner_it_cuts() -> None:
    """Square clearance model: a rectangle added beside a diagonal path, its corner more than the
    clearance from the path by the Euclidean distance but less along the axes (the grown rectangle
    covers the path), makes the query searched again, not the kept path given."""
    start, goal = (0.1, 0.1), (0.9, 0.9)
    world = prepare(sp.Scenario(UNIT, start, goal, [sp.Rectangle(0.0, 0.9, 0.05, 0.95)]))
    checker = world.checker(0.05, "square")
    first = tangent_search(checker, start, goal)
    assert first.status is PlannerStatus.FOUND and len(first.pieces) == 1  # the straight line
    world.update(add=[sp.Rectangle(0.54, 0.3, 0.7, 0.46)])  # corner (0.54, 0.46): 0.057 off, 0.04 along x
    assert not checker.segments_valid(np.array([start]), np.array([goal]))[0]
    again = tangent_search(checker, start, goal)
    fresh = tangent_search(prepare(world.scenario).checker(0.05, "square"), start, goal)
    assert again.expansions > 0 and again.length == pytest.approx(fresh.length, rel=1e-9)
    assert again.length > first.length


def test_an_obstacle_that_comes_and_goes_brings_the_first_answer_back() -> None:
    """An obstacle across the path, then removed again (a costmap's passing shadow): the search
    runs for the world with it, and the world without it gets its first answer back, unsearched."""
    rng = np.random.default_rng(3)
    world = prepare(sp.Scenario(UNIT, START, GOAL, _boxes(rng, 30)))
    checker = world.checker(0.005)
    first = tangent_search(checker, START, GOAL)
    mid = first.points[len(first.points) // 2]
    (box,) = world.update(add=[sp.Rectangle(mid[0] - 0.01, mid[1] - 0.01, mid[0] + 0.01, mid[1] + 0.01)])
    around = tangent_search(checker, START, GOAL)
    assert around.expansions > 0 and around.length > first.length
    world.update(remove=[box])
    back = tangent_search(checker, START, GOAL)
    assert back.expansions == 0 and back.length == first.length
    # an obstacle of the first world removed: freed space, searched again (here no shorter)
    world.update(remove=[world.ids[0]])
    again = tangent_search(checker, START, GOAL)
    fresh = tangent_search(CollisionChecker(sp.Scenario(UNIT, START, GOAL, list(world.scenario.obstacles)),
                                            clearance=0.005), START, GOAL)
    assert again.length == pytest.approx(fresh.length, rel=1e-9)


def test_an_obstacle_of_the_map_that_goes_and_comes_back_brings_the_first_answer_back() -> None:
    """An obstacle of the first world removed (searched again: free space grew), then added back
    exactly as it was: it gets its id back, and the first answer holds again, unsearched. Added
    back moved a hair, it is a new obstacle, and the search runs."""
    rng = np.random.default_rng(3)
    world = prepare(sp.Scenario(UNIT, START, GOAL, _boxes(rng, 30)))
    checker = world.checker(0.005)
    first = tangent_search(checker, START, GOAL)
    pts = np.asarray(first.points)

    def gap(ob: sp.Rectangle) -> float:  # from the obstacle's box to the path's points
        return float(np.hypot(np.maximum(0, np.maximum(ob.x0 - pts[:, 0], pts[:, 0] - ob.x1)),
                              np.maximum(0, np.maximum(ob.y0 - pts[:, 1], pts[:, 1] - ob.y1))).min())

    i = min(world.ids, key=lambda k: gap(world.obstacle(k)))  # one the path wraps
    shape = world.obstacle(i)
    world.update(remove=[i])
    assert tangent_search(checker, START, GOAL).expansions > 0  # free space grew: searched
    assert world.update(add=[shape]) == [i]  # back as it was: its id again
    back = tangent_search(checker, START, GOAL)
    assert back.expansions == 0 and back.length == first.length
    # through sync (a new costmap without the cell, then with it again), the same
    obstacles = list(world.scenario.obstacles)
    j = world.ids[7]
    assert world.sync([ob for ob in obstacles if ob != world.obstacle(j)]) == ([], [j])
    assert world.sync(obstacles) == ([j], [])
    assert tangent_search(checker, START, GOAL).expansions == 0
    # a shape not equal to the one removed is new: a new id, searched
    k = world.ids[9]
    gone = world.obstacle(k)
    assert isinstance(gone, sp.Rectangle)
    world.update(remove=[k])
    (new,) = world.update(add=[sp.Rectangle(gone.x0 + 1e-6, gone.y0, gone.x1, gone.y1)])
    assert new != k
    again = tangent_search(checker, START, GOAL)
    fresh = tangent_search(CollisionChecker(sp.Scenario(UNIT, START, GOAL, list(world.scenario.obstacles)),
                                            clearance=0.005), START, GOAL)
    assert again.length == pytest.approx(fresh.length, rel=1e-9)


def test_a_kept_curve_is_certified_again_only_when_an_addition_comes_nearer_than_its_clearance() -> None:
    """A straight curve 0.1 m from the border: an obstacle added 0.45 m off it leaves its certificate
    as it was (no check); one 0.049 m off it, still clear of the 0.005 m required, is certified again
    and lowers the minimum clearance to it."""
    world = prepare(sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5), [sp.Rectangle(0.4, 0.7, 0.6, 0.8)]))
    query = sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5))
    first = sp.plan(query, seed=0, clearance=0.005, world=world)
    assert first.certificate.min_clearance == pytest.approx(0.1, abs=1e-6)
    (far_id,) = world.update(add=[sp.Circle((0.5, 0.95), 0.001)])
    far = sp.plan(query, seed=0, clearance=0.005, world=world)
    assert "kept" in far.optimization.message and far.timings_s["verify"] == 0.0
    assert far.certificate == first.certificate
    world.update(remove=[far_id])  # gone again: the curve's own world
    back = sp.plan(query, seed=0, clearance=0.005, world=world)
    assert back.timings_s["verify"] == 0.0 and back.certificate == first.certificate
    world.update(add=[sp.Circle((0.5, 0.55), 0.001)])
    near = sp.plan(query, seed=0, clearance=0.005, world=world)
    assert "kept" in near.optimization.message and near.timings_s["verify"] > 0.0
    assert near.certificate.collision_free and near.certificate.min_clearance == pytest.approx(0.049, abs=1e-6)
