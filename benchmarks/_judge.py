"""Judge a peer's polyline on a navigation mesh, exactly: valid, grazing, through a wall, through a pinch.

splinepath's checker (``checker.segments_valid``) takes obstacles as closed:
a segment that touches a wall, even at one point, is rejected. An any-angle
shortest path bends *at* the obstacles' corners, so every exact peer's
answer touches them; that is the limit of valid paths, not an error. This
module tells the two kinds of touching apart:

* ``valid``: every segment passes ``segments_valid`` (strictly inside the free space);
* ``touches``: the rejected segments lie in the closed free space and, at
  every point where the path meets the free space's border, the path just
  before and just after the contact lie in the same local piece of free
  space (the free space cut by a small disc about the contact): the path
  grazes a corner or runs along a wall, and moving it by any epsilon
  inwards makes it valid;
* ``wall``: a segment leaves the closed free space (cuts a wall, crosses an
  obstacle or leaves the map); ``depth`` is the deepest point of the path
  inside an obstacle (sampled on the pieces outside the free space);
* ``pinch``: the path stays in the closed free space but goes from one
  local piece to another through a single point where they touch (a hole
  touching the boundary, two holes touching at a corner): a zero-width
  passage that no robot, however small, can take.

Exact predicates (GEOS's ``covers``, ``intersects``) decide; the local test
uses a disc of radius ``1.5 r`` and points ``r`` along the path from the
contact, ``r`` a small fraction of the map's diagonal (1e-6 by default),
far below the meshes' feature sizes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely


@dataclass(frozen=True)
class Verdict:
    kind: str  # valid, touches, wall, pinch
    depth: float = 0.0  # wall: deepest point inside an obstacle
    where: tuple[float, float] | None = None  # wall / pinch: a point of the fault


class Judge:
    """Judges polylines against a free space ``free`` (shapely, closed) and ``checker``."""

    def __init__(self, free: Any, checker: Any, r: float | None = None) -> None:
        self.free = free
        shapely.prepare(free)
        xmin, ymin, xmax, ymax = free.bounds
        self.r = float(r if r is not None else 1e-6 * np.hypot(xmax - xmin, ymax - ymin))
        self.checker = checker
        rings = [ring for part in shapely.get_parts(free) for ring in (part.exterior, *part.interiors)]
        edges = []
        for ring in rings:
            c = np.asarray(ring.coords, dtype=float)
            edges.append(np.stack([c[:-1], c[1:]], axis=1))
        self.edges = shapely.linestrings(np.concatenate(edges))
        self.tree = shapely.STRtree(self.edges)

    def __call__(self, points: Any) -> Verdict:
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        a, b = pts[:-1], pts[1:]
        keep = np.any(a != b, axis=1)  # a repeated point is no segment
        a, b = a[keep], b[keep]
        if a.shape[0] == 0:
            return Verdict("valid")
        ok = np.asarray(self.checker.segments_valid(a, b), dtype=bool)
        if ok.all():
            return Verdict("valid")
        bad = np.flatnonzero(~ok)
        lines = shapely.linestrings(np.stack([a[bad], b[bad]], axis=1))
        covered = shapely.covers(self.free, lines)
        if not covered.all():
            return self._wall(lines[~covered])
        path = shapely.LineString(pts[np.r_[True, keep]])
        contacts = []
        for line in lines:
            idx = self.tree.query(line, predicate="intersects")
            if idx.size:
                contacts.append(shapely.get_coordinates(shapely.intersection(line, self.edges[idx])))
        if not contacts:  # rejected, covered, yet touching no edge: cannot be; say so rather than guess
            return Verdict("wall", 0.0, tuple(map(float, a[bad[0]])))
        cs = np.unique(np.concatenate(contacts), axis=0)
        for c in cs:
            if not self._same_piece(path, c):
                return Verdict("pinch", 0.0, (float(c[0]), float(c[1])))
        return Verdict("touches")

    def _same_piece(self, path: Any, c: Any) -> bool:
        r = self.r
        s = path.project(shapely.Point(c))
        before = path.interpolate(max(s - r, 0.0))
        after = path.interpolate(min(s + r, path.length))
        local = shapely.get_parts(shapely.intersection(self.free, shapely.Point(c).buffer(1.5 * r, quad_segs=32)))
        local = [g for g in local if g.geom_type == "Polygon" and g.area > 0]
        if len(local) <= 1:
            return True
        d0 = shapely.distance(local, before)
        d1 = shapely.distance(local, after)
        return bool(np.argmin(d0) == np.argmin(d1))

    def _wall(self, lines: Any) -> Verdict:
        out = shapely.get_parts(shapely.difference(lines, self.free))
        out = [g for g in out if not g.is_empty]
        best, where = 0.0, None
        for g in out:
            n = 65
            pts = shapely.line_interpolate_point(g, np.linspace(0.0, 1.0, n), normalized=True) \
                if g.geom_type == "LineString" else shapely.points(shapely.get_coordinates(g))
            d = shapely.distance(self.free.boundary, pts)
            k = int(np.argmax(d))
            if d[k] >= best:
                best, where = float(d[k]), tuple(map(float, shapely.get_coordinates(pts[k])[0]))
        return Verdict("wall", best, where)
