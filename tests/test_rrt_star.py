"""planners/rrt_star.py: RRT* over the checker, checked against an independent exact test (shapely)."""

from __future__ import annotations

import numpy as np
import pytest

from splinepath import CollisionChecker, NoPathFound, Scenario, bundled
from splinepath.planners import Problem, rrt_star
from splinepath.planners import PlannerStatus
from splinepath.curves.spline import polyline_length

from .conftest import make_scenario, polyline_collides


def run(sc: Scenario, seed: int = 0, clearance: float = 0.0, **kw: object):  # type: ignore[no-untyped-def]
    return rrt_star(Problem.from_scenario(sc), CollisionChecker(sc, clearance=clearance), rng=seed, **kw)  # type: ignore[arg-type]


def assert_valid_path(sc: Scenario, path: np.ndarray, clearance: float = 0.0) -> None:
    np.testing.assert_array_equal(path[0], sc.start)
    np.testing.assert_array_equal(path[-1], sc.goal)
    for a, b in zip(path[:-1], path[1:]):
        assert not polyline_collides(sc, np.vstack([a, b]), clearance), f"segment {a} -> {b} collides"


@pytest.mark.parametrize("seed", range(4))
def test_path_from_start_to_goal_with_every_segment_free(
    seed: int, wall_world: Scenario, two_walls_world: Scenario
) -> None:
    for sc in (wall_world, two_walls_world):
        res = run(sc, seed, max_iter=800)
        assert_valid_path(sc, res.path)
        assert res.length == pytest.approx(polyline_length(res.path), rel=1e-12)
        assert res.status is PlannerStatus.FOUND and not res.time_limited and res.n_iter == 800
        assert 0 <= res.first_solution_iter < 800
        assert res.path.shape[0] >= 3  # it has to go around the wall


@pytest.mark.parametrize("number", range(1, 7))
def test_bundled_scenarios_give_free_paths_of_about_the_papers_k(number: int) -> None:
    sc = bundled(number)
    res = run(sc, seed=0)  # the default budget
    assert_valid_path(sc, res.path)
    assert 8 <= res.path.shape[0] <= 30  # the paper's K is 12 to 25


def test_paths_keep_the_clearance(two_walls_world: Scenario) -> None:
    for seed in range(3):
        res = run(two_walls_world, seed, clearance=0.03, max_iter=800)
        assert_valid_path(two_walls_world, res.path, clearance=0.03)


def test_same_seed_same_path_and_different_seeds_differ(two_walls_world: Scenario) -> None:
    a = run(two_walls_world, 7, max_iter=500)
    b = run(two_walls_world, 7, max_iter=500)
    c = rrt_star(Problem.from_scenario(two_walls_world), CollisionChecker(two_walls_world),
                 rng=np.random.default_rng(7), max_iter=500)
    np.testing.assert_array_equal(a.path, b.path)
    np.testing.assert_array_equal(a.cost_history, b.cost_history)
    np.testing.assert_array_equal(a.path, c.path)
    assert a.n_nodes == b.n_nodes
    d = run(two_walls_world, 8, max_iter=500)
    assert not (a.path.shape == d.path.shape and np.array_equal(a.path, d.path))


def test_does_not_use_the_global_numpy_random_state(wall_world: Scenario) -> None:
    np.random.seed(1)
    a = run(wall_world, 3, max_iter=300).path
    np.random.seed(2)
    b = run(wall_world, 3, max_iter=300).path
    np.testing.assert_array_equal(a, b)


def test_walled_off_goal_raises_no_path_found(walled_goal_world: Scenario) -> None:
    with pytest.raises(NoPathFound, match=r"raise the iteration budget \(--rrt-iterations\)"):
        run(walled_goal_world, 0, max_iter=300)


def test_straight_line_when_the_goal_is_in_sight(open_world: Scenario) -> None:
    res = run(open_world, 0, max_iter=200)
    np.testing.assert_allclose(res.length, np.hypot(0.8, 0.8), rtol=1e-12)
    assert res.first_solution_iter == 0


def test_time_limit_stops_with_timeout_status(open_world: Scenario) -> None:
    res = run(open_world, 0, max_iter=100_000, time_limit=0.0)
    assert res.status is PlannerStatus.FOUND and res.time_limited
    assert res.n_iter < 100_000
    np.testing.assert_array_equal(res.path, [open_world.start, open_world.goal])


def test_cost_history_never_grows_after_the_first_solution(two_walls_world: Scenario) -> None:
    res = run(two_walls_world, 2, max_iter=1500)
    h = res.cost_history
    assert h.shape == (1500,)
    first = res.first_solution_iter
    assert np.isinf(h[:first]).all() and np.isfinite(h[first:]).all()
    assert (np.diff(h[first:]) <= 1e-12).all()
    assert h[-1] == pytest.approx(res.length, rel=1e-9)
    assert h[-1] < h[first]  # it kept improving after the first solution


def test_more_iterations_give_shorter_paths_on_average(wall_world: Scenario) -> None:
    short = np.mean([run(wall_world, s, max_iter=200).length for s in range(8)])
    long = np.mean([run(wall_world, s, max_iter=2000).length for s in range(8)])
    assert long < short
    # and it approaches the true shortest path over the wall's corners (0.1,0.1)-(0.45,0.7)-(0.55,0.7)-(0.9,0.1):
    # 1.1 % longer on average at 2000 iterations (without rewiring, RRT with choose-parent only: 2.4 %)
    best = 2 * np.hypot(0.35, 0.6) + 0.1
    assert best <= long < 1.018 * best


def test_defaults_scale_with_the_domain() -> None:
    unit = make_scenario([(0.45, 0.0, 0.55, 0.7)], start=(0.1, 0.1), goal=(0.9, 0.1))
    big = make_scenario([(4.5, 0.0, 5.5, 7.0)], start=(1.0, 1.0), goal=(9.0, 1.0), domain=(0.0, 0.0, 10.0, 10.0))
    a = run(unit, 3, max_iter=800)
    b = run(big, 3, max_iter=800)
    assert a.path.shape == b.path.shape
    np.testing.assert_allclose(b.path, 10.0 * a.path, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"max_iter": 0}, "max_iter must be >= 1"),
        ({"goal_bias": 1.0}, "goal_bias must be in"),
        ({"goal_bias": -0.1}, "goal_bias must be in"),
        ({"step": 0.0}, "step must be > 0"),
    ],
)
def test_bad_parameters_raise(open_world: Scenario, kwargs: dict[str, float], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        run(open_world, 0, **kwargs)


class CountingChecker(CollisionChecker):
    """A checker that overrides segments_valid (the planner must then go through it)."""

    calls = 0

    def segments_valid(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        type(self).calls += 1
        return super().segments_valid(a, b)


def test_a_checker_subclass_is_asked_and_gives_the_same_tree(two_walls_world: Scenario) -> None:
    problem = Problem.from_scenario(two_walls_world)
    fast = rrt_star(problem, CollisionChecker(two_walls_world), rng=4, max_iter=400)
    CountingChecker.calls = 0
    slow = rrt_star(problem, CountingChecker(two_walls_world), rng=4, max_iter=400)
    assert CountingChecker.calls > 100
    np.testing.assert_array_equal(fast.path, slow.path)
    np.testing.assert_allclose(fast.cost_history, slow.cost_history, rtol=1e-12)
    assert fast.n_nodes == slow.n_nodes
