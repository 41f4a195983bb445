"""The exact search's answer (:class:`TangentPath`), kept per checker, and when an answer still holds after the world
changed: a robot's planner is asked the same query again and again while its map changes.

A kept answer of a query (start, goal) is given again, unsearched, when it is provably the
answer a search of the world as it now is would give:

* **no change since**: the same world, the same answer;
* **obstacles only added** (:attr:`~splinepath.world.collision.WorldChange.added`): distances
  only grow, so a shortest path that is still valid is still shortest. It is still valid when
  every one of its pieces keeps more than the clearance plus the search's resolution step from
  every added obstacle's bounding box (the obstacle lies inside its box; an arc lies within its
  circle, so its distance is at least its centre's less its radius); under the square clearance
  model, keeps off the box grown by as much along both axes (a rectangle grows into a
  rectangle, whose corners lie farther than that from the box). A proven "no path" stays
  proven (adding closes no gap open);
* **an obstacle added since, removed again** (a costmap's passing shadow): nothing of the
  answer's world is freed, the rest is as above. A query keeps the answers of the last few
  worlds it was asked in (:data:`KEPT_PER_QUERY`), so an obstacle that comes and goes, across
  the path, brings the answer of the world without it back;
* **obstacles removed or moved**: a path shorter than the kept one must pass where the removed
  obstacles were, within the clearance (plus the step) of their boxes; any path through a point
  ``p`` there is at least ``|start - p| + |p - goal|`` long, at least the start's distance to the
  grown box plus the goal's. When that exceeds the kept length for every such box, and the kept
  path keeps off the added ones as above, it is still shortest. Otherwise the query is searched
  again.

The kept answers (a few per checker, :data:`KEPT_ANSWERS`) are small: a path's pieces.
"""

from __future__ import annotations

import dataclasses
import weakref
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from ...curves.arcs import Arc, Segment
from ...world.collision import CHANGE_HOOKS, ChangesSince, CollisionChecker, WorldChange
from ..base import PlannerStatus
from ..._types import FloatArray

@dataclass(frozen=True)
class TangentPath:
    """The outcome of :func:`tangent_search`.

    Attributes
    ----------
    status : PlannerStatus
        ``FOUND``; ``NO_PATH`` (proven); ``BUDGET_EXHAUSTED`` (past ``max_expansions``).
    length : float, metres
        Exact length of the shortest path (inf when none exists).
    points : ndarray, shape (P, 2)
        Start, the tangent points (arcs between them sampled exactly on the
        circles, at most 11.25 degrees apart), goal.
    pieces : tuple
        The path as alternating :class:`Arc` (possibly of zero length) and
        segments ``((x0, y0), (x1, y1))``, start to goal.
    witness : tuple of int
        When ``status`` is NO_PATH: the obstacles (scenario indices; -1 the
        border) that seal the side proven closed.
    sealed : str
        ``"goal"`` or ``"start"``: which end lies in the closed pocket.
    proof : str
        When ``status`` is NO_PATH: ``"components"`` (a component of the grown obstacles
        separates the ends, decided before any search) or ``"search"`` (a side's graph exhausted).
    expansions, checks : int
        States expanded, and candidate segments checked.
    n_circles : int
        Circles of the graph.
    time_s : float
    """

    status: PlannerStatus
    length: float
    points: FloatArray
    pieces: tuple[Arc | Segment, ...]
    witness: tuple[int, ...] = ()
    sealed: str = ""
    proof: str = ""
    expansions: int = 0
    checks: int = 0
    n_circles: int = 0
    time_s: float = field(default=0.0, compare=False)

    @property
    def found(self) -> bool:
        return self.status is PlannerStatus.FOUND


#: the queries whose answers each checker keeps (the most recent), and the answers kept per query
#: (for the worlds it was asked in: an obstacle that comes and goes brings an earlier one back)
KEPT_ANSWERS, KEPT_PER_QUERY = 8, 4


@dataclass
class _Kept:
    """An answer and what changed since it was found."""

    path: TangentPath
    since: ChangesSince = field(default_factory=ChangesSince)


_ANSWERS: weakref.WeakKeyDictionary[CollisionChecker, OrderedDict[tuple[float, ...], list[_Kept]]] = (
    weakref.WeakKeyDictionary()
)


def forget(checker: CollisionChecker) -> None:
    """Drop ``checker``'s kept answers: its next queries are searched (to time the search itself)."""
    _ANSWERS.pop(checker, None)


def _key(start: FloatArray, goal: FloatArray, max_expansions: int) -> tuple[float, ...]:
    return (float(start[0]), float(start[1]), float(goal[0]), float(goal[1]), float(max_expansions))


def remember(checker: CollisionChecker, start: FloatArray, goal: FloatArray, max_expansions: int,
             path: TangentPath) -> None:
    """Keep ``path``, the search's answer (FOUND or NO_PATH; others are not kept)."""
    if path.status not in (PlannerStatus.FOUND, PlannerStatus.NO_PATH):
        return
    kept = _ANSWERS.setdefault(checker, OrderedDict())
    key = _key(start, goal, max_expansions)
    answers = kept.setdefault(key, [])
    answers.append(_Kept(path))
    del answers[:-KEPT_PER_QUERY]
    kept.move_to_end(key)
    while len(kept) > KEPT_ANSWERS:
        kept.popitem(last=False)


