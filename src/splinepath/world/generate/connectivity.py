"""Proofs about a drawn world's ends: valid at the clearance, and connected through the free region.

Start and goal are valid for :class:`~splinepath.world.collision.CollisionChecker`
at ``clearance`` when :func:`ends_clear` says so (exact distances). They are
proven connected in two steps:

1. above 300 obstacles, a cheap grid test (1024 x 1024 cells; a cell is free
   when no obstacle's bounding box grown by the clearance touches it): free
   cells joining start and goal prove a path (about 20-40 ms on 10 000
   obstacles);
2. otherwise the exact test: start and goal in one connected part of the free
   region (the domain shrunk by the clearance minus the obstacles grown by
   it, round parts *circumscribed*, so it errs only towards "not connected").
   It unions only the obstacles that touch another one, the border, or have a
   hole (a lone hole-free obstacle cannot separate anything): from ~10 ms for
   a sparse world to ~1.5 s for 10 000 obstacles that overlap a lot. Above
   :data:`CONNECTIVITY_LIMIT` obstacles it is not run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import shapely

from ..scenario import Scenario
from ..shapes import Circle, Rectangle, Shape
from .builders import FloatArray, bounds_of, box_point_distance

#: above this many obstacles the exact connectivity test is not run (only the grid test)
CONNECTIVITY_LIMIT = 20_000

#: above this many obstacles the cheap grid test runs first
_GRID_FIRST = 300

#: cells a side of the grid test
_GRID_CELLS = 1024

#: segments per quarter circle of the grown round parts in the connectivity test
_TEST_QUAD_SEGS = 8

__all__ = ["CONNECTIVITY_LIMIT", "ends_clear", "ends_connected", "grid_connected", "grown_outer", "prove_connected"]


def grown_outer(obstacles: Sequence[Shape], clearance: float) -> list[Any]:
    """Every obstacle grown by ``clearance`` as shapely geometry that *contains* the true grown set."""
    q = _TEST_QUAD_SEGS
    scale = 1.0 / math.cos(math.pi / (4 * q))
    circles = [ob for ob in obstacles if isinstance(ob, Circle)]
    rects = [ob for ob in obstacles if isinstance(ob, Rectangle)]
    others = [ob for ob in obstacles if not isinstance(ob, (Circle, Rectangle))]
    parts: list[Any] = []
    if circles:
        centers = np.array([c.center for c in circles])
        radii = np.array([c.radius for c in circles])
        parts.extend(shapely.buffer(shapely.points(centers), (radii + clearance) * scale, quad_segs=q))
    angular: list[Any] = []  # rectangles, then every other shape: grown with round joins
    if rects:
        b = np.array([r.bounds for r in rects])
        angular.extend(shapely.box(b[:, 0], b[:, 1], b[:, 2], b[:, 3]))
    angular.extend(ob.to_shapely() for ob in others)
    if angular:
        geoms = np.array(angular, dtype=object)
        if clearance > 0:
            geoms = shapely.buffer(geoms, clearance * scale, quad_segs=q, join_style="round")
        parts.extend(geoms)
    return parts


def ends_connected(scenario: Scenario, *, clearance: float = 0.0) -> bool:
    """Do start and goal lie in one connected part of the free region? Errs only towards False.

    The free region is the domain shrunk by ``clearance`` minus the obstacles
    grown by it (Euclidean), with round parts circumscribed about the true arcs
    (8 segments a quarter): it lies inside the true free region, so ``True``
    proves a path exists; ``False`` may, rarely, miss a passage narrower than
    about 0.5 % of ``clearance`` plus the radii of the circles beside it.
    Above 300 obstacles a grid test of bounding boxes may answer ``True``
    first (see the module's notes); above :data:`CONNECTIVITY_LIMIT` obstacles
    a world it cannot prove connected gets ``False``.

    Parameters
    ----------
    scenario : Scenario
    clearance : float, metres

    Returns
    -------
    bool
    """
    return prove_connected(scenario.domain, scenario.start, scenario.goal, scenario.obstacles, float(clearance)) is True


def grid_connected(
    domain: Sequence[float], start: Sequence[float], goal: Sequence[float], bounds: FloatArray, c: float,
    cells: int = _GRID_CELLS,
) -> bool:
    """A cheap sufficient test: start and goal joined through grid cells that no grown bounding box touches.

    The domain is cut into ``cells x cells`` closed cells; a cell is blocked when it touches
    (closed) the bounding box of an obstacle grown by ``c`` (that box is the obstacle's box
    plus ``c`` on every side) or reaches within ``c`` of the border. Edge-adjacent free cells
    form a connected set that keeps ``c`` from every obstacle, so ``True`` proves a path;
    ``False`` proves nothing. Vectorized: a summed-area table and one labelling.
    """
    from scipy import ndimage

    xmin, ymin, xmax, ymax = domain
    hx, hy = (xmax - xmin) / cells, (ymax - ymin) / cells
    # cell i spans [xmin + i hx, xmin + (i + 1) hx]; it meets [a, b] iff a/hx - 1 <= i <= b/hx
    # (a cell more on each side when rounding lands on a cell boundary: err towards blocked)
    eps = 1e-9
    i0 = np.clip(np.ceil((bounds[:, 0] - c - xmin) / hx - 1 - eps), 0, cells).astype(np.intp)
    i1 = np.clip(np.floor((bounds[:, 2] + c - xmin) / hx + eps), -1, cells - 1).astype(np.intp)
    j0 = np.clip(np.ceil((bounds[:, 1] - c - ymin) / hy - 1 - eps), 0, cells).astype(np.intp)
    j1 = np.clip(np.floor((bounds[:, 3] + c - ymin) / hy + eps), -1, cells - 1).astype(np.intp)
    ok = (i0 <= i1) & (j0 <= j1)
    i0, i1, j0, j1 = i0[ok], i1[ok] + 1, j0[ok], j1[ok] + 1
    mark = np.zeros((cells + 1, cells + 1), dtype=np.int32)
    np.add.at(mark, (i0, j0), 1)
    np.add.at(mark, (i1, j0), -1)
    np.add.at(mark, (i0, j1), -1)
    np.add.at(mark, (i1, j1), 1)
    blocked = np.cumsum(np.cumsum(mark, axis=0), axis=1)[:cells, :cells] > 0
    # cells reaching within c of the border
    k = int(math.floor(c / min(hx, hy))) + 1 if c > 0 else 0
    if k:
        blocked[:k, :] = blocked[-k:, :] = True
        blocked[:, :k] = blocked[:, -k:] = True
    labels, _ = ndimage.label(~blocked)
    si = min(int((start[0] - xmin) / hx), cells - 1), min(int((start[1] - ymin) / hy), cells - 1)
    gi = min(int((goal[0] - xmin) / hx), cells - 1), min(int((goal[1] - ymin) / hy), cells - 1)
    ls, lg = labels[si], labels[gi]
    return bool(ls != 0 and ls == lg)


def prove_connected(
    domain: Sequence[float], start: Sequence[float], goal: Sequence[float], obstacles: Sequence[Shape], c: float
) -> bool | None:
    """True: proven connected; False: proven not (up to the circumscribed arcs); None: not decided
    (the cheap grid test failed and there are more than CONNECTIVITY_LIMIT obstacles)."""
    if len(obstacles) > _GRID_FIRST and grid_connected(domain, start, goal, bounds_of(obstacles), c):
        return True
    if len(obstacles) > CONNECTIVITY_LIMIT:
        return None
    xmin, ymin, xmax, ymax = domain
    region = shapely.box(xmin + c, ymin + c, xmax - c, ymax - c)
    if obstacles:
        grown = np.array(grown_outer(obstacles, c), dtype=object)
        tree = shapely.STRtree(grown)
        ends = shapely.points(np.array([start, goal], dtype=float))
        if tree.query(ends, predicate="intersects").size:
            return False
        # An obstacle that touches no other one nor the border and has no hole is a compact set
        # whose complement is connected: taking it out of a connected open region leaves the
        # region connected. So only clusters of touching obstacles, those at the border and
        # those with holes can separate start from goal: union only them.
        pairs = tree.query(grown, predicate="intersects")
        n = grown.size
        degree = np.bincount(pairs[0], minlength=n)  # counts the obstacle itself once
        alone = (degree <= 1) & shapely.contains_properly(region, grown)
        alone &= shapely.get_num_interior_rings(grown) == 0
        blocking = grown[~alone]
        if blocking.size:
            region = shapely.difference(region, shapely.union_all(blocking))
    parts = shapely.get_parts(region)
    if len(parts) == 0:
        return False
    s = shapely.contains_xy(parts, *start)
    g = shapely.contains_xy(parts, *goal)
    return bool(np.any(s & g))


def ends_clear(obstacles: Sequence[Shape], size: float, ends: FloatArray, clearance: float) -> bool:
    """Are both ``ends`` (2, 2) farther than ``clearance`` (plus 1e-9 of the side) from every obstacle
    and the border? Exact distances (boxes, discs, polygons through shapely) after a box prefilter, so
    the checker at this clearance finds them valid; cheap on 10 000 obstacles."""
    need = clearance + 1e-9 * size
    if np.any(ends < need) or np.any(ends > size - need):
        return False
    if not obstacles:
        return True
    bounds = bounds_of(obstacles)
    for p in ends:
        for k in np.flatnonzero(box_point_distance(bounds, p) <= need):
            ob = obstacles[int(k)]
            if isinstance(ob, Rectangle):
                d = float(box_point_distance(bounds[k : k + 1], p)[0])
            elif isinstance(ob, Circle):
                d = math.hypot(p[0] - ob.center[0], p[1] - ob.center[1]) - ob.radius
            else:
                d = float(shapely.distance(ob.to_shapely(), shapely.Point(p)))
            if d <= need:
                return False
    return True
