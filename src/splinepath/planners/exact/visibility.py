"""The exact shortest path keeping a clearance: A* on the tangent-visibility graph.

Grown by a Euclidean clearance ``R``, every convex obstacle corner becomes an
arc of radius ``R`` (radius 0 with no clearance, or for rectangles under the
``"square"`` model) and every disc a circle of its radius plus ``R``; the
shortest path of a disc robot is a chain of straight segments tangent to
these circles and arcs along them (the free space's boundary elsewhere is
straight or concave, where a shortest path never bends). The checker lists
the circles (:meth:`~splinepath.world.collision.CollisionChecker.tangent_circles`).

Search
------
A state is a point where the path arrives on a circle, with the winding it
keeps around it (counter-clockwise: the obstacle on the left). From a state
the candidates are the tangent segments to every other circle, in both
windings, and to the goal; a candidate's cost adds the arc from the arrival
point to the segment's departure point (it must stay inside the corner's
outward sector) and the segment's length. Candidates are ranked by cost plus
the straight-line distance to the goal (A*: admissible; the lattice's bound,
when it serves, is admissible but not consistent: dominance compares g) and
checked only when they come first (lazily), several at a time: the
segments' exact clearance from the checker, and the arcs' at samples of each
circle taken once. A state dominated by an earlier arrival on the same
circle (cheaper once the free arc between them is added) is not expanded.

Broad phase: an expansion's candidates are generated in shells of cost
(compiled, :func:`~splinepath.planners.exact.candidate_kernels.shell`): the first holds those with ``f`` up to 2 % of
the diagonal above the state's own, each next one twice as wide, and a
shell is generated only when the search's frontier reaches it. A grid of
the circles' centres skips whole cells whose lower bound on ``f`` (segment
at least the gap between the circles, heuristic at least the gap to the
goal) lies beyond the shell, so a state sees the circles inside an ellipse
about it and the goal, not the whole world. A batch is done only when no
candidate was left beyond its last shell (neither a circle by that bound nor
a candidate by its own ``f``). A popped batch's candidates are taken in
one compiled loop (:func:`~splinepath.planners.exact.candidate_kernels.advance`)
while they come before the heap's next entry: those found invalid, or
dominated by an arrival settled on their circle, are passed over, the
others validated a block at a time (segments exactly, arcs by their
samples), and the first valid one is settled.

Walls: a lattice
----------------
In worlds of more than ``LATTICE_MIN_CIRCLES`` circles, the lattice of
:mod:`splinepath.planners.exact.lattice_bound` serves twice: where obstacles block at least
``FILTER_MIN_BLOCKED`` of its cells, its cells proven blocked drop every
candidate segment with a point inside one before it is generated (most
candidates in a cluttered map); where walls block ``BOUND_MIN_BLOCKED``
(maps, mazes), its Dijkstra from the goal bounds the distance through the
free space from below, and the heuristic is the larger of that bound and the
straight line (still admissible: the search stays exact). The bound's lattice
has ``BOUND_CELLS_PER_CIRCLE`` cells per circle (between ``BOUND_CELLS_MIN``
and ``BOUND_CELLS_MAX``): the finer it is, the closer the bound, and its
Dijkstra (once per goal) stays a fraction of the search. On the warehouse
map (17 813 circles, the forward query), 2^19 cells leave 1 283 expansions,
2^20 866 and 2^21 843 (its Dijkstra twice as long); on the depot map the
bound cuts them from 844 (straight line) to 186. The Dijkstra is aimed at the
start and stops a little past it; it goes on, in place, as the search's
frontier nears what it covers (:func:`~splinepath.planners.exact.lattice_bound.widened_bound`,
before each step of the start's side). It is not computed when the straight
line is free, and where a coarse lattice (``PROBE_CELLS``) finds no wall
lengthening the path it joins only after ``BOUND_AFTER`` expansions: the
heuristic may change during the search, each version admissible.

Fans: in worlds of more than ``RAY_MIN_CIRCLES`` circles, the departures
of a state (rays tangent to its circle, in its winding) are binned by
direction; a bin's fan is proven blocked at a ``t`` where a sample of its
middle ray lies deep enough inside the blocked cells (by the distance
transforms of :func:`~splinepath.planners.exact.lattice_bound.ray_field`) that every ray of
the bin is invalid there: first where a neighbouring bin's is, if one sample
proves it (on the warehouse map the walks had taken a third of the shells'
time), else the first such ``t`` a walk along the ray finds. A circle whose two candidates (a state's winding
fixes their directions) leave in fans blocked before their lengths is
skipped before any tangent is computed: on the warehouse map that is all but
2 % of the circles a state's shell reaches. Whole blocks and cells of circles
go first, by coarse fans (``COARSE_BINS`` bins each): a box is skipped when
every coarse fan over its directions (widened by ``asin((r1 + rmax) / d)``)
is blocked before its candidates' least length (``sqrt(d^2 - (r1 + rmax)^2)``,
``d`` its distance). On the warehouse map 3 in 4 of the blocks a state's
shells reach are skipped so (a search's CPU -17 %, the same states).

Dense worlds: a shell keeps its ``SHELL_MAX_CANDIDATES`` cheapest, found by visiting the
blocks of cells by their bound on ``f`` and bounding the rest by the last kept
(:func:`~splinepath.planners.exact.candidate_kernels.shell_cheapest`); and in worlds of more
than ``OCCLUDER_MIN_CIRCLES`` circles without the fans' ray field, the obstacles' convex pieces
near a state prove its hidden candidates invalid by bins of directions before their tangents
are computed (:mod:`splinepath.planners.exact.occluders`): 100 000 squares checked 6.9 million
segments, now 0.1 million.

Cones: a candidate segment's direction differs from its circles' centre line
by at most ``asin(|delta| / dist)``, so circles (and whole far cells of them)
outside the directions the state's remaining sector allows for departure, or
the other circle's sector for arrival, are skipped before their tangents are
computed; the candidates are the same.

Kept successors
---------------
In worlds of more than ``SHELL_MIN_CIRCLES`` and at most ``KEPT_MAX_CIRCLES``
circles (a navigation mesh of a few thousand vertices, a depot map), the
search from the start runs over the checker's kept free bitangents instead
(:mod:`~splinepath.planners.exact.kept_graph`): a bitangent between two
circles in given windings does not depend on the query, so a node's free
successors are found once (when a search first expands it, or in
:func:`warm`) and every later query reads them; a query only adds its two
ends' tangents. Its A* is compiled and expands the same states (the same
arrivals, the same dominance), so its length is the shells' to rounding.
Its heuristic is the straight line: the lattice's bound (a Dijkstra per
goal, 10-20 ms on the mesh scene_mp_2p_01, where it saved no expansion)
comes only once it has run ``KEPT_BOUND_AFTER`` expansions, and the search
then starts again with it. A change of the world drops the kept successors.

Beyond ``KEPT_MAX_CIRCLES``, where the fans' ray field serves (maps), a node's
successors are found among the circles its fans leave
(:func:`~splinepath.planners.exact.candidate_kernels.sector_picks`: whole
blocks and cells of circles by coarse fans, then circles by the fine ones),
and the kept search serves when a sample of nodes shows few candidates a node
(:meth:`~splinepath.planners.exact.kept_graph.KeptSuccessors.sparse`, once per
checker: the warehouse map checks 9 a node, Nav2's 100by100_20, whose sight
lines are long, 66-111 and keeps the shells). There the bound follows the
shells' rule (at once unless the probe finds no wall, else after
``BOUND_AFTER`` expansions, the search then starting again with it), on a
lattice of at most ``KEPT_BOUND_CELLS`` cells (a coarser bound costs expansions,
which cost little here, and saves most of its Dijkstra). A node's successors
cost about 0.16 ms to find on the warehouse map (35 600 nodes, 5 free
successors each; found inside the search's kernel,
:func:`~splinepath.planners.exact.kept_graph.node_rows`): a query on a checker
that has found few pays them, later ones read them (warehouse, 40 random
queries asked twice: 2.2 s of the search's kernel the first time, 0.08 s the
second).

Complete, and proven
--------------------
In worlds of more than ``SHELL_MIN_CIRCLES`` circles, ends that link to one
region of the lattice's cells proven wholly free are connected
(:mod:`splinepath.planners.exact.free_cells`: most queries of a map), and
the search from the start then runs alone: at once when the checker has its
free cells, else once the search has run ``FREE_CELLS_AFTER`` expansions
(or the checker's goal sides that many). Otherwise connectivity is decided
from the components of the grown obstacles (:meth:`CollisionChecker.separation`,
see :mod:`splinepath.geometry.regions`): first, when an earlier query of
the checker has computed them; else only when the search is still going
after ``COMPONENTS_AFTER`` expansions (computing them costs seconds on a big
map, more than most searches). Ends that a component separates are answered
"no path", with the obstacles that bound the sealed region as the witness.
Otherwise the graph contains a shortest path whenever one exists, so a
search that runs out of states proves that none does. When connectivity is
undecided (a gap within the polygonization's error) a search from the goal
runs beside the one from the start, so a sealed goal (or start) is still
proven in the few expansions its pocket holds, the witness then being the
obstacles that stop rays cast from it.

Resolution: the circles are grown by ``eps = 1e-9 x diagonal`` beyond the
clearance and a segment or arc is free when its clearance is at least
``R + eps / 2``. So touching obstacles, and passages whose free width after
growing is under about ``eps``, are closed (the coordinates cannot resolve
them), and the length is that of the true shortest path to within ``eps``
times the total turning angle (about 1e-8 relative).

Modules
-------
This module holds the search's stages (:func:`tangent_search`: prepare the
graph, decide connectivity, run the two sides, build the path), its result
and the constants that tune it, and the planners' interface. Beside it:
:mod:`~splinepath.planners.exact.search_sides` (one side's A*: states,
batches of candidates, its step), :mod:`~splinepath.planners.exact.circle_grids`
(the grown circles, their cell grid and cones, the arcs' samples) and
:mod:`~splinepath.planners.exact.candidate_kernels` (the compiled shells and
scans; ``RAY_BINS`` and ``CONE_TOLERANCE`` are compiled into them, and only
read here).
"""

