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
