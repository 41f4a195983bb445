"""The collision checker: the only door planners, smoothing and verification have to the world.

A planner asks :class:`CollisionChecker` whether points and segments are
valid, in batches, how much clearance they have, the signed distance and its
gradient, and where a shortest path may bend; it never reads the obstacle
list, nor asks which kinds of shape it holds (as OMPL's
``StateValidityChecker``, python-fcl's ``distance``). Shapes lower
themselves into primitive families (:mod:`splinepath.geometry`); one grid
over all primitives answers every query near its point.

A :class:`PreparedWorld` lowers a scenario's obstacles once and hands out
checkers for any clearance, so many start/goal queries on one world (a robot
replanning, a benchmark) reuse its geometry.
"""

from __future__ import annotations

import dataclasses
import math
import weakref
from collections import OrderedDict
from collections.abc import Callable, Iterable, Mapping
from typing import Any, NamedTuple

import numpy as np

from ..errors import ScenarioError
from ..geometry import queries
from ..geometry.queries import point_valid, segment_free, scratch_for
from ..geometry.inside import piece_points, polygons_hold_points
from ..geometry.regions import Regions, Separation
from ..geometry.world import (
    Circles,
    ConvexPieces,
    World,
    WorldBuilder,
    bend_points,
    convex_pieces,
    corners,
    tangent_circles,
)
from .burial import BURIED_STEP as BURIED_STEP
from .burial import buried
from .changes import ChangesSince, WorldChange, shape_key
from .scenario import CLEARANCE_SHAPES, DEFAULT_CLEARANCE_SHAPE, Scenario, remember_checked
from .shapes import Shape, as_obstacle
from .._types import BoolArray, FloatArray, IntArray


__all__ = [
    "ChangesSince", "Circles", "CollisionChecker", "ConvexPieces", "PreparedWorld", "Proximity", "Separation",
    "WorldChange", "point_valid", "prepare", "scratch_for", "segment_free",
]


class Proximity(NamedTuple):
    """Pairs (point, obstacle) closer than a reach: :meth:`CollisionChecker.proximity`.

    Attributes
    ----------
    point : ndarray of int, shape (K,)
        Index of the query point.
    obstacle : ndarray of int, shape (K,)
        Obstacle index in the scenario, or -1 for a side of the domain's border.
    distance : ndarray, shape (K,), metres
        Signed distance (negative inside the obstacle; to a border side, the
        distance inside the domain).
    gradient : ndarray, shape (K, 2)
        Unit gradient of the signed distance in the point.
    """

    point: IntArray
    obstacle: IntArray
    distance: FloatArray
    gradient: FloatArray


def _as_points(points: Any) -> FloatArray:
    return np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)


#: how many removed shapes a prepared world remembers, to give one added again its old id
KEPT_DEPARTED = 4096


#: what a cache keyed by a checker does when its world changes: called with the checker (already
#: showing the new world) and the change; planners register theirs (the world layer imports none)
ChangeHook = Callable[["CollisionChecker", WorldChange], None]
CHANGE_HOOKS: list[ChangeHook] = []


#: the checkers (one per clearance and model) a prepared world keeps, the most recent: a plan uses
#: three (its clearance, the exact planner's strict one a hair above it, the distances' at 0), a
#: plan with a preferred clearance two more (the same two at that clearance)
KEPT_CHECKERS = 6


