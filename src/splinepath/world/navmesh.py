"""Navigation meshes (the ``.mesh`` files of the any-angle pathfinding benchmarks) as worlds.

A navigation mesh is a decomposition of the traversable space into convex
polygons ("faces"), the input of Polyanya (Cui, Harabor, Grastien 2017) and
of the mesh benchmarks of pathfinding.ai. Two versions of the text format are
read; numbers are separated by any whitespace, and ``//`` starts a comment
to the end of the line:

**Version 2** (``mesh``, ``2``, ``V P``; every polygon is traversable; indices from 0)::

    mesh
    2
    V P
    x y n p_1 ... p_n              # V vertex lines: coordinates, then the n faces around it (-1: none)
    n v_1 ... v_n q_1 ... q_n      # P polygon lines: n vertices (counter-clockwise), n neighbours (-1: none)

**Version 3** (``mesh``, ``3``, ``V F``; faces traversable or not; indices from 1)::

    mesh
    3
    V F
    x y                            # V vertex lines
    t n v_1 ... v_n q_1 ... q_n    # F face lines: t = 1 traversable, 0 not; q_j > 0 a traversable
                                   # neighbour, < 0 a blocked one (-q_j), 0 the mesh's edge

The world: the domain is the bounding box of the mesh's vertices; the free
space is the union of the traversable faces, and everything else in the
box (the non-traversable faces, holes in the mesh, the area outside it) is
obstacles: :meth:`NavMesh.obstacle_polygons`, polygons with holes where an
obstacle encloses free space. Coordinates are used as they are (Polyanya's
convention: a benchmark query's ``(x, y)`` is the point ``(x, y)`` of the
mesh; no half-cell offset, no flip). Faces must not overlap: their union is
the free space whatever they are.

Bad input (a header other than ``mesh``, a version other than 2 or 3,
counts that the numbers do not match, a non-integer count or index, an
index out of range, a non-finite coordinate, a face of fewer than 3
vertices or of zero area, a traversable flag other than 0 or 1, no
traversable face) raises :class:`~splinepath.errors.MapError` with one sentence.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import GoalInCollision, MapError, StartInCollision
from .scenario import Scenario
from .shapes import Polygon
from .validation import read_text
from .._types import BoolArray, FloatArray, IntArray

#: the versions of the format read
MESH_VERSIONS = (2, 3)

#: largest count of vertices or faces a file may declare (the arrays are allocated from them)
MAX_COUNT = 50_000_000

_COMMENT = re.compile(r"//[^\n]*")


@dataclass(frozen=True, eq=False)
class NavMesh:
    """A navigation mesh: vertices and convex faces, each traversable or not.

    Attributes
    ----------
    vertices : ndarray, shape (V, 2)
        Coordinates (read-only).
    face_start : ndarray of int, shape (F + 1,)
        Face ``f``'s vertices are ``face_vertices[face_start[f]:face_start[f + 1]]``.
    face_vertices : ndarray of int, shape (sum of the faces' sizes,)
        Indices into ``vertices``, from 0 (a version-3 file's are shifted down by one).
    traversable : ndarray of bool, shape (F,)
        Whether each face is free space (every face of a version-2 file is).
    version : int
        The file's format version, 2 or 3.
    source : str
        The file read ("" for a mesh built in memory).
    """

    vertices: FloatArray
    face_start: IntArray
    face_vertices: IntArray
    traversable: BoolArray
    version: int = 3
    source: str = ""
    _cache: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        v = np.array(self.vertices, dtype=np.float64, copy=True).reshape(-1, 2)
        start = np.array(self.face_start, dtype=np.int64, copy=True).reshape(-1)
        fv = np.array(self.face_vertices, dtype=np.int64, copy=True).reshape(-1)
        trav = np.array(self.traversable, dtype=bool, copy=True).reshape(-1)
        where = f"mesh {self.source}" if self.source else "mesh"
        if v.shape[0] == 0:
            raise MapError(f"{where} has no vertices")
        bad = np.flatnonzero(~np.isfinite(v).all(axis=1))
        if bad.size:
            raise MapError(f"{where}: vertex {int(bad[0])} has a non-finite coordinate {v[bad[0]].tolist()}")
        if start.size < 2 or start[0] != 0 or start[-1] != fv.size or np.any(np.diff(start) < 3):
            raise MapError(f"{where}: face_start must rise from 0 to {fv.size} in steps of at least 3 vertices")
        if trav.size != start.size - 1:
            raise MapError(f"{where}: {trav.size} traversable flags for {start.size - 1} faces")
        out = np.flatnonzero((fv < 0) | (fv >= v.shape[0]))
        if out.size:
            face = int(np.searchsorted(start, out[0], side="right") - 1)
            raise MapError(f"{where}: face {face} names vertex {int(fv[out[0]])}, out of range 0..{v.shape[0] - 1}")
        if not trav.any():
            raise MapError(f"{where} has no traversable face: there is no free space")
        for a in (v, start, fv, trav):
            a.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "face_start", start)
        object.__setattr__(self, "face_vertices", fv)
        object.__setattr__(self, "traversable", trav)
        area = self.face_areas()
        flat = np.flatnonzero(area == 0.0)
        if flat.size:
            raise MapError(f"{where}: face {int(flat[0])} has zero area (its vertices are collinear or repeated)")

    # -- geometry ----------------------------------------------------------
    @property
    def n_faces(self) -> int:
        """Number of faces, traversable or not."""
        return int(self.traversable.size)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the vertices: the world's domain."""
        lo, hi = self.vertices.min(axis=0), self.vertices.max(axis=0)
        return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))

    def face(self, f: int) -> FloatArray:
        """Face ``f``'s vertices in the file's order, shape (n, 2)."""
        return self.vertices[self.face_vertices[self.face_start[f]:self.face_start[f + 1]]]

    def face_areas(self) -> FloatArray:
        """Signed area of every face (shoelace; > 0 counter-clockwise), shape (F,)."""
        start, fv = self.face_start, self.face_vertices
        p = self.vertices[fv]
        nxt = np.arange(fv.size) + 1
        nxt[start[1:] - 1] = start[:-1]  # each face's last vertex wraps to its first
        q = p[nxt]
        cross = p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]
        out: FloatArray = 0.5 * np.add.reduceat(cross, start[:-1])
        return out

    def _faces_shapely(self, which: BoolArray) -> Any:
        import shapely

        idx = np.flatnonzero(which)
        sizes = np.diff(self.face_start)[idx]
        take = np.concatenate([np.arange(self.face_start[f], self.face_start[f + 1]) for f in idx])
        coords = self.vertices[self.face_vertices[take]]
        rings = shapely.linearrings(coords, indices=np.repeat(np.arange(idx.size), sizes))
        return shapely.polygons(rings)

    def free_space(self) -> Any:
        """The union of the traversable faces (a shapely geometry; computed once)."""
        if "free" not in self._cache:
            import shapely

            faces = self._faces_shapely(self.traversable)
            total = float(shapely.area(faces).sum())
            # Faces that share whole edges and do not overlap (a mesh) are a coverage: its union is ten
            # times faster; anything else (overlaps, T-junctions) shows in the area or the validity.
            free = shapely.coverage_union_all(faces)
            if not (free.is_valid and abs(free.area - total) <= 1e-9 * total):
                free = shapely.union_all(faces)
                free = free if free.is_valid else shapely.make_valid(free)
            self._cache["free"] = free
        return self._cache["free"]

    def obstacle_geometry(self) -> Any:
        """The domain minus :meth:`free_space`: every point that is not traversable (shapely)."""
        if "blocked" not in self._cache:
            import shapely

            xmin, ymin, xmax, ymax = self.extent
            self._cache["blocked"] = shapely.difference(shapely.box(xmin, ymin, xmax, ymax), self.free_space())
        return self._cache["blocked"]

    def obstacle_polygons(self) -> tuple[Polygon, ...]:
        """:meth:`obstacle_geometry` as scenario obstacles: one polygon (with holes where it encloses
        free space) per connected part of positive area, in a stable order (by lower-left corner)."""
        if "polygons" not in self._cache:
            import shapely

            parts = [g for g in shapely.get_parts(self.obstacle_geometry()) if g.geom_type == "Polygon" and g.area > 0]
            parts.sort(key=lambda g: (g.bounds[1], g.bounds[0], -g.area))
            polys = []
            for g in parts:
                shell = np.asarray(g.exterior.coords, dtype=float)[:-1]
                holes = tuple(tuple(map(tuple, np.asarray(r.coords, dtype=float)[:-1])) for r in g.interiors)
                polys.append(Polygon(tuple(map(tuple, shell)), holes))
            self._cache["polygons"] = tuple(polys)
        out: tuple[Polygon, ...] = self._cache["polygons"]
        return out

    def interior_points(self, n: int = 1) -> FloatArray:
        """``n`` distinct points strictly inside the free space (on the largest traversable face's
        diagonal), shape (n, 2): ends for a scenario that only holds the world."""
        import shapely

        f = int(np.argmax(np.where(self.traversable, np.abs(self.face_areas()), -1.0)))
        poly = shapely.Polygon(self.face(f))
        c = np.asarray(shapely.get_coordinates(poly.centroid))[0]
        corner = self.face(f)[0]
        t = (np.arange(n, dtype=float) + 1.0) / (n + 1.0)
        out: FloatArray = c + t[:, None] * (corner - c) * 0.5  # within the convex face, off its edges
        return out

    def locate(self, points: FloatArray) -> IntArray:
        """A traversable face holding each point (closed faces; the lowest index where several do),
        or -1 off the free space, shape (N,).

        Parameters
        ----------
        points : array_like, shape (N, 2)
        """
        import shapely

        p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if "tree" not in self._cache:
            self._cache["tree"] = (shapely.STRtree(self._faces_shapely(self.traversable)),
                                   np.flatnonzero(self.traversable))
        tree, ids = self._cache["tree"]
        pt_idx, face_idx = tree.query(shapely.points(p), predicate="covered_by")
        out = np.full(p.shape[0], -1, dtype=np.int64)
        order = np.lexsort((ids[face_idx], pt_idx))[::-1]  # the lowest face index is written last
        out[pt_idx[order]] = ids[face_idx[order]]
        return out


