"""Drake's Graph of Convex Sets (``GcsTrajectoryOptimization``) behind the planners' one interface.

The ``gcs`` extra (``pip install -e '.[gcs]'``, drake 1.51). GCS plans a
piecewise Bézier curve through a graph of convex regions of free space,
by a convex relaxation of the shortest-path problem and rounding
(Marcucci et al., "Motion planning around obstacles with convex
optimization", 2023). Its regions come from our checker
(:meth:`~splinepath.world.collision.CollisionChecker.convex_pieces`), never from
the shapes:

* **Boxes** (a world of axis-aligned boxes, with no clearance or the
  ``"square"`` clearance): the free space is cut *exactly* into boxes
  (:func:`free_boxes`, a sweep over the obstacles' coordinates, merged along
  the sweep); boxes that share a face of positive length are joined. This
  decomposition is complete: when start and goal lie in different
  components of it, no path exists (``NO_PATH``).
* **IRIS** elsewhere (discs, polygons, a Euclidean clearance): Drake's
  ``Iris`` grows a convex polygon around a seed among the obstacles as
  convex sets (discs grown by the clearance exactly; boxes and polygons
  grown as circumscribed polygons, at most 2 % of the clearance farther
  out, :func:`grown_polygon`). Seeds: the start, the goal, then the
  uncovered free sample farthest from the obstacles until the regions cover
  ``coverage`` of the free area, then, while they do not join start and
  goal, the uncovered sample nearest to both ends' regions; at most
  ``budget`` regions. With many obstacle pieces each region grows in a
  window about its seed (among the pieces reaching into it). Every region
  is checked by our checker (outline valid, no obstacle inside) and dropped
  if Drake's solver let an obstacle in (``info["iris_failures"]``). The
  regions cover only part of the free space, so a failure is never
  ``NO_PATH``; ``info["coverage"]`` is the covered share of the free area,
  estimated from points sampled (from ``rng``) through the checker.

Regions are built in the world grown by a small ``margin`` (default
``1e-4`` of the domain's diagonal), so that a curve GCS keeps inside them
(the convex hull of each piece's control points is in its region) also
keeps the clearance with the solver's tolerance to spare.

GCS then runs with cubic pieces (``order=3``), Drake's path-length cost
(the control polygon's length), velocity bounds, continuity of the first
derivative where pieces meet, the convex relaxation and rounding, solved by
Clarabel (Drake's default open conic solver; ``info["solver"]`` names the
one that ran). Its curve becomes a
:class:`~splinepath.curves.piecewise.PiecewiseCubic` (pieces joined exactly at
their shared end points) and is judged by our certificate,
:func:`~splinepath.verify.certificate.certify`: the result is ``FOUND`` only when the
continuous curve is CERTIFIED and its dense polyline (chords within the
certified spare clearance of the curve) passes ``segments_valid``;
otherwise ``DIVERGED`` with the certificate's verdict.

``budget``: the most IRIS regions (default 40); the box decomposition has
no budget (it is exact).

**Given regions** (``regions=``): convex polygons the caller already has, for
example a navigation mesh's traversable faces kept a margin off its walls
(``benchmarks/peers.py``). Each is checked by our checker as IRIS's are (its
outline valid, no obstacle inside) and refused with an error naming it
otherwise; regions that intersect are joined (Drake's own test). They are not
known to cover the free space, so a failure is never ``NO_PATH``.
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
import time
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...verify.certificate import CertificateStatus, certify
from ...world.collision import CollisionChecker, ConvexPieces
from ...errors import SettingsError, SplinepathError
from ...curves.piecewise import PiecewiseCubic
from ..base import PlannerResult, PlannerStatus, as_point, endpoint_failure, finish, positive_budget
from ..registry import PLANNERS
from ..._types import FloatArray, IntArray


__all__ = ["GcsUnavailable", "box_adjacency", "free_boxes", "gcs", "is_box_world", "world_boxes"]


class GcsUnavailable(SplinepathError, ImportError):
    """Drake (pydrake) is not installed: the ``gcs`` extra."""


# -- the exact box decomposition ---------------------------------------------
def _slab_boxes(domain: FloatArray, obstacles: FloatArray) -> FloatArray:
    """The free part of ``domain`` cut into boxes by vertical lines at every obstacle x, merged along x."""
    x0, y0, x1, y1 = (float(v) for v in domain)
    ob = obstacles[(obstacles[:, 2] > x0) & (obstacles[:, 0] < x1) & (obstacles[:, 3] > y0) & (obstacles[:, 1] < y1)]
    xs = np.unique(np.clip(np.concatenate([[x0, x1], ob[:, 0], ob[:, 2]]), x0, x1))
    out: list[tuple[float, float, float, float]] = []
    open_: dict[tuple[float, float], float] = {}  # free y-interval -> x where its box started
    for k in range(xs.size - 1):
        mid = 0.5 * (xs[k] + xs[k + 1])
        cover = ob[(ob[:, 0] < mid) & (ob[:, 2] > mid)]
        cover = cover[np.argsort(cover[:, 1], kind="stable")]
        free: list[tuple[float, float]] = []
        y = y0
        for lo, hi in zip(cover[:, 1], cover[:, 3]):
            if lo > y:
                free.append((y, float(min(lo, y1))))
            y = max(y, float(hi))
            if y >= y1:
                break
        if y < y1:
            free.append((y, y1))
        now = set(free)
        for iv in [iv for iv in open_ if iv not in now]:
            out.append((open_.pop(iv), iv[0], float(xs[k]), iv[1]))
        for iv in free:
            open_.setdefault(iv, float(xs[k]))
    for iv, xa in open_.items():
        out.append((xa, iv[0], x1, iv[1]))
    boxes = np.array(sorted(out), dtype=float).reshape(-1, 4)
    keep = (boxes[:, 2] > boxes[:, 0]) & (boxes[:, 3] > boxes[:, 1])
    return boxes[keep]


def free_boxes(domain: FloatArray, obstacles: FloatArray) -> FloatArray:
    """The free part of a box cut exactly into boxes, shape (K, 4) rows ``x0, y0, x1, y1``.

    Free means in the closed box ``domain`` and outside the interior of every
    box of ``obstacles`` (B, 4). The boxes' interiors are disjoint, miss every
    obstacle, and their union is the closure of the free space, so their areas
    sum to the domain's area minus the obstacles' (union, within the domain).
    A sweep cuts the domain at every obstacle coordinate across one axis and
    merges runs of equal free intervals along it; of the two axes, the one
    giving fewer boxes is kept.
    """
    dom = np.asarray(domain, dtype=float).reshape(4)
    ob = np.asarray(obstacles, dtype=float).reshape(-1, 4)
    along_x = _slab_boxes(dom, ob)
    swap = [1, 0, 3, 2]
    along_y = _slab_boxes(dom[swap], ob[:, swap])[:, swap]
    if along_y.shape[0] < along_x.shape[0]:
        return along_y[np.lexsort((along_y[:, 1], along_y[:, 0]))]
    return along_x


def box_adjacency(boxes: FloatArray) -> IntArray:
    """Pairs ``(i, j)``, ``i < j``, of boxes that share a face of positive length, shape (E, 2).

    (Boxes that touch only at a corner are not joined: at no clearance that
    corner is where two obstacles meet.) Faces are matched by their exact
    coordinate, so the work grows with the pairs that touch, not with all pairs.
    """
    b = np.asarray(boxes, dtype=float).reshape(-1, 4)
    out: list[IntArray] = []
    for lo_col, hi_col, a_lo, a_hi in ((0, 2, 1, 3), (1, 3, 0, 2)):
        # box i's high side touches box j's low side along the other axis
        order_hi = np.argsort(b[:, hi_col], kind="stable")
        order_lo = np.argsort(b[:, lo_col], kind="stable")
        keys_hi, keys_lo = b[order_hi, hi_col], b[order_lo, lo_col]
        for v in np.intersect1d(keys_hi, keys_lo):
            ii = order_hi[np.searchsorted(keys_hi, v, "left"):np.searchsorted(keys_hi, v, "right")]
            jj = order_lo[np.searchsorted(keys_lo, v, "left"):np.searchsorted(keys_lo, v, "right")]
            over = np.minimum(b[ii, a_hi][:, None], b[jj, a_hi][None, :]) - np.maximum(
                b[ii, a_lo][:, None], b[jj, a_lo][None, :])
            pi, pj = np.nonzero(over > 0)
            out.append(np.column_stack([ii[pi], jj[pj]]))
    pairs = np.vstack(out) if out else np.zeros((0, 2), dtype=np.int64)
    pairs = np.sort(pairs, axis=1)
    return np.unique(pairs, axis=0).astype(np.int64).reshape(-1, 2)


def is_box_world(pieces: ConvexPieces) -> bool:
    """Is every obstacle a box, with nothing of a Euclidean clearance left to keep from them?"""
    return not pieces.polygons and pieces.discs.shape[0] == 0 and pieces.box_grow == 0.0


def world_boxes(checker: CollisionChecker, margin: float = 0.0) -> FloatArray | None:
    """The exact box decomposition of the free space of ``checker``, or None if it is no box world.

    With ``margin`` > 0, of the world whose boxes are grown by ``margin`` more
    (into boxes) and whose domain is shrunk by it.
    """
    pieces = checker.convex_pieces()
    if not is_box_world(pieces):
        return None
    m = float(margin)
    return free_boxes(pieces.domain + np.array([m, m, -m, -m]), pieces.boxes + np.array([-m, -m, m, m]))


def _components(n: int, pairs: IntArray) -> IntArray:
    """Connected component label of each of ``n`` nodes joined by ``pairs``."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    g = coo_matrix((np.ones(pairs.shape[0]), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(g, directed=False)
    return np.asarray(labels, dtype=np.int64)


