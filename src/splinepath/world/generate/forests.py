"""The forest family: mixed shapes scattered at random, in a domain of side 10 m by default."""

from __future__ import annotations

import math

import numpy as np

from ..scenario import Scenario
from ..shapes import Shape
from .builders import FloatArray, circles, disc_boxes, rectangles, trusted_polygons
from .checks import Seed, check_clearance, check_count, check_fraction, check_size
from .drafts import Draft, clear_of_ends, corner_ends, finish

__all__ = ["forest"]


def forest(
    *,
    seed: Seed,
    size: float = 10.0,
    n: int = 200,
    coverage: float = 0.25,
    clearance: float = 0.0,
    connected: bool = True,
) -> Scenario:
    """Mixed shapes scattered at random: circles, rectangles, rotated rectangles, convex and concave polygons.

    Shares: 35 % circles, 25 % axis-aligned rectangles, 15 % rotated
    rectangles, 15 % convex polygons (5-8 vertices), 10 % concave star
    polygons (4-6 points). Sizes are scaled so the obstacles cover
    ``coverage`` of the domain (summed before overlaps). Shapes near start
    and goal are dropped. Vectorized: 10 000 obstacles, proven connected,
    take a few tenths of a second.

    Parameters
    ----------
    seed : int or numpy.random.Generator
    size : float, metres
    n : int
        Number of obstacles before those near start and goal are dropped.
    coverage : float
        Density: fraction of the domain covered, summed before overlaps.
    clearance : float, metres
    connected : bool

    Returns
    -------
    Scenario
    """
    size = check_size(size)
    n = check_count(n, "n")
    coverage = check_fraction(coverage, "coverage", upper=0.6)
    clearance = check_clearance(clearance, size)

    def draw(rng: np.random.Generator) -> Draft:
        start, goal = corner_ends(rng, size)
        kind = rng.choice(5, size=n, p=[0.35, 0.25, 0.15, 0.15, 0.10])
        centers = rng.random((n, 2)) * size
        scale = rng.uniform(0.6, 1.4, n)  # relative sizes, rescaled below
        aspect = rng.uniform(0.3, 1.0, n)  # rectangles: height / width
        theta = rng.uniform(0.0, math.pi, n)
        n_vert = rng.integers(5, 9, n)  # convex polygons
        n_points = rng.integers(4, 7, n)  # stars
        inner = rng.uniform(0.35, 0.6, n)
        jitter = rng.uniform(-0.3, 0.3, (n, 12))
        # areas at scale 1: circle pi s^2; rectangle (2s)(2s aspect); regular k-gon (k/2) sin(2 pi/k) s^2;
        # star with 2k points ~ k sin(pi/k) s^2 inner
        s2 = scale**2
        area = np.select(
            [kind == 0, (kind == 1) | (kind == 2), kind == 3, kind == 4],
            [math.pi * s2, 4 * aspect * s2, n_vert / 2 * np.sin(2 * np.pi / n_vert) * s2,
             n_points * np.sin(np.pi / n_points) * inner * s2],
        )
        s = scale * math.sqrt(coverage * size * size / area.sum())
        obstacles: list[Shape] = []
        half = np.c_[s, s * aspect]
        # shapes near start and goal are dropped, each judged by the box of its disc of radius s
        clear = clear_of_ends(disc_boxes(centers, s), start, goal, clearance, size)
        m = (kind == 0) & clear  # circles
        obstacles += circles(centers[m], s[m])
        m = (kind == 1) & clear  # rectangles, axis-aligned
        obstacles += rectangles(np.clip(np.c_[centers[m] - half[m], centers[m] + half[m]], 0.0, size))
        m = np.flatnonzero((kind == 2) & clear)  # rectangles, rotated
        if m.size:
            corner = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float)
            local = corner[None, :, :] * half[m, None, :]
            c, si = np.cos(theta[m])[:, None], np.sin(theta[m])[:, None]
            rot = np.stack([c * local[..., 0] - si * local[..., 1], si * local[..., 0] + c * local[..., 1]], axis=-1)
            obstacles += trusted_polygons(centers[m, None, :] + rot)
        for k in range(5, 9):  # convex: points on a circle at jittered angles
            m = np.flatnonzero((kind == 3) & clear & (n_vert == k))
            if m.size:
                ang = theta[m, None] + 2 * np.pi * (np.arange(k)[None, :] + 0.45 * jitter[m, :k]) / k
                obstacles += trusted_polygons(_around(centers[m], s[m, None], ang))
        for k in range(4, 7):  # concave: stars, radii alternating s and inner * s
            m = np.flatnonzero((kind == 4) & clear & (n_points == k))
            if m.size:
                j = np.arange(2 * k)
                ang = theta[m, None] + np.pi * (j[None, :] + 0.3 * jitter[m, : 2 * k]) / k
                rad = s[m, None] * np.where(j % 2 == 0, 1.0, inner[m, None])
                obstacles += trusted_polygons(_around(centers[m], rad, ang))
        return Draft(obstacles, start, goal)

    params = {"n": n, "coverage": coverage}
    return finish("forest", seed, params, draw, size=size, clearance=clearance, connected=connected)



def _around(centers: FloatArray, radii: FloatArray, angles: FloatArray) -> FloatArray:
    """Rings (M, V, 2) of points at ``angles`` (M, V) and ``radii`` ((M, 1) or (M, V)) about ``centers`` (M, 2)."""
    out: FloatArray = centers[:, None, :] + radii[..., None] * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    return out
