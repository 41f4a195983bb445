"""The exact shortest collision-free path of a disc robot: the lower bound of every planner.

:func:`shortest_path` is exact for every obstacle kind and clearance: it runs
the tangent-visibility search of :mod:`splinepath.planners.exact.visibility` (true arcs)
through the collision checker. :func:`polygonal_bracket`, below, is the
independent reference it is tested against (shapely, polygonized arcs).

:func:`polygonal_bracket` finds the shortest path from start to goal through the
free region, on the *visibility graph* (Lozano-Pérez & Wesley, 1979): the
shortest path in a polygonal region is a polyline that bends only at reflex
corners of the region (corners that point into the free space), so it is a
shortest path in the graph whose nodes are the start, the goal and those
corners, and whose edges are the straight segments between them that stay in
the free region. No path, smooth or not, is shorter.

Geometry (shapely 2.x)
----------------------
The free region is the domain shrunk by the clearance minus the union of the
obstacles grown by the clearance. Obstacles may touch or overlap one another
and the border: the union and the difference resolve that, and a corner where
two obstacles meet points into the obstacles, not the free space, so it is no
node. Every candidate edge is tested against the prepared free region in one
vectorized ``shapely.covers`` call; the region is first grown by a tiny
tolerance (``1e-9`` x the domain's diagonal) so that segments along an edge or
through a corner, which the rounding of the region's coordinates could put a
hair outside it, count as inside. Gaps between obstacles narrower than twice
that tolerance, and corners where two obstacles touch diagonally, are thus
treated as open.

Obstacles are closed sets, so a path that touches a corner is, strictly, in
collision: the length returned is the *infimum* over collision-free paths,
reached by paths that pass arbitrarily close to the corners.

Clearance > 0: the polygonal approximation of arcs
--------------------------------------------------
Growing a rectangle by ``c`` rounds its corners into circular arcs, which
shapely approximates by polygons (``buffer(c, quad_segs=q, join_style="round")``):
``q`` segments per quarter circle, with vertices *on* the arc. The polygon is
thus inscribed in the true grown obstacle, the free region is slightly larger
than the true one and

* ``length`` is a **lower bound** of the true shortest length. Each chord
  cuts into the arc by at most the sagitta ``c (1 - cos(pi / (4 q)))``
  (3.8e-6 m for ``c = 0.05 m``, ``q = 64``), and a path wrapping an arc of
  angle ``theta`` is shorter on the inscribed polygon by at most
  ``c theta (pi / (2 q))^2 / 24`` (relative error 2.5e-5 of the wrapped arc
  length for ``q = 64``).
* ``length_upper`` is a proven **upper bound**: the length on the polygons
  drawn with the radius ``c / cos(pi / (4 q))``, which circumscribe the true
  arcs, so the true grown obstacles lie inside them and that path is truly
  collision-free.

The true shortest length lies in ``[length, length_upper]``; with
``clearance = 0`` both are the exact value (up to floating-point rounding).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry.polygon import orient

from ...world.collision import PreparedWorld
from ...errors import GoalInCollision, NoPathExists, NoPathFound, StartInCollision
from ...world.scenario import CLEARANCE_SHAPES, DEFAULT_CLEARANCE_SHAPE, Scenario
from ..._types import FloatArray

IntArray = NDArray[np.intp]

#: segments per quarter circle of a grown obstacle's rounded corner (clearance > 0)
DEFAULT_QUAD_SEGS = 64

#: tolerance of the visibility test, relative to the domain's diagonal
RELATIVE_TOLERANCE = 1e-9

#: candidate edges tested per vectorized batch (bounds memory for large graphs)
_BATCH = 200_000


@dataclass(frozen=True)
class OptimalPath:
    """The shortest collision-free path found by :func:`shortest_path`.

    Attributes
    ----------
    path : ndarray, shape (N, 2), metres
        Start, the corners it bends at, goal (read-only).
    length : float, metres
        Length of ``path``: the exact shortest length for ``clearance = 0``,
        a lower bound of it for ``clearance > 0`` (see the module's notes).
    length_upper : float, metres
        A proven upper bound of the true shortest length; equals ``length``
        for ``clearance = 0``.
    clearance : float, metres
    quad_segs : int
        Segments per quarter circle used for the grown obstacles' arcs.
    n_nodes : int
        Nodes of the visibility graph (start and goal included).
    """

    path: FloatArray
    length: float
    length_upper: float
    clearance: float
    quad_segs: int
    n_nodes: int


def free_region(
    scenario: Scenario,
    *,
    clearance: float = 0.0,
    shape: str = DEFAULT_CLEARANCE_SHAPE,
    quad_segs: int = DEFAULT_QUAD_SEGS,
    outer: bool = False,
) -> shapely.Geometry:
    """The free region: the domain shrunk by ``clearance`` minus the obstacles grown by it.

    Parameters
    ----------
    scenario : Scenario
    clearance : float, metres
    shape : {"disc", "square"}
        How the clearance grows rectangles (see :func:`splinepath.plan`).
    quad_segs : int
        Segments per quarter circle of round parts (circles, rounded corners).
    outer : bool
        Round parts circumscribed about the true arcs instead of inscribed:
        a region inside the true one (for an upper bound of the length).

    Returns
    -------
    shapely Polygon or MultiPolygon (possibly empty)
    """
    xmin, ymin, xmax, ymax = scenario.domain
    c = clearance
    if xmax - xmin <= 2 * c or ymax - ymin <= 2 * c:
        return shapely.Polygon()
    domain = shapely.box(xmin + c, ymin + c, xmax - c, ymax - c)
    if not scenario.obstacles:
        return domain
    grown = [
        ob.grown_shapely(c, square=shape == "square", quad_segs=quad_segs, outer=outer) for ob in scenario.obstacles
    ]
    return shapely.difference(domain, shapely.union_all(grown))


def _reflex_vertices(region: shapely.Geometry, tol: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Reflex corners of ``region`` and their two neighbours along the boundary.

    Returns
    -------
    vertex, prev, next : ndarray, shape (R, 2) each
    """
    verts: list[FloatArray] = []
    prevs: list[FloatArray] = []
    nexts: list[FloatArray] = []
    for part in shapely.get_parts(region):
        poly = orient(part, sign=1.0)  # exterior counter-clockwise, holes clockwise
        rings = [poly.exterior, *poly.interiors]
        for ring in rings:
            xy = np.asarray(ring.coords, dtype=float)[:-1]  # closed ring: drop the repeat
            if xy.shape[0] < 3:
                continue
            prev = np.roll(xy, 1, axis=0)
            nxt = np.roll(xy, -1, axis=0)
            # Free space on the left of every ring (exterior CCW, holes CW):
            # a clockwise turn is a reflex corner of the free space.
            e1 = xy - prev
            e2 = nxt - xy
            cross = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
            scale = np.hypot(e1[:, 0], e1[:, 1]) * np.hypot(e2[:, 0], e2[:, 1])
            reflex = cross < -1e-12 * np.maximum(scale, tol * tol)
            verts.append(xy[reflex])
            prevs.append(prev[reflex])
            nexts.append(nxt[reflex])
    if not verts:
        empty = np.empty((0, 2))
        return empty, empty, empty
    return np.concatenate(verts), np.concatenate(prevs), np.concatenate(nexts)


def _tangent(
    u: FloatArray, v: FloatArray, prev: FloatArray, nxt: FloatArray, tol: float
) -> NDArray[np.bool_]:
    """Does the line ``u v`` support the corner at ``u`` (both neighbours on one side)?

    A shortest path bends at a corner only along supporting lines; every other
    edge can be dropped before the (costlier) visibility test.
    """
    d = v - u
    a = prev - u
    b = nxt - u
    ca = d[:, 0] * a[:, 1] - d[:, 1] * a[:, 0]
    cb = d[:, 0] * b[:, 1] - d[:, 1] * b[:, 0]
    eps = tol * np.hypot(d[:, 0], d[:, 1])
    ok: NDArray[np.bool_] = (ca * cb >= 0) | (np.abs(ca) <= eps * np.hypot(a[:, 0], a[:, 1])) | (
        np.abs(cb) <= eps * np.hypot(b[:, 0], b[:, 1])
    )
    return ok


def _solve(
    scenario: Scenario, region: shapely.Geometry, tol: float
) -> tuple[FloatArray, float, int]:
    """Shortest start-goal polyline in ``region``: (path, length, number of nodes)."""
    start = np.asarray(scenario.start, dtype=float)
    goal = np.asarray(scenario.goal, dtype=float)
    test_region = shapely.buffer(region, tol, join_style="mitre")
    shapely.prepare(test_region)
    for label, p, err in (("start", start, StartInCollision), ("goal", goal, GoalInCollision)):
        if region.is_empty or not shapely.covers(test_region, shapely.Point(p)):
            raise err(f"{label} {p.tolist()} is not in the free region for this clearance")
    corner, prev, nxt = _reflex_vertices(region, tol)
    n_corner = corner.shape[0]
    # Node 0 is the start, node 1 the goal, then the corners. Start and goal
    # have no corner to support: give them degenerate neighbours (always tangent).
    nodes = np.vstack([start, goal, corner])
    prev_all = np.vstack([start, goal, prev])
    next_all = np.vstack([start, goal, nxt])
    is_corner = np.r_[False, False, np.ones(n_corner, dtype=bool)]
    n = nodes.shape[0]
    if np.array_equal(start, goal):
        return np.vstack([start, goal]), 0.0, n

    rows: list[IntArray] = []
    cols: list[IntArray] = []
    weights: list[FloatArray] = []
    iu, ju = np.triu_indices(n, k=1)
    for lo in range(0, iu.size, _BATCH):
        i = iu[lo : lo + _BATCH]
        j = ju[lo : lo + _BATCH]
        a, b = nodes[i], nodes[j]
        keep = np.ones(i.size, dtype=bool)
        ci, cj = is_corner[i], is_corner[j]
        keep[ci] &= _tangent(a[ci], b[ci], prev_all[i[ci]], next_all[i[ci]], tol)
        keep[cj] &= _tangent(b[cj], a[cj], prev_all[j[cj]], next_all[j[cj]], tol)
        i, j, a, b = i[keep], j[keep], a[keep], b[keep]
        if not i.size:
            continue
        lines = shapely.linestrings(np.stack([a, b], axis=1))
        visible = shapely.covers(test_region, lines)
        i, j, a, b = i[visible], j[visible], a[visible], b[visible]
        rows.append(i)
        cols.append(j)
        weights.append(np.hypot(*(b - a).T))
    if rows:
        r, c, w = np.concatenate(rows), np.concatenate(cols), np.concatenate(weights)
    else:
        r = c = np.empty(0, dtype=np.intp)
        w = np.empty(0)
    graph = csr_matrix((w, (r, c)), shape=(n, n))
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[1]):
        raise NoPathFound(
            f"the goal {goal.tolist()} cannot be reached from the start {start.tolist()}: "
            "the obstacles (grown by the clearance) separate them"
        )
    order = [1]
    while order[-1] != 0:
        order.append(int(pred[order[-1]]))
    path = nodes[order[::-1]]
    return path, float(dist[1]), n