def _boxes_containing(boxes: FloatArray, p: FloatArray) -> IntArray:
    inside = (boxes[:, 0] <= p[0]) & (p[0] <= boxes[:, 2]) & (boxes[:, 1] <= p[1]) & (p[1] <= boxes[:, 3])
    return np.flatnonzero(inside).astype(np.int64)


# -- Drake ----------------------------------------------------------------------
def _pydrake() -> Any:
    try:
        from pydrake.geometry import optimization as geo
        from pydrake import planning, solvers
    except ImportError:
        raise GcsUnavailable(
            "planner gcs needs Drake (pydrake): pip install -e '.[gcs]' (or pip install 'drake>=1.51,<1.52')"
        ) from None
    return geo, planning, solvers


@contextlib.contextmanager
def _quiet_drake() -> Iterator[None]:
    """Drake's INFO lines (GCS's rounding, the solver's retries) off while it runs."""
    log = logging.getLogger("drake")
    level = log.level
    log.setLevel(max(level, logging.WARNING))
    try:
        yield
    finally:
        log.setLevel(level)


def _drake_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("drake")
    except PackageNotFoundError:  # a source build of pydrake
        return "unknown"


def grown_polygon(poly: FloatArray, distance: float, *, max_step: float = np.pi / 8) -> FloatArray:
    """Vertices of a convex polygon containing the convex ``poly`` (k, 2) grown by ``distance``.

    Around each corner, the arc of the grown outline is replaced by the
    polygon circumscribed about it (sub-arcs of at most ``max_step``), so the
    result contains the exact grown set and lies at most
    ``distance * (1 / cos(max_step / 2) - 1)`` (2 % with the default) outside it.
    """
    p = np.asarray(poly, dtype=float)
    if distance <= 0.0:
        return p.copy()
    e_in = p - np.roll(p, 1, axis=0)
    e_out = np.roll(p, -1, axis=0) - p
    a0 = np.arctan2(-e_in[:, 0], e_in[:, 1])  # outward (right) normal of each incoming edge, CCW ring
    a1 = np.arctan2(-e_out[:, 0], e_out[:, 1])
    sweep = np.mod(a1 - a0, 2 * np.pi)
    out: list[FloatArray] = []
    for v, start, turn in zip(p, a0, sweep):
        k = max(int(np.ceil(turn / max_step - 1e-12)), 1)
        step = turn / k
        ang = start + step * np.arange(k + 1)
        rad = distance / np.cos(step / 2.0)
        out.append(v + rad * np.column_stack([np.cos(ang), np.sin(ang)]))
    return np.vstack(out)


