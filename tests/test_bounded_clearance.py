"""The bounded clearance queries a new clearance's preparation uses (issue 24): the nearest obstacle
within a distance, a clearance capped at a value, and arcs proven below a clearance."""

from __future__ import annotations

import numpy as np
import pytest

from splinepath import CollisionChecker

from .conftest import make_scenario


def _world(seed: int) -> CollisionChecker:
    rng = np.random.default_rng(seed)
    lo = rng.uniform(0.0, 0.9, (40, 2))
    size = rng.uniform(0.01, 0.08, (40, 2))
    boxes = [tuple(map(float, (*a, *(a + s)))) for a, s in zip(lo, size)]
    # the obstacles inside a larger domain: the border plays no part in the obstacles' distances
    return CollisionChecker(make_scenario(boxes, start=(-0.9, -0.9), goal=(1.9, 1.9), domain=(-1.0, -1.0, 2.0, 2.0)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_bounded_queries_agree_with_the_full_clearance(seed: int) -> None:
    real = _world(seed)
    rng = np.random.default_rng(seed + 10)
    pts = rng.uniform(-0.05, 1.05, (3000, 2))
    full = real.clearance_of_points(pts)
    for cap in (0.0, 0.01, 0.05, 0.3):
        assert np.array_equal(real.clearance_below(pts, cap), np.minimum(full, cap))
        assert np.array_equal(real.obstacles_within(pts, cap), full < cap)
    assert full.min() == 0.0 and (full > 0.05).any()  # both sides of the caps met


@pytest.mark.parametrize("seed", [0, 1])
def test_arcs_proven_below_have_every_point_below(seed: int) -> None:
    real = _world(seed)
    rng = np.random.default_rng(seed + 20)
    n = 600
    centers = rng.uniform(0.0, 1.0, (n, 2))
    radii = rng.uniform(0.005, 0.05, n)
    a0 = rng.uniform(-np.pi, np.pi, n)
    sweep = rng.uniform(0.0, np.pi, n)
    limit = 0.03
    proven = real.arcs_below(centers, radii, a0, sweep, limit, np.full(n, np.pi / 64))
    assert 0 < proven.sum() < n  # some proven, some not
    t = np.linspace(0.0, 1.0, 400)
    for k in np.flatnonzero(proven):
        ang = a0[k] + t * sweep[k]
        arc = centers[k] + radii[k] * np.column_stack([np.cos(ang), np.sin(ang)])
        assert (real.clearance_of_points(arc) < limit).all()
    # an arc about a point far from every obstacle is never proven
    far = real.arcs_below(np.array([[1.8, 1.8]]), np.array([0.01]), np.array([0.0]), np.array([1.0]), limit,
                          np.array([0.01]))
    assert not far[0]
