"""optimizers/vct_pso.py: VCT-PSO as a general, seeded, scipy-like minimizer."""

from __future__ import annotations

import numpy as np
import pytest

from splinepath.optimizers import vct_pso
from splinepath.methods.paper.vct_pso import clamp_to_bounds, velocity_update
from splinepath.results import OptimizeResult


def sphere(x: np.ndarray) -> np.ndarray:
    return (x**2).sum(axis=1)


def rosenbrock_shifted(x: np.ndarray) -> np.ndarray:
    """Rosenbrock with its minimum moved from (1, 1) to (0.5, 0.5)."""
    z = x + 0.5
    return (100.0 * (z[:, 1:] - z[:, :-1] ** 2) ** 2 + (1.0 - z[:, :-1]) ** 2).sum(axis=1)


RASTRIGIN_SHIFT = np.array([1.3, -0.7])


def rastrigin_shifted(x: np.ndarray) -> np.ndarray:
    """Rastrigin (many local minima) with its global minimum 0 at (1.3, -0.7, 1.3, ...)."""
    z = x - np.resize(RASTRIGIN_SHIFT, x.shape[1])
    return 10.0 * z.shape[1] + (z**2 - 10.0 * np.cos(2 * np.pi * z)).sum(axis=1)


# -- it minimizes ----------------------------------------------------------------
@pytest.mark.parametrize("seed", range(4))
def test_minimizes_the_sphere(seed: int) -> None:
    res = vct_pso(sphere, [[-5.0, 5.0]] * 5, rng=seed)
    assert res.fun < 1e-5
    np.testing.assert_allclose(res.x, 0.0, atol=5e-3)
    assert res.fun == pytest.approx(float(sphere(res.x[None])[0]), rel=1e-12)
    assert res.success and res.nit == 100


@pytest.mark.parametrize("seed", range(3))
def test_minimizes_a_shifted_rosenbrock(seed: int) -> None:
    res = vct_pso(rosenbrock_shifted, [[-2.0, 2.0]] * 2, n_iter=300, rng=seed)
    assert res.fun < 1e-5
    np.testing.assert_allclose(res.x, 0.5, atol=2e-3)


@pytest.mark.parametrize("seed", range(3))
def test_finds_the_global_minimum_of_a_shifted_rastrigin(seed: int) -> None:
    res = vct_pso(rastrigin_shifted, [[-5.12, 5.12]] * 2, n_iter=200, rng=seed)
    assert res.fun < 1e-6
    np.testing.assert_allclose(res.x, RASTRIGIN_SHIFT, atol=1e-3)


# -- seeding ------------------------------------------------------------------
def test_same_rng_repeats_x_exactly() -> None:
    kw = dict(n_particles=20, n_iter=30)
    a = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, rng=123, **kw)
    b = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, rng=123, **kw)
    c = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, rng=np.random.default_rng(123), **kw)
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.history, b.history)
    assert a.fun == b.fun
    np.testing.assert_array_equal(a.x, c.x)  # an int seed and a Generator of it are the same


def test_different_seeds_differ() -> None:
    xs = [vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, n_particles=20, n_iter=10, rng=s).x for s in range(4)]
    for i in range(4):
        for j in range(i + 1, 4):
            assert not np.array_equal(xs[i], xs[j])


def test_never_touches_the_global_numpy_random_state() -> None:
    np.random.seed(0)
    before = np.random.get_state()[1].copy()
    vct_pso(sphere, [[-1.0, 1.0]] * 2, n_particles=5, n_iter=5, rng=1)
    np.testing.assert_array_equal(np.random.get_state()[1], before)


# -- bounds ---------------------------------------------------------------------
def test_bounds_are_respected_at_every_iteration() -> None:
    low = np.array([-1.0, 0.0, 2.0])
    high = np.array([1.0, 0.5, 2.5])
    target = np.array([10.0, -10.0, 2.2])  # optimum outside the box in two coordinates
    seen: list[np.ndarray] = []

    def fun(x: np.ndarray) -> np.ndarray:
        seen.append(x.copy())
        return ((x - target) ** 2).sum(axis=1)

    res = vct_pso(fun, np.c_[low, high], n_particles=15, n_iter=40, rng=3)
    assert len(seen) == 41  # the initial swarm, then one call per iteration, whole swarm each time
    swarm = np.stack(seen)
    assert swarm.shape == (41, 15, 3)
    assert (swarm >= low).all() and (swarm <= high).all()
    # the clamp is exercised: particles sit exactly on the violated bounds
    assert (swarm[:, :, 0] == high[0]).any() and (swarm[:, :, 1] == low[1]).any()
    np.testing.assert_allclose(res.x[:2], [high[0], low[1]])
    assert res.x[2] == pytest.approx(2.2, abs=1e-4)


