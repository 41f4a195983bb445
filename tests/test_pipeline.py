"""pipeline.py: plan() wires the stages together; results are reproducible, honest and complete."""

from __future__ import annotations

import json

import numpy as np
import pytest

from splinepath import (
    CollisionChecker,
    GoalInCollision,
    NoPathFound,
    PlanResult,
    PlanStatus,
    Scenario,
    StartInCollision,
    bundled,
    plan,
    result_to_dict,
)
from splinepath.methods.paper.objective import DELTA_DOMAIN, DELTA_OBSTACLE, CrObjective, domain_penalty, obstacle_penalty
from splinepath.errors import NoPathExists
from splinepath.planners.exact.optimum import shortest_path
from splinepath.curves.spline import polyline_length

from .conftest import GOAL_BOX, make_scenario, points_in_collision, polyline_collides

FAST = dict(method="paper", rrt_iterations=600, n_iter=20)

S_BEND = make_scenario([(0.3, 0.0, 0.4, 0.6), (0.6, 0.4, 0.7, 1.0)], start=(0.1, 0.1), goal=(0.9, 0.9), name="s-bend")


@pytest.fixture(scope="module")
def paper_runs() -> list[PlanResult]:
    """The paper's method on bundled scenario 1 and on the S-bend, a few seeds each, small budgets."""
    return [plan(sc, seed=s, **FAST) for sc in (bundled(1), S_BEND) for s in range(3)]  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def certified_run() -> PlanResult:
    return plan(S_BEND, seed=1, rrt_iterations=600)


