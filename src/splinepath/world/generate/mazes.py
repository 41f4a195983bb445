"""The maze family: a perfect maze of thin walls, in a domain of side 10 m by default."""

from __future__ import annotations

import numpy as np

from ...errors import ScenarioError
from ..scenario import Scenario
from .builders import rectangles
from .checks import Seed, check_clearance, check_count, check_share, check_size
from .drafts import Draft, finish

__all__ = ["maze"]


def maze(
    *,
    seed: Seed,
    size: float = 10.0,
    n: int = 10,
    wall: float = 0.1,
    clearance: float = 0.0,
    connected: bool = True,
) -> Scenario:
    """A perfect maze on an ``n x n`` grid (randomized depth-first search), thin walls.

    Exactly one way leads between any two cells. Walls are thin rectangles on
    the grid lines (collinear pieces merged), ``wall`` x the cell side thick;
    the domain's border is the outer wall. Start is the centre of the
    lower-left cell, goal that of the upper-right one.

    Parameters
    ----------
    seed : int or numpy.random.Generator
    size : float, metres
    n : int
        Cells a side (>= 2).
    wall : float
        Wall thickness as a fraction of the cell side, in (0, 0.5].
    clearance : float, metres
        Must be below half the free width of a cell, ``(1 - wall) size / (2 n)``.
    connected : bool
        Accepted for a uniform interface; a perfect maze is connected.

    Returns
    -------
    Scenario
    """
    size = check_size(size)
    n = check_count(n, "n", at_least=2)
    wall = check_share(wall, "wall", upper=0.5, of="the cell")
    if n > 200:
        raise ScenarioError(f"n must be at most 200 cells a side, got {n}")
    clearance = check_clearance(clearance, size)
    cell = size / n
    t = wall * cell
    if cell - t <= 2 * clearance:
        raise ScenarioError(
            f"clearance {clearance:g} does not fit the maze's corridors ({cell - t:g} wide); lower n or wall"
        )

    def draw(rng: np.random.Generator) -> Draft:
        # h[j, i]: wall on the horizontal line y = j cell between x = i and i + 1 cells; v[i, j] likewise.
        h = np.ones((n + 1, n), dtype=bool)
        v = np.ones((n + 1, n), dtype=bool)
        seen = np.zeros((n, n), dtype=bool)
        stack = [(0, 0)]
        seen[0, 0] = True
        while stack:
            i, j = stack[-1]
            nbrs = [(i + di, j + dj) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
                    if 0 <= i + di < n and 0 <= j + dj < n and not seen[i + di, j + dj]]
            if not nbrs:
                stack.pop()
                continue
            a, b = nbrs[int(rng.integers(len(nbrs)))]
            if a != i:
                v[max(a, i), j] = False
            else:
                h[max(b, j), i] = False
            seen[a, b] = True
            stack.append((a, b))
        rects: list[list[float]] = []
        for line, horizontal in ((h, True), (v, False)):
            for k in range(1, n):
                row = line[k]
                edges = np.flatnonzero(np.diff(np.r_[0, row.astype(np.int8), 0]))
                for r0, r1 in zip(edges[::2], edges[1::2]):
                    a0, a1 = max(r0 * cell - t / 2, 0.0), min(r1 * cell + t / 2, size)
                    b0, b1 = k * cell - t / 2, k * cell + t / 2
                    rects.append([a0, b0, a1, b1] if horizontal else [b0, a0, b1, a1])
        start = (cell / 2, cell / 2)
        goal = (size - cell / 2, size - cell / 2)
        return Draft(rectangles(np.asarray(rects).reshape(-1, 4)), start, goal)

    params = {"n": n, "wall": wall}
    return finish("maze", seed, params, draw, size=size, clearance=clearance, connected=connected)