def _iris_obstacles(geo: Any, pieces: ConvexPieces, margin: float) -> tuple[list[Any], FloatArray]:
    """Drake convex sets covering every point closer than allowed (plus ``margin``) to an obstacle,
    and the bounding box of each, shape (P, 4): discs exactly, boxes and polygons grown as
    circumscribed polygons (:func:`grown_polygon`)."""
    out: list[Any] = []
    aabb: list[FloatArray] = []
    polys: list[FloatArray] = []
    for b in pieces.boxes:
        ring = np.array([[b[0], b[1]], [b[2], b[1]], [b[2], b[3]], [b[0], b[3]]])
        if pieces.box_grow == 0.0:
            polys.append(ring + margin * np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]))
        else:
            polys.append(grown_polygon(ring, pieces.box_grow + margin))
    polys.extend(grown_polygon(q, pieces.grow + margin) for q in pieces.polygons)
    for q in polys:
        out.append(geo.VPolytope(np.ascontiguousarray(q.T)))
        aabb.append(np.concatenate([q.min(axis=0), q.max(axis=0)]))
    grow = pieces.grow + margin
    for cx, cy, r in pieces.discs:
        out.append(geo.Hyperellipsoid.MakeHypersphere(r + grow, np.array([cx, cy])))
        aabb.append(np.array([cx - r - grow, cy - r - grow, cx + r + grow, cy + r + grow]))
    return out, np.array(aabb, dtype=float).reshape(-1, 4)


