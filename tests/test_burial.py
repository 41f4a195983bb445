"""The buried circles (world/burial.py): the samples proven inside by their neighbours' clearance
give the answer asking every sample gives."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

import splinepath as sp
from splinepath.geometry.world import Circles, tangent_circles
from splinepath.world import burial
from splinepath.world.collision import prepare


def _every_sample(clearance_of: Callable[[np.ndarray], np.ndarray], circ: Circles, clearance: float) -> np.ndarray:
    """The reference: every sample of every circle asked."""
    out = np.zeros(circ.center.shape[0], dtype=bool)
    for c in range(circ.center.shape[0]):
        r = float(circ.radius[c])
        if r <= 0.0 or clearance <= 0.0:
            continue
        n = int(np.ceil(circ.sweep[c] / burial.BURIED_STEP)) + 1
        ang = circ.a0[c] + np.arange(n) / max(n - 1, 1) * circ.sweep[c]
        pts = circ.center[c] + r * np.column_stack([np.cos(ang), np.sin(ang)])
        limit = clearance - 0.5 * r * circ.sweep[c] / max(n - 1, 1)
        out[c] = bool((clearance_of(pts) < limit).all())
    return out


def _clutter(seed: int) -> sp.Scenario:
    """Touching and overlapping rectangles (ragged walls, where most corners are buried) and discs."""
    rng = np.random.default_rng(seed)
    obstacles: list[sp.Rectangle | sp.Circle] = []
    for _ in range(60):
        x, y = rng.uniform(0.05, 0.9, 2)
        w, h = rng.choice([0.02, 0.04, 0.08], 2)
        obstacles.append(sp.Rectangle(float(x), float(y), float(x + w), float(y + h)))
    for _ in range(5):
        obstacles.append(sp.Circle((float(rng.uniform(0.1, 0.9)), float(rng.uniform(0.1, 0.9))), 0.03))
    return sp.Scenario((0.0, 0.0, 1.0, 1.0), (0.01, 0.01), (0.99, 0.99), obstacles)


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("clearance", [0.004, 0.02, 0.06])
def test_buried_equals_asking_every_sample(seed: int, clearance: float) -> None:
    world = prepare(_clutter(seed))
    checker = world.checker(clearance)
    real = checker.euclidean()
    raw = tangent_circles(checker.compiled(), world._builder.rings)
    got = burial.buried(real.clearance_below, real.diagonal, raw, clearance)
    want = _every_sample(real.clearance_of_points, raw, clearance)
    assert got.any() and not got.all()  # the worlds have both
    assert np.array_equal(got, want)


def test_buried_asks_fewer_points() -> None:
    world = prepare(_clutter(0))
    checker = world.checker(0.02)
    real = checker.euclidean()
    raw = tangent_circles(checker.compiled(), world._builder.rings)
    asked = []

    def counting(points: np.ndarray, caps: np.ndarray) -> np.ndarray:
        asked.append(points.shape[0])
        return real.clearance_below(points, caps)

    burial.buried(counting, real.diagonal, raw, 0.02)
    samples = int((np.ceil(raw.sweep[raw.radius > 0] / burial.BURIED_STEP) + 1).sum())
    assert sum(asked) < 0.6 * samples


def test_clearance_below_is_the_clearance_under_the_cap() -> None:
    world = prepare(_clutter(1))
    real = world.checker(0.0)
    pts = np.random.default_rng(3).uniform(0.0, 1.0, (2000, 2))
    full = real.clearance_of_points(pts)
    caps = np.random.default_rng(4).uniform(0.0, 0.1, 2000)
    got = real.clearance_below(pts, caps)
    assert np.array_equal(got, np.minimum(full, caps))
    assert (full > caps).any() and (full < caps).any()