# -- reading ---------------------------------------------------------------
def _numbers(words: list[str], where: str) -> FloatArray:
    """The words after the header as numbers (one sentence naming the first that is not)."""
    try:
        return np.array(words, dtype=np.float64)
    except ValueError:
        pass
    for k, w in enumerate(words):
        try:
            float(w)
        except ValueError:
            raise MapError(f"{where}: word {k + 5} ({w[:40]!r}) is not a number") from None
    raise AssertionError("unreachable")  # pragma: no cover


def _ranges(first: IntArray, length: IntArray) -> IntArray:
    """The indices first[k] .. first[k] + length[k] - 1 of every k, concatenated."""
    total = int(length.sum())
    offset = np.repeat(first - np.cumsum(length) + length, length)
    out: IntArray = np.arange(total, dtype=np.int64) + offset
    return out


def _walk(vals: list[float], version: int, n_v: int, n_f: int, where: str) -> tuple[IntArray, IntArray, int]:
    """Where each vertex record and each face record starts in ``vals``, and where the faces end.

    The records' lengths follow from their counts, so this one pass is sequential (plain Python
    over floats: ~50 ns a record); everything else is checked on whole arrays afterwards."""
    size = len(vals)
    vpos = np.empty(n_v, dtype=np.int64)
    fpos = np.empty(n_f, dtype=np.int64)
    base = 0 if version == 2 else 1
    pos = 0
    if version == 2:
        for i in range(n_v):
            if pos + 3 > size:
                raise MapError(f"{where} ends early, in vertex {i} of the {n_v} that line 3 declares")
            n = vals[pos + 2]
            if not (n.is_integer() and n >= 0):
                raise MapError(f"{where}: vertex {i}'s count of neighbouring faces must be a whole number >= 0, "
                               f"got {n:g}")
            vpos[i] = pos
            pos += 3 + int(n)
    else:
        vpos[:] = np.arange(n_v, dtype=np.int64) * 2
        pos = 2 * n_v
    skip = 0 if version == 2 else 1  # a version-3 face starts with its traversable flag
    for f in range(n_f):
        if pos + 1 + skip > size:
            raise MapError(f"{where} ends early, in face {f + base} of the {n_f} that line 3 declares")
        n = vals[pos + skip]
        if not (n.is_integer() and n >= 3):
            raise MapError(f"{where}: face {f + base} has {n:g} vertices; a face needs a whole number >= 3")
        fpos[f] = pos
        pos += skip + 1 + 2 * int(n)
    if pos > size:
        raise MapError(f"{where} ends early, in face {n_f - 1 + base} of the {n_f} that line 3 declares")
    if pos < size:
        raise MapError(f"{where} has {size - pos} numbers after its {n_v} vertices and {n_f} faces: "
                       "the counts in line 3 do not match the file")
    return vpos, fpos, pos