def polygonal_bracket(
    scenario: Scenario,
    *,
    clearance: float = 0.0,
    shape: str = DEFAULT_CLEARANCE_SHAPE,
    quad_segs: int = DEFAULT_QUAD_SEGS,
) -> OptimalPath:
    """The shortest path on polygonized obstacles (shapely visibility graph): an independent bracket.

    The reference :func:`shortest_path` is checked against: exact for
    rectangles and polygons with no clearance; with round parts (circles, a
    Euclidean clearance) ``[length, length_upper]`` brackets the true
    shortest length (inscribed and circumscribed polygons, see the module's
    notes).

    Parameters
    ----------
    scenario : Scenario
    clearance : float, metres
        Radius of the robot (or safety margin) kept from obstacles and the
        domain's border; 0 for the paper's point robot.
    shape : {"square", "disc"}
        ``"square"``: obstacles grown by ``clearance`` into larger rectangles
        (:meth:`Scenario.inflated`); the optimum is then exact. ``"disc"``:
        Euclidean clearance, obstacles with rounded corners.
    quad_segs : int
        Segments per quarter circle approximating the rounded corners of the
        grown obstacles (clearance > 0 only); see the module's notes for the
        error this approximation makes.

    Returns
    -------
    OptimalPath
        ``length`` is exact for ``clearance = 0`` and a lower bound otherwise;
        ``length_upper`` is a proven upper bound.

    Raises
    ------
    StartInCollision, GoalInCollision
        The start or goal is not in the free region for this clearance.
    NoPathFound
        The goal cannot be reached from the start.
    ValueError
        ``clearance`` is negative or not finite, or ``quad_segs < 1``.

    Examples
    --------
    >>> from splinepath import Rectangle, Scenario
    >>> wall = Scenario((0, 0, 1, 1), (0.1, 0.5), (0.9, 0.5), (Rectangle(0.4, 0.0, 0.6, 0.8),))
    >>> best = polygonal_bracket(wall)
    >>> best.path.tolist()
    [[0.1, 0.5], [0.4, 0.8], [0.6, 0.8], [0.9, 0.5]]
    >>> round(best.length, 6)
    1.048528
    """
    if not math.isfinite(clearance) or clearance < 0:
        raise ValueError(f"clearance must be a finite number >= 0, got {clearance!r}")
    if quad_segs < 1:
        raise ValueError(f"quad_segs must be >= 1, got {quad_segs}")
    if shape not in CLEARANCE_SHAPES:
        raise ValueError(f"shape must be one of {', '.join(CLEARANCE_SHAPES)}, got {shape!r}")
    clearance = float(clearance)
    tol = RELATIVE_TOLERANCE * scenario.diagonal
    region = free_region(scenario, clearance=clearance, shape=shape, quad_segs=quad_segs)
    path, length, n_nodes = _solve(scenario, region, tol)
    upper = length
    region_outer = free_region(scenario, clearance=clearance, shape=shape, quad_segs=quad_segs, outer=True)
    if not shapely.equals(region_outer, region):  # round parts: solve on the circumscribed ones too
        try:
            upper = _solve(scenario, region_outer, tol)[1]
        except (NoPathFound, StartInCollision, GoalInCollision):
            upper = math.inf
    path.setflags(write=False)
    return OptimalPath(
        path=path,
        length=length,
        length_upper=upper,
        clearance=clearance,
        quad_segs=int(quad_segs),
        n_nodes=n_nodes,
    )