from __future__ import annotations

import dataclasses
import math
import time
import weakref
from collections.abc import Callable
from typing import Any

import numpy as np

from ...curves.arcs import Arc, Segment
from ...world.collision import CollisionChecker, Separation
from ..base import PlannerResult, PlannerStatus, begin_run, endpoint_failure, finish
from ..registry import PLANNERS
from .candidate_kernels import CONE_TOLERANCE as CONE_TOLERANCE
from .candidate_kernels import RAY_BINS as RAY_BINS
from .candidate_kernels import TWO_PI
from .circle_grids import arc_store, grown_circles
from .answers import TangentPath as TangentPath
from .answers import recall, remember
from .free_cells import free_cells, free_cells_ready, linked
from .kept_graph import KEPT_BOUND_AFTER, RUN_CHUNK, KeptSide, kept_successors
from .lattice_bound import (DistanceBound, Lattice, detour_ratio, goal_bound, lattice, move_masks, ray_field,
                            widen_frontier, widened_bound)
from .occluders import occluders
from .search_sides import FilterArgs, RayArgs, Side, TangentGraph
from ..._types import FloatArray


#: in worlds of more than SHELL_MIN_CIRCLES circles whose components an earlier query has not
#: computed yet, a search still going after this many expansions (both sides') computes them and
#: decides connectivity (it may be exploring two large regions that a wall separates); most
#: queries end before, and the goal's side proves a sealed pocket in the few expansions it holds.
#: Once the goal's sides of a checker's queries have expanded as many states in all, the next
#: query computes them first: from then on no goal's side runs
COMPONENTS_AFTER = 2000
#: ... and the free cells (:mod:`.free_cells`, a fraction of a second) after this many, or from the
#: first expansion once the checker's goal sides have cost as much (or it has them already)
FREE_CELLS_AFTER = 200
#: each checker's goal-side expansions so far, while its components are not computed
_GOAL_SIDES: weakref.WeakKeyDictionary[CollisionChecker, int] = weakref.WeakKeyDictionary()
#: validity tolerance, relative to the domain's diagonal
RELATIVE_TOLERANCE = 1e-9
#: arcs are checked at points this many radians apart
ARC_STEP = math.pi / 90
#: candidates of an expansion checked together at first, and at most (each validation doubles it)
VALIDATE_FIRST, VALIDATE_MAX = 16, 512
#: up to this many circles every expansion takes all its candidates at once
SHELL_MIN_CIRCLES = 512
#: beyond SHELL_MIN_CIRCLES and up to this many circles, the search from the start runs over the
#: checker's kept free bitangents (:mod:`.kept_graph`; a node's are found in one pass over every
#: circle, so beyond, the shells' broad phase pays more)
KEPT_MAX_CIRCLES = 8192
#: ... and beyond, where the fans' ray field serves (maps), whose broad phase
#: (:func:`~splinepath.planners.exact.candidate_kernels.sector_picks`) finds a node's successors
#: among the circles its fans leave; there the goal's bound has at most this many cells (the kept
#: search's expansions cost little, a finer bound's Dijkstra more than it saves: warehouse, 120
#: queries with the straight line first, median CPU 2^20: 84 ms, 2^19: 76, 2^18: 58, 2^17: 63)
KEPT_BOUND_CELLS = 1 << 18
#: beyond, the first shell of an expansion's candidates spans this much cost past its lower bound,
#: relative to the diagonal (each next shell twice the last)
SHELL_FIRST_SPAN = 0.02
#: ... or less, so that it reaches about this many circles at the world's mean density
SHELL_FIRST_CIRCLES = 64
#: beyond this many circles the heuristic adds the lattice's bound (:mod:`splinepath.planners.exact.lattice_bound`)
LATTICE_MIN_CIRCLES = SHELL_MIN_CIRCLES
#: cells of the lattice whose blocked cells filter candidates
FILTER_CELLS = 1 << 17
#: cells of the lattice of the bound: this many per circle, within these limits (its Dijkstra, once
#: per goal, then costs a fraction of the search; the finer it is, the closer the bound: on the
#: warehouse map, 2^19 cells leave 1 283 expansions, 2^20 866, 2^21 843)
BOUND_CELLS_PER_CIRCLE, BOUND_CELLS_MIN, BOUND_CELLS_MAX = 64, 1 << 17, 1 << 20
#: where the bound of a coarse lattice of PROBE_CELLS cells (1-2 ms) is below the straight line at
#: the start (no wall between the ends), the goal's bound joins the heuristic only once the search
#: from the start has run BOUND_AFTER expansions with the straight line alone: most queries of an
#: open map end before, and its Dijkstra would cost more than they (on 100by100_20 a query's median
#: 60 -> 32 ms; on the warehouse map, where walls matter, it slowed most queries)
PROBE_CELLS, BOUND_AFTER = 1 << 16, 100
#: the fans of departures (RAY_BINS bins of directions, compiled into
#: :func:`~splinepath.planners.exact.candidate_kernels.shell`) are proven blocked in worlds of more
#: than this many circles (fewer: the casts cost more than they save; A/B of the search, CPU: the
#: depot map, 1 651 circles, 0.154 s with them, 0.146 s without; the warehouse, 17 813, 0.84 s, 1.30 s)
RAY_MIN_CIRCLES = 4096
#: in worlds of more than this many circles without the fans' ray field, the obstacles' convex pieces
#: near a state prove its hidden candidates invalid before their tangents are computed
#: (:mod:`.occluders`)
OCCLUDER_MIN_CIRCLES = 2048
#: the filter is used when at least this fraction of the lattice's cells is blocked, the bound
#: when at least that (maps, mazes: walls); in open worlds they cost more than they save
FILTER_MIN_BLOCKED, BOUND_MIN_BLOCKED = 0.05, 0.1