def _check_indices(values: FloatArray, owner: IntArray, lo: int, hi: int, what: str, where: str) -> None:
    """Every value a whole number in lo..hi, else one sentence naming the first record (``what``
    formats its index) and the value."""
    bad = np.flatnonzero(~((values == np.floor(values)) & (values >= lo) & (values <= hi)))
    if bad.size:
        v = float(values[bad[0]])
        kind = "out of range" if v == math.floor(v) else "not a whole number"
        raise MapError(f"{where}: {what.format(int(owner[bad[0]]))} {v:g}, {kind} {lo}..{hi}")


def read_mesh(text: str, *, source: str = "") -> NavMesh:
    """Parse the text of a ``.mesh`` file, version 2 or 3 (see the module).

    Raises
    ------
    MapError
        One sentence naming what is wrong.
    """
    where = f"mesh {source}" if source else "mesh"
    if "//" in text:
        text = _COMMENT.sub(" ", text)
    words = text.split()
    if not words or words[0] != "mesh":
        got = repr(words[0][:40]) if words else "an empty file"
        raise MapError(f"{where} is not a navigation mesh: its first word must be 'mesh', got {got}")
    if len(words) < 4:
        raise MapError(f"{where} ends in its header: 'mesh', the version and the counts V F are needed")
    if words[1] not in ("2", "3"):
        raise MapError(f"{where} has version {words[1][:20]!r}: only versions 2 and 3 are read")
    version = int(words[1])
    try:
        n_v, n_f = int(words[2]), int(words[3])
    except ValueError:
        raise MapError(f"{where}: the counts of vertices and faces must be whole numbers, got "
                       f"{words[2][:20]!r} {words[3][:20]!r}") from None
    if not (1 <= n_v <= MAX_COUNT and 1 <= n_f <= MAX_COUNT):
        raise MapError(f"{where} declares {n_v} vertices and {n_f} faces: each must be in 1..{MAX_COUNT}")
    arr = _numbers(words[4:], where)
    vpos, fpos, _ = _walk(arr.tolist(), version, n_v, n_f, where)
    base = 0 if version == 2 else 1
    xy = np.column_stack([arr[vpos], arr[vpos + 1]])
    bad_v = np.flatnonzero(~np.isfinite(xy).all(axis=1))
    if bad_v.size:
        i = int(bad_v[0])
        raise MapError(f"{where}: vertex {i + base} has a non-finite coordinate {xy[i].tolist()}")
    if version == 2:
        n_around = arr[vpos + 2].astype(np.int64)
        owner = np.repeat(np.arange(n_v), n_around)
        _check_indices(arr[_ranges(vpos + 3, n_around)], owner, -1, n_f - 1, "vertex {} names face", where)
        trav = np.ones(n_f, dtype=bool)
        sizes = arr[fpos].astype(np.int64)
        first = fpos + 1
    else:
        flag = arr[fpos]
        bad = np.flatnonzero((flag != 0) & (flag != 1))
        if bad.size:
            raise MapError(f"{where}: face {int(bad[0]) + 1}'s traversable flag must be 0 or 1, got {flag[bad[0]]:g}")
        trav = flag == 1
        sizes = arr[fpos + 1].astype(np.int64)
        first = fpos + 2
    owner = np.repeat(np.arange(n_f) + base, sizes)
    fv = arr[_ranges(first, sizes)]
    _check_indices(fv, owner, base, n_v - 1 + base, "face {} names vertex", where)
    lo, hi = (-1, n_f - 1) if version == 2 else (-n_f, n_f)
    _check_indices(arr[_ranges(first + sizes, sizes)], owner, lo, hi, "face {} names neighbour", where)
    start = np.zeros(n_f + 1, dtype=np.int64)
    np.cumsum(sizes, out=start[1:])
    return NavMesh(xy, start, fv.astype(np.int64) - base, trav, version=version, source=source)