def recall(checker: CollisionChecker, start: FloatArray, goal: FloatArray, max_expansions: int,
           eps: float) -> TangentPath | None:
    """The kept answer of this query when it provably still holds (see the module's notes), with
    no expansion and no check counted; None when the query must be searched."""
    kept = _ANSWERS.get(checker)
    answers = kept.get(_key(start, goal, max_expansions)) if kept else None
    for entry in reversed(answers or []):  # the most recent first
        if _holds(entry, checker, start, goal, eps):
            return dataclasses.replace(entry.path, expansions=0, checks=0, time_s=0.0)
    return None


def _holds(entry: _Kept, checker: CollisionChecker, start: FloatArray, goal: FloatArray, eps: float) -> bool:
    """Does ``entry``'s answer provably still hold (see the module's notes)?"""
    path = entry.path
    reach = checker.clearance + eps
    added, removed = entry.since.added_boxes(), entry.since.removed_boxes()
    if path.status is PlannerStatus.NO_PATH:
        return not removed.shape[0]
    if added.shape[0] and not _keeps_off(path.pieces, added, reach, checker.clearance_shape == "square"):
        return False
    return not removed.shape[0] or _longer_through(start, goal, removed, reach, path.length)


def _keeps_off(pieces: tuple[Arc | Segment, ...], boxes: FloatArray, reach: float, square: bool = False) -> bool:
    """Does every piece keep more than ``reach`` from every box? With ``square`` (the square
    clearance model, whose rectangles grow into rectangles: a point ``reach`` from a box's corner
    by the Euclidean distance may lie inside it grown), every piece keeps off each box grown by
    ``reach`` along both axes, which holds the box grown under either model."""
    if square:
        boxes, reach = boxes + np.array([-reach, -reach, reach, reach]), 0.0
    seg_a: list[tuple[float, float]] = []
    seg_b: list[tuple[float, float]] = []
    centres: list[tuple[float, float]] = []
    radii: list[float] = []
    for piece in pieces:
        if isinstance(piece, Arc):
            if piece.length > 0.0:
                centres.append(piece.center)
                radii.append(piece.radius)
        else:
            seg_a.append(piece[0])
            seg_b.append(piece[1])
    if centres:
        d = _point_box_distance(np.asarray(centres, dtype=float), boxes) - np.asarray(radii)[:, None]
        if not (d > reach).all():
            return False
    if seg_a:
        d = _segment_box_distance(np.asarray(seg_a, dtype=float), np.asarray(seg_b, dtype=float), boxes)
        if not (d > reach).all():
            return False
    return True


def _longer_through(start: FloatArray, goal: FloatArray, boxes: FloatArray, reach: float, length: float) -> bool:
    """Is every path through the boxes grown by ``reach`` longer than ``length`` (by the start's
    and the goal's distances to each grown box)?"""
    grown = boxes + np.array([-reach, -reach, reach, reach])
    ends = np.asarray([start, goal], dtype=float)
    d = _point_box_distance(ends, grown)  # (2, K)
    return bool((d[0] + d[1] > length * (1.0 + 1e-12)).all())


def _point_box_distance(points: FloatArray, boxes: FloatArray) -> FloatArray:
    """Euclidean distance from each point to each closed box, shape (N, K)."""
    px, py = points[:, 0:1], points[:, 1:2]
    dx = np.maximum(np.maximum(boxes[None, :, 0] - px, px - boxes[None, :, 2]), 0.0)
    dy = np.maximum(np.maximum(boxes[None, :, 1] - py, py - boxes[None, :, 3]), 0.0)
    out: FloatArray = np.hypot(dx, dy)
    return out


def _segment_box_distance(a: FloatArray, b: FloatArray, boxes: FloatArray) -> FloatArray:
    """Euclidean distance from each segment ``a b`` to each closed box, shape (N, K): 0 when they
    meet (Liang-Barsky clipping), else the least of the ends' distances to the box and the box's
    corners' distances to the segment."""
    n, k = a.shape[0], boxes.shape[0]
    t0, t1 = np.zeros((n, k)), np.ones((n, k))
    meets = np.ones((n, k), dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis in (0, 1):
            p = (b[:, axis] - a[:, axis])[:, None]
            lo = (boxes[None, :, axis] - a[:, axis, None]) / p
            hi = (boxes[None, :, axis + 2] - a[:, axis, None]) / p
            flat = p == 0.0
            inside = (a[:, axis, None] >= boxes[None, :, axis]) & (a[:, axis, None] <= boxes[None, :, axis + 2])
            meets &= ~flat | inside
            t0 = np.where(flat, t0, np.maximum(t0, np.minimum(lo, hi)))
            t1 = np.where(flat, t1, np.minimum(t1, np.maximum(lo, hi)))
    meets &= t0 <= t1
    d = np.minimum(_point_box_distance(a, boxes), _point_box_distance(b, boxes))
    ab = b - a
    den = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    for cx, cy in ((0, 1), (0, 3), (2, 1), (2, 3)):
        corner = boxes[:, [cx, cy]]  # (K, 2)
        t = np.clip(((corner[None, :, 0] - a[:, 0:1]) * ab[:, 0:1] + (corner[None, :, 1] - a[:, 1:2]) * ab[:, 1:2])
                    / den[:, None], 0.0, 1.0)
        qx, qy = a[:, 0:1] + t * ab[:, 0:1], a[:, 1:2] + t * ab[:, 1:2]
        d = np.minimum(d, np.hypot(corner[None, :, 0] - qx, corner[None, :, 1] - qy))
    out: FloatArray = np.where(meets, 0.0, d)
    return out


def _world_changed(checker: CollisionChecker, change: WorldChange) -> None:
    """Every kept answer of the checker notes the change (:class:`ChangesSince`)."""
    for answers in (_ANSWERS.get(checker) or {}).values():
        for entry in answers:
            entry.since.fold(change)


CHANGE_HOOKS.append(_world_changed)