#: the name of earlier versions: the search's outcome is a planner status (FOUND, NO_PATH proven,
#: BUDGET_EXHAUSTED past ``max_expansions``)
SearchStatus = PlannerStatus


def tangent_search(
    checker: CollisionChecker,
    start: tuple[float, float] | FloatArray,
    goal: tuple[float, float] | FloatArray,
    *,
    max_expansions: int = 1_000_000,
    use_lattice: bool | None = None,
    kept: bool | None = None,
) -> TangentPath:
    """The exact shortest path from ``start`` to ``goal`` keeping ``checker.clearance``, or a proof
    that none exists (see the module's notes).

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
        Both must be valid points of the checker.
    max_expansions : int
        A safety cap on expanded states; past it the search ends with the
        status ``BUDGET_EXHAUSTED`` (no answer is guessed).
    use_lattice : bool or None
        Whether the lattice's filter and bound serve the search (see "Walls:
        a lattice"); None: where they pay. The path is the same either way.
    kept : bool or None
        Whether the search from the start runs over the checker's kept free bitangents
        (:mod:`.kept_graph`, see "Kept successors"); None: in worlds of more than
        ``SHELL_MIN_CIRCLES`` and at most ``KEPT_MAX_CIRCLES`` circles. The length is the same
        either way.

    Returns
    -------
    TangentPath
        A query asked of the checker before gets its kept answer, unsearched (``expansions`` 0),
        when that provably still holds in the world as it now is (:mod:`.answers`).
    """
    t0 = time.perf_counter()
    s_arr = np.asarray(start, dtype=float)
    g_arr = np.asarray(goal, dtype=float)
    answer = recall(checker, s_arr, g_arr, max_expansions, RELATIVE_TOLERANCE * checker.diagonal)
    if answer is not None:
        return dataclasses.replace(answer, time_s=time.perf_counter() - t0)
    path = _search(checker, s_arr, g_arr, max_expansions, use_lattice, t0, kept)
    remember(checker, s_arr, g_arr, max_expansions, path)
    return path


