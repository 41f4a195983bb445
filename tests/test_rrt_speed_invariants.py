"""What the speed work must not change: RRT*'s answers per seed, and the swarm objective's values.

Timings live in ``benchmarks/``; these tests only pin behaviour.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from splinepath import CollisionChecker, bundled
from splinepath.planners import Problem, rrt_star
from splinepath.planners import PlannerStatus
from splinepath.curves.spline import chord_parameters, natural_moments, sample_splines

#: exact shortest lengths of the bundled scenarios (scenarios/README.md)
OPTIMUM = {1: 2.2885, 2: 2.3900, 3: 2.9511, 4: 1.5256, 5: 1.6896, 6: 1.3416}


class NumpyLoop(CollisionChecker):
    """Overriding segments_valid sends RRT* down its generic numpy loop."""

    def segments_valid(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        return super().segments_valid(a, b)


@pytest.mark.parametrize(("number", "clearance", "seed"), [(2, 0.0, 2), (4, 0.0, 3), (6, 0.01, 1)])
def test_compiled_loop_builds_the_same_tree_as_the_numpy_loop(number: int, clearance: float, seed: int) -> None:
    sc = bundled(number)
    problem = Problem.from_scenario(sc)
    fast = rrt_star(problem, CollisionChecker(sc, clearance=clearance), max_iter=700, rng=seed)
    slow = rrt_star(problem, NumpyLoop(sc, clearance=clearance), max_iter=700, rng=seed)
    np.testing.assert_array_equal(fast.path, slow.path)
    np.testing.assert_array_equal(fast.cost_history, slow.cost_history)
    assert (fast.n_nodes, fast.n_iter, fast.first_solution_iter) == (
        slow.n_nodes, slow.n_iter, slow.first_solution_iter)


@pytest.mark.parametrize("number", [1, 3, 5])
def test_same_seed_same_result_and_a_consistent_tree(number: int) -> None:
    sc = bundled(number)
    problem = Problem.from_scenario(sc)
    checker = CollisionChecker(sc)
    one = rrt_star(problem, checker, rng=11)
    two = rrt_star(problem, CollisionChecker(sc), rng=np.random.default_rng(11))
    np.testing.assert_array_equal(one.path, two.path)
    np.testing.assert_array_equal(one.cost_history, two.cost_history)
    # Rewiring moved whole subtrees: the best cost the loop tracked is the length of the path it returns.
    assert one.length == pytest.approx(one.cost_history[-1], rel=1e-12)
    assert checker.segments_valid(one.path[:-1], one.path[1:]).all()


def test_a_generous_time_limit_changes_nothing() -> None:
    sc = bundled(3)
    problem = Problem.from_scenario(sc)
    free = rrt_star(problem, CollisionChecker(sc), max_iter=1000, rng=2)
    timed = rrt_star(problem, CollisionChecker(sc), max_iter=1000, rng=2, time_limit=1e6)
    assert timed.status is PlannerStatus.FOUND and not timed.time_limited
    np.testing.assert_array_equal(free.path, timed.path)
    np.testing.assert_array_equal(free.cost_history, timed.cost_history)


@pytest.mark.parametrize("number", range(1, 7))
def test_default_quality_on_the_bundled_scenarios(number: int) -> None:
    sc = bundled(number)
    result = rrt_star(Problem.from_scenario(sc), CollisionChecker(sc), rng=0)
    assert 10 <= len(result.path) <= 30
    assert 1.0 <= result.length / OPTIMUM[number] <= 1.05


def test_batched_splines_match_scipy_natural_splines() -> None:
    rng = np.random.default_rng(5)
    knots = np.cumsum(rng.normal(0.0, 1.0, (40, 9, 2)), axis=1)
    knots[3, 4] = knots[3, 3]  # coincident knots stay defined
    samples = sample_splines(knots, 73)
    t = chord_parameters(knots)
    moments = natural_moments(t, knots)
    for s in (0, 3, 17, 39):
        cs = CubicSpline(t[s], knots[s], bc_type="natural")
        tau = np.linspace(0.0, 1.0, 73) * t[s, -1]
        np.testing.assert_allclose(samples[s], cs(tau), rtol=0, atol=1e-9 * np.abs(knots[s]).max())
        np.testing.assert_allclose(moments[s], cs(t[s], 2), rtol=0, atol=1e-8 * np.abs(moments[s]).max())
    # two knots give the straight line
    line = sample_splines(np.array([[[0.0, 0.0], [2.0, 1.0]]]), 5)[0]
    np.testing.assert_allclose(line, np.linspace([0.0, 0.0], [2.0, 1.0], 5), atol=1e-15)