class PreparedWorld:
    """A scenario's obstacles lowered once into primitives; checkers for any clearance from it.

    Memory: the lowered obstacles (about 100 bytes per rectangle or disc, and per polygon edge)
    and, for each of the last :data:`KEPT_CHECKERS` clearances asked for, what its queries share:
    the tangent circles (about 100 bytes each), the components (shapely geometry, about the grown
    obstacles' outlines) and the exact planner's lattices, at most ``2^20`` cells each: one byte
    per cell for the blocked cells, eight per lattice point for the moves' masks, the ray field
    and each of the last 4 goals' distance bounds (``KEPT_GOALS``): at most about 60 MB per
    clearance on a large map, 360 MB in all, whatever the number of queries.

    The world remembers what its queries share (each checker's tangent circles, components and the
    planners' caches keyed by the checker) and can change: :meth:`update` adds, removes or replaces
    obstacles, which keep their ids (their order in :attr:`scenario` ``.obstacles`` is the ids'
    order; :meth:`ids` maps positions to ids).

    Parameters
    ----------
    scenario : Scenario
        Its domain and obstacles; start and goal do not matter here. The obstacles get the ids
        ``0 .. n - 1``.
    """

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self._ids: list[int] = list(range(len(scenario.obstacles)))
        self._next_id = len(self._ids)
        #: the shapes removed lately (their key -> id, the last :data:`KEPT_DEPARTED`): one added
        #: again exactly as it was gets its id back (a costmap's cell that flickers)
        self._departed: OrderedDict[Any, int] = OrderedDict()
        self._builder = self._lower(scenario.obstacles)
        self._checkers: OrderedDict[tuple[float, str], CollisionChecker] = OrderedDict()
        #: every checker of this world still alive (kept or not, made here or by CollisionChecker):
        #: each sees an update, so that one held past its eviction never answers of the old world
        self._alive: weakref.WeakSet[CollisionChecker] = weakref.WeakSet()
        #: set by :func:`splinepath.plan` once the obstacles passed its precision check in this domain
        self.precision_checked = False
        #: changes so far (:meth:`update` adds one each time)
        self.version = 0

    @staticmethod
    def _lower(obstacles: tuple[Shape, ...]) -> WorldBuilder:
        builder = WorldBuilder()
        for i, ob in enumerate(obstacles):
            ob.lower(builder, i)
        return builder

    def checker(self, clearance: float = 0.0, shape: str = DEFAULT_CLEARANCE_SHAPE) -> CollisionChecker:
        """The checker keeping ``clearance`` of the given model (cached: the last
        :data:`KEPT_CHECKERS` asked for are kept, with what they remember)."""
        key = (float(clearance), shape)
        if key not in self._checkers:
            self._checkers[key] = CollisionChecker(self, clearance=clearance, clearance_shape=shape)
        self._checkers.move_to_end(key)
        while len(self._checkers) > KEPT_CHECKERS:
            self._checkers.popitem(last=False)  # its caches go with it (they are keyed by it, weakly)
        return self._checkers[key]

    def checkers(self) -> list[CollisionChecker]:
        """Every live checker of this world (those it keeps, and those still held elsewhere)."""
        return list(self._alive)

    @property
    def ids(self) -> tuple[int, ...]:
        """The id of each obstacle of :attr:`scenario`, in order."""
        return tuple(self._ids)

    def obstacle(self, obstacle_id: int) -> Shape:
        """The obstacle of id ``obstacle_id`` (ScenarioError when there is none)."""
        try:
            return self.scenario.obstacles[self._ids.index(int(obstacle_id))]
        except ValueError:
            raise ScenarioError(f"the world has no obstacle of id {obstacle_id!r}") from None

    def update(
        self, add: Iterable[Any] = (), remove: Iterable[int] = (), replace: Mapping[int, Any] | None = None,
    ) -> list[int]:
        """Change the obstacles: remove those of ids ``remove``, put ``replace[id]`` in place of the
        obstacle ``id`` (a move), add ``add`` (shapes or their mappings). Returns the new obstacles' ids:
        a shape added exactly as one removed earlier (equal, one of the last :data:`KEPT_DEPARTED`
        removed) gets that one's id back, and what was kept of the world it was in holds again there.

        The checkers made so far (kept or not, while alive) stay valid and see the new world; what they and the planners keep is
        dropped or patched where the change touches it (the boxes of the obstacles removed and
        added). An id that is not the world's, or given twice, is a ScenarioError and changes nothing.
        """
        gone = [int(i) for i in remove]
        moved = {int(k): v for k, v in (replace or {}).items()}
        known = set(self._ids)
        for i in gone + list(moved):
            if i not in known:
                raise ScenarioError(f"the world has no obstacle of id {i!r}")
        if len(set(gone)) < len(gone) or set(gone) & set(moved):
            raise ScenarioError("an obstacle id is given twice (remove, replace)")
        gone_set = set(gone)
        new_shapes = [as_obstacle(o, len(self._ids) + k) for k, o in enumerate(add)]
        returning: dict[int, int] = {}  # position in new_shapes -> the id it had
        for k, ob in enumerate(new_shapes):
            back = self._departed.get(shape_key(ob))
            if back is not None and back not in known and back not in returning.values():
                returning[k] = back
        moved_shapes = {i: as_obstacle(o, i) for i, o in moved.items()}
        changed = [self.obstacle(i).bounds for i in gone + list(moved)]
        changed += [ob.bounds for ob in list(moved_shapes.values()) + new_shapes]
        obstacles: list[Shape] = []
        ids: list[int] = []
        departing: list[tuple[int, Shape]] = []
        for i, ob in zip(self._ids, self.scenario.obstacles):
            if i in gone_set:
                departing.append((i, ob))
                continue
            obstacles.append(moved_shapes.get(i, ob))
            ids.append(i)
        new_ids: list[int] = []
        next_id = self._next_id
        for k in range(len(new_shapes)):
            if k in returning:
                new_ids.append(returning[k])
            else:
                new_ids.append(next_id)
                next_id += 1
        obstacles += new_shapes
        ids += new_ids
        keep = np.array([i not in gone_set for i in self._ids], dtype=bool)
        bounds = np.vstack([self.scenario.obstacle_bounds()[keep],
                            np.array([ob.bounds for ob in new_shapes], dtype=float).reshape(-1, 4)])
        for k, i in enumerate(ids[: int(keep.sum())]):  # the moved ones' new boxes
            if i in moved_shapes:
                bounds[k] = moved_shapes[i].bounds
        # the old obstacles' primitives renumbered, the moved and added ones lowered: as a fresh
        # lowering of every obstacle would give, without lowering the 10 000 cells of a map again
        new_index = np.full(len(self._ids), -1, dtype=np.int64)
        lowered: list[tuple[int, Shape]] = []
        position = 0
        for k, i in enumerate(self._ids):
            if i in gone_set:
                continue
            if i in moved_shapes:
                lowered.append((position, moved_shapes[i]))
            else:
                new_index[k] = position
            position += 1
        lowered += [(position + k, ob) for k, ob in enumerate(new_shapes)]
        builder = self._builder.renumbered(new_index, lowered)
        new_tuple = tuple(obstacles)
        remember_checked(new_tuple, bounds)  # every shape checked: the new scenario need not again
        self.scenario = dataclasses.replace(self.scenario, obstacles=new_tuple)  # (may refuse: nothing changed)
        self._next_id = next_id
        for k in returning:
            del self._departed[shape_key(new_shapes[k])]
        for i, ob in departing:
            key = shape_key(ob)
            self._departed[key] = i
            self._departed.move_to_end(key)
        while len(self._departed) > KEPT_DEPARTED:
            self._departed.popitem(last=False)
        self._builder = builder
        self._ids = ids
        self.precision_checked = False
        self.version += 1
        added = np.array([ob.bounds for ob in list(moved_shapes.values()) + new_shapes], dtype=float).reshape(-1, 4)
        change = WorldChange(np.asarray(changed, dtype=float).reshape(-1, 4), freed=bool(gone or moved), added=added,
                             removed_ids=tuple(gone + list(moved)), added_ids=tuple(list(moved_shapes) + new_ids),
                             restored_ids=tuple(returning.values()))
        checkers = list(self._alive)
        for checker in checkers:  # every checker sees the new world before any cache is patched
            checker._see_new_world(change)
        for checker in checkers:
            for hook in CHANGE_HOOKS:
                hook(checker, change)
        return new_ids

    def sync(self, obstacles: Iterable[Any]) -> tuple[list[int], list[int]]:
        """Make the world's obstacles ``obstacles`` (shapes or their mappings), changing only what
        differs: those not among them are removed, the new ones added (e.g. the merged cells of a
        new costmap: ``world.sync(new_map.obstacles())``). Returns the ids added and removed."""
        wanted = [as_obstacle(o, k) for k, o in enumerate(obstacles)]

        have: dict[Any, list[int]] = {}
        for i, ob in zip(self._ids, self.scenario.obstacles):
            have.setdefault(shape_key(ob), []).append(i)
        add: list[Shape] = []
        for ob in wanted:
            ids = have.get(shape_key(ob))
            if ids:
                ids.pop()
            else:
                add.append(ob)
        gone = sorted(i for ids in have.values() for i in ids)
        if not add and not gone:
            return [], []
        return self.update(add=add, remove=gone), gone

    def _world(self, clearance: float, shape: str) -> World:
        return self._builder.build(
            self.scenario.domain,
            len(self.scenario.obstacles),
            clearance=clearance,
            box_pad=clearance if shape == "square" else 0.0,
        )


