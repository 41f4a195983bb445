"""Issue 26: the car search (``planners/se2/car_search.py``): the free-space optimum, the parallel
park, proven and unproven failures, and every returned pose checked independently (shapely)."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
import shapely

import splinepath as sp
from splinepath.planners.base import PlannerStatus
from splinepath.planners.se2.car_search import CarSearch, car_search
from splinepath.planners.se2.reeds_shepp import dubins, reeds_shepp
from splinepath.world.collision import CollisionChecker, prepare
from splinepath.motion.footprint import Footprint

CAR = [[1.6, 0.4], [-0.4, 0.4], [-0.4, -0.4], [1.6, -0.4]]  # 2.0 x 0.8 m, the rear axle at the origin


@pytest.fixture(scope="module")
def worlds() -> ModuleType:
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "_car_worlds.py"
    spec = importlib.util.spec_from_file_location("_car_worlds", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["_car_worlds"] = mod  # its dataclass looks its module up
    spec.loader.exec_module(mod)
    return mod


def independent_check(sc: sp.Scenario, r: CarSearch, footprint: list[list[float]], margin: float) -> None:
    """Every pose's footprint keeps ``margin`` from every obstacle and lies in the domain, and the
    hull of each consecutive pair touches none (shapely, not the checker)."""
    obstacles = shapely.union_all([o.to_shapely() for o in sc.obstacles]) if sc.obstacles else shapely.Polygon()
    x0, y0, x1, y1 = sc.domain
    room = shapely.box(x0, y0, x1, y1)
    posed = Footprint.parse(footprint).posed(r.poses[:, 0], r.poses[:, 1], r.poses[:, 2])
    polys = shapely.polygons(posed)
    if not obstacles.is_empty:
        assert shapely.distance(polys, obstacles).min() >= margin - 1e-9
    assert shapely.within(polys, room).all()
    hulls = shapely.convex_hull(shapely.multipolygons([[a, b] for a, b in zip(polys[:-1], polys[1:])]))
    if not obstacles.is_empty:
        assert not shapely.intersects(hulls, obstacles).any()


def consistent(r: CarSearch, start: tuple[float, ...], goal: tuple[float, ...], radius: float) -> None:
    """Directions, cusps and stretches agree; the motion is dense and its curvature <= 1/R."""
    assert r.found and r.poses.shape == (len(r.directions), 3)
    assert set(np.unique(r.directions)) <= {-1, 1}
    assert np.allclose(r.poses[0], start)
    assert np.allclose(r.poses[-1, :2], goal[:2])
    assert math.remainder(r.poses[-1, 2] - goal[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
    assert len(r.stretches) == len(r.cusps) + 1
    stacked = np.vstack([p for p, _ in r.stretches])
    assert np.array_equal(stacked, r.poses)
    for (p, d), (q, e) in zip(r.stretches, r.stretches[1:]):
        assert d == -e and np.array_equal(p[-1], q[0])  # a cusp: the same pose, the direction flips
    run, length = 0.0, 0.0
    for k, (p, d) in enumerate(r.stretches):
        step = np.diff(p, axis=0)
        chords = np.hypot(step[:, 0], step[:, 1])
        assert chords.max() <= r.resolution[0] + 1e-9
        tangent = np.arctan2(step[:, 1], step[:, 0])
        heading = 0.5 * (p[:-1, 2] + p[1:, 2]) + (math.pi if d < 0 else 0.0)
        moving = chords > 1e-9
        off = np.abs(np.remainder(tangent - heading + math.pi, 2 * math.pi) - math.pi)
        assert off[moving].max() < 1e-6  # the heading is the car's: the tangent, + pi in reverse
        most = 2 * np.arcsin(np.minimum(1.0, chords / (2 * radius)))
        assert (np.abs(step[:, 2]) <= most * (1 + 1e-6) + 1e-12).all()
        run += chords.sum()
        if k < len(r.cusps):
            assert r.cusps[k] == pytest.approx(run, rel=1e-3)
    assert r.length == pytest.approx(run, rel=1e-3) and r.length >= run - 1e-9
    assert r.length >= r.free_length - 1e-9


@pytest.mark.parametrize("reverse", [True, False])
def test_free_space_gives_the_optimal_word(reverse: bool) -> None:
    sc = sp.Scenario((-20, -20, 20, 20), (0, 0), (1, 0), [])
    checker = prepare(sc).checker(0.0)
    rng = np.random.default_rng(5)
    for _ in range(6):
        s = (*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi))
        g = (*rng.uniform(-4, 4, 2), rng.uniform(-math.pi, math.pi))
        r = car_search(checker, CAR, s, g, min_turn_radius=1.5, reverse=reverse)
        best = (reeds_shepp if reverse else dubins)(s, g, 1.5)
        assert r.length == pytest.approx(best.length, rel=1e-9) and r.free_length == pytest.approx(best.length)
        assert len(r.cusps) == best.cusps
        consistent(r, s, g, 1.5)
        if not reverse:
            assert (r.directions == 1).all()


def test_sideways_keeps_the_heading_with_cusps() -> None:
    sc = sp.Scenario((-10, -10, 10, 10), (0, 0), (0, 1.5), [])
    r = car_search(prepare(sc).checker(0.0), CAR, (0, 0, 0), (0, 1.5, 0), min_turn_radius=4.0)
    assert r.found and len(r.cusps) >= 1 and (r.directions == -1).any()
    consistent(r, (0, 0, 0), (0, 1.5, 0), 4.0)


def test_the_parallel_park_is_found_and_checked(worlds: ModuleType) -> None:
    w = worlds.parking()
    checker = prepare(w.scenario).checker(0.0)
    r = car_search(checker, w.footprint, w.start, w.goal, min_turn_radius=w.radius)
    assert r.found, r.reason
    consistent(r, w.start, w.goal, w.radius)
    assert (r.directions == -1).any()  # it backs into the gap
    independent_check(w.scenario, r, w.footprint, 0.25 * r.resolution[0] - 1e-9)


def test_a_tighter_gap_needs_cusps_and_every_pose_is_clear(worlds: ModuleType) -> None:
    w = worlds.parking(gap=7.0)
    r = car_search(prepare(w.scenario).checker(0.0), w.footprint, w.start, w.goal, min_turn_radius=w.radius)
    assert r.found, r.reason
    consistent(r, w.start, w.goal, w.radius)
    assert len(r.cusps) >= 1 and r.length > r.free_length  # the free-space word clips a parked car
    independent_check(w.scenario, r, w.footprint, 0.25 * r.resolution[0] - 1e-9)


def test_the_clearance_is_kept(worlds: ModuleType) -> None:
    w = worlds.parking(curb_gap=0.3, lane=3.5)
    r = car_search(prepare(w.scenario).checker(0.1), w.footprint, w.start, w.goal, min_turn_radius=w.radius)
    assert r.found, r.reason
    consistent(r, w.start, w.goal, w.radius)
    independent_check(w.scenario, r, w.footprint, 0.1 + 0.25 * r.resolution[0] - 1e-9)


def test_penalties_cost_but_do_not_lengthen_the_free_optimum() -> None:
    sc = sp.Scenario((-10, -10, 10, 10), (0, 0), (0, 1.5), [])
    checker = prepare(sc).checker(0.0)
    plain = car_search(checker, CAR, (0, 0, 0), (0, 1.5, 0), min_turn_radius=4.0)
    pen = car_search(checker, CAR, (0, 0, 0), (0, 1.5, 0), min_turn_radius=4.0, reverse_penalty=2.0, cusp_penalty=1.0)
    assert pen.found and pen.length == pytest.approx(plain.length)
    back = sum(float(np.hypot(*np.diff(p[:, :2], axis=0).T).sum()) for p, d in pen.stretches if d < 0)
    assert pen.cost == pytest.approx(pen.length + back + len(pen.cusps), rel=1e-3)
    assert plain.cost == pytest.approx(plain.length)


def test_no_path_is_proven_when_the_inscribed_disc_has_none() -> None:
    sc = sp.Scenario((0, 0, 10, 6), (2, 1.5), (8, 1.5), [sp.Rectangle(4.8, 0, 5.2, 6)])  # a wall across
    r = car_search(prepare(sc).checker(0.0), CAR, (2, 1.5, 0), (8, 1.5, 0), min_turn_radius=1.0)
    assert r.status is PlannerStatus.NO_PATH and "no path exists" in r.reason
    assert r.poses.shape == (0, 3) and r.directions.shape == (0,)


def test_a_dead_end_a_forward_car_cannot_leave_facing_out_is_not_proven_impossible() -> None:
    # a 1 m dead-end corridor, the goal in it facing out: the 0.8 m inscribed disc gets there, a car
    # that cannot reverse (R = 3 m) cannot turn round in it: "none at resolution", nothing proven
    sc = sp.Scenario((0, 0, 10, 4), (2, 2), (8, 2), [sp.Rectangle(5, 0, 10, 1.5), sp.Rectangle(5, 2.5, 10, 4)])
    r = car_search(prepare(sc).checker(0.0), CAR, (2, 2, 0), (8, 2, math.pi), min_turn_radius=3.0, reverse=False,
                   resolution=0.25, heading_bins=16)
    assert r.status is PlannerStatus.NO_PATH_AT_RESOLUTION, r.reason
    assert "0.25 m" in r.reason and "no path exists" not in r.reason
    back = car_search(prepare(sc).checker(0.0), CAR, (2, 2, 0), (8, 2, math.pi), min_turn_radius=3.0,
                      resolution=0.25, heading_bins=16)
    assert back.found and len(back.cusps) >= 1  # reversing, it can: it turns outside and backs in


def test_invalid_ends_and_bad_settings() -> None:
    sc = sp.Scenario((0, 0, 10, 10), (2, 2), (5, 5), [sp.Rectangle(7.5, 7.5, 9, 9)])
    checker: CollisionChecker = prepare(sc).checker(0.0)
    r = car_search(checker, CAR, (2, 2, 0), (6.5, 8, 0), min_turn_radius=1.0)  # the nose in the box
    assert r.status is PlannerStatus.INVALID_GOAL
    r = car_search(checker, CAR, (0.2, 5, 0), (5, 5, 0), min_turn_radius=1.0)  # the tail out of the domain
    assert r.status is PlannerStatus.INVALID_START
    with pytest.raises(ValueError, match="min_turn_radius"):
        car_search(checker, CAR, (2, 2, 0), (5, 5, 0), min_turn_radius=0.0)
    with pytest.raises(ValueError, match="cusp_penalty"):
        car_search(checker, CAR, (2, 2, 0), (5, 5, 0), min_turn_radius=1.0, cusp_penalty=-1.0)
    with pytest.raises(ValueError, match="pose"):
        car_search(checker, CAR, (2, 2), (5, 5, 0), min_turn_radius=1.0)


def test_the_independent_check_catches_a_motion_through_a_parked_car(worlds: ModuleType) -> None:
    w = worlds.parking()
    r = car_search(prepare(w.scenario).checker(0.0), w.footprint, w.start, w.goal, min_turn_radius=w.radius)
    bad = np.array(r.poses)
    bad[len(bad) // 2:, 1] -= 0.3  # the second half slid 0.3 m towards the curb: into the kerb's border
    fake = CarSearch(r.status, r.reason, bad, r.directions, ((bad, -1),), np.zeros(0), r.length, r.cost,
                     r.free_length, r.inscribed_length, r.expansions, r.resolution, r.time_s)
    with pytest.raises(AssertionError):
        independent_check(w.scenario, fake, w.footprint, 0.0)
    through = np.array(r.poses)
    through[:, 0] += 3.0  # the whole motion 3 m along: its end overlaps the front parked car
    fake = CarSearch(r.status, r.reason, through, r.directions, ((through, -1),), np.zeros(0), r.length, r.cost,
                     r.free_length, r.inscribed_length, r.expansions, r.resolution, r.time_s)
    with pytest.raises(AssertionError):
        independent_check(w.scenario, fake, w.footprint, 0.0)


def test_the_ompl_peer_on_the_parking_world(worlds: ModuleType) -> None:
    pytest.importorskip("ompl.base")
    from splinepath.planners.peers.ompl_car import ompl_car_bit_star

    w = worlds.parking(gap=7.0)
    checker = prepare(w.scenario).checker(0.0)
    ours = car_search(checker, w.footprint, w.start, w.goal, min_turn_radius=w.radius)
    peer = ompl_car_bit_star(checker, w.footprint, w.start, w.goal, min_turn_radius=w.radius, budget=2.0, rng=3)
    if peer.found:  # BIT* may need longer: not a failure of ours
        assert peer.length >= ours.free_length - 1e-9
        assert np.allclose(peer.dense[0], w.start) and np.allclose(peer.dense[-1, :2], w.goal[:2])
