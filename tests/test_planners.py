"""The comparison planners behind one interface: honest statuses, seeded, valid when found."""

from __future__ import annotations

import numpy as np
import pytest

import splinepath as sp
from splinepath import CollisionChecker, Scenario, SplinepathError
from splinepath.planners import PLANNERS, PlannerStatus, get_planner

from .conftest import GOAL_BOX, make_scenario, polyline_collides

ALL = sorted(n for n in PLANNERS if not n.startswith("ompl_") and n != "gcs")  # extras: OMPL below, gcs in test_gcs.py
SAMPLING = ("rrt", "rrt_star", "prm_star")
#: budgets that keep every test quick
QUICK = {"rrt": 3000, "rrt_star": 800, "prm_star": 400, "potential_field": 2000, "chomp": 300, "trajopt": 60,
         "astar": None, "theta_star": None, "visibility": None}


def mixed_world() -> Scenario:
    """A rectangle, a disc and a triangle between start and goal."""
    return Scenario(
        [0, 0, 1, 1], [0.1, 0.5], [0.9, 0.5],
        [
            {"type": "rectangle", "bounds": [0.25, 0.3, 0.32, 0.56]},
            {"type": "circle", "center": [0.5, 0.46], "radius": 0.08},
            {"type": "polygon", "vertices": [[0.65, 0.42], [0.78, 0.5], [0.66, 0.58]]},
        ],
        name="mixed",
    )


def corridor() -> Scenario:
    """A straight corridor 0.2 m wide between two walls."""
    return make_scenario([(0.2, 0.0, 0.8, 0.4), (0.2, 0.6, 0.8, 1.0)], start=(0.1, 0.5), goal=(0.9, 0.5),
                         name="corridor")


#: a zig-zag start inside the corridor, valid but long
ZIGZAG = np.array([[0.1, 0.5], [0.3, 0.43], [0.45, 0.57], [0.6, 0.43], [0.75, 0.57], [0.9, 0.5]])


def run(name: str, scenario: Scenario, seed: int = 3, **settings: object):  # type: ignore[no-untyped-def]
    checker = CollisionChecker(scenario)
    return checker, get_planner(name)(checker, scenario.start, scenario.goal, rng=seed, budget=QUICK[name],
                                      **settings)


def test_registry_names_the_known_planners() -> None:
    assert {"rrt", "rrt_star", "prm_star", "potential_field", "chomp", "trajopt"} <= set(PLANNERS)
    with pytest.raises(SplinepathError, match="unknown planner 'nope'.*prm_star"):
        get_planner("nope")


@pytest.mark.parametrize("name", ALL)
def test_sealed_goal_is_never_found(name: str) -> None:
    sealed = make_scenario(GOAL_BOX, start=(0.1, 0.1), goal=(0.8, 0.8))
    _, res = run(name, sealed)
    assert res.status is not PlannerStatus.FOUND
    assert res.reason
    if name in SAMPLING:
        assert res.status is PlannerStatus.BUDGET_EXHAUSTED and res.path.shape == (0, 2)