def _search(checker: CollisionChecker, s_arr: FloatArray, g_arr: FloatArray, max_expansions: int,
            use_lattice: bool | None, t0: float, kept: bool | None = None) -> TangentPath:
    """The search of :func:`tangent_search` (its stages: prepare, connectivity, the two sides)."""
    graph, bound_for = _prepare(checker, g_arr, use_lattice, s_arr)
    n_c = graph.circles.n
    if kept is None:
        kept = _kept_search(checker, graph)
    _, with_bound, bound_cells, _ = _lattice_use(checker, n_c, use_lattice)  # (the cells, once the search is decided)
    # the kept successors' search takes the lattice's bound only once it has run long (or when asked)
    if graph.segments_ok(s_arr[None], g_arr[None])[0]:
        straight: list[Arc | Segment] = [((float(s_arr[0]), float(s_arr[1])), (float(g_arr[0]), float(g_arr[1])))]
        return _found(straight, float(np.hypot(*(g_arr - s_arr))), s_arr, g_arr, graph, 0, t0)
    # connectivity first where the components are at hand; else only once the search has run long
    large = n_c > SHELL_MIN_CIRCLES
    # ... or when the goal's sides of earlier queries of the checker have cost as much as a late decision
    due = large and _GOAL_SIDES.get(checker, 0) >= COMPONENTS_AFTER
    sep: Separation | None = None
    req = checker.clearance + 0.5 * graph.eps
    # the free cells, when the checker has them or its goal sides have cost enough to pay for them
    if large and (free_cells_ready(checker, req) or _GOAL_SIDES.get(checker, 0) >= FREE_CELLS_AFTER) \
            and linked(checker, req, s_arr, g_arr):
        sep = Separation("connected")  # the free cells prove it: no goal's side, no components
    elif large and (due or checker.components_ready(graph.eps)):
        sep = _connectivity(checker, s_arr, g_arr, graph)
    if sep is not None and sep.verdict == "separated":
        return _separated(sep, graph, n_c, t0)

    def decide() -> Separation:
        return _connectivity(checker, s_arr, g_arr, graph)

    def link() -> bool:
        return linked(checker, req, s_arr, g_arr)

    deferred = False
    main: Side | KeptSide
    if kept:
        def kept_bound() -> DistanceBound:
            got = bound_for()
            assert got is not None  # asked only where the lattice serves a bound
            return got

        # beyond KEPT_MAX_CIRCLES (a map: walls), the shells' rule: the bound at once unless a coarse
        # lattice finds no wall between the ends, else after BOUND_AFTER expansions
        mapped = n_c > KEPT_MAX_CIRCLES
        wait = with_bound and mapped and detour_ratio(checker, PROBE_CELLS, g_arr, s_arr) < 1.0
        early = bound_for() if with_bound and (use_lattice is True or (mapped and not wait)) else None
        main = KeptSide(checker, graph, s_arr, g_arr, early, max_expansions,
                        kept_bound if with_bound and early is None else None,
                        BOUND_AFTER if mapped else KEPT_BOUND_AFTER)
    else:
        # where a coarse lattice finds no wall between the ends, the goal's bound waits until the
        # straight line has not done within BOUND_AFTER expansions
        deferred = with_bound and BOUND_AFTER > 0 and detour_ratio(checker, PROBE_CELLS, g_arr, s_arr) < 1.0
        main = Side(graph, s_arr, g_arr, heuristic=True, bound=None if deferred else bound_for())
    back = Side(graph, g_arr, s_arr, heuristic=False, bound=None)
    pending = [deferred]

    def widen(frontier: float) -> None:
        """The goal's bound, once the search has run :data:`BOUND_AFTER` expansions; gone on when
        the search nears its reach (see :func:`widened_bound`)."""
        if not isinstance(main, Side):
            return  # the kept search takes its bound once (see "Kept successors")
        if pending[0]:
            if main.expansions >= BOUND_AFTER:
                pending[0] = False
                main.use_bound(bound_for())
        elif main.bound is not None:
            wider = widened_bound(checker, bound_cells, g_arr, main.bound, s_arr, frontier)
            if wider is not None:
                main.use_bound(wider)

    def widen_at() -> tuple[float, int]:
        """Until where the search runs before :func:`widen` has something to do: the frontier at
        which it widens the bound, and the steps after which the deferred bound is due."""
        if pending[0]:
            return math.inf, max(BOUND_AFTER - main.expansions, 1)
        if isinstance(main, Side) and main.bound is not None:
            return widen_frontier(main.bound, s_arr), 1 << 62
        return math.inf, 1 << 62

    # connected: no pocket to prove, the search from the start alone finds the path
    outcome, late = _bidirectional(main, back, connected=sep is not None and sep.verdict == "connected",
                                   max_expansions=max_expansions, decide=decide if large and sep is None else None,
                                   link=link if large and sep is None else None,
                                   widen=widen if with_bound else None, widen_at=widen_at if with_bound else None)
    if large and sep is None:
        _GOAL_SIDES[checker] = _GOAL_SIDES.get(checker, 0) + back.expansions
    if late is not None and late.verdict == "separated":
        return _separated(late, graph, n_c, t0)
    if outcome == "start":
        return _no_path(checker, "start", s_arr, main, graph.checks, n_c, t0)
    if outcome == "goal":
        return _no_path(checker, "goal", g_arr, back, graph.checks, n_c, t0)
    expansions = main.expansions + back.expansions
    if outcome == "budget":
        return TangentPath(PlannerStatus.BUDGET_EXHAUSTED, math.inf, np.zeros((0, 2)), (), expansions=expansions,
                           checks=graph.checks, n_circles=n_c, time_s=time.perf_counter() - t0)
    assert main.best is not None
    length, hit = main.best
    return _found(main.pieces_to(hit), length, s_arr, g_arr, graph, expansions, t0)


