"""Issue 23: plans through passages barely wider than the clearance (doorways 2 R (1 + 1e-4 .. 1e-3)
wide, from benchmarks/_worlds.passage_world) are certified, collision-free by the independent check,
and quick; each world here ended ``in_collision`` or missed a turn radius it can keep before."""

from __future__ import annotations

import json
import time
from typing import Any

import numpy as np
import pytest

import splinepath as sp
from splinepath.io import result_to_dict
from splinepath.methods.certified.rounding import bends, room_tilts, side_room
from splinepath.planners.exact.visibility import tangent_search
from splinepath.verify.check import check_result

from .conftest import make_scenario

# passage_world(48): one wall with a doorway 0.2943 m wide for R = 0.147 (free width 3e-4 m), near the top
DOOR = dict(obstacles=[(2.068, 0.0, 2.237, 5.0049), (2.068, 5.2992, 2.237, 5.6)],
            start=(0.7377, 3.3165), goal=(3.8165, 2.1574), domain=(0.0, 0.0, 7.6, 5.6))
# passage_world(1): a thick wall, its door 0.3564 m wide for R = 0.178, then a box
DOOR_BOX = dict(obstacles=[(6.9527, 0.0, 7.3095, 1.0419), (6.9527, 1.3983, 7.3095, 3.7),
                           (8.2487, 1.1926, 8.7293, 2.0713)],
                start=(5.1979, 3.1338), goal=(8.9515, 1.0027), domain=(0.0, 0.0, 9.7, 3.7))
# passage_world(55): a door 0.5166 m wide for R = 0.258, passed on a slant, a 0.5 rad turn at its exit
SLANT = dict(obstacles=[(2.2142, 0.0, 2.4361, 2.084), (2.2142, 2.6006, 2.4361, 4.1),
                        (8.2478, 2.1796, 8.9558, 2.5777), (0.1996, 1.1461, 1.1274, 1.515)],
             start=(1.1903, 2.3545), goal=(4.2979, 1.3515), domain=(0.0, 0.0, 9.2, 4.1))


def _certified(world: dict[str, Any], **robot: Any) -> sp.PlanResult:
    sc = make_scenario(**world)
    t0 = time.perf_counter()
    result = sp.plan(sc, seed=0, **robot)
    elapsed = time.perf_counter() - t0
    assert result.collision_free, (result.status, result.certificate)
    report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(result))))
    assert report.ok, report.problems
    assert elapsed < 20.0  # before: up to 26 s, retrying fits that could not keep the margin
    return result


@pytest.mark.parametrize("world, robot", [
    # the fit's certified curves were dropped (the margin's quarter does not fit in 3e-4 m) and
    # its doubled margins pushed the curve into the door's other post: in_collision
    (DOOR, dict(clearance=0.147, clearance_shape="square")),
    (DOOR_BOX, dict(clearance=0.178, objective="time", v_max=0.5)),
    (SLANT, dict(clearance=0.258, objective="time", v_max=0.5)),
], ids=["door-square", "door-box-time", "slant-time"])
def test_a_passage_barely_wider_than_the_clearance_is_certified(world: dict[str, Any], robot: Any) -> None:
    _certified(world, **robot)


@pytest.mark.parametrize("world, robot", [
    # the rounding of the bend at the door's exit bulged into the door's post (in_collision), and the
    # door's two bends were rounded in one circle that could not fit in it (the radius not kept, 26 s)
    (SLANT, dict(clearance=0.258, min_turn_radius=0.516)),
    (DOOR, dict(clearance=0.147, min_turn_radius=0.294)),
    (DOOR, dict(clearance=0.147, min_turn_radius=0.294, objective="time", v_max=0.5)),
], ids=["slant-turn", "door-turn", "door-turn-time"])
def test_a_doorway_is_passed_at_the_turn_radius(world: dict[str, Any], robot: Any) -> None:
    result = _certified(world, **robot)
    assert result.status is sp.PlanStatus.COLLISION_FREE  # the turn radius proven too
    assert result.curvature is not None and result.curvature.met


def test_the_rounding_of_a_doorway_bend_turns_outside_the_door() -> None:
    sc = make_scenario(**DOOR)  # type: ignore[arg-type]
    checker = sp.CollisionChecker(sc, clearance=0.147)
    path = tangent_search(checker, sc.start, sc.goal)
    arcs = bends(path)
    room_in, room_out = side_room(path, checker, 0.5)
    # the segment through the door: 3e-4 m of room on its free side; the others are open
    np.testing.assert_allclose([room_out[0], room_in[1]], 3e-4, rtol=0.01)
    assert np.isinf(room_in[0]) and np.isinf(room_out[1])
    margin = np.full(2, 1e-5)
    tilt, rho = room_tilts(arcs, margin, np.full(2, 0.35), room_in, room_out)
    np.testing.assert_array_equal(rho, 0.35)  # the radius is kept
    assert tilt[0] > 0.9 and tilt[1] < 0.1  # the first bend turns before the door, the second after
    for k, arc in enumerate(arcs):
        a = arc.radius + margin[k]
        theta = abs(arc.sweep)
        assert margin[k] + (rho[k] - a) * (1 - np.cos((1 - tilt[k]) * theta)) <= 0.5 * room_out[k] + 1e-12
        assert margin[k] + (rho[k] - a) * (1 - np.cos(tilt[k] * theta)) <= 0.5 * room_in[k] + 1e-12


def test_a_lab_with_a_turn_radius_and_the_time_objective_is_certified() -> None:
    # benchmarks/_worlds.lab_world(20): a 6 x 4 m lab (walls, a partition with a 0.78 m doorway,
    # benches, tables, a cabinet), radius 0.15 m, turn radius 0.3 m, v_max 0.5 m/s, the time
    # objective: in_collision before (the time fit's curves did not certify and had no fallback)
    obstacles = [(0.0, 0.0, 6.0, 0.1), (0.0, 3.9, 6.0, 4.0), (0.0, 0.0, 0.1, 4.0), (5.9, 0.0, 6.0, 4.0),
                 (2.697, 0.1, 2.797, 0.936), (2.697, 1.713, 2.797, 3.9), (0.1, 3.3, 2.209, 3.9),
                 (2.797, 0.1, 4.361, 0.7), (0.829, 0.84, 2.395, 1.878), (4.179, 2.056, 5.108, 2.721),
                 (5.4, 2.915, 5.9, 3.9)]
    sc = sp.Scenario((0.0, 0.0, 6.0, 4.0), (0.321, 0.623), (5.625, 0.903),
                     [sp.Rectangle(*b) for b in obstacles], name="lab")
    result = sp.plan(sc, seed=20, radius=0.15, min_turn_radius=0.3, v_max=0.5, objective="time")
    assert result.collision_free, (result.status, result.certificate)
    report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(result))))
    assert report.ok, report.problems