def shortest_path(
    scenario: Scenario,
    *,
    clearance: float = 0.0,
    shape: str = DEFAULT_CLEARANCE_SHAPE,
    world: PreparedWorld | None = None,
) -> OptimalPath:
    """The exact shortest collision-free path from start to goal: the bound every planner is measured by.

    The same algorithm as the certified method's front-end: A* on the
    tangent-visibility graph through the collision checker
    (:func:`splinepath.planners.exact.visibility.tangent_search`), exact with a Euclidean
    clearance (true arcs around corners and circles, no polygons), to within
    ``1e-9 x diagonal`` times the turning angle.

    Parameters
    ----------
    scenario : Scenario
    clearance : float, metres
        Robot radius kept from obstacles and the border; 0 for the paper's point robot.
    shape : {"disc", "square"}
        ``"disc"`` (default) a Euclidean clearance; ``"square"`` rectangles grown into rectangles.
    world : PreparedWorld, optional
        The scenario's geometry, already prepared.

    Returns
    -------
    OptimalPath
        ``length`` exact; ``length_upper`` equals it (the old polygonal bracket
        is :func:`polygonal_bracket`).

    Raises
    ------
    StartInCollision, GoalInCollision
        The start or goal is not valid for this clearance.
    NoPathExists
        Proven: the goal cannot be reached (a subclass of NoPathFound).

    Examples
    --------
    >>> from splinepath import Rectangle, Scenario
    >>> wall = Scenario((0, 0, 1, 1), (0.1, 0.5), (0.9, 0.5), (Rectangle(0.4, 0.0, 0.6, 0.8),))
    >>> round(shortest_path(wall).length, 6)
    1.048528
    """
    from ...world.collision import CollisionChecker
    from .visibility import tangent_search

    if world is not None:
        checker = world.checker(float(clearance), shape)
    else:
        checker = CollisionChecker(scenario, clearance=clearance, clearance_shape=shape)
    ends = checker.points_valid(np.array([scenario.start, scenario.goal], dtype=float))
    for ok, label, err in ((ends[0], "start", StartInCollision), (ends[1], "goal", GoalInCollision)):
        if not ok:
            raise err(f"{label} is not in the free region for the clearance {clearance:g}")
    t = tangent_search(checker, scenario.start, scenario.goal)
    if not t.found:
        raise NoPathExists(
            f"the goal {list(scenario.goal)} cannot be reached from the start {list(scenario.start)}: "
            f"the {t.sealed} lies in a pocket sealed by obstacles {', '.join(map(str, t.witness))} "
            "(grown by the clearance)",
            witness=t.witness, sealed=t.sealed,
        )
    path = np.array(t.points, dtype=float)
    path.setflags(write=False)
    return OptimalPath(
        path=path, length=t.length, length_upper=t.length, clearance=float(clearance), quad_segs=0,
        n_nodes=t.n_circles + 2,
    )