def _prepare(
    checker: CollisionChecker, goal: FloatArray, use_lattice: bool | None, start: FloatArray | None = None,
) -> tuple[TangentGraph, Callable[[], DistanceBound | None]]:
    """The query's graph (see :class:`~splinepath.planners.exact.search_sides.TangentGraph`) and what
    gives the lattice's bound on the distance to ``goal`` for the heuristic (None: the straight line
    alone), computed when called."""
    eps = RELATIVE_TOLERANCE * checker.diagonal
    # Circles one resolution step wider than the clearance; free means clearance >= R + eps / 2:
    # touching obstacles and gaps under eps of free width are closed, tangents clear their own circles.
    circles = grown_circles(checker, eps)
    n_c = circles.n
    filtered, bound_for, rays = _lattices(checker, n_c, goal, use_lattice, start)
    # Worlds of few circles take every candidate at once; larger ones in shells of cost.
    first_span = math.inf if n_c <= SHELL_MIN_CIRCLES else _first_span(checker, n_c)
    # Validity at the threshold: the same world kept at the clearance req (exact tests, early exits).
    req = checker.clearance + 0.5 * eps
    strict = checker.with_clearance(req)
    ang_tol = 1e-9
    arcs = arc_store(checker, circles, ARC_STEP)
    graph = TangentGraph(circles, strict, arcs, eps, ang_tol, first_span, VALIDATE_FIRST, VALIDATE_MAX, filtered, rays)
    if n_c > OCCLUDER_MIN_CIRCLES and not rays[0].size:  # dense worlds, not the maps' (their fans serve)
        graph.occluders = occluders(checker)
    return graph, bound_for


def _first_span(checker: CollisionChecker, n_c: int) -> float:
    """The cost the first shell of an expansion spans: :data:`SHELL_FIRST_SPAN` of the diagonal, or
    less in a dense world, where a disc of that radius would hold more than about
    :data:`SHELL_FIRST_CIRCLES` circles at the world's mean density (100 000 squares in a unit
    square: 7 mm, not 28; their candidates, kept until the search ends, had filled the memory)."""
    x0, y0, x1, y1 = checker.domain
    dense = math.sqrt(SHELL_FIRST_CIRCLES * (x1 - x0) * (y1 - y0) / (math.pi * n_c))
    return min(SHELL_FIRST_SPAN * checker.diagonal, dense)