def load_mesh(path: str | os.PathLike[str]) -> NavMesh:
    """Read a ``.mesh`` file (version 2 or 3; see the module).

    Raises
    ------
    MapError
        The file cannot be read, or is malformed (one sentence).
    """
    return read_mesh(read_text(path, "mesh file", MapError), source=os.fspath(path))


# -- scenarios ---------------------------------------------------------------
def check_on_mesh(mesh: NavMesh, label: str, point: Sequence[float]) -> tuple[float, float]:
    """``point`` as (x, y) if it lies strictly inside the mesh's free space, else
    :class:`~splinepath.errors.StartInCollision` / :class:`~splinepath.errors.GoalInCollision`
    (``label`` "start" or "goal") naming why."""
    import shapely

    err = StartInCollision if label == "start" else GoalInCollision
    pt = np.asarray(point, dtype=np.float64).reshape(-1)
    if pt.shape != (2,) or not np.all(np.isfinite(pt)):
        raise err(f"{label} must be two finite numbers x y, got {list(point)!r}")
    p = shapely.Point(pt)
    free = mesh.free_space()
    if not shapely.covers(free, p):
        raise err(f"{label} {pt.tolist()} lies off the mesh's traversable faces")
    if shapely.intersects(free.boundary, p):
        raise err(f"{label} {pt.tolist()} lies on the edge of the traversable faces (an obstacle's border); "
                  "move it strictly inside")
    return (float(pt[0]), float(pt[1]))


def scenario_from_mesh(
    mesh: NavMesh,
    start: Sequence[float],
    goal: Sequence[float],
    *,
    name: str | None = None,
    robot: Mapping[str, Any] | None = None,
) -> Scenario:
    """A scenario on the mesh: the domain its bounding box, the obstacles :meth:`NavMesh.obstacle_polygons`.

    Raises
    ------
    StartInCollision, GoalInCollision
        The point is off the traversable faces or on their edge.
    """
    a = check_on_mesh(mesh, "start", start)
    b = check_on_mesh(mesh, "goal", goal)
    stem = os.path.splitext(os.path.basename(mesh.source))[0] or "mesh"
    faces = f"{mesh.n_faces} faces, {int(mesh.traversable.sum())} traversable"
    return Scenario(
        mesh.extent, a, b, mesh.obstacle_polygons(), name=name or stem,
        description=f"navigation mesh {mesh.source or '(in memory)'} (version {mesh.version}, "
                    f"{mesh.vertices.shape[0]} vertices, {faces})",
        robot=robot,
    )


__all__ = ["MESH_VERSIONS", "NavMesh", "check_on_mesh", "load_mesh", "read_mesh", "scenario_from_mesh"]