def _take(c: Circles, keep: BoolArray) -> Circles:
    return Circles(c.center[keep], c.radius[keep], c.a0[keep], c.sweep[keep], c.owner[keep])


def prepare(scenario: Scenario) -> PreparedWorld:
    """Lower ``scenario``'s obstacles once, for many queries (see :class:`PreparedWorld`)."""
    return PreparedWorld(scenario)


#: :meth:`CollisionChecker.blocked_cells` decides blocks of this many cells a side at once where it
#: can, then the rest at the next, down to single cells
BLOCKED_LEVELS = (16, 4, 1)


def _polygon_edges(polygons: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Polygons (K, m, 2) as a contiguous array and their K * m edges' ends ``a``, ``b`` (each
    (K * m, 2), polygon by polygon)."""
    polys = np.ascontiguousarray(polygons, dtype=np.float64)
    return polys, polys.reshape(-1, 2), np.roll(polys, -1, axis=1).reshape(-1, 2)


class CollisionChecker:
    """Batched validity, clearance and signed-distance queries for one world and clearance.

    A point is valid when it lies in the closed domain shrunk by
    ``clearance`` and farther than ``clearance`` from every closed obstacle
    (with ``clearance = 0``: outside every closed obstacle). Every answer is
    exact up to floating-point rounding.

    Parameters
    ----------
    world : Scenario or PreparedWorld
    clearance : float, metres
        Robot radius or safety margin; 0 (a point robot) as in the paper.
    clearance_shape : {"disc", "square"}
        ``"disc"`` (default): the Euclidean distance ``clearance`` from every
        obstacle and the border (a disc robot). ``"square"``: rectangles grown
        by ``clearance`` into larger rectangles (square corners), the
        Euclidean distance from circles and polygons.
    """

    def __init__(
        self,
        world: Scenario | PreparedWorld,
        *,
        clearance: float = 0.0,
        clearance_shape: str = DEFAULT_CLEARANCE_SHAPE,
    ) -> None:
        number = isinstance(clearance, (int, float, np.integer, np.floating)) and not isinstance(clearance, bool)
        if not number or not math.isfinite(float(clearance)) or clearance < 0.0:
            raise ScenarioError(f"clearance must be a finite number >= 0, got {clearance!r}")
        if clearance_shape not in CLEARANCE_SHAPES:
            raise ScenarioError(
                f"unknown clearance shape {clearance_shape!r}; choose one of {', '.join(CLEARANCE_SHAPES)}"
            )
        prepared = world if isinstance(world, PreparedWorld) else PreparedWorld(world)
        self.prepared = prepared
        self.scenario = prepared.scenario
        self.clearance = float(clearance)
        self.clearance_shape = clearance_shape
        self.domain = self.scenario.domain
        self.diagonal = self.scenario.diagonal
        xmin, ymin, xmax, ymax = self.domain
        if not (xmax - xmin > 2 * self.clearance and ymax - ymin > 2 * self.clearance):
            raise ScenarioError(f"clearance {self.clearance} leaves no room in the domain {list(self.domain)}")
        self._built: World | None = prepared._world(self.clearance, clearance_shape)
        self._circles: Circles | None = None
        #: the raw circles, which are covered, and the ids of their owners (for an update to reuse)
        self._circle_flags: tuple[Circles, BoolArray, IntArray] | None = None
        #: after an update: the old raw circles, their covered flags, their owners' ids, the changed boxes
        self._circle_reuse: tuple[Circles, BoolArray, IntArray, FloatArray] | None = None
        self._regions: dict[float, Regions] = {}
        #: a point of every obstacle primitive and their KD-tree (:meth:`polygons_clearance`)
        self._piece_tree: tuple[FloatArray, Any] | None = None
        prepared._alive.add(self)  # (last: only a checker made whole sees updates)

    @property
    def _world(self) -> World:
        """The lowered world at this checker's clearance (built when first asked after a change)."""
        if self._built is None:
            self._built = self.prepared._world(self.clearance, self.clearance_shape)
        return self._built

    def _see_new_world(self, change: WorldChange) -> None:
        """The prepared world's obstacles changed: see the new world, drop the components, keep the
        circles' covered flags to reuse those the change cannot reach; the planners' caches are
        patched by their :data:`CHANGE_HOOKS`."""
        self.scenario = self.prepared.scenario
        self._built = None  # built again when next asked (most of a world's checkers are not, soon)
        if self._circle_flags is not None:  # the circles of the world before this change
            raw, covered, owner_ids = self._circle_flags
            self._circle_reuse = (raw, covered, owner_ids, change.boxes)
        elif self._circle_reuse is not None:  # those of an earlier world: this change adds its boxes
            raw, covered, owner_ids, boxes = self._circle_reuse
            self._circle_reuse = (raw, covered, owner_ids, np.vstack([boxes, change.boxes]))
        self._circles = None
        self._circle_flags = None
        self._regions = {}
        self._piece_tree = None

    @property
    def n_obstacles(self) -> int:
        return self._world.n_obstacles

    def with_clearance(self, clearance: float, shape: str | None = None) -> CollisionChecker:
        """The checker of the same world for another clearance (shares the lowered obstacles)."""
        return self.prepared.checker(clearance, self.clearance_shape if shape is None else shape)

    def euclidean(self) -> CollisionChecker:
        """The same world with no clearance: distances to the real obstacles."""
        return self.prepared.checker(0.0, DEFAULT_CLEARANCE_SHAPE)

    def compiled(self) -> World:
        """The world for compiled planners: pass it, unread, to :func:`segment_free`, :func:`point_valid` (and
        :func:`scratch_for`), this module's compiled query — a planner sees the checker's
        answers, never obstacles."""
        return self._world

    # -- validity ---------------------------------------------------------
    def points_valid(self, points: FloatArray) -> BoolArray:
        """Is each point valid? ``points`` shape (N, 2) -> bool (N,)."""
        out: BoolArray = queries.points_valid(_as_points(points), self._world)
        return out

    def segments_valid(self, a: FloatArray, b: FloatArray) -> BoolArray:
        """Is every point of each segment ``a[i] b[i]`` valid? Exact, shape (N,)."""
        out: BoolArray = queries.segments_valid(_as_points(a), _as_points(b), self._world)
        return out

    # -- clearance --------------------------------------------------------
    def clearance_of_points(self, points: FloatArray) -> FloatArray:
        """Clearance of each point, shape (N,), metres: the smaller of the distance to the nearest
        obstacle (0 inside one) and the signed distance to the domain's border (negative outside)."""
        out: FloatArray = queries.clearance_of_points(_as_points(points), self._world)
        return out

    def obstacles_within(self, points: FloatArray, within: float) -> BoolArray:
        """Does an obstacle come nearer than ``within`` to each point (distance, not counting the
        clearance; 0 inside one)? Shape (N,)."""
        out: BoolArray = queries.obstacles_within(_as_points(points), float(within), self._world)
        return out

    def arcs_below(self, centers: FloatArray, radii: FloatArray, a0: FloatArray, sweep: FloatArray, limit: float,
                   min_step: FloatArray) -> BoolArray:
        """Is every point of each arc (``centers`` (N, 2), ``radii``, from angle ``a0`` through
        ``sweep``) proven at a clearance below ``limit``? Shape (N,); False: not proven (points
        along each arc, each proving those within ``limit`` minus its clearance; an arc whose
        points prove less than ``min_step`` radians of it is given up)."""
        f = np.ascontiguousarray
        out: BoolArray = queries.arcs_below(_as_points(centers), f(radii, dtype=float), f(a0, dtype=float),
                                            f(sweep, dtype=float), float(limit), f(min_step, dtype=float), self._world)
        return out

    def clearance_below(self, points: FloatArray, caps: FloatArray | float) -> FloatArray:
        """``min(clearance, cap)`` of each point, shape (N,): exact where the clearance is below
        the point's cap (``caps``, shape (N,) or one for all), cheaper than
        :meth:`clearance_of_points` (the search for the nearest obstacle stops at the cap)."""
        pts = _as_points(points)
        cap = np.ascontiguousarray(np.broadcast_to(np.asarray(caps, dtype=float), (pts.shape[0],)))
        out: FloatArray = queries.clearance_below(pts, cap, self._world)
        return out

    def clearance_of_segments(self, a: FloatArray, b: FloatArray) -> FloatArray:
        """Smallest clearance over every point of each segment, exact, shape (N,)."""
        out: FloatArray = queries.clearance_of_segments(_as_points(a), _as_points(b), self._world)
        return out

    def signed_distance(self, points: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Signed distance to the nearest obstacle or border side (negative inside) and its gradient.

        Returns
        -------
        sd : ndarray, shape (N,), metres
        grad : ndarray, shape (N, 2)
        """
        out = queries.signed_distance(_as_points(points), self._world)
        return out[:, 0], out[:, 1:]

    def proximity(self, points: FloatArray, within: float, *, border: bool = True) -> Proximity:
        """Every (point, obstacle) pair with signed distance below ``within``, and border sides if ``border``.

        One row per obstacle (a polygon's distance is to its whole outline),
        so penalties can sum over obstacles as the paper's eq. (7) does.
        """
        rows = queries.proximity(_as_points(points), float(within), self._world, bool(border))
        return Proximity(
            rows[:, 0].astype(np.int64), rows[:, 1].astype(np.int64), rows[:, 2], rows[:, 3:5]
        )

    # -- penalties (eq. 6 and 7) ------------------------------------------
    def obstacle_penetration_sum(self, points: FloatArray) -> FloatArray:
        """Depth of each point in each obstacle grown by the clearance, summed over obstacles, (N,).

        With ``clearance = 0`` this is the paper's eq. (7) term: for a
        rectangle the distance to its nearest side, for every kind the
        penetration depth (distance to the outline from inside).
        """
        out: FloatArray = queries.penetration(_as_points(points), self._world, False)
        return out

    def obstacle_penetration_max(self, points: FloatArray) -> FloatArray:
        """The deepest of those depths for each point (0 outside every obstacle), shape (N,)."""
        out: FloatArray = queries.penetration(_as_points(points), self._world, True)
        return out

    def domain_excess(self, points: FloatArray) -> FloatArray:
        """How far each point lies outside the domain shrunk by the clearance, shape (N,)."""
        out: FloatArray = queries.domain_excess(_as_points(points), self._world)
        return out

    # -- where paths bend ---------------------------------------------------
    def corners(self) -> FloatArray:
        """Every obstacle corner (eq. (4)'s ``O_{i,r}``), shape (C, 2)."""
        return corners(self._world, self.prepared._builder.rings)

    def bend_points(
        self, margin: float, *, near: FloatArray | None = None, within: float = math.inf
    ) -> FloatArray:
        """Valid points where a shortest path may bend, shape (P, 2).

        Around each convex obstacle corner and each disc, ``clearance +
        margin`` out (on the polygon circumscribed about the rounded corner
        when ``clearance > 0``, so that segments joining them keep the
        clearance). With ``near`` (a polyline (K, 2)), only points within
        ``within`` of it.
        """
        pts = bend_points(self._world, self.prepared._builder.rings, float(margin))
        if near is not None and pts.size and math.isfinite(within):
            from ..geometry.edge import point_segment_distances

            path = _as_points(near)
            if path.shape[0] >= 2:
                d = point_segment_distances(pts, path[:-1], path[1:]).min(axis=0)
            else:
                d = np.hypot(*(pts - path[0]).T)
            pts = pts[d <= within]
        out: FloatArray = pts[self.points_valid(pts)] if pts.size else pts.reshape(0, 2)
        return out

    def tangent_circles(self) -> Circles:
        """Where a shortest path keeping the clearance may wrap around an obstacle.

        Each convex obstacle corner is a circle of radius ``clearance`` (0 at
        a sharp corner, and for rectangles under the ``"square"`` model) with
        the sector of outward normal angles it may be touched along; each disc
        is a full circle of its radius plus the clearance. A corner with another
        obstacle just outside it (merged map cells, overlapping shapes) is no
        corner of their union and no circle: a path cannot wrap it.
        """
        if self._circles is None:
            raw = tangent_circles(self._world, self.prepared._builder.rings)
            ids = np.asarray(self.prepared.ids, dtype=np.int64)
            owner_ids = ids[raw.owner] if raw.owner.size else raw.owner
            covered = np.zeros(raw.center.shape[0], dtype=bool)
            fresh = self._reused_flags(raw, owner_ids, covered)
            if fresh.any():
                covered[fresh] = self._covered(_take(raw, fresh))
            self._circle_flags = (raw, covered, owner_ids)
            self._circle_reuse = None
            self._circles = _take(raw, ~covered) if covered.any() else raw
        return self._circles

    def _covered(self, circ: Circles) -> BoolArray:
        """Which of ``circ`` bound no part of the grown union (see :meth:`tangent_circles`)."""
        if not circ.center.shape[0]:
            return np.zeros(0, dtype=bool)
        # A corner the union of the obstacles does not turn at: just outside it, along
        # its outward bisector, lies another obstacle (merged map cells, overlaps).
        # (Discs are full circles about their centre: never dropped.)
        mid = circ.a0 + 0.5 * np.minimum(circ.sweep, np.pi)
        probe = circ.center + 1e-7 * self.diagonal * np.column_stack([np.cos(mid), np.sin(mid)])
        real = self.euclidean()
        covered: BoolArray = (real.obstacle_penetration_max(probe) > 0.0) & (circ.sweep < 2 * np.pi - 1e-12)
        # A circle no part of which bounds the grown union: every sample of its sector lies
        # inside another grown obstacle by half the samples' spacing, so the points between
        # the samples do too (distances are 1-Lipschitz). Ragged map walls lose most corners.
        # (Asked only of the circles the probe kept.)
        rest = ~covered
        covered[rest] = buried(real.clearance_below, real.diagonal, _take(circ, rest), self.clearance,
                                real.arcs_below)
        return covered

    def _reused_flags(self, raw: Circles, owner_ids: IntArray, covered: BoolArray) -> BoolArray:
        """After an update: copy into ``covered`` the flags of the circles the change cannot reach
        (the same circle of the same obstacle, farther than its radius, the clearance and a margin
        from every changed box); returns the circles to decide afresh."""
        fresh = np.ones(raw.center.shape[0], dtype=bool)
        if self._circle_reuse is None or not raw.center.shape[0]:
            return fresh
        old, old_cov, old_ids, boxes = self._circle_reuse

        def rows(c: Circles, owners: IntArray) -> FloatArray:
            out: FloatArray = np.column_stack([owners.astype(float), c.center, c.radius, c.a0, c.sweep])
            return np.ascontiguousarray(out)

        new_rows, old_rows = rows(raw, owner_ids), rows(old, old_ids)
        void = np.dtype((np.void, new_rows.dtype.itemsize * new_rows.shape[1]))
        _, i_new, i_old = np.intersect1d(new_rows.view(void).ravel(), old_rows.view(void).ravel(),
                                         assume_unique=False, return_indices=True)
        reach = raw.radius[i_new] + self.clearance + 1e-6 * self.diagonal
        cx, cy = raw.center[i_new, 0], raw.center[i_new, 1]
        dx = np.maximum(np.maximum(boxes[None, :, 0] - cx[:, None], cx[:, None] - boxes[None, :, 2]), 0.0)
        dy = np.maximum(np.maximum(boxes[None, :, 1] - cy[:, None], cy[:, None] - boxes[None, :, 3]), 0.0)
        far = (np.hypot(dx, dy) > reach[:, None]).all(axis=1) if boxes.shape[0] else np.ones(i_new.size, dtype=bool)
        covered[i_new[far]] = old_cov[i_old[far]]
        fresh[i_new[far]] = False
        return fresh

    def blocked_cells(self, origin: tuple[float, float], side: float, shape: tuple[int, int]) -> BoolArray:
        """Which cells of a square lattice are wholly invalid, shape ``shape`` (nx, ny): cell
        ``(i, j)`` is the closed square of ``side`` with lower-left corner ``origin + side (i, j)``.

        A cell is reported only when its centre lies deeper than its half diagonal inside an
        obstacle grown by the clearance (as a disc), or farther than that off the domain shrunk
        by it: depth and distance are 1-Lipschitz, so every point of the cell is invalid. No
        valid point lies in a reported cell (the converse need not hold).

        Coarse to fine (:data:`BLOCKED_LEVELS`): a block of cells whose centre's clearance ``c``
        (the real obstacles' and the border's, 1-Lipschitz) proves every cell centre in it deep
        (``R - c`` above the half diagonal by the block's reach) or shallow (``R - c`` below it
        and ``c > 0``: no centre inside an obstacle) is decided at once; only the others are
        looked at closer, the last level cell by cell as above: the same cells (compiled:
        :func:`~splinepath.geometry.queries.blocked_cells`; a cell whose block's centre already
        keeps it far enough from the obstacles is not asked again).
        """
        nx, ny = shape
        disc = self if self.clearance_shape == "disc" else self.with_clearance(self.clearance, "disc")
        half = 0.5 * math.sqrt(2.0) * side * (1.0 + 1e-9) + 1e-12 * self.diagonal
        r = disc.clearance
        # a centre nearer an obstacle than r - half (> 0) is deeper than half inside it grown by r,
        # and one deeper is nearer (inside it: at 0); else the depths are measured, below
        within = r > half
        out, left = queries.blocked_cells(float(origin[0]), float(origin[1]), float(side), int(nx), int(ny), r, half,
                                          1e-12 * self.diagonal, np.asarray(BLOCKED_LEVELS, dtype=np.int64), within,
                                          self.euclidean().compiled())
        step = 1 << 16  # a batch at a time: the queries' memory stays small
        for a in range(0, left.shape[0], step):
            cells = left[a:a + step]
            deep = disc.obstacle_penetration_max(np.asarray(origin) + side * (cells + 0.5)) > half
            out[cells[deep, 0], cells[deep, 1]] = True
        return out

    def components_ready(self, eps: float) -> bool:
        """Whether :meth:`separation` has its components for ``eps`` already (answers at once)."""
        return eps in self._regions

    def separation(self, start: FloatArray, goal: FloatArray, eps: float) -> Separation:
        """Do the obstacles grown by the clearance separate two valid points? ``"separated"``,
        ``"connected"`` (also when grown ``eps`` more) or ``"undecided"``; never wrong
        (:mod:`splinepath.geometry.regions`). The components are computed once per checker."""
        if eps not in self._regions:
            self._regions[eps] = Regions(
                self.scenario.obstacles, self.domain, self.clearance,
                square=self.clearance_shape == "square", eps=eps,
            )
        return self._regions[eps].separation(np.asarray(start, dtype=float), np.asarray(goal, dtype=float))

    def polygons_clearance(self, polygons: FloatArray) -> FloatArray:
        """Smallest clearance over every point of each closed polygon (its inside too), exact.

        ``polygons`` shape (K, m, 2): K polygons of m vertices each (any orientation; a footprint
        posed K times). Returns shape (K,), metres: the smallest :meth:`clearance_of_segments` of
        its edges, and 0 when an obstacle lies inside it without meeting its outline.
        """
        polys, a, b = _polygon_edges(polygons)
        out: FloatArray = self.clearance_of_segments(a, b).reshape(polys.shape[:2]).min(axis=1)
        out[self._holding(polys, out > 0.0)] = 0.0
        return out

    def polygons_valid(self, polygons: FloatArray) -> BoolArray:
        """Is every point of each closed polygon (its inside too) valid? Exact, shape (K,).

        ``polygons`` shape (K, m, 2), as :meth:`polygons_clearance`: every edge valid
        (:meth:`segments_valid`) and no obstacle inside; cheaper than the clearance when only the
        verdict is needed.
        """
        polys, a, b = _polygon_edges(polygons)
        out: BoolArray = np.asarray(self.segments_valid(a, b).reshape(polys.shape[:2]).all(axis=1), dtype=bool)
        out[self._holding(polys, out)] = False
        return out

    def polygons_holding(self, polygons: FloatArray) -> BoolArray:
        """Does a point of an obstacle lie inside each closed polygon (K, m, 2)? The test beside
        the edges' that :meth:`polygons_clearance` makes: an obstacle wholly inside one meets no
        edge. Shape (K,)."""
        polys = np.ascontiguousarray(polygons, dtype=np.float64)
        out = np.zeros(polys.shape[0], dtype=bool)
        out[self._holding(polys, np.ones(polys.shape[0], dtype=bool))] = True
        return out

    def _holding(self, polys: FloatArray, ask: BoolArray) -> IntArray:
        """Indices of the polygons ``polys[ask]`` that hold a point of an obstacle primitive."""
        pts, tree = self._pieces()
        if tree is None or not ask.any():
            return np.zeros(0, dtype=np.int64)
        out: IntArray = np.flatnonzero(ask)[polygons_hold_points(polys[ask], pts, tree)]
        return out

    def _pieces(self) -> tuple[FloatArray, Any]:
        """A point of every obstacle primitive and their KD-tree (None: no primitive), kept."""
        if self._piece_tree is None:
            from scipy.spatial import cKDTree

            pts = piece_points(self._world)
            self._piece_tree = (pts, cKDTree(pts) if pts.shape[0] else None)
        return self._piece_tree

    def convex_pieces(self) -> ConvexPieces:
        """The world as convex pieces and the distances to keep from them (see :class:`ConvexPieces`).

        For planners that build convex sets of free space (Drake's IRIS and
        GCS): boxes (grown by the square clearance), discs and convex polygons
        (a concave one as its triangles), never which shape they came from.
        """
        return convex_pieces(self._world, self.prepared._builder.rings)

    def nearest_obstacles(self, point: tuple[float, float], within: float) -> list[int]:
        """Indices of the obstacles (-1: the border) within ``within`` of ``point``, nearest first."""
        prox = self.proximity(np.asarray([point], dtype=float), within)
        order = np.argsort(prox.distance, kind="stable")
        seen: list[int] = []
        for o in prox.obstacle[order]:
            if int(o) not in seen:
                seen.append(int(o))
        return seen