@pytest.mark.parametrize("name", ALL)
def test_found_paths_are_valid_and_end_exactly(name: str) -> None:
    world = make_scenario([(0.4, 0.3, 0.6, 0.55)], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker, res = run(name, world)
    if name == "potential_field":  # the box in front of the goal traps the descent
        assert res.status is PlannerStatus.LOCAL_MINIMUM
        return
    assert res.status is PlannerStatus.FOUND, res.reason
    assert np.array_equal(res.path[0], world.start) and np.array_equal(res.path[-1], world.goal)
    assert checker.segments_valid(res.path[:-1], res.path[1:]).all()
    assert not polyline_collides(world, res.path)
    assert res.length == pytest.approx(float(np.hypot(*np.diff(res.path, axis=0).T).sum()))


@pytest.mark.parametrize("name", ALL)
def test_mixed_shapes(name: str) -> None:
    world = mixed_world()
    checker, res = run(name, world)
    assert res.status in (PlannerStatus.FOUND, PlannerStatus.LOCAL_MINIMUM, PlannerStatus.DIVERGED)
    if res.found:
        assert np.array_equal(res.path[[0, -1]], np.array([world.start, world.goal]))
        assert not polyline_collides(world, res.path)
    else:
        assert polyline_collides(world, res.path) or name == "potential_field"


@pytest.mark.parametrize("name", ALL)
def test_same_seed_same_path(name: str) -> None:
    world = mixed_world()
    _, a = run(name, world, seed=11)
    _, b = run(name, world, seed=11)
    assert a.status is b.status
    assert np.array_equal(a.path, b.path)


@pytest.mark.parametrize("name", SAMPLING)
def test_sampling_planners_depend_on_the_seed(name: str) -> None:
    world = mixed_world()
    _, a = run(name, world, seed=1)
    _, b = run(name, world, seed=2)
    assert not np.array_equal(a.path, b.path)


@pytest.mark.parametrize("name", ALL)
def test_invalid_ends(name: str) -> None:
    world = make_scenario([(0.4, 0.4, 0.6, 0.6)], start=(0.1, 0.1), goal=(0.9, 0.9))
    checker = CollisionChecker(world)
    fn = get_planner(name)
    assert fn(checker, (0.5, 0.5), (0.9, 0.9), budget=10).status is PlannerStatus.INVALID_START
    assert fn(checker, (0.1, 0.1), (0.5, 0.5), budget=10).status is PlannerStatus.INVALID_GOAL
    with pytest.raises(SplinepathError, match="budget"):
        fn(checker, (0.1, 0.1), (0.9, 0.9), budget=0)
    with pytest.raises(SplinepathError, match="start"):
        fn(checker, (0.1,), (0.9, 0.9))


def test_potential_field_reports_the_u_trap() -> None:
    # A U open towards the start, right in front of the goal.
    trap = [(0.6, 0.3, 0.62, 0.7), (0.45, 0.3, 0.62, 0.32), (0.45, 0.68, 0.62, 0.7)]
    _, res = run("potential_field", make_scenario(trap, start=(0.1, 0.5), goal=(0.9, 0.5)))
    assert res.status is PlannerStatus.LOCAL_MINIMUM
    assert "local minimum" in res.reason or "force vanishes" in res.reason or "blocked" in res.reason
    end = res.path[-1]
    assert 0.45 < end[0] < 0.6 and 0.32 < end[1] < 0.68  # stuck inside the U
    # With nothing in the way it reaches the goal.
    _, free = run("potential_field", make_scenario([], start=(0.1, 0.5), goal=(0.9, 0.5)))
    assert free.found and np.array_equal(free.path[-1], (0.9, 0.5))


@pytest.mark.parametrize("name", ["chomp", "trajopt"])
def test_optimizers_reduce_their_cost_in_a_corridor(name: str) -> None:
    world = corridor()
    checker, res = run(name, world, init=ZIGZAG)
    h = res.cost_history
    assert h.size >= 2 and h[-1] < 0.8 * h[0]
    if name == "trajopt":  # accepted steps only: the merit decreases at every step of one round
        assert np.all(np.diff(h) < 0)
    else:
        assert np.all(np.diff(h) <= 1e-9 * h[0])
    assert res.status is PlannerStatus.FOUND, res.reason
    zig = float(np.hypot(*np.diff(ZIGZAG, axis=0).T).sum())
    assert res.length < zig
    assert checker.segments_valid(res.path[:-1], res.path[1:]).all()


@pytest.mark.parametrize("name", ["chomp", "trajopt"])
def test_optimizers_report_divergence(name: str) -> None:
    # A wall across the whole domain but for a slit far from the straight line.
    world = make_scenario([(0.45, 0.0, 0.55, 0.9)], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker, res = run(name, world)
    assert res.status is PlannerStatus.DIVERGED
    assert "not valid" in res.reason
    assert not checker.segments_valid(res.path[:-1], res.path[1:]).all()


def test_any_planner_seeds_the_certified_fit() -> None:
    from splinepath import NoPathFound, plan

    world = make_scenario([(0.4, 0.3, 0.6, 0.55)], start=(0.1, 0.5), goal=(0.9, 0.5))
    res = plan(world, seed=2, planner="prm_star", planner_budget=300)
    assert res.collision_free
    assert res.rrt is None and res.front_end.planner == "prm_star"
    assert np.array_equal(res.front_end.path[[0, -1]], np.array([world.start, world.goal]))
    direct = get_planner("prm_star")(CollisionChecker(world), world.start, world.goal,
                                     rng=np.random.default_rng(2), budget=300)
    assert np.array_equal(res.front_end.path, direct.path)  # the front-end is the planner's own polyline
    with pytest.raises(NoPathFound, match="potential_field.*local_minimum"):
        plan(world, seed=2, planner="potential_field")
    with pytest.raises(SplinepathError, match="unknown planner"):
        plan(world, seed=2, planner="nope")
    with pytest.raises(ValueError, match="setting of the 'certified' method"):  # the paper's method runs RRT*
        plan(world, seed=2, method="paper", planner="rrt")


def test_rrt_generic_loop_matches_the_compiled_one() -> None:
    class Counting(CollisionChecker):
        def segments_valid(self, a, b):  # type: ignore[no-untyped-def]
            return super().segments_valid(a, b)

    world = mixed_world()
    compiled = get_planner("rrt")(CollisionChecker(world), world.start, world.goal, rng=5, budget=2000)
    generic = get_planner("rrt")(Counting(world), world.start, world.goal, rng=5, budget=2000)
    assert compiled.found and np.array_equal(compiled.path, generic.path)


def test_trajopt_subproblem_solver_matches_slsqp() -> None:
    import sys

    from scipy.optimize import minimize

    hinge_qp = sys.modules["splinepath.planners.optimizing.trajopt"].hinge_qp
    rng = np.random.default_rng(0)
    n, m, mu = 12, 20, 10.0
    lap = 2 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
    h = 2 * (n + 1) * np.kron(lap, np.eye(2))
    c, jac, rhs = rng.normal(size=2 * n), rng.normal(size=(m, 2 * n)), rng.normal(size=m)
    x0 = np.zeros(2 * n)
    lo, hi = x0 - 0.3, x0 + 0.3

    def merit(x: np.ndarray) -> float:
        return float(0.5 * x @ h @ x + c @ x + mu * np.maximum(rhs - jac @ x, 0).sum())

    x = hinge_qp(h, c, jac, rhs, mu, lo, hi, x0)
    a = np.hstack([jac, np.eye(m)])
    ref = minimize(
        lambda z: 0.5 * z[:2 * n] @ h @ z[:2 * n] + c @ z[:2 * n] + mu * z[2 * n:].sum(),
        np.concatenate([x0, np.maximum(rhs, 0)]), method="SLSQP",
        bounds=list(zip(lo, hi)) + [(0, None)] * m,
        constraints=[{"type": "ineq", "fun": lambda z: a @ z - rhs, "jac": lambda z: a}],
        options={"maxiter": 500, "ftol": 1e-14},
    )
    assert np.all((x >= lo) & (x <= hi))
    assert merit(x) == pytest.approx(merit(ref.x[:2 * n]), rel=1e-6)


@pytest.mark.parametrize("name", ALL)
def test_found_paths_keep_the_clearance(name: str) -> None:
    world = Scenario([0, 0, 1, 1], [0.1, 0.5], [0.9, 0.5],
                     [{"type": "circle", "center": [0.5, 0.42], "radius": 0.12}])
    checker = CollisionChecker(world, clearance=0.03)
    res = get_planner(name)(checker, world.start, world.goal, rng=4, budget=QUICK[name])
    if name == "potential_field" and not res.found:
        assert res.status is PlannerStatus.LOCAL_MINIMUM
        return
    assert res.status is PlannerStatus.FOUND, res.reason
    assert not polyline_collides(world, res.path, clearance=0.03)


@pytest.mark.parametrize("name", ["ompl_prm_star", "ompl_informed_rrt_star", "ompl_bit_star"])
def test_ompl_adapters_are_judged_by_the_exact_check(name: str) -> None:
    pytest.importorskip("ompl")
    world = make_scenario([(0.4, 0.3, 0.6, 0.55)], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(world)
    res = get_planner(name)(checker, world.start, world.goal, rng=1, budget=0.2)
    assert res.status in (PlannerStatus.FOUND, PlannerStatus.DIVERGED, PlannerStatus.BUDGET_EXHAUSTED)
    if res.status is PlannerStatus.FOUND:  # FOUND only when the exact check passes
        assert checker.segments_valid(res.path[:-1], res.path[1:]).all()
    sealed = make_scenario(GOAL_BOX, start=(0.1, 0.1), goal=(0.8, 0.8))
    assert get_planner(name)(CollisionChecker(sealed), sealed.start, sealed.goal, budget=0.1).status is not PlannerStatus.FOUND


def test_ompl_needs_its_extra_or_says_so(monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "ompl", None)  # as if not installed
    world = make_scenario([], start=(0.1, 0.5), goal=(0.9, 0.5))
    with pytest.raises(SplinepathError, match="needs OMPL"):
        get_planner("ompl_bit_star")(CollisionChecker(world), world.start, world.goal)


def test_ompl_exact_motions_do_not_step_over_a_thin_wall() -> None:
    # A wall 1 mm thick with a door far off the straight line: OMPL's discrete motion check
    # (every 1 % of the extent, ~14 mm) steps over it; the exact motion validator never does.
    pytest.importorskip("ompl")
    world = make_scenario([(0.5, 0.0, 0.501, 0.8)], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(world)
    exact = get_planner("ompl_bit_star")(checker, world.start, world.goal, rng=3, budget=0.2)
    assert exact.settings["motions"] == "exact"
    assert exact.status is PlannerStatus.FOUND, exact.reason
    assert checker.segments_valid(exact.path[:-1], exact.path[1:]).all()
    assert exact.length > 1.0  # round the wall's end, not through it
    discrete = get_planner("ompl_bit_star")(checker, world.start, world.goal, budget=0.2, motions="discrete")
    assert discrete.status in (PlannerStatus.DIVERGED, PlannerStatus.FOUND)
    if discrete.status is PlannerStatus.DIVERGED:
        assert "not valid" in discrete.reason
    with pytest.raises(SplinepathError, match="motions='discrete'"):
        get_planner("ompl_bit_star")(checker, world.start, world.goal, budget=0.1, resolution=0.01)


# -- the exact front-end as a registry planner ---------------------------------------------------

def test_the_visibility_planner_gives_a_valid_polyline_within_a_thousandth_of_the_optimum() -> None:
    from splinepath.planners import get_planner
    from splinepath.planners.exact.visibility import tangent_search

    sc = sp.bundled("scenario-2-spiral")
    for clearance in (0.0, 0.02):
        checker = CollisionChecker(sc, clearance=clearance)
        res = get_planner("visibility")(checker, sc.start, sc.goal)
        assert res.found and checker.segments_valid(res.path[:-1], res.path[1:]).all()
        assert np.array_equal(res.path[0], sc.start) and np.array_equal(res.path[-1], sc.goal)
        best = tangent_search(checker, sc.start, sc.goal).length
        assert best <= res.length <= 1.001 * best


def test_the_visibility_planner_proves_a_sealed_goal() -> None:
    from splinepath.planners import PlannerStatus, get_planner

    walls = [sp.Rectangle(0.6, 0.6, 0.9, 0.62), sp.Rectangle(0.6, 0.88, 0.9, 0.9),
             sp.Rectangle(0.6, 0.6, 0.62, 0.9), sp.Rectangle(0.88, 0.6, 0.9, 0.9)]
    sc = sp.Scenario((0, 0, 1, 1), (0.1, 0.1), (0.75, 0.75), walls)
    res = get_planner("visibility")(CollisionChecker(sc), sc.start, sc.goal)
    assert res.status is PlannerStatus.NO_PATH and "goal" in res.reason and not res.path.size