def _lattices(
    checker: CollisionChecker, n_c: int, goal: FloatArray, use_lattice: bool | None, start: FloatArray | None = None,
) -> tuple[FilterArgs, Callable[[], DistanceBound | None], RayArgs]:
    """The lattices that serve a world of ``n_c`` circles (see "Walls: a lattice" and "Fans"): the
    blocked cells that drop candidates, what gives the bound on the distance to ``goal`` when
    called, and the distance transforms that prove fans of departures blocked (each empty, or
    None, where it is not used)."""
    fine, with_bound, _, ray_cells = _lattice_use(checker, n_c, use_lattice)

    def bound() -> DistanceBound | None:
        # (its cells read when called: they depend on whether the kept search serves, decided after)
        return goal_bound(checker, _lattice_use(checker, n_c, use_lattice)[2], goal, start) if with_bound else None

    filtered: FilterArgs = (
        (fine.blocked, *fine.origin, fine.side) if fine is not None else (np.zeros((0, 0), dtype=bool), 0.0, 0.0, 1.0)
    )
    rays: RayArgs = (np.zeros((0, 0)), 0.0, 0.0, 1.0)
    if ray_cells:
        ray_lat = lattice(checker, ray_cells)
        rays = (ray_field(checker, ray_cells), *ray_lat.origin, ray_lat.side)
    return filtered, bound, rays


def _lattice_use(checker: CollisionChecker, n_c: int, use_lattice: bool | None) -> tuple[Lattice | None, bool, int, int]:
    """Which lattices serve a world of ``n_c`` circles: the filter's (None: not used), whether the
    bound is used and its cells, and the cells of the lattice that proves fans blocked (0: none)."""
    # Large worlds: cells proven blocked drop candidates before they are checked, and (a coarser
    # lattice) bound the distance to the goal through the free space, for the heuristic.
    wanted = n_c > LATTICE_MIN_CIRCLES if use_lattice is None else use_lattice
    fine = lattice(checker, FILTER_CELLS) if wanted else None
    blocked_share = float(fine.blocked.mean()) if fine is not None else 0.0
    # open worlds: the filter and the bound would cost more than they save
    with_bound = fine is not None and (use_lattice is True or blocked_share >= BOUND_MIN_BLOCKED)
    if use_lattice is None and blocked_share < FILTER_MIN_BLOCKED:
        fine = None
    bound_cells = min(max(BOUND_CELLS_PER_CIRCLE * n_c, BOUND_CELLS_MIN), BOUND_CELLS_MAX)
    # the finer of the lattices in use proves fans of departures blocked (see the kernels' shell)
    ray_cells = (bound_cells if with_bound else FILTER_CELLS if fine is not None else 0) if n_c > RAY_MIN_CIRCLES else 0
    if n_c > KEPT_MAX_CIRCLES and _KEPT_LARGE.get(checker, False):
        bound_cells = min(bound_cells, KEPT_BOUND_CELLS)  # (its expansions cost little: a coarser bound pays)
    return fine, with_bound, bound_cells, ray_cells


#: per checker of more than KEPT_MAX_CIRCLES circles, whether the kept search serves it (decided once)
_KEPT_LARGE: weakref.WeakKeyDictionary[CollisionChecker, bool] = weakref.WeakKeyDictionary()


def _kept_search(checker: CollisionChecker, graph: TangentGraph) -> bool:
    """Does the search from the start run over the kept successors (see "Kept successors")? In worlds
    of more than ``SHELL_MIN_CIRCLES`` and at most ``KEPT_MAX_CIRCLES`` circles, yes; beyond, where
    the fans' ray field serves and a sample of nodes finds their successors among few candidates
    (:meth:`~splinepath.planners.exact.kept_graph.KeptSuccessors.sparse`, decided once per checker)."""
    n_c = graph.circles.n
    if n_c <= KEPT_MAX_CIRCLES:
        return n_c > SHELL_MIN_CIRCLES
    if not graph.rays[0].size:
        return False
    if checker not in _KEPT_LARGE:
        _KEPT_LARGE[checker] = kept_successors(checker, graph).sparse(graph)
    return _KEPT_LARGE[checker]


def warm(checker: CollisionChecker, *, components: bool = True, successors: bool = True) -> float:
    """Compute up front what every query of ``checker`` shares, so that its first query costs what
    a later one does: the grown circles, the lattices (blocked cells, the moves' masks, the ray
    field), with ``components`` the components that decide connectivity, and with ``successors``
    every node's free bitangents where the kept search serves (:mod:`.kept_graph`; otherwise
    queries find them as they need them). Returns the seconds spent. (A goal's distance bound
    depends on the goal: each query computes its own.)"""
    t0 = time.perf_counter()
    eps = RELATIVE_TOLERANCE * checker.diagonal
    n_c = grown_circles(checker, eps).n
    if n_c > SHELL_MIN_CIRCLES:
        x0, y0, x1, y1 = checker.domain
        mid = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)])
        graph, _ = _prepare(checker, mid, None, mid)
        # whether the kept search serves (a large world: its sample of nodes, whose cells the bound
        # then takes); in a world of at most KEPT_MAX_CIRCLES circles, every node's successors (a
        # larger one finds them as its queries need them)
        if _kept_search(checker, graph) and successors and n_c <= KEPT_MAX_CIRCLES:
            kept_successors(checker, graph).fill_all(graph)
    _, with_bound, bound_cells, ray_cells = _lattice_use(checker, n_c, None)
    if ray_cells:  # (first, as a query does: a coarser lattice's blocked cells come from its)
        ray_field(checker, ray_cells)
    if with_bound:
        move_masks(checker, bound_cells)
    if n_c > SHELL_MIN_CIRCLES:
        free_cells(checker, checker.clearance + 0.5 * eps)
    if components and n_c > SHELL_MIN_CIRCLES:
        x0, y0, x1, y1 = checker.domain
        mid = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)])
        checker.separation(mid, mid, eps)  # builds the components (and the border's faces)
    return time.perf_counter() - t0


