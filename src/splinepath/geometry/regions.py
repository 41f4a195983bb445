"""Which free region a point lies in: connectivity decided before any search.

Grown by the clearance, obstacles that overlap or touch one another, or the
border, form *components*. Two points outside every grown obstacle lie in
one free region unless a single component separates them (Janiszewski's
theorem: in the plane, if neither of two compact sets whose intersection is
connected separates two points, their union does not either; disjoint
components qualify, the border counted as a frame inside a large box). So
connectivity is decided one component at a time, and only components that
can enclose an end need a look: the border's, and those whose bounding box
holds the start or the goal.

Each look is one-sided, so the verdict is never wrong, only sometimes
undecided:

* **separated** when the component grown *inside* the true arcs (round
  parts as inscribed polygons) already puts the ends in different faces:
  the true grown obstacles contain it, so they separate the ends too;
* **connected** when no component grown *outside* the true arcs, by the
  clearance plus the resolution step, separates them: the true free space
  (and the search's, whose threshold lies between) is larger;
* **undecided** otherwise (a gap within the polygonization's error, about
  1e-3 of the clearance, or an end within it of an obstacle): the search
  then decides, as a proof by exhaustion.

The geometry is shapely's (GEOS): a tree of the obstacles for the pairs
within reach, scipy's connected components, unions and differences of the
few components that matter, cached per component.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray
from .._types import FloatArray


#: segments per quarter circle of the unions' round parts
QUAD_SEGS = 16
#: segments per quarter circle of the obstacles in the tree that finds the pairs
TREE_QUAD_SEGS = 8


class Separation(NamedTuple):
    """The verdict on two points: ``"separated"``, ``"connected"`` or ``"undecided"``.

    When separated: ``witness`` holds the obstacles (scenario indices, -1 the
    border) on the boundary of the sealed end's region, and ``sealed`` says
    which end (``"start"`` or ``"goal"``) lies in the smaller region."""

    verdict: str
    witness: tuple[int, ...] = ()
    sealed: str = ""


class Regions:
    """Components of one world's obstacles grown by one clearance, and the faces they cut.

    Parameters
    ----------
    obstacles : sequence of shapes
        Each with ``to_shapely`` and ``grown_shapely`` (see :mod:`splinepath.world.shapes`).
    domain : (xmin, ymin, xmax, ymax)
    clearance : float
    square : bool
        Rectangles grown into larger rectangles (the ``"square"`` clearance model).
    eps : float
        The search's resolution step: the free space it searches lies between
        the obstacles grown by ``clearance`` and by ``clearance + eps``.
    """

    def __init__(
        self, obstacles: Sequence[Any], domain: tuple[float, float, float, float], clearance: float, *,
        square: bool, eps: float,
    ) -> None:
        import shapely
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        self._obstacles = obstacles
        self._domain = domain
        self._r = clearance
        self._square = square
        self._eps = eps
        n = len(obstacles)
        self._n = n
        geoms = np.array([ob.to_shapely(quad_segs=TREE_QUAD_SEGS) for ob in obstacles], dtype=object)
        bounds = shapely.bounds(geoms).reshape(n, 4) if n else np.zeros((0, 4))
        # Round parts of the tree's shapes are inscribed: distances may be too long by this much.
        size = np.max(bounds[:, 2:] - bounds[:, :2], axis=1) if n else np.zeros(0)
        pad = float(size.max()) * (1.0 - math.cos(math.pi / (4 * TREE_QUAD_SEGS))) if n else 0.0
        # An obstacle's outer growth (round parts circumscribed) reaches no farther than this:
        # obstacles within twice of it of each other are one component, so that components stay
        # disjoint even grown outer.
        reach = (self._r + eps) / math.cos(math.pi / (4 * QUAD_SEGS)) + pad
        # (the square model grows rectangles by up to sqrt(2) x the clearance along a diagonal)
        reach_pair = 2.0 * (reach * (math.sqrt(2.0) if square else 1.0))
        xmin, ymin, xmax, ymax = domain
        border = (
            (bounds[:, 0] - xmin <= reach) | (bounds[:, 1] - ymin <= reach)
            | (xmax - bounds[:, 2] <= reach) | (ymax - bounds[:, 3] <= reach)
        )
        if n:
            tree = shapely.STRtree(geoms)
            # Pairs whose boxes come within reach, then their true distance (GEOS, on the pairs only).
            d = reach_pair
            i, j = tree.query(shapely.box(*(bounds + np.array([-d, -d, d, d])).T))
            keep = i < j
            i, j = i[keep], j[keep]
            near = shapely.distance(geoms[i], geoms[j]) <= reach_pair
            i, j = i[near], j[near]
        else:
            i = j = np.zeros(0, dtype=np.int64)
        b_idx = np.flatnonzero(border)
        rows = np.concatenate([i, b_idx])
        cols = np.concatenate([j, np.full(b_idx.size, n)])
        graph = coo_matrix((np.ones(rows.size), (rows, cols)), shape=(n + 1, n + 1))
        _, labels = connected_components(graph, directed=False)
        self._labels = labels
        self._border_label = int(labels[n])
        grow = reach * (math.sqrt(2.0) if square else 1.0)
        lab = labels[:n]
        n_lab = int(labels.max()) + 1
        box = np.empty((n_lab, 4))
        box[:, :2] = np.inf
        box[:, 2:] = -np.inf
        if n:
            np.minimum.at(box[:, 0], lab, bounds[:, 0] - grow)
            np.minimum.at(box[:, 1], lab, bounds[:, 1] - grow)
            np.maximum.at(box[:, 2], lab, bounds[:, 2] + grow)
            np.maximum.at(box[:, 3], lab, bounds[:, 3] + grow)
        self._box = box
        self._tree_geoms = geoms
        self._faces: dict[tuple[int, bool], tuple[Any, Any, Any, int]] = {}

    def _members(self, label: int) -> NDArray[np.int64]:
        return np.flatnonzero(self._labels[: self._n] == label)

    def _component_faces(self, label: int, outer: bool) -> tuple[Any, Any, Any, int]:
        """The faces that component ``label`` cuts, grown inside the true arcs or (``outer``)
        outside them by the clearance plus ``eps``: shapely polygons, a tree of them, the frame
        they lie in, and the face along the frame (-1 for the border's: its frame is the border)."""
        key = (label, outer)
        if key not in self._faces:
            import shapely

            c = self._r + (self._eps if outer else 0.0)
            grown = [
                self._obstacles[k].grown_shapely(c, square=self._square, quad_segs=QUAD_SEGS, outer=outer)
                for k in self._members(label)
            ]
            xmin, ymin, xmax, ymax = self._domain
            if label == self._border_label:
                frame = shapely.box(xmin + c, ymin + c, xmax - c, ymax - c)  # inside the grown border
            else:
                x0, y0, x1, y1 = self._box[label]
                m = 1.0 + 0.01 * max(x1 - x0, y1 - y0)
                frame = shapely.box(x0 - m, y0 - m, x1 + m, y1 + m)
            faces = shapely.get_parts(shapely.difference(frame, shapely.union_all(grown))) if grown else \
                np.array([frame], dtype=object)
            rim = -1
            if label != self._border_label:
                touching = np.flatnonzero(shapely.intersects(faces, shapely.boundary(frame)))
                rim = int(touching[0]) if touching.size == 1 else -1
            self._faces[key] = (faces, shapely.STRtree(faces), frame, rim)
        return self._faces[key]

    def _face_of(self, label: int, outer: bool, point: FloatArray) -> int:
        """Index of the face of component ``label`` holding ``point`` (-1: in none, e.g. inside)."""
        import shapely

        faces, tree, frame, rim = self._component_faces(label, outer)
        pt = shapely.Point(point)
        if rim >= 0 and not shapely.intersects(frame, pt):
            return rim  # beyond a bounded component's frame: its outer face
        hits = tree.query(pt, predicate="intersects")
        return int(hits[0]) if hits.size == 1 else -1

    def separation(self, start: FloatArray, goal: FloatArray) -> Separation:
        """Are ``start`` and ``goal`` (valid points) in one free region? See the module's notes.

        A component whose geometry GEOS cannot resolve (a TopologyException on degenerate
        coordinates) leaves the verdict undecided."""
        import shapely

        try:
            with np.errstate(all="ignore"):
                return self._separation(start, goal)
        except shapely.errors.GEOSException:
            return Separation("undecided")

    def _separation(self, start: FloatArray, goal: FloatArray) -> Separation:
        labels = {self._border_label}
        for p in (start, goal):
            box = self._box
            inside = (box[:, 0] <= p[0]) & (p[0] <= box[:, 2]) & (box[:, 1] <= p[1]) & (p[1] <= box[:, 3])
            labels.update(int(k) for k in np.flatnonzero(inside))
        undecided = False
        for label in sorted(labels):
            fs, fg = self._face_of(label, False, start), self._face_of(label, False, goal)
            if fs >= 0 and fg >= 0 and fs != fg:
                return self._sealed(label, fs, fg)
            os_, og = self._face_of(label, True, start), self._face_of(label, True, goal)
            if os_ < 0 or og < 0 or os_ != og:
                undecided = True
        return Separation("undecided" if undecided else "connected")

    def _sealed(self, label: int, fs: int, fg: int) -> Separation:
        import shapely

        faces = self._component_faces(label, False)[0]
        sealed, face = ("start", faces[fs]) if shapely.area(faces[fs]) <= shapely.area(faces[fg]) else \
            ("goal", faces[fg])
        # The witness: obstacles of the component along the sealed region's boundary.
        members = self._members(label)
        reach = self._r * (math.sqrt(2.0) if self._square else 1.0) + 1e-6 * max(
            self._domain[2] - self._domain[0], self._domain[3] - self._domain[1]
        )
        near = shapely.dwithin(self._tree_geoms[members], shapely.boundary(face), reach + 1e-3 * self._r)
        witness = [int(k) for k in members[near]]
        if label == self._border_label:
            xmin, ymin, xmax, ymax = self._domain
            c = self._r
            frame = shapely.boundary(shapely.box(xmin + c, ymin + c, xmax - c, ymax - c))
            if shapely.distance(frame, shapely.boundary(face)) <= 1e-6 * max(xmax - xmin, ymax - ymin):
                witness.insert(0, -1)
        return Separation("separated", tuple(witness), sealed)
