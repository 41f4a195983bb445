"""The visibility-graph optimum: the README's values, user worlds, clearance, failures."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from splinepath import GoalInCollision, NoPathFound, Rectangle, Scenario, StartInCollision, bundled
from splinepath.planners.exact.optimum import polygonal_bracket, OptimalPath, shortest_path

#: ../shared/scenarios/README.md, "exact shortest length"
README_LENGTHS = {1: 2.2885, 2: 2.3900, 3: 2.9511, 4: 1.5256, 5: 1.6896, 6: 1.3416}


def world(
    *bounds: tuple[float, float, float, float],
    start: tuple[float, float] = (0.1, 0.1),
    goal: tuple[float, float] = (0.9, 0.1),
) -> Scenario:
    return Scenario((0.0, 0.0, 1.0, 1.0), start, goal, tuple(Rectangle(*b) for b in bounds), name="user-world")


def enters_an_obstacle(scenario: Scenario, path: np.ndarray, clearance: float = 0.0) -> bool:
    """Independent check: does the polyline come closer than ``clearance`` (less a hair) to an obstacle?"""
    line = shapely.linestrings(path)
    hair = 1e-9
    for ob in scenario.obstacles:
        box = shapely.box(*ob.bounds)
        if clearance == 0.0:
            if shapely.intersects(shapely.buffer(box, -hair, join_style="mitre"), line):
                return True
        elif shapely.distance(box, line) < clearance - hair:
            return True
    return False


@pytest.mark.parametrize("number", sorted(README_LENGTHS))
def test_bundled_scenarios_match_the_readme(number: int) -> None:
    best = shortest_path(bundled(number))
    assert isinstance(best, OptimalPath)
    assert best.length == pytest.approx(README_LENGTHS[number], abs=1e-4)
    assert best.length_upper == best.length
    np.testing.assert_array_equal(best.path[0], bundled(number).start)
    np.testing.assert_array_equal(best.path[-1], bundled(number).goal)
    seg = np.diff(best.path, axis=0)
    assert np.hypot(seg[:, 0], seg[:, 1]).sum() == pytest.approx(best.length, rel=1e-8)
    assert not enters_an_obstacle(bundled(number), best.path)
    assert not best.path.flags.writeable


def test_user_world_with_overlapping_obstacles_touching_the_border() -> None:
    # A wall from the bottom border, crossed by an overlapping bar; an unrelated
    # block in the top-left corner touches two borders.
    sc = world((0.4, 0.0, 0.6, 0.8), (0.3, 0.5, 0.7, 0.6), (0.0, 0.9, 0.2, 1.0))
    best = shortest_path(sc)
    expected = 2 * (math.hypot(0.2, 0.5) + math.hypot(0.1, 0.2)) + 0.2
    assert best.length == pytest.approx(expected, abs=1e-8)
    np.testing.assert_allclose(
        best.path, [[0.1, 0.1], [0.3, 0.6], [0.4, 0.8], [0.6, 0.8], [0.7, 0.6], [0.9, 0.1]], atol=1e-12
    )
    assert not enters_an_obstacle(sc, best.path)


def test_straight_line_when_nothing_is_in_the_way() -> None:
    sc = world((0.4, 0.5, 0.6, 0.9))
    best = shortest_path(sc)
    assert best.length == pytest.approx(0.8, abs=1e-15)
    assert best.path.shape == (2, 2)


def test_clearance_grows_the_length_and_matches_the_arc_formula() -> None:
    sc = world((0.45, 0.0, 0.55, 0.7), start=(0.1, 0.5), goal=(0.9, 0.5))
    lengths = [shortest_path(sc, clearance=c, shape="disc").length for c in (0.0, 0.02, 0.05)]
    assert lengths[0] < lengths[1] < lengths[2]

    # Exact: tangent to the circle of radius c about the corner (0.45, 0.7),
    # along the arc, across the wall's top, and back down symmetrically.
    c = 0.05
    dx, dy = 0.35, 0.2
    d = math.hypot(dx, dy)
    turn = math.atan2(dy, dx) + math.asin(c / d)
    exact = 2 * (math.sqrt(d * d - c * c) + c * turn) + 0.1
    best = shortest_path(sc, clearance=c, shape="disc")
    assert best.length == pytest.approx(exact, abs=1e-8)  # true arcs: exact
    # the polygonal reference brackets it
    ref = polygonal_bracket(sc, clearance=c, shape="disc")
    assert ref.length <= exact <= ref.length_upper + 1e-12
    assert ref.length_upper - ref.length < 1e-4
    # The documented error bound of the inscribed arcs: c theta (pi / 2q)^2 / 24 (+ rounding).
    theta = 2 * turn
    assert exact - ref.length <= c * theta * (math.pi / (2 * ref.quad_segs)) ** 2 / 24 + 1e-12
    sagitta = c * (1 - math.cos(math.pi / 32))  # arcs are sampled every pi / 16
    assert not enters_an_obstacle(sc, best.path, clearance=c - sagitta)
    assert best.path[:, 1].max() <= 1.0 - c


def test_square_clearance_is_the_exact_optimum_of_the_inflated_world() -> None:
    sc = world((0.45, 0.0, 0.55, 0.7), start=(0.1, 0.5), goal=(0.9, 0.5))
    c = 0.05
    square = shortest_path(sc, clearance=c, shape="square")
    # Around the grown wall's corners (0.4, 0.75) and (0.6, 0.75).
    exact = 2 * math.hypot(0.3, 0.25) + 0.2
    assert square.length == pytest.approx(exact, abs=1e-8)
    assert square.length_upper == square.length
    assert square.length > shortest_path(sc, clearance=c, shape="disc").length_upper
    np.testing.assert_allclose(square.path, [[0.1, 0.5], [0.4, 0.75], [0.6, 0.75], [0.9, 0.5]], atol=1e-12)


def test_unreachable_goal_raises_no_path_found() -> None:
    boxed = world(
        (0.7, 0.7, 0.9, 0.72), (0.7, 0.88, 0.9, 0.9), (0.7, 0.7, 0.72, 0.9), (0.88, 0.7, 0.9, 0.9),
        goal=(0.8, 0.8),
    )
    with pytest.raises(NoPathFound, match="cannot be reached"):
        shortest_path(boxed)


def test_clearance_wider_than_the_slit_closes_it() -> None:
    slit = bundled(4)  # a 0.06 m slit in a wall from border to border
    assert shortest_path(slit, clearance=0.02).length > shortest_path(slit).length
    with pytest.raises(NoPathFound):
        shortest_path(slit, clearance=0.04)


def test_start_and_goal_must_keep_the_clearance() -> None:
    sc = bundled(4)  # start (0.05, 0.95) and goal (0.95, 0.95): 0.05 m from the border
    with pytest.raises(StartInCollision):
        shortest_path(sc, clearance=0.06)
    far_start = sc.replace(start=(0.2, 0.8), goal=(0.95, 0.95))
    with pytest.raises(GoalInCollision):
        shortest_path(far_start, clearance=0.06)


@pytest.mark.parametrize("bad", [-0.01, math.nan, math.inf])
def test_bad_clearance_is_refused(bad: float) -> None:
    with pytest.raises(ValueError, match="clearance"):
        shortest_path(world(), clearance=bad)