def _separated(sep: Separation, graph: TangentGraph, n_c: int, t0: float) -> TangentPath:
    """No path, proven by the components (``sep`` says which end is sealed, and by what)."""
    return TangentPath(
        PlannerStatus.NO_PATH, math.inf, np.zeros((0, 2)), (), witness=sep.witness, sealed=sep.sealed,
        proof="components", checks=graph.checks, n_circles=n_c, time_s=time.perf_counter() - t0,
    )


def _connectivity(checker: CollisionChecker, start: FloatArray, goal: FloatArray, graph: TangentGraph) -> Separation:
    """Connectivity first, in worlds large enough for it to pay (it loads shapely and scipy's
    graphs): the grown obstacles' components decide most of them at once."""
    if graph.circles.n > SHELL_MIN_CIRCLES:
        return checker.separation(start, goal, graph.eps)
    return Separation("undecided")


def _bidirectional(
    main: Side | KeptSide, back: Side, *, connected: bool, max_expansions: int,
    decide: Callable[[], Separation] | None = None, link: Callable[[], bool] | None = None,
    widen: Callable[[float], None] | None = None, widen_at: Callable[[], tuple[float, int]] | None = None,
) -> tuple[str, Separation | None]:
    """Run the search from the start (``main``) and, unless the ends are known ``connected``, the
    one from the goal (``back``) by turns, the latter only until it reaches the start (then the ends
    are connected) or runs out of states. After :data:`COMPONENTS_AFTER` expansions ``decide``
    (when given) decides connectivity from the components: separated ends end the search, connected
    ones stop the goal's side. ``widen`` (when given) sees the least ``f`` of the start's side
    before each call of its steps; ``widen_at`` says until where it has nothing to do (the
    frontier, the steps), so that the start's side, once it runs alone, runs that far in one call
    (by turns, one step a call): it sees the frontier whenever the search by single steps would
    have found something to do.

    Returns ``"found"`` (``main.best`` then holds the arrival at the goal: its length and state),
    ``"start"`` or ``"goal"`` (that end's side ran out of states: it is sealed), ``"separated"``
    (the components separate the ends) or ``"budget"`` (past ``max_expansions`` expanded states,
    both sides'), with ``decide``'s answer when it was asked.
    """
    late: Separation | None = None
    for side in (main, back)[: 1 if connected else 2]:
        side.expand(0)
    turn = 0
    while True:
        if main.exhausted:
            return "start", late
        if back.exhausted and not connected:
            return "goal", late
        if main.expansions + back.expansions > max_expansions:
            return "budget", late
        if link is not None and not connected and main.expansions + back.expansions >= FREE_CELLS_AFTER:
            connected, link = link(), None  # the free cells may prove the ends connected
        if decide is not None and not connected and main.expansions + back.expansions >= COMPONENTS_AFTER:
            late, decide = decide(), None
            if late.verdict == "separated":
                return "separated", late
            connected = late.verdict == "connected"
        if main.best is not None and (not isinstance(main, Side) or main.frontier == math.inf):
            return "found", late
        if turn % 2 == 0 or back.exhausted or connected:
            if widen is not None and isinstance(main, Side) and main.frontier < math.inf:
                widen(main.frontier)  # the goal's bound goes on as the search nears its reach
            # (either search runs many expansions a call once it runs alone, up to the budget and what
            # widen waits for; by turns, one)
            alone = back.exhausted or connected
            if isinstance(main, Side):
                f_stop, due = widen_at() if widen_at is not None else (math.inf, 1 << 62)
                left = max_expansions + 1 - (main.expansions + back.expansions)
                hit = main.run(max(min(due, left), 1), f_stop) if alone else main.step()
            else:
                hit = main.step(RUN_CHUNK if alone else 1)
            if hit is not None:
                main.best = (main.g_of(hit), hit)
                return "found", late
        else:
            connected = back.step() is not None  # the goal side reached the start
        turn += 1


def _found(
    pieces: list[Arc | Segment], length: float, start: FloatArray, goal: FloatArray, graph: TangentGraph,
    expansions: int, t0: float,
) -> TangentPath:
    """The found path of ``pieces``: its points, and the outcome."""
    return TangentPath(
        PlannerStatus.FOUND, float(length), _path_points(pieces, start, goal, graph.eps), tuple(pieces),
        expansions=expansions, checks=graph.checks, n_circles=graph.circles.n, time_s=time.perf_counter() - t0,
    )


def _path_points(pieces: list[Arc | Segment], start: FloatArray, goal: FloatArray, eps: float) -> FloatArray:
    """Start, the tangent points (arcs sampled on their circles), goal; points closer than the
    resolution's arcs merged."""
    pts = [start]
    for piece in pieces:
        if isinstance(piece, Arc):
            # (an arc within 8 eps of its centre: its points, 16 eps apart at most, are merged below)
            if piece.length > 0.0 and piece.radius > 8.0 * eps:
                pts.append(piece.points(max_step=math.pi / 16)[1:])
        else:
            pts.append(np.asarray(piece[1])[None])
    points = np.vstack(pts)
    # Arcs about sharp corners have the resolution's radius: one point each.
    keep = np.r_[True, np.hypot(*np.diff(points, axis=0).T) > 16 * eps]
    keep[-1] = True
    points = points[keep]
    if points.shape[0] >= 3 and np.hypot(*(points[-1] - points[-2])) <= 16 * eps:
        points = np.delete(points, -2, axis=0)
    points[-1] = goal
    return points