def _region_clear(geo: Any, region: Any, a: FloatArray, b: FloatArray, checker: CollisionChecker,
                  inner: FloatArray) -> bool:
    """Is the convex polygon ``region`` free, by our checker: its outline valid, no obstacle inside?

    ``inner`` holds a point of every obstacle piece: a piece wholly inside
    the polygon would leave the outline valid.
    """
    v = np.asarray(geo.VPolytope(region).vertices(), dtype=float).T
    if v.shape[0] < 3:
        return False
    c = v.mean(axis=0)
    v = v[np.argsort(np.arctan2(v[:, 1] - c[1], v[:, 0] - c[0]), kind="stable")]
    if not checker.segments_valid(v, np.roll(v, -1, axis=0)).all():
        return False
    return not (inner @ a.T <= b).all(axis=1).any()


def _piece_points(pieces: ConvexPieces) -> FloatArray:
    """A point inside every convex obstacle piece, shape (P, 2)."""
    return np.vstack([(pieces.boxes[:, :2] + pieces.boxes[:, 2:]) / 2, pieces.discs[:, :2].reshape(-1, 2),
                      *[q.mean(axis=0, keepdims=True) for q in pieces.polygons]])


def _given_regions(geo: Any, polygons: Sequence[Any], checker: CollisionChecker, pieces: ConvexPieces) -> list[Any]:
    """The caller's convex polygons as Drake sets, each checked free by our checker."""
    inner = _piece_points(pieces)
    out: list[Any] = []
    for k, poly in enumerate(polygons):
        v = np.asarray(poly, dtype=float)
        if v.ndim != 2 or v.shape[0] < 3 or v.shape[1] != 2 or not np.isfinite(v).all():
            raise SettingsError(f"region {k} of gcs must be an (n >= 3, 2) array of finite vertices, got shape {v.shape}")
        w = np.roll(v, -1, axis=0) - v
        cross = w[:, 0] * np.roll(w, -1, axis=0)[:, 1] - w[:, 1] * np.roll(w, -1, axis=0)[:, 0]
        if not ((cross >= 0).all() or (cross <= 0).all()) or abs(cross.sum()) == 0.0:
            raise SettingsError(f"region {k} of gcs is not a convex polygon of positive area")
        region = geo.HPolyhedron(geo.VPolytope(v.T))
        if not _region_clear(geo, region, region.A(), region.b(), checker, inner):
            raise SettingsError(f"region {k} of gcs is not free: an obstacle crosses its outline or lies inside it")
        out.append(region)
    if not out:
        raise SettingsError("regions of gcs is empty")
    return out


