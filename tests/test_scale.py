"""Issue 24, "Scale": costs that follow what is near the curve, not the size of the world."""

from __future__ import annotations

import numpy as np
import pytest

from splinepath.curves.cubic import SampleBasis, basis_matrix


@pytest.mark.parametrize("clamped", [(False, False), (True, False), (False, True), (True, True)])
@pytest.mark.parametrize("u", [2, 3, 7, 60])
def test_sample_basis_is_the_dense_basis_as_an_operator(u: int, clamped: tuple[bool, bool]) -> None:
    rng = np.random.default_rng(u)
    t = np.r_[0.0, np.cumsum(rng.uniform(0.05, 3.0, u - 1))]
    s = np.r_[t, rng.uniform(t[0], t[-1], 300)]
    dense = np.vstack([basis_matrix(t, s, order=k, clamped=clamped) for k in (0, 1, 2)])
    op = SampleBasis(t, s, clamped=clamped)
    assert op.shape == dense.shape
    x = rng.normal(size=(dense.shape[1], 2))
    g = rng.normal(size=(dense.shape[0], 2))
    np.testing.assert_allclose(op @ x, dense @ x, rtol=0, atol=1e-12 * np.abs(dense @ x).max())
    np.testing.assert_allclose(op.rmatmul(g), dense.T @ g, rtol=0, atol=1e-12 * np.abs(dense.T @ g).max())


def test_sample_basis_memory_follows_samples_plus_knots() -> None:
    # 4 000 knots and 100 000 samples: the dense basis would be 3 x 100 000 x 4 000 doubles (9.6 GB).
    import tracemalloc

    t = np.linspace(0.0, 1.0, 4000)
    s = np.linspace(0.0, 1.0, 100_000)
    tracemalloc.start()
    op = SampleBasis(t, s)
    out = op @ np.ones((4000, 2))
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    np.testing.assert_allclose(out[: s.size], 1.0, atol=1e-9)  # the spline through ones is one
    np.testing.assert_allclose(out[s.size :], 0.0, atol=1e-6)
    assert peak < 200 * 2**20, peak / 2**20


def test_the_fit_runs_scipys_blas_single_threaded_in_a_fresh_process() -> None:
    # scipy.optimize, imported by the first fit, brings its own BLAS after plan() limited the loaded
    # ones to one thread: unlimited, its threads made L-BFGS-B 15x slower on a busy 2-core machine.
    import os
    import subprocess
    import sys

    code = (
        "import numpy as np, splinepath as sp, sys\n"
        "from splinepath.world.collision import CollisionChecker\n"
        "from splinepath.methods.certified.fit import smooth_certified\n"
        "assert 'scipy.optimize' not in sys.modules\n"
        "import scipy.optimize as so\n"  # loaded here so that minimize can be wrapped; the BLAS it brings is unlimited
        "from threadpoolctl import threadpool_info\n"
        "seen = []\n"
        "real = so.minimize\n"
        "def spy(*a, **k):\n"
        "    seen.append(max(d['num_threads'] for d in threadpool_info() if d['user_api'] == 'blas'))\n"
        "    return real(*a, **k)\n"
        "so.minimize = spy\n"
        "sc = sp.Scenario((0, 0, 1, 1), (0.1, 0.1), (0.9, 0.9), [sp.Rectangle(0.4, 0.3, 0.6, 0.7)])\n"
        "poly = np.array([[0.1, 0.1], [0.62, 0.28], [0.9, 0.9]])\n"
        "r = smooth_certified(poly, CollisionChecker(sc), spacing=0.1, corner_offset=0.02, margin=1e-3)\n"
        "assert seen and r.nfev > 0, (seen, r.nfev)\n"
        "print(max(seen))\n"
    )
    env = dict(os.environ, OPENBLAS_NUM_THREADS="2", OMP_NUM_THREADS="2")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split()[-1] == "1", out.stdout


def test_twenty_thousand_tiny_squares_plan_within_a_memory_budget() -> None:
    # 20 000 squares of side 5e-4 m in a unit square (benchmarks/big_worlds.py's family): the plan's
    # peak of Python allocations (numpy's arrays included) was 67 MB at commit time; the budget of
    # 150 MB is about linear growth from there, far below what the 100 000 squares of issue 24
    # reached (past 17 GB). A budget, not a timing.
    import tracemalloc

    import splinepath as sp

    rng = np.random.default_rng(0)
    side = 5e-4
    xy = rng.uniform(0.0, 1.0 - side, (20_000, 2))
    c = xy + side / 2
    keep = (np.hypot(*(c - 0.005).T) > 0.005) & (np.hypot(*(c - 0.995).T) > 0.005)
    rects = [sp.Rectangle(float(x), float(y), float(x + side), float(y + side)) for x, y in xy[keep]]
    sc = sp.Scenario((0.0, 0.0, 1.0, 1.0), (0.005, 0.005), (0.995, 0.995), rects)
    sp.plan(sp.bundled("3"), seed=0)  # compiled and imported outside the measurement
    tracemalloc.start()
    try:
        r = sp.plan(sc, seed=0)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert r.certified
    assert peak < 150 * 2**20, f"peak {peak / 2**20:.0f} MB"