def _no_path(
    checker: CollisionChecker, sealed: str, point: FloatArray, side: Side | KeptSide, checks: int, n_c: int, t0: float
) -> TangentPath:
    """The proof's witness: the obstacles that stop rays cast from the sealed end."""
    rays = 64
    ang = np.arange(rays) * (TWO_PI / rays)
    far = checker.diagonal * 2.0
    direction = np.column_stack([np.cos(ang), np.sin(ang)])
    lo = np.zeros(rays)
    hi = np.full(rays, far)
    for _ in range(40):  # bisection on the free length of each ray
        mid = 0.5 * (lo + hi)
        ok = checker.segments_valid(np.broadcast_to(point, (rays, 2)), point + mid[:, None] * direction)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    stops = point + hi[:, None] * direction
    witness: list[int] = []
    prox = checker.proximity(stops, checker.clearance + 1e-6 * checker.diagonal)
    for o in prox.obstacle[np.argsort(prox.distance, kind="stable")]:
        if int(o) not in witness:
            witness.append(int(o))
    return TangentPath(
        PlannerStatus.NO_PATH, math.inf, np.zeros((0, 2)), (), witness=tuple(sorted(witness)), sealed=sealed,
        proof="search",
        expansions=side.expansions, checks=checks, n_circles=n_c, time_s=time.perf_counter() - t0,
    )


# -- the planners' interface ----------------------------------------------------------
NAME = "visibility"
#: its budget when none is given, expanded states (the registry's record holds it)
DEFAULT_BUDGET = PLANNERS[NAME].default_budget
#: radians between the tangents of an arc's circumscribed polygon
ARC_POLYGON_STEP = math.pi / 32


def circumscribed_polyline(path: TangentPath) -> FloatArray:
    """The path as a polyline whose arcs are polygons circumscribed about them (shape (K, 2))."""
    pts: list[FloatArray] = [np.asarray(path.points[0], dtype=float)[None]]
    for piece in path.pieces:
        if isinstance(piece, Arc):
            n = int(math.ceil(abs(piece.sweep) / ARC_POLYGON_STEP - 1e-12))
            if n == 0 or piece.radius == 0.0:
                continue
            step = piece.sweep / n
            # vertices where consecutive tangents meet: mid-angles, at radius r / cos(step / 2)
            ang = piece.start + step * (np.arange(n) + 0.5)
            r = piece.radius / math.cos(0.5 * abs(step))
            c = piece.center
            pts.append(np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)]))
        else:
            pts.append(np.asarray(piece[1], dtype=float)[None])
    out = np.vstack(pts)
    keep = np.r_[True, np.hypot(*np.diff(out, axis=0).T) > 0.0]
    return np.ascontiguousarray(out[keep])


def visibility(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    **settings: Any,
) -> PlannerResult:
    """The exact tangent search through the planners' one interface.

    Its answer is the shortest path keeping the clearance: tangent segments
    and arcs about the grown corners and discs (``arcs``). As a polyline
    (``path``), each arc becomes the polygon circumscribed about it (its edges
    tangent to the circle every ``ARC_POLYGON_STEP`` at most), so every segment
    keeps the clearance and the checker accepts it; the polyline is longer than
    the exact length by under 0.1 % of the arcs' length. ``FOUND``, or
    ``NO_PATH`` (proven), or ``BUDGET_EXHAUSTED`` past ``budget`` expanded
    states. ``rng`` is not used (the search draws no random numbers).
    """
    t0, cap, a, b = begin_run(budget, DEFAULT_BUDGET, "expanded states", start, goal)
    used = {"budget": cap, **settings}
    bad = endpoint_failure(NAME, checker, a, b, t0, used)
    if bad is not None:
        return bad
    res = tangent_search(checker, a, b, max_expansions=cap)
    if res.status is PlannerStatus.BUDGET_EXHAUSTED:
        return finish(NAME, res.status, f"the tangent search exceeded {cap} expanded states", None, cap, t0, used)
    if res.status is PlannerStatus.NO_PATH:
        what = ", ".join("the border" if i < 0 else str(i) for i in res.witness)
        how = "proven: they separate the ends" if res.proof == "components" else "proven on the tangent-visibility graph"
        out = finish(NAME, PlannerStatus.NO_PATH,
                     f"the {res.sealed} lies in a pocket sealed by obstacles {what} "
                     f"(grown by the clearance {checker.clearance:g}; {how})", None, res.expansions, t0, used)
        return dataclasses.replace(out, info={"witness": list(res.witness), "sealed": res.sealed, "proof": res.proof})
    line = circumscribed_polyline(res)
    if not checker.segments_valid(line[:-1], line[1:]).all():  # never expected: said, not passed off
        return finish(NAME, PlannerStatus.DIVERGED, "the circumscribed polyline left the free space",
                      line, res.expansions, t0, used)
    out = finish(NAME, PlannerStatus.FOUND,
                 f"exact shortest length {res.length:.9g} m ({res.expansions} states expanded, "
                 f"{res.checks} segments checked)", line, res.expansions, t0, used)
    return dataclasses.replace(out, arcs=res, info={"expansions": res.expansions, "checks": res.checks,
                                                    "circles": res.n_circles})