def _iris_regions(
    geo: Any, checker: CollisionChecker, pieces: ConvexPieces, s: FloatArray, g: FloatArray,
    rng: np.random.Generator, max_regions: int, coverage: float, samples: int, margin: float, window: int,
) -> tuple[list[Any], dict[str, Any]]:
    """IRIS regions seeded at start, goal, then free points not yet covered.

    Until the regions cover ``coverage`` of the free samples, each new seed is
    the uncovered sample farthest from the obstacles (large regions first).
    Then, while they do not join start and goal (regions that intersect are
    joined), each seed is the uncovered sample nearest to both what the
    start's and what the goal's regions cover (the gap between them). At
    most ``max_regions``. With more than ``window`` convex pieces,
    each region grows in a square window about its seed sized to hold about
    ``window`` of them on average (with the pieces that reach into it). A seed at which IRIS fails (Drake's
    solver reports a numerical error) is skipped and counted.
    Returns the regions and what to report: ``coverage``, ``coverage_samples``,
    ``joined``, ``iris_failures``.
    """
    from scipy.spatial import cKDTree

    m = margin
    dom = pieces.domain + np.array([m, m, -m, -m])
    domain = geo.HPolyhedron.MakeBox(dom[:2], dom[2:])
    obstacles, aabb = _iris_obstacles(geo, pieces, m)
    inner = _piece_points(pieces)
    # Many pieces: each region grows inside a window about its seed, among the pieces that reach
    # into it (exact: the region lies in the window, and every piece meeting the window is there).
    half = 0.5 * float(max(dom[2] - dom[0], dom[3] - dom[1])) * min(1.0, float(np.sqrt(window / max(len(obstacles), 1))))
    x0, y0, x1, y1 = checker.domain
    pts = np.column_stack([rng.uniform(x0, x1, samples), rng.uniform(y0, y1, samples)])
    free = pts[checker.points_valid(pts)]
    room = checker.clearance_of_points(free)
    tol = 1e-9 * checker.diagonal
    options = geo.IrisOptions()
    options.random_seed = int(rng.integers(0, 2**31 - 1))
    regions: list[Any] = []
    member: list[NDArray[np.bool_]] = []  # free samples in each region
    pairs: list[tuple[int, int]] = []
    ends = np.vstack([s, g])
    holds = np.zeros((0, 2), dtype=bool)  # region k holds start / goal
    tried = np.zeros(free.shape[0], dtype=bool)  # seeds that gave nothing
    failures = 0

    def add(seed: FloatArray) -> bool:
        nonlocal holds, failures
        if 2 * half < max(dom[2] - dom[0], dom[3] - dom[1]):
            lo, hi = np.maximum(seed - half, dom[:2]), np.minimum(seed + half, dom[2:])
            near = (aabb[:, 0] <= hi[0]) & (aabb[:, 2] >= lo[0]) & (aabb[:, 1] <= hi[1]) & (aabb[:, 3] >= lo[1])
            where, among = geo.HPolyhedron.MakeBox(lo, hi), [obstacles[k] for k in np.flatnonzero(near)]
        else:
            where, among = domain, obstacles
        try:
            r = geo.Iris(among, seed, where, options)
        except RuntimeError:
            failures += 1
            return False
        a, b = np.asarray(r.A()), np.asarray(r.b())
        if not (seed @ a.T <= b + tol).all():
            return False
        if not _region_clear(geo, r, a, b, checker, inner):  # Drake's solver slipped: never use it
            failures += 1
            return False
        pairs.extend((k, len(regions)) for k in range(len(regions)) if r.IntersectsWith(regions[k]))
        regions.append(r)
        member.append((free @ a.T <= b + tol).all(axis=1))
        holds = np.vstack([holds, (ends @ a.T <= b + tol).all(axis=1)])
        return True

    def labels() -> IntArray:
        return _components(len(regions), np.array(pairs, dtype=np.int64).reshape(-1, 2))

    def joined() -> bool:
        if not regions or not (holds[:, 0].any() and holds[:, 1].any()):
            return False
        lab = labels()
        return bool(set(lab[holds[:, 0]]) & set(lab[holds[:, 1]]))

    def covered() -> NDArray[np.bool_]:
        return np.any(member, axis=0) if member else np.zeros(free.shape[0], dtype=bool)

    for col in (0, 1):  # the start's region, then the goal's unless it holds the goal too
        if len(regions) < max_regions and not holds[:, col].any():
            add(ends[col])
    while len(regions) < max_regions and free.shape[0]:
        cov = covered()
        link = joined()
        if link and cov.mean() >= coverage:
            break
        cand = np.flatnonzero(~cov & ~tried)
        if cand.size == 0:
            break
        if link or cov.mean() < coverage:  # cover: the free sample farthest from the obstacles
            pick = int(cand[int(np.argmax(room[cand]))])
        else:  # bridge: the uncovered sample nearest to both the start's and the goal's regions
            lab = labels()
            gap = np.zeros(cand.size)
            for col in (0, 1):
                mine = np.flatnonzero(np.isin(lab, lab[holds[:, col]]))  # regions joined to this end
                near = free[np.any([member[k] for k in mine], axis=0)] if mine.size else np.zeros((0, 2))
                d, _ = cKDTree(near if near.shape[0] else ends[col : col + 1]).query(free[cand])
                gap += d
            pick = int(cand[int(np.argmin(gap))])
        if not add(free[pick]):
            tried[pick] = True
    share = float(covered().mean()) if free.shape[0] else 0.0
    return regions, {"coverage": share, "coverage_samples": int(free.shape[0]), "joined": joined(),
                     "iris_failures": failures, "iris_window": 2 * half, "pieces": len(obstacles)}