def test_clamp_sets_coordinate_to_bound_and_zeroes_its_velocity() -> None:
    x = np.array([[-2.0, 0.5, 3.0], [0.0, 1.0, -1.0]])
    v = np.array([[-1.0, 0.2, 4.0], [0.3, 0.1, -0.5]])
    cx, cv = clamp_to_bounds(x, v, np.array([-1.0, 0.0, -1.0]), np.array([1.0, 1.0, 1.0]))
    np.testing.assert_array_equal(cx, [[-1.0, 0.5, 1.0], [0.0, 1.0, -1.0]])
    np.testing.assert_array_equal(cv, [[0.0, 0.2, 0.0], [0.3, 0.1, -0.5]])


def test_velocity_update_formula() -> None:
    rng = np.random.default_rng(0)
    v, x, pb, r1, r2 = (rng.normal(size=(4, 3)) for _ in range(5))
    g = rng.normal(size=3)
    out = velocity_update(v, x, pb, g, r1, r2, w=0.72, c1=1.19, c2=1.3)
    np.testing.assert_allclose(out, 0.72 * v + 1.19 * r1 * (pb - x) + 1.3 * r2 * (g - x), rtol=1e-15)


# -- result and callback ---------------------------------------------------------
def test_history_is_non_increasing_and_ends_at_fun() -> None:
    res = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 4, n_particles=10, n_iter=60, rng=2)
    assert res.history.shape == (60,)
    assert (np.diff(res.history) <= 0).all()
    assert res.history[-1] == res.fun
    assert res.history[0] > res.history[-1]  # it did improve
    assert res.nfev == 10 * 61
    assert res.message == "maximum number of iterations reached"


def test_callback_returning_true_stops() -> None:
    calls: list[OptimizeResult] = []

    def cb(state: OptimizeResult) -> bool:
        calls.append(state)
        return state.nit == 3

    res = vct_pso(sphere, [[-1.0, 1.0]] * 2, n_particles=8, n_iter=50, rng=0, callback=cb)
    assert res.nit == 3 and len(calls) == 3
    assert [c.nit for c in calls] == [1, 2, 3]
    assert res.history.shape == (3,)
    assert res.nfev == 8 * 4
    assert "callback" in res.message
    np.testing.assert_array_equal(calls[-1].x, res.x)
    # a callback that returns None keeps going
    res2 = vct_pso(sphere, [[-1.0, 1.0]] * 2, n_particles=8, n_iter=7, rng=0, callback=lambda s: None)
    assert res2.nit == 7


def test_zero_iterations_returns_the_best_initial_particle() -> None:
    seen: list[np.ndarray] = []

    def fun(x: np.ndarray) -> np.ndarray:
        seen.append(x.copy())
        return sphere(x)

    res = vct_pso(fun, [[-1.0, 1.0]] * 2, n_particles=6, n_iter=0, rng=0)
    assert res.nit == 0 and res.history.shape == (0,)
    best = seen[0][np.argmin(sphere(seen[0]))]
    np.testing.assert_array_equal(res.x, best)


def test_nan_costs_are_never_chosen() -> None:
    def fun(x: np.ndarray) -> np.ndarray:
        f = sphere(x)
        return np.where(x[:, 0] < 0.0, np.nan, f)  # the left half is undefined

    res = vct_pso(fun, [[-1.0, 1.0]] * 2, n_particles=20, n_iter=30, rng=4)
    assert res.x[0] >= 0.0 and np.isfinite(res.fun)