# -- reproducibility ------------------------------------------------------------
def assert_same(a: PlanResult, b: PlanResult) -> None:
    for name in ("diluted_path", "knots", "path", "dense_path"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    np.testing.assert_array_equal(a.front_end.path, b.front_end.path)
    if a.rrt is not None or b.rrt is not None:
        assert a.rrt is not None and b.rrt is not None
        np.testing.assert_array_equal(a.rrt.path, b.rrt.path)
    np.testing.assert_array_equal(a.optimization.history, b.optimization.history)
    assert a.cr == b.cr and a.status is b.status and a.seed == b.seed
    assert a.certificate == b.certificate


def test_same_seed_gives_identical_results(paper_runs: list[PlanResult]) -> None:
    again = plan(bundled(1), seed=1, **FAST)  # type: ignore[arg-type]
    assert_same(paper_runs[1], again)
    d1, d2 = result_to_dict(paper_runs[1]), result_to_dict(again)
    d1.pop("timings_s"), d2.pop("timings_s")
    assert d1 == d2


def test_different_seeds_differ(paper_runs: list[PlanResult]) -> None:
    a, b = paper_runs[0], paper_runs[1]
    assert not (a.knots.shape == b.knots.shape and np.array_equal(a.knots, b.knots))


def test_certified_method_same_seed_identical(certified_run: PlanResult) -> None:
    assert_same(certified_run, plan(S_BEND, seed=1, rrt_iterations=600))


def test_a_seed_is_drawn_and_recorded_when_none_is_given() -> None:
    r = plan(S_BEND, seed=None, **FAST)  # type: ignore[arg-type]
    assert isinstance(r.seed, int)
    assert_same(r, plan(S_BEND, seed=r.seed, **FAST))  # type: ignore[arg-type]


# -- every stage ------------------------------------------------------------------
def test_front_end_paths_are_collision_free(paper_runs: list[PlanResult], certified_run: PlanResult) -> None:
    rrt_run = plan(S_BEND, seed=1, rrt_iterations=600, planner="rrt_star")
    for r in [*paper_runs, rrt_run]:
        assert r.rrt is not None and r.front_end.planner == "rrt_star"
        assert not polyline_collides(r.scenario, r.rrt.path)
        np.testing.assert_array_equal(r.rrt.path[[0, -1]], [r.scenario.start, r.scenario.goal])
    fe = certified_run.front_end
    assert certified_run.rrt is None and fe.planner == "visibility"
    assert fe.length == pytest.approx(shortest_path(S_BEND).length, rel=1e-8)
    assert not polyline_collides(S_BEND, certified_run.diluted_path)  # the seed polyline
    np.testing.assert_array_equal(fe.path[[0, -1]], [S_BEND.start, S_BEND.goal])


def test_diluted_path_and_knots(paper_runs: list[PlanResult]) -> None:
    for r in paper_runs:
        # the diluted path is a sub-sequence of p_RRT* with its start and goal
        rows = [int(np.flatnonzero((r.rrt.path == p).all(axis=1))[0]) for p in r.diluted_path]
        assert rows == sorted(set(rows)) and rows[0] == 0 and rows[-1] == len(r.rrt.path) - 1
        # the knots are the diluted points shifted within +-0.1 of the 1 m domain, ends fixed
        assert r.knots.shape == r.diluted_path.shape
        np.testing.assert_array_equal(r.knots[[0, -1]], r.diluted_path[[0, -1]])
        assert np.abs(r.knots - r.diluted_path).max() <= 0.1 + 1e-12
        # the spline goes through them, J = 100 samples
        np.testing.assert_allclose(r.spline(r.spline.breakpoints), r.knots, atol=1e-13)
        assert r.path.shape == (100, 2)


def test_cr_is_consistent_with_the_returned_curve(paper_runs: list[PlanResult]) -> None:
    for r in paper_runs:
        checker = CollisionChecker(r.scenario)
        obj = CrObjective(r.diluted_path, r.rrt.length, checker)
        shifts = (r.knots[1:-1] - r.diluted_path[1:-1]).reshape(1, -1)
        assert obj(shifts)[0] == pytest.approx(r.cr, rel=1e-9)
        samples = r.path[None]
        penalty = DELTA_DOMAIN * domain_penalty(samples, checker)[0] + DELTA_OBSTACLE * obstacle_penalty(samples, checker)[0]
        assert (polyline_length(r.path) + penalty) / r.rrt.length == pytest.approx(r.cr, rel=1e-6)
        if penalty == 0.0:
            assert r.cr == pytest.approx(r.lengths["samples"] / r.lengths["rrt"], rel=1e-12)
        h = r.optimization.history
        assert h.shape == (20,) and (np.diff(h) <= 0).all() and h[-1] == r.cr


def test_spline_is_no_longer_than_rrt_and_c2(paper_runs: list[PlanResult]) -> None:
    for r in paper_runs:
        assert r.lengths["spline"] <= r.lengths["rrt"]
        assert r.lengths["spline"] == pytest.approx(r.spline.length(), rel=1e-15)
        assert r.metrics.max_jump_d1 < 1e-12 and r.metrics.max_jump_d2 < 1e-9


def test_status_is_honest(paper_runs: list[PlanResult], certified_run: PlanResult) -> None:
    for r in [*paper_runs, certified_run]:
        bad = points_in_collision(r.scenario, r.dense_path, r.clearance)
        assert r.collision_free == (r.status is PlanStatus.COLLISION_FREE) == r.certificate.collision_free
        if r.collision_free:
            assert not bad.any()
        if bad.any():
            assert r.status is PlanStatus.IN_COLLISION
        if r.status is PlanStatus.IN_COLLISION:
            _, x, y = r.certificate.witness  # type: ignore[misc]
            assert points_in_collision(r.scenario, np.array([[x, y]]), r.clearance + 1e-12)[0]
    # the paper's method does cut corners in these worlds, and the result says so
    assert any(r.status is PlanStatus.IN_COLLISION for r in paper_runs)


def test_certified_method_is_collision_free(certified_run: PlanResult) -> None:
    r = certified_run
    assert r.status is PlanStatus.COLLISION_FREE
    assert r.certificate.min_clearance_lower > 0
    assert r.lengths["front_end"] <= r.lengths["spline"] <= 1.003 * r.lengths["front_end"]
    allowance = r.front_end.info["allowance"]  # what rounding the bends at the turn radius must add
    assert allowance > 0 and r.lengths["spline"] <= 1.001 * (r.lengths["front_end"] + allowance)


def test_dense_path_runs_from_start_to_goal(paper_runs: list[PlanResult], certified_run: PlanResult) -> None:
    for r in [*paper_runs, certified_run]:
        assert r.dense_path.shape[0] >= 2000 and r.dense_path.shape[1] == 2
        np.testing.assert_allclose(r.dense_path[0], r.scenario.start, atol=1e-12)
        np.testing.assert_allclose(r.dense_path[-1], r.scenario.goal, atol=1e-12)
        # neighbouring dense points are close: at most 0.1 % of the diagonal apart
        step = np.hypot(*np.diff(r.dense_path, axis=0).T).max()
        assert step <= 1e-3 * r.scenario.diagonal * 1.5


CONTRACT = {
    "scenario": str, "seed": int, "status": str, "front_end": dict, "diluted_path": list, "knots": list,
    "path": list, "dense_path": list, "lengths": dict, "cr": (float, type(None)), "collision_free": bool,
    "convergence": list, "timings_s": dict, "clearance_model": dict, "schema_version": int, "seed_path": list,
    "request": dict,
}


def test_json_has_every_key_of_the_contract(paper_runs: list[PlanResult], certified_run: PlanResult) -> None:
    for r in (paper_runs[0], certified_run):
        d = json.loads(json.dumps(result_to_dict(r), allow_nan=False))  # strict JSON
        for key, kind in CONTRACT.items():
            assert isinstance(d[key], kind), key
        assert set(d["lengths"]) >= {"front_end", "seed", "diluted", "spline"}
        assert d["seed_path"] == d["diluted_path"] and d["schema_version"] == 2
        assert d["request"]["method"] == r.method and d["request"]["seed"] == r.seed
        assert (d["cr"] is None) == (r.method != "paper")  # Cr only where the paper's method minimized it
        assert set(d["front_end"]) >= {"planner", "path", "length"}
        assert all(isinstance(v, float) and v >= 0 for v in d["timings_s"].values())
        if r.rrt is None:  # RRT*'s keys only when it ran
            assert not {"rrt_path", "rrt"} & set(d) and "K" not in d["counts"] and "rrt" not in d["lengths"]
            assert set(d["timings_s"]) >= {"front_end", "optimize", "verify", "total"}
            continue
        assert set(d["timings_s"]) >= {"rrt", "dilution", "optimize", "verify", "total"}
        assert d["timings_s"]["total"] >= d["timings_s"]["rrt"]
        assert d["scenario"] == r.scenario.name and d["seed"] == r.seed
        assert d["status"] == r.status.value and d["collision_free"] == r.collision_free
        for key, arr in (("rrt_path", r.rrt.path), ("diluted_path", r.diluted_path), ("knots", r.knots),
                         ("path", r.path), ("dense_path", r.dense_path)):
            assert np.array_equal(np.array(d[key]), arr), key
        assert len(d["dense_path"]) >= 2000
        assert d["lengths"]["rrt"] == pytest.approx(polyline_length(r.rrt.path), rel=1e-12)
        assert d["lengths"]["diluted"] == pytest.approx(polyline_length(r.diluted_path), rel=1e-12)
        assert d["cr"] == r.cr
        assert len(d["convergence"]) == len(r.optimization.history)
        if r.method == "paper":
            assert d["convergence"][-1] == r.cr


def test_paper_method_when_the_goal_is_in_sight(open_world: Scenario) -> None:
    # p_RRT* is the straight segment, U = 2: nothing to optimize, and the result is still complete
    r = plan(open_world, seed=0, **FAST)  # type: ignore[arg-type]
    assert r.diluted_path.shape == (2, 2) and r.optimization.history.shape == (20,)
    assert r.status is PlanStatus.COLLISION_FREE
    assert r.cr == pytest.approx(1.0, rel=1e-12)
    assert r.lengths["spline"] == pytest.approx(np.hypot(0.8, 0.8), rel=1e-12)


def inside_grown(sc: Scenario, pts: np.ndarray, c: float) -> np.ndarray:
    """Bool (N,): in some obstacle grown by c into a rectangle, or outside the domain shrunk by c."""
    xmin, ymin, xmax, ymax = sc.domain
    x, y = pts[:, 0], pts[:, 1]
    bad = (x < xmin + c) | (x > xmax - c) | (y < ymin + c) | (y > ymax - c)
    for ob in sc.obstacles:
        bad |= (x >= ob.x0 - c) & (x <= ob.x1 + c) & (y >= ob.y0 - c) & (y <= ob.y1 + c)
    return np.asarray(bad)


@pytest.mark.parametrize("shape", ["square", "disc"])
def test_clearance_is_kept_in_the_shape_asked_for(shape: str) -> None:
    c = 0.02
    runs = [plan(S_BEND, seed=s, clearance=c, clearance_shape=shape, **FAST) for s in range(3)]  # type: ignore[arg-type]
    for r in runs:
        assert r.clearance == c and r.clearance_shape == shape
        # the RRT* path keeps the clearance exactly (checked segment by segment)
        if shape == "disc":
            assert not polyline_collides(S_BEND, r.rrt.path, c)
        else:
            grown = make_scenario([(o.x0 - c, o.y0 - c, o.x1 + c, o.y1 + c) for o in S_BEND.obstacles],
                                  start=S_BEND.start, goal=S_BEND.goal)
            assert not polyline_collides(grown, r.rrt.path, 0.0) and not polyline_collides(S_BEND, r.rrt.path, c)
        def bad(pts: np.ndarray) -> np.ndarray:
            return inside_grown(S_BEND, pts, c) if shape == "square" else points_in_collision(S_BEND, pts, c + 1e-12)

        if r.collision_free:
            assert not bad(r.dense_path).any()
        elif r.status is PlanStatus.IN_COLLISION:
            _, x, y = r.certificate.witness  # type: ignore[misc]
            assert bad(np.array([[x, y]]))[0]
    with pytest.raises(ValueError, match="unknown clearance shape"):
        plan(S_BEND, seed=0, clearance=c, clearance_shape="hexagon", **FAST)  # type: ignore[arg-type]


def test_certified_method_keeps_a_square_clearance() -> None:
    c = 0.02
    r = plan(S_BEND, seed=1, rrt_iterations=600, clearance=c, clearance_shape="square")
    assert r.status is PlanStatus.COLLISION_FREE and r.clearance_shape == "square"
    assert not inside_grown(S_BEND, r.dense_path, c).any()
    assert r.metrics.min_clearance >= c  # Euclidean clearance to the real obstacles


# -- failures -------------------------------------------------------------------------
def test_no_path_within_the_budget_raises() -> None:
    walled = make_scenario(GOAL_BOX, start=(0.1, 0.1), goal=(0.8, 0.8))
    with pytest.raises(NoPathFound, match="raise the iteration budget"):
        plan(walled, seed=0, method="paper", rrt_iterations=200)
    with pytest.raises(NoPathFound):  # the certified method's doubling stops
        plan(walled, seed=0, rrt_iterations=100, rrt_max_iterations=400, planner="rrt_star")


def test_a_sealed_goal_is_proven_unreachable_with_its_witness() -> None:
    walled = make_scenario(GOAL_BOX, start=(0.1, 0.1), goal=(0.8, 0.8))
    with pytest.raises(NoPathExists, match="goal lies in a pocket sealed by obstacles 0, 1, 2, 3") as info:
        plan(walled, seed=0)
    assert info.value.witness == (0, 1, 2, 3) and info.value.sealed == "goal"
    inside_out = make_scenario(GOAL_BOX, start=(0.8, 0.8), goal=(0.1, 0.1))
    with pytest.raises(NoPathExists, match="start lies in a pocket"):
        plan(inside_out, seed=0, clearance=0.01)


def test_start_or_goal_within_the_clearance_raise(wall_world: Scenario) -> None:
    with pytest.raises(StartInCollision, match="start"):
        plan(wall_world, seed=0, clearance=0.15, **FAST)  # type: ignore[arg-type]
    near_goal = make_scenario([(0.8, 0.8, 0.86, 0.86)], start=(0.1, 0.1), goal=(0.9, 0.9))
    with pytest.raises(GoalInCollision, match="goal"):
        plan(near_goal, seed=0, clearance=0.06, **FAST)  # type: ignore[arg-type]


def test_bad_method_and_settings_raise(wall_world: Scenario) -> None:
    with pytest.raises(ValueError, match="unknown method 'magic'"):
        plan(wall_world, method="magic")
    with pytest.raises(ValueError, match="unknown setting.*n_itr"):
        plan(wall_world, method="paper", n_itr=5)


def test_endpoints_on_the_border_or_equal_are_clear_errors() -> None:
    from splinepath import GoalInCollision, ScenarioError, StartInCollision

    with pytest.raises(StartInCollision, match="border"):
        plan(make_scenario(start=(0.1, 0.0), goal=(0.9, 0.5)), seed=0)
    with pytest.raises(GoalInCollision, match="0.02 from the border"):
        plan(make_scenario(start=(0.1, 0.5), goal=(0.9, 0.02)), seed=0, clearance=0.02, clearance_shape="disc")
    with pytest.raises(ScenarioError, match="same point"):
        plan(make_scenario(start=(0.3, 0.3), goal=(0.3, 0.3)), seed=0)


def test_the_json_knots_and_knot_params_rebuild_the_certified_curve() -> None:
    from splinepath import PathSpline, bundled, certify, result_to_dict

    res = plan(bundled(6), seed=2)
    data = result_to_dict(res)
    curve = PathSpline(np.array(data["knots"]), np.array(data["knot_params"]))
    assert certify(curve, res.checker).collision_free
    np.testing.assert_allclose(curve.sample(len(data["path"])), np.array(data["path"]), atol=1e-12)
    assert data["counts"]["U"] == len(data["knots"])


@pytest.mark.parametrize(
    ("method", "setting"),
    [("certified", {"knot_spacing": 0}), ("certified", {"n_samples": 1}), ("paper", {"n_particles": 0}),
     ("paper", {"w": float("nan")})],
)
def test_settings_out_of_range_are_refused(method: str, setting: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="setting"):
        plan(make_scenario(), seed=0, method=method, **setting)