def gcs(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: Any = None,
    budget: int | None = None,
    margin: float | None = None,
    max_speed: float = 1.0,
    continuity: int = 1,
    coverage: float = 0.95,
    samples: int = 4000,
    max_rounded_paths: int = 5,
    window: int = 40,
    regions: Sequence[Any] | None = None,
    region_edges: Any = None,
) -> PlannerResult:
    """Drake's GCS through exact free boxes (box worlds), IRIS regions (elsewhere) or given regions, certified.

    Parameters
    ----------
    checker, start, goal, rng
        As every planner (``rng`` draws the IRIS seeds' order, the coverage
        samples and GCS's rounding seed).
    budget : int, optional
        The most IRIS regions (default 40); unused by the box decomposition.
    margin : float, metres, optional
        How much farther than the clearance the regions stay from the
        obstacles and the border; default ``1e-4 x`` the domain's diagonal.
        (Divided by 10, up to three times, when the start or goal, or a
        passage, is narrower than it.)
    max_speed : float, metres per second
        Velocity bound per axis (GCS's curves are timed; the cost is the length).
    continuity : int
        Order of the derivative made continuous where pieces meet (0: none).
    coverage : float
        Share of the free area (estimated from ``samples`` points) at which IRIS stops adding regions.
    samples : int
        Random points for the IRIS seeds and the coverage estimate.
    max_rounded_paths : int
        Paths GCS rounds from its convex relaxation.
    window : int
        IRIS: with more convex pieces than this, each region grows in a window
        about its seed holding about this many on average (IRIS's time grows with
        the pieces it separates from).
    regions : sequence of array_like, shape (n_i, 2), optional
        Convex polygons (vertices in either order) in the free space, used instead of boxes or
        IRIS; each must be free by the checker (:class:`~splinepath.errors.SettingsError` names
        the first that is not, or that is not a convex polygon of positive area).
    region_edges : array_like of int, shape (E, 2), optional
        With ``regions``: the pairs of regions that meet (both directions are joined); default
        Drake's test of every pair (quadratic in the regions).

    Returns
    -------
    PlannerResult
        ``curve`` the GCS curve (:class:`~splinepath.curves.piecewise.PiecewiseCubic`),
        ``certificate`` its certificate, ``path`` dense points on it, ``length``
        that polyline's length; ``info``: ``regions`` (kind and count),
        ``coverage``, ``solver``, ``drake``, ``solve_s`` (GCS alone),
        ``regions_s``, ``curve_length``, ``margin``; ``iterations`` the regions used.
    """
    t0 = time.perf_counter()
    geo, planning, solvers = _pydrake()
    s, g = as_point(start, "start"), as_point(goal, "goal")
    max_regions = positive_budget(budget, PLANNERS["gcs"].default_budget, "the most IRIS regions")
    diag = checker.diagonal
    m0 = 1e-4 * diag if margin is None else float(margin)
    if not (m0 > 0 and np.isfinite(m0)):
        raise SettingsError(f"margin of gcs must be a finite number > 0, got {margin!r}")
    if not (max_speed > 0 and np.isfinite(max_speed)):
        raise SettingsError(f"max_speed of gcs must be > 0, got {max_speed!r}")
    if continuity not in (0, 1, 2):
        raise SettingsError(f"continuity of gcs must be 0, 1 or 2, got {continuity!r}")
    if not 0.0 < coverage <= 1.0:
        raise SettingsError(f"coverage of gcs must be in (0, 1], got {coverage!r}")
    settings: dict[str, Any] = {
        "budget": max_regions, "margin": m0, "order": 3, "max_speed": float(max_speed),
        "continuity": int(continuity), "coverage": float(coverage), "samples": int(samples),
        "max_rounded_paths": int(max_rounded_paths), "window": int(window),
    }
    bad = endpoint_failure("gcs", checker, s, g, t0, settings)
    if bad is not None:
        return bad
    gen = np.random.default_rng(rng)
    pieces = checker.convex_pieces()
    info: dict[str, Any] = {"drake": _drake_version()}

    def result(status: PlannerStatus, reason: str, **extra: Any) -> PlannerResult:
        info["time_s"] = time.perf_counter() - t0
        res = finish("gcs", status, reason, extra.pop("path", None), int(info.get("n_regions", 0)), t0, settings)
        return dataclasses.replace(res, info=dict(info), **extra)

    # -- regions
    t_reg = time.perf_counter()
    edges: IntArray | None = None
    if regions is not None:
        given = _given_regions(geo, regions, checker, pieces)
        regions = given
        held = [any(r.PointInSet(p) for r in given) for p in (s, g)]
        info.update(regions="given", n_regions=len(given), margin=0.0)
        if region_edges is not None:
            pairs = np.asarray(region_edges, dtype=np.int64).reshape(-1, 2)
            if pairs.size and (pairs.min() < 0 or pairs.max() >= len(given)):
                raise SettingsError(f"region_edges of gcs must name regions 0..{len(given) - 1}")
            edges = np.vstack([pairs, pairs[:, ::-1]])
        if not all(held):
            info["regions_s"] = time.perf_counter() - t_reg
            return result(PlannerStatus.BUDGET_EXHAUSTED,
                          f"the {'start' if not held[0] else 'goal'} lies in none of the {len(given)} given regions")
    elif region_edges is not None:
        raise SettingsError("region_edges of gcs needs regions")
    elif is_box_world(pieces):
        exact = world_boxes(checker, 0.0)
        assert exact is not None
        labels = _components(exact.shape[0], box_adjacency(exact))
        ls, lg = set(labels[_boxes_containing(exact, s)]), set(labels[_boxes_containing(exact, g)])
        info.update(regions="boxes", exact_boxes=int(exact.shape[0]), coverage=1.0)
        if not ls & lg:
            info["regions_s"] = time.perf_counter() - t_reg
            return result(
                PlannerStatus.NO_PATH,
                f"start and goal lie in different components of the exact decomposition of the free space "
                f"into {exact.shape[0]} boxes: no path exists")
        m = m0
        for _ in range(4):
            boxes = world_boxes(checker, m)
            assert boxes is not None
            pairs = box_adjacency(boxes)
            labels = _components(boxes.shape[0], pairs)
            ls, lg = set(labels[_boxes_containing(boxes, s)]), set(labels[_boxes_containing(boxes, g)])
            if ls & lg:
                break
            m /= 10.0
        else:
            info["regions_s"] = time.perf_counter() - t_reg
            return result(
                PlannerStatus.BUDGET_EXHAUSTED,
                f"a path exists, but the start, the goal or a passage is narrower than the margin {m * 10:g} "
                f"(the least tried) the regions keep")
        regions = [geo.HPolyhedron.MakeBox(b[:2], b[2:]) for b in boxes]
        edges = np.vstack([pairs, pairs[:, ::-1]]) if pairs.size else pairs
        info.update(n_regions=len(regions), margin=m)
    else:
        m = m0
        with _quiet_drake():
            regions, found = _iris_regions(geo, checker, pieces, s, g, gen, max_regions, coverage, samples, m,
                                           window)
        info.update(regions="iris", n_regions=len(regions), margin=m, **found)
        share = found["coverage"]
        if not found["joined"]:
            info["regions_s"] = time.perf_counter() - t_reg
            return result(
                PlannerStatus.BUDGET_EXHAUSTED,
                f"{len(regions)} IRIS regions{' (the budget)' if len(regions) >= max_regions else ''} cover "
                f"{100 * share:.1f} % of the free area but do not join start and goal")
    info["regions_s"] = time.perf_counter() - t_reg

    # -- GCS
    t_gcs = time.perf_counter()
    opt = planning.GcsTrajectoryOptimization(2)
    if edges is None:
        main = opt.AddRegions(regions, order=3)
    else:
        main = opt.AddRegions(regions, [(int(i), int(j)) for i, j in edges], order=3)
    source = opt.AddRegions([geo.Point(s)], order=0)
    target = opt.AddRegions([geo.Point(g)], order=0)
    opt.AddEdges(source, main)
    opt.AddEdges(main, target)
    opt.AddPathLengthCost()
    opt.AddVelocityBounds(-max_speed * np.ones(2), max_speed * np.ones(2))
    if continuity:
        opt.AddPathContinuityConstraints(int(continuity))
    options = geo.GraphOfConvexSetsOptions()
    options.convex_relaxation = True
    options.preprocessing = True
    options.max_rounded_paths = int(max_rounded_paths)
    options.rounding_seed = int(gen.integers(0, 2**31 - 1))
    options.solver = solvers.ClarabelSolver()
    try:
        with _quiet_drake():
            traj, sol = opt.SolvePath(source, target, options)
    except RuntimeError as exc:
        info["solve_s"] = time.perf_counter() - t_gcs
        return result(PlannerStatus.DIVERGED, f"GCS's solve failed: {exc}")
    info["solve_s"] = time.perf_counter() - t_gcs
    info["solver"] = sol.get_solver_id().name()
    if not sol.is_success():
        why = f"GCS found no path through the {len(regions)} {info['regions']} regions ({sol.get_solution_result()})"
        if info["regions"] == "iris":
            why += f"; they cover {100 * info['coverage']:.1f} % of the free area"
        return result(PlannerStatus.BUDGET_EXHAUSTED, why)

    curve = _curve(traj, s, g)
    info["curve_length"] = curve.length()
    info["n_pieces"] = curve.n_pieces
    cert = certify(curve, checker)
    info["certificate"] = cert.status.value
    if cert.status is not CertificateStatus.CERTIFIED:
        path = curve.polyline(1e-3 * diag)
        path[0], path[-1] = s, g
        where = "" if cert.witness is None else f" at ({cert.witness[1]:.6g}, {cert.witness[2]:.6g})"
        return result(PlannerStatus.DIVERGED,
                      f"GCS's curve is not certified ({cert.status.value}{where}, clearance lower bound "
                      f"{cert.min_clearance_lower:.3g} m, required {checker.clearance:g})",
                      path=path, curve=curve, certificate=cert)
    # Chords within half the certified spare clearance of the curve keep the clearance; a curve
    # that grazes it would need too many points, so the sag is raised until they fit (and checked).
    sag = max(0.5 * (cert.min_clearance_lower - checker.clearance), 1e-9 * diag)
    while True:
        try:
            path = curve.polyline(sag)
            break
        except ValueError:
            sag *= 4.0
    path[0], path[-1] = s, g
    valid = checker.segments_valid(path[:-1], path[1:])
    if not valid.all():
        return result(PlannerStatus.DIVERGED,
                      f"GCS's curve is certified, but {int((~valid).sum())} chords of its polyline are not valid",
                      path=path, curve=curve, certificate=cert)
    return result(
        PlannerStatus.FOUND,
        f"GCS ({info['solver']}) through {len(regions)} {info['regions']} regions; its continuous curve "
        f"({curve.n_pieces} cubic pieces) is certified (clearance >= {cert.min_clearance_lower:.3g} m)",
        path=path, curve=curve, certificate=cert)


def _curve(traj: Any, s: FloatArray, g: FloatArray) -> PiecewiseCubic:
    """GCS's piecewise Bézier trajectory as cubic pieces meeting exactly, from ``s`` to ``g`` exactly."""
    ctrl: list[FloatArray] = []
    times: list[float] = []
    for k in range(traj.get_number_of_segments()):
        seg = traj.segment(k)
        if seg.end_time() <= seg.start_time():
            continue
        p = np.asarray(seg.control_points(), dtype=float).T  # (order + 1, 2)
        if p.shape[0] == 1:
            continue
        if p.shape[0] != 4:
            raise SplinepathError(f"GCS returned a Bézier piece of order {p.shape[0] - 1}, expected 3")
        ctrl.append(p)
        times.append(float(seg.start_time()))
        end = float(seg.end_time())
    cp = np.array(ctrl)
    # Join the pieces exactly where they meet (the solver leaves ~1e-9 gaps) and at the ends.
    joint = 0.5 * (cp[:-1, 3] + cp[1:, 0])
    cp[:-1, 3] = joint
    cp[1:, 0] = joint
    cp[0, 0] = s
    cp[-1, 3] = g
    return PiecewiseCubic.from_bezier(cp, np.array(times + [end]))