# -- the RC rule ------------------------------------------------------------------
def test_rc_rule_changes_the_run() -> None:
    kw = dict(n_particles=20, n_iter=30, rng=9)
    plain = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, rc=0, **kw)  # type: ignore[arg-type]
    every = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, rc=1, **kw)  # type: ignore[arg-type]
    fifth = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, rc=5, **kw)  # type: ignore[arg-type]
    assert not np.array_equal(plain.x, every.x)
    assert not np.array_equal(plain.history, fifth.history)
    # rc larger than the number of iterations never triggers: exactly plain PSO
    never = vct_pso(rastrigin_shifted, [[-5.0, 5.0]] * 3, rc=31, **kw)  # type: ignore[arg-type]
    np.testing.assert_array_equal(never.x, plain.x)
    np.testing.assert_array_equal(never.history, plain.history)


def _reference_vct_pso(fun, low, high, *, n_particles, n_iter, w, c1, c2, rc, seed):  # type: ignore[no-untyped-def]
    """Issue 2's statement of VCT-PSO, one particle at a time (draws: r1, r2, then the m indices)."""
    rng = np.random.default_rng(seed)
    dim = low.size
    x = low + rng.random((n_particles, dim)) * (high - low)
    v = np.zeros_like(x)
    f = fun(x)
    pbest, pf = x.copy(), f.copy()
    g = pbest[np.argmin(pf)].copy()
    gf = pf.min()
    hist = []
    for t in range(1, n_iter + 1):
        r1 = rng.random((n_particles, dim))
        r2 = rng.random((n_particles, dim))
        m = rng.integers(0, n_particles, n_particles) if rc and t % rc == 0 else np.arange(n_particles)
        new_x = x.copy()
        for i in range(n_particles):
            for d in range(dim):
                v[i, d] = w * v[i, d] + c1 * r1[i, d] * (pbest[m[i], d] - x[i, d]) + c2 * r2[i, d] * (g[d] - x[i, d])
                new_x[i, d] = x[i, d] + v[i, d]
                if new_x[i, d] < low[d] or new_x[i, d] > high[d]:
                    new_x[i, d] = min(max(new_x[i, d], low[d]), high[d])
                    v[i, d] = 0.0
        x = new_x
        f = fun(x)  # bests are updated after the whole swarm has moved
        for i in range(n_particles):
            if f[i] < pf[i]:
                pbest[i], pf[i] = x[i].copy(), f[i]
        if pf.min() < gf:
            g, gf = pbest[np.argmin(pf)].copy(), pf.min()
        hist.append(gf)
    return g, gf, np.array(hist)


@pytest.mark.parametrize("rc", [0, 1, 3, 5])
def test_matches_the_issue_statement_step_by_step(rc: int) -> None:
    low, high = np.array([-5.0, -2.0, 0.0]), np.array([5.0, 3.0, 1.0])
    kw = dict(n_particles=7, n_iter=25, w=0.72, c1=1.19, c2=1.19, rc=rc)
    x, f, hist = _reference_vct_pso(rastrigin_shifted, low, high, seed=5, **kw)
    res = vct_pso(rastrigin_shifted, np.c_[low, high], rng=5, **kw)  # type: ignore[arg-type]
    np.testing.assert_allclose(res.x, x, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(res.history, hist, rtol=1e-13, atol=1e-13)


# -- input validation ------------------------------------------------------------
@pytest.mark.parametrize(
    ("bounds", "match"),
    [
        ([[0.0, 1.0, 2.0]], "bounds must have shape"),
        ([0.0, 1.0], "bounds must have shape"),
        (np.empty((0, 2)), "bounds must have shape"),
        ([[1.0, 0.0]], "low <= high"),
        ([[0.0, np.inf]], "finite"),
        ([[np.nan, 1.0]], "finite"),
    ],
)
def test_bad_bounds_raise(bounds: object, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        vct_pso(sphere, bounds, n_iter=1, rng=0)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_particles": 0}, "n_particles must be >= 1"),
        ({"n_iter": -1}, "n_iter >= 0"),
        ({"rc": -1}, "rc must be >= 0"),
        ({"w": float("nan")}, "finite"),
        ({"c1": float("inf")}, "finite"),
        ({"c2": float("nan")}, "finite"),
    ],
)
def test_bad_parameters_raise(kwargs: dict[str, float], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        vct_pso(sphere, [[-1.0, 1.0]], rng=0, **kwargs)  # type: ignore[arg-type]


def test_fun_with_wrong_output_shape_raises() -> None:
    with pytest.raises(ValueError, match="one cost per particle"):
        vct_pso(lambda x: x, [[-1.0, 1.0]] * 2, n_particles=4, rng=0)
