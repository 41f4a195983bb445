"""Seeded, deterministic world generators: one function per family, one entry point.

=======================  ====  ==========================================================
kind                     size  what it draws (``n`` counts ...)
=======================  ====  ==========================================================
``balls_and_walls``      1     random circles and thin walls, some walls touching a ball
                               (``n``: obstacles)
``narrow_tunnels``       1     parallel thick walls across the domain, each pierced by
                               1-3 narrow tunnels of different widths; one tunnel may be
                               plugged (``n``: walls)
``branching_corridors``  1     a tree of corridors carved out of solid, dead ends
                               included (``n``: corridor segments)
``forest``               10    mixed shapes: circles, rectangles, rotated rectangles,
                               convex and concave polygons (``n``: obstacles)
``maze``                 10    a perfect maze (randomized depth-first search), thin walls
                               (``n``: cells a side)
``office``               10    rooms along a hallway, door gaps, furniture boxes and
                               circles (``n``: rooms)
=======================  ====  ==========================================================

The first three are the paper's families (its conclusions: "randomly set balls
and walls, multiple narrow tunnels, multiple branching corridors").

Every random choice goes through one :func:`numpy.random.default_rng` made
from ``seed`` (or the Generator passed), so a seed gives the same scenario,
obstacle for obstacle (``generate(k, seed=s).to_dict()`` repeats exactly), for
a given numpy version (numpy keeps a Generator's streams stable only within
its compatibility policy, NEP 19).

Start and goal lie far apart (opposite corners or ends) and are valid for
:class:`~splinepath.collision.CollisionChecker` at ``clearance`` (checked with
exact distances). Unless ``connected=False``, start and goal are also proven
connected, in two steps:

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

A world that fails is drawn again from the same Generator, deterministically,
at most :data:`MAX_ATTEMPTS` times, then a :class:`~splinepath.errors.ScenarioError`
says why. The structured families (tunnels, corridors, maze, office) are
connected by construction (except a tunnel plugged on request), and checked
all the same.

Examples
--------
>>> from splinepath.generate import generate
>>> sc = generate("maze", seed=1, n=6)
>>> sc.name
'maze-seed1'
>>> generate("maze", seed=1, n=6).to_dict() == sc.to_dict()
True
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import shapely
from numpy.typing import NDArray

from ..errors import ScenarioError
from .scenario import Scenario
from .shapes import Circle, Polygon, Rectangle, Shape

FloatArray = NDArray[np.float64]
Seed = int | np.random.Generator

#: draws of one world before a generator gives up on connecting start and goal
MAX_ATTEMPTS = 10

#: above this many obstacles the exact connectivity test is not run (only the grid test)
CONNECTIVITY_LIMIT = 20_000

#: above this many obstacles the cheap grid test runs first
_GRID_FIRST = 300

#: cells a side of the grid test
_GRID_CELLS = 1024

#: segments per quarter circle of the grown round parts in the connectivity test
_TEST_QUAD_SEGS = 8

__all__ = [
    "CONNECTIVITY_LIMIT",
    "GENERATORS",
    "MAX_ATTEMPTS",
    "balls_and_walls",
    "branching_corridors",
    "ends_connected",
    "forest",
    "generate",
    "maze",
    "narrow_tunnels",
    "office",
]


# ---------------------------------------------------------------------------
# shared machinery
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class _Draft:
    """One drawn world before it becomes a Scenario."""

    obstacles: list[Shape]
    start: tuple[float, float]
    goal: tuple[float, float]


class _Drawer(Protocol):
    def __call__(self, rng: np.random.Generator) -> _Draft: ...


def _rng(seed: Seed) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ScenarioError(f"seed must be a whole number >= 0 or a numpy Generator, got {seed!r}")
    return np.random.default_rng(int(seed))


def _positive(value: Any, what: str) -> float:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if not ok or not math.isfinite(float(value)) or float(value) <= 0:
        raise ScenarioError(f"{what} must be a finite number > 0, got {value!r}")
    return float(value)


def _size(value: Any) -> float:
    size = _positive(value, "size")
    if not 1e-6 <= size <= 1e6:
        raise ScenarioError(f"size must be between 1e-6 and 1e6 metres, got {size:g}")
    return size


def _fraction(value: Any, what: str, *, upper: float = 1.0) -> float:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if not ok or not (0.0 <= float(value) <= upper):
        raise ScenarioError(f"{what} must be a number in [0, {upper}], got {value!r}")
    return float(value)


def _count(value: Any, what: str, *, at_least: int = 1) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < at_least:
        raise ScenarioError(f"{what} must be a whole number >= {at_least}, got {value!r}")
    return int(value)


def _clearance(value: Any, size: float) -> float:
    ok = isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))
    if not ok or not math.isfinite(float(value)) or float(value) < 0:
        raise ScenarioError(f"clearance must be a finite number >= 0, got {value!r}")
    if float(value) >= 0.1 * size:
        raise ScenarioError(f"clearance {value} is too large for a world of size {size} (keep it below {0.1 * size:g})")
    return float(value)


def _seed_label(seed: Seed) -> str:
    return "Generator" if isinstance(seed, np.random.Generator) else str(int(seed))


def _trusted_polygons(rings: FloatArray) -> list[Shape]:
    """Polygons from an (M, V, 2) array of rings that are simple by construction.

    Validated in one vectorized shapely call (simple, non-zero area); then built
    without :class:`Polygon`'s per-object checks, which cost ~0.4 ms each. Any
    ring that fails goes through the ordinary constructor and its error.
    """
    if rings.shape[0] == 0:
        return []
    geoms = shapely.polygons(rings)
    ok = shapely.is_valid(geoms) & (shapely.area(geoms) > 0)
    out: list[Shape] = []
    for ring, geom, good in zip(rings.tolist(), geoms, ok):
        verts = tuple((float(x), float(y)) for x, y in ring)
        if not good:
            out.append(Polygon(verts))
            continue
        poly = object.__new__(Polygon)
        object.__setattr__(poly, "vertices", verts)
        object.__setattr__(poly, "holes", ())
        object.__setattr__(poly, "_shapely", geom)
        out.append(poly)
    return out


def _ring(coords: Any) -> tuple[tuple[float, float], ...]:
    """A shapely ring's coordinates as float pairs, without the repeated closing vertex."""
    return tuple((float(x), float(y)) for x, y in np.asarray(coords, dtype=float)[:-1].tolist())


def _circles(centers: FloatArray, radii: FloatArray) -> list[Shape]:
    return [Circle((x, y), r) for (x, y), r in zip(centers.tolist(), radii.tolist())]


def _rectangles(bounds: FloatArray) -> list[Shape]:
    return [Rectangle(*b) for b in bounds.tolist()]


def _box_point_distance(bounds: FloatArray, p: Sequence[float]) -> FloatArray:
    """Distance from point ``p`` to each box ``bounds`` (M, 4), 0 inside."""
    dx = np.maximum(np.maximum(bounds[:, 0] - p[0], p[0] - bounds[:, 2]), 0.0)
    dy = np.maximum(np.maximum(bounds[:, 1] - p[1], p[1] - bounds[:, 3]), 0.0)
    out: FloatArray = np.hypot(dx, dy)
    return out


def _box_box_distance(a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance between box ``a`` (4,) and each box ``b`` (M, 4), 0 when they overlap."""
    dx = np.maximum(np.maximum(b[:, 0] - a[2], a[0] - b[:, 2]), 0.0)
    dy = np.maximum(np.maximum(b[:, 1] - a[3], a[1] - b[:, 3]), 0.0)
    out: FloatArray = np.hypot(dx, dy)
    return out


def _grown_outer(obstacles: Sequence[Shape], clearance: float) -> list[Any]:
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
    if rects:
        b = np.array([r.bounds for r in rects])
        boxes = shapely.box(b[:, 0], b[:, 1], b[:, 2], b[:, 3])
        if clearance > 0:
            boxes = shapely.buffer(boxes, clearance * scale, quad_segs=q, join_style="round")
        parts.extend(boxes)
    if others:
        geoms = np.array([ob.to_shapely() for ob in others], dtype=object)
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
    return _connected(scenario.domain, scenario.start, scenario.goal, scenario.obstacles, float(clearance)) is True


def _bounds_of(obstacles: Sequence[Shape]) -> FloatArray:
    """Bounding boxes (M, 4) of the obstacles; polygons' in one vectorized shapely call."""
    bounds = np.empty((len(obstacles), 4))
    poly = np.array([isinstance(ob, Polygon) for ob in obstacles], dtype=bool)
    if not poly.all():
        bounds[~poly] = [ob.bounds for ob, q in zip(obstacles, poly) if not q]
    if poly.any():  # Polygon.bounds is a numpy reduction per polygon
        bounds[poly] = shapely.bounds(np.array([ob.to_shapely() for ob, q in zip(obstacles, poly) if q]))
    return bounds


def _grid_connected(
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


def _connected(
    domain: Sequence[float], start: Sequence[float], goal: Sequence[float], obstacles: Sequence[Shape], c: float
) -> bool | None:
    """True: proven connected; False: proven not (up to the circumscribed arcs); None: not decided
    (the cheap grid test failed and there are more than CONNECTIVITY_LIMIT obstacles)."""
    if len(obstacles) > _GRID_FIRST and _grid_connected(domain, start, goal, _bounds_of(obstacles), c):
        return True
    if len(obstacles) > CONNECTIVITY_LIMIT:
        return None
    xmin, ymin, xmax, ymax = domain
    region = shapely.box(xmin + c, ymin + c, xmax - c, ymax - c)
    if obstacles:
        grown = np.array(_grown_outer(obstacles, c), dtype=object)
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


def _ends_clear(obstacles: Sequence[Shape], size: float, ends: FloatArray, clearance: float) -> bool:
    """Are both ``ends`` (2, 2) farther than ``clearance`` (plus 1e-9 of the side) from every obstacle
    and the border? Exact distances (boxes, discs, polygons through shapely) after a box prefilter, so
    the checker at this clearance finds them valid; cheap on 10 000 obstacles."""
    need = clearance + 1e-9 * size
    if np.any(ends < need) or np.any(ends > size - need):
        return False
    if not obstacles:
        return True
    bounds = _bounds_of(obstacles)
    for p in ends:
        for k in np.flatnonzero(_box_point_distance(bounds, p) <= need):
            ob = obstacles[int(k)]
            if isinstance(ob, Rectangle):
                d = float(_box_point_distance(bounds[k : k + 1], p)[0])
            elif isinstance(ob, Circle):
                d = math.hypot(p[0] - ob.center[0], p[1] - ob.center[1]) - ob.radius
            else:
                d = float(shapely.distance(ob.to_shapely(), shapely.Point(p)))
            if d <= need:
                return False
    return True


def _finish(
    kind: str,
    seed: Seed,
    params: dict[str, Any],
    draw: _Drawer,
    *,
    size: float,
    clearance: float,
    connected: bool,
) -> Scenario:
    """Draw until start and goal are valid (and connected), at most MAX_ATTEMPTS times."""
    rng = _rng(seed)
    label = ", ".join(f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in params.items())
    domain = (0.0, 0.0, size, size)
    why = "start or goal not valid"
    for attempt in range(MAX_ATTEMPTS):
        d = draw(rng)
        if not _ends_clear(d.obstacles, size, np.array([d.start, d.goal]), clearance):
            why = f"start or goal within the clearance {clearance:g} of an obstacle or the border"
            continue
        if not connected:
            note = "connectivity not required"
        else:
            verdict = _connected(domain, d.start, d.goal, d.obstacles, clearance)
            if verdict is None:
                why = f"connection not proven by the grid test, and over {CONNECTIVITY_LIMIT} obstacles for the exact one"
                continue
            if not verdict:
                why = "start and goal not connected"
                continue
            note = "start and goal connected"
        redraw = f", draw {attempt + 1}" if attempt else ""
        description = (
            f"{kind}(seed={_seed_label(seed)}, size={size:g}, {label}, clearance={clearance:g}{redraw}): "
            f"{len(d.obstacles)} obstacles; {note}"
        )
        name = f"{kind}-seed{_seed_label(seed)}"
        return Scenario(domain, d.start, d.goal, tuple(d.obstacles), name=name, description=description)
    raise ScenarioError(
        f"{kind}: no valid world in {MAX_ATTEMPTS} draws from seed {_seed_label(seed)} ({why}); "
        "lower the density or the clearance"
    )


def _clear_ends(bounds: FloatArray, start: Sequence[float], goal: Sequence[float], keep: float) -> NDArray[np.bool_]:
    """Mask of boxes farther than ``keep`` from both start and goal."""
    out: NDArray[np.bool_] = (_box_point_distance(bounds, start) > keep) & (_box_point_distance(bounds, goal) > keep)
    return out


def _corner_ends(rng: np.random.Generator, size: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Start near the lower-left corner, goal near the upper-right one."""
    s = size * (0.04 + 0.03 * rng.random(2))
    g = size * (0.96 - 0.03 * rng.random(2))
    return (float(s[0]), float(s[1])), (float(g[0]), float(g[1]))


# ---------------------------------------------------------------------------
# the paper's families
# ---------------------------------------------------------------------------


def balls_and_walls(
    *,
    seed: Seed,
    size: float = 1.0,
    n: int = 60,
    coverage: float = 0.25,
    wall_fraction: float = 0.35,
    touching: float = 0.4,
    clearance: float = 0.0,
    connected: bool = True,
) -> Scenario:
    """Randomly set balls (circles) and thin axis-aligned walls, some walls touching a ball.

    Parameters
    ----------
    seed : int or numpy.random.Generator
    size : float, metres
        Side of the square domain ``[0, size]^2``.
    n : int
        Number of obstacles (balls plus walls), before those near start and
        goal are dropped.
    coverage : float
        Fraction of the domain the obstacles cover, summed before overlaps.
    wall_fraction : float
        Share of walls among the obstacles.
    touching : float
        Share of walls that start inside a ball (touching it).
    clearance : float, metres
        Robot radius the start, goal and connectivity are checked for.
    connected : bool
        Guarantee that start and goal are connected (see the module's notes).

    Returns
    -------
    Scenario
    """
    size = _size(size)
    n = _count(n, "n")
    coverage = _fraction(coverage, "coverage", upper=0.6)
    wall_fraction = _fraction(wall_fraction, "wall_fraction")
    touching = _fraction(touching, "touching")
    clearance = _clearance(clearance, size)
    n_walls = int(round(n * wall_fraction))
    n_balls = n - n_walls

    def draw(rng: np.random.Generator) -> _Draft:
        start, goal = _corner_ends(rng, size)
        # Scale r0 of every size: balls r ~ U[0.5, 1.5] r0 (E r^2 = 13/12 r0^2), walls
        # L ~ U[4, 10] r0 long and U[0.15, 0.4] r0 thick (E area = 7 * 0.275 r0^2).
        per = n_balls * math.pi * 13 / 12 + n_walls * 7 * 0.275
        r0 = math.sqrt(coverage * size * size / max(per, 1e-12))
        centers = rng.random((n_balls, 2)) * size
        radii = r0 * rng.uniform(0.5, 1.5, n_balls)
        length = r0 * rng.uniform(4.0, 10.0, n_walls)
        thick = r0 * rng.uniform(0.15, 0.4, n_walls)
        vertical = rng.random(n_walls) < 0.5
        anchor = rng.random((n_walls, 2)) * size  # one end of the wall
        sign = np.where(rng.random(n_walls) < 0.5, -1.0, 1.0)
        if n_balls:
            attach = rng.random(n_walls) < touching
            ball = rng.integers(0, n_balls, n_walls)
            # start at half the ball's radius from its centre: the wall enters the ball
            inside = centers[ball] + 0.5 * radii[ball, None] * np.c_[~vertical, vertical] * sign[:, None]
            anchor = np.where(attach[:, None], inside, anchor)
        along = np.where(vertical, 1, 0)
        lo = anchor.copy()
        hi = anchor.copy()
        idx = np.arange(n_walls)
        far = anchor[idx, along] + sign * length
        lo[idx, along] = np.minimum(anchor[idx, along], far)
        hi[idx, along] = np.maximum(anchor[idx, along], far)
        lo[idx, 1 - along] -= thick / 2
        hi[idx, 1 - along] += thick / 2
        walls = np.clip(np.c_[lo, hi], 0.0, size)
        walls = walls[(walls[:, 2] - walls[:, 0] > 1e-9 * size) & (walls[:, 3] - walls[:, 1] > 1e-9 * size)]
        balls = np.c_[centers - radii[:, None], centers + radii[:, None]]
        keep = clearance + 0.02 * size
        bm = _clear_ends(balls, start, goal, keep)
        wm = _clear_ends(walls, start, goal, keep)
        obstacles = _circles(centers[bm], radii[bm]) + _rectangles(walls[wm])
        return _Draft(obstacles, start, goal)

    params = {"n": n, "coverage": coverage, "wall_fraction": wall_fraction, "touching": touching}
    return _finish("balls_and_walls", seed, params, draw, size=size, clearance=clearance, connected=connected)


def narrow_tunnels(
    *,
    seed: Seed,
    size: float = 1.0,
    n: int = 4,
    max_tunnels: int = 3,
    min_width: float = 0.004,
    max_width: float = 0.05,
    closed: float = 0.5,
    clearance: float = 0.0,
    connected: bool = True,
) -> Scenario:
    """Parallel thick walls across the domain, each pierced by narrow tunnels; one may be plugged.

    The walls run top to bottom; start is left of the first, goal right of
    the last. Wall ``k`` has 1 to ``max_tunnels`` tunnels at random heights,
    each of free width ``2 clearance + w`` with ``w`` log-uniform in
    ``[min_width, max_width] x size`` (some much narrower than others). With
    probability ``closed`` one tunnel is plugged by a thin block in its middle:
    with ``connected=True`` only a tunnel of a wall that keeps another, with
    ``connected=False`` any tunnel, so the goal may be sealed off.

    Parameters
    ----------
    seed : int or numpy.random.Generator
    size : float, metres
    n : int
        Number of walls.
    max_tunnels : int
        Most tunnels a wall has.
    min_width, max_width : float
        Range of the tunnels' spare width, as fractions of ``size``.
    closed : float
        Probability that one tunnel is plugged.
    clearance : float, metres
    connected : bool

    Returns
    -------
    Scenario
    """
    size = _size(size)
    n = _count(n, "n")
    max_tunnels = _count(max_tunnels, "max_tunnels")
    min_width = _positive(min_width, "min_width")
    max_width = _positive(max_width, "max_width")
    if not min_width <= max_width <= 0.2:
        raise ScenarioError(f"need min_width <= max_width <= 0.2, got {min_width} and {max_width}")
    closed = _fraction(closed, "closed")
    clearance = _clearance(clearance, size)
    if n > 20:
        raise ScenarioError(f"n (walls) must be at most 20 to leave room between them, got {n}")
    spacing = 0.7 * size / n

    def draw(rng: np.random.Generator) -> _Draft:
        xs = 0.15 * size + spacing * (np.arange(n) + 0.5) + rng.uniform(-0.15, 0.15, n) * spacing
        thick = size * rng.uniform(0.03, 0.07, n)
        thick = np.minimum(thick, 0.5 * spacing)
        rects: list[list[float]] = []
        tunnels: list[tuple[int, float, float]] = []  # wall, centre y, width
        for k in range(n):
            m = int(rng.integers(1, max_tunnels + 1))
            width = 2 * clearance + size * np.exp(rng.uniform(math.log(min_width), math.log(max_width), m))
            # heights apart by at least the widths plus a wall piece
            placed: list[tuple[float, float]] = []  # (centre y, width); a tunnel with no room is dropped
            for w in width.tolist():
                for _ in range(50):
                    y = float(rng.uniform(0.08 * size + w / 2, 0.92 * size - w / 2))
                    if all(abs(y - yo) > (w + wo) / 2 + 0.04 * size for yo, wo in placed):
                        placed.append((y, w))
                        break
            x0, x1 = float(xs[k] - thick[k] / 2), float(xs[k] + thick[k] / 2)
            bottom = 0.0
            for y, w in sorted(placed):
                rects.append([x0, bottom, x1, y - w / 2])
                tunnels.append((k, y, w))
                bottom = y + w / 2
            rects.append([x0, bottom, x1, size])
        if rng.random() < closed:
            per_wall = np.bincount([t[0] for t in tunnels], minlength=n)
            choices = [i for i, t in enumerate(tunnels) if not connected or per_wall[t[0]] > 1]
            if choices:
                k, y, w = tunnels[choices[int(rng.integers(len(choices)))]]
                plug = thick[k] / 4
                rects.append([float(xs[k] - plug / 2), y - w / 2, float(xs[k] + plug / 2), y + w / 2])
        start = (0.05 * size, float(rng.uniform(0.1, 0.9) * size))
        goal = (0.95 * size, float(rng.uniform(0.1, 0.9) * size))
        return _Draft(_rectangles(np.asarray(rects)), start, goal)

    params = {"n": n, "max_tunnels": max_tunnels, "min_width": min_width, "max_width": max_width, "closed": closed}
    return _finish("narrow_tunnels", seed, params, draw, size=size, clearance=clearance, connected=connected)


def branching_corridors(
    *,
    seed: Seed,
    size: float = 1.0,
    n: int = 14,
    width: float = 0.05,
    clearance: float = 0.0,
    connected: bool = True,
) -> Scenario:
    """A tree of corridors carved out of solid: branches, bends and dead ends.

    Corridor segments (axis-aligned, ``width x size`` wide) grow as a tree
    from a root on the left: each new one branches off the side of an
    existing one or turns at its free end, and keeps at least half a width of
    wall from every other corridor, so the free space is the tree and nothing
    else. The solid is the domain minus the corridors, cut along a 3 x 3 grid
    into polygons. Start is the root's open end, goal the corridor end
    farthest from it; every other leaf is a dead end.

    Parameters
    ----------
    seed : int or numpy.random.Generator
    size : float, metres
    n : int
        Corridor segments wanted (fewer when the domain fills up).
    width : float
        Free width of a corridor, as a fraction of ``size``; widened to
        ``2 clearance + 0.01 size`` if narrower.
    clearance : float, metres
    connected : bool
        Accepted for a uniform interface; the tree is connected by construction.

    Returns
    -------
    Scenario
    """
    size = _size(size)
    n = _count(n, "n")
    width = _positive(width, "width")
    if width > 0.2:
        raise ScenarioError(f"width must be at most 0.2 (a fraction of size), got {width}")
    clearance = _clearance(clearance, size)
    w = max(width * size, 2 * clearance + 0.01 * size)
    margin = w
    lo_lim, hi_lim = margin, size - margin

    def draw(rng: np.random.Generator) -> _Draft:
        # segment: a (start point), direction (unit axis vector), length
        seg_a: list[FloatArray] = []
        seg_d: list[FloatArray] = []
        seg_len: list[float] = []
        end_used: list[bool] = []

        def box_of(a: FloatArray, b: FloatArray) -> FloatArray:
            out: FloatArray = np.r_[np.minimum(a, b) - w / 2, np.maximum(a, b) + w / 2]
            return out

        a0 = np.array([margin + w / 2, rng.uniform(0.2, 0.8) * size])
        d0 = np.array([1.0, 0.0])
        l0 = float(rng.uniform(0.2, 0.35) * size)
        seg_a.append(a0)
        seg_d.append(d0)
        seg_len.append(l0)
        end_used.append(False)
        boxes = box_of(a0, a0 + d0 * l0)[None, :]
        for _ in range(60 * n):
            if len(seg_a) >= n:
                break
            p = int(rng.integers(len(seg_a)))
            turn_at_end = not end_used[p] and rng.random() < 0.4
            perp = np.array([seg_d[p][1], seg_d[p][0]]) * (1.0 if rng.random() < 0.5 else -1.0)
            if turn_at_end:
                t = seg_len[p]
            else:
                if seg_len[p] < 4 * w:
                    continue
                t = float(rng.uniform(1.5 * w, seg_len[p] - 1.5 * w))
            a = seg_a[p] + seg_d[p] * t
            length = float(rng.uniform(0.08, 0.3) * size)
            b = a + perp * length
            if not (lo_lim + w / 2 <= b[0] <= hi_lim - w / 2 and lo_lim + w / 2 <= b[1] <= hi_lim - w / 2):
                continue
            # the part beyond one width from the parent must keep half a width of wall from every corridor
            tail = box_of(a + perp * 2.0 * w, b)
            if length <= 3.0 * w or np.any(_box_box_distance(tail, boxes) < w / 2):
                continue
            seg_a.append(a)
            seg_d.append(perp)
            seg_len.append(length)
            end_used.append(False)
            if turn_at_end:
                end_used[p] = True
            boxes = np.vstack([boxes, box_of(a, b)])
        ends = np.array([a + d * length for a, d, length in zip(seg_a, seg_d, seg_len)])
        goal_pt = ends[int(np.argmax(np.hypot(*(ends - a0).T)))]  # the corridor end farthest from the start
        free = shapely.union_all(shapely.box(boxes[:, 0], boxes[:, 1], boxes[:, 2], boxes[:, 3]))
        solid = shapely.difference(shapely.box(0.0, 0.0, size, size), free)
        cuts = np.linspace(0.0, size, 4)
        cells = [shapely.box(cuts[i], cuts[j], cuts[i + 1], cuts[j + 1]) for j in range(3) for i in range(3)]
        obstacles: list[Shape] = []
        for cell in cells:
            for part in shapely.get_parts(shapely.intersection(solid, cell)):
                if part.geom_type != "Polygon" or part.area <= 0:
                    continue
                part = shapely.simplify(part, 0.0)  # drop collinear vertices left by the cuts
                holes = tuple(_ring(r.coords) for r in part.interiors)
                obstacles.append(Polygon(_ring(part.exterior.coords), holes))
        return _Draft(obstacles, (float(a0[0]), float(a0[1])), (float(goal_pt[0]), float(goal_pt[1])))

    params = {"n": n, "width": width}
    return _finish("branching_corridors", seed, params, draw, size=size, clearance=clearance, connected=connected)


# ---------------------------------------------------------------------------
# more families
# ---------------------------------------------------------------------------


def forest(
    *,
    seed: Seed,
    size: float = 10.0,
    n: int = 200,
    coverage: float = 0.25,
    clearance: float = 0.0,
    connected: bool = True,
) -> Scenario:
    """Mixed shapes scattered at random: circles, rectangles, rotated rectangles, convex and concave polygons.

    Shares: 35 % circles, 25 % axis-aligned rectangles, 15 % rotated
    rectangles, 15 % convex polygons (5-8 vertices), 10 % concave star
    polygons (4-6 points). Sizes are scaled so the obstacles cover
    ``coverage`` of the domain (summed before overlaps). Shapes near start
    and goal are dropped. Vectorized: 10 000 obstacles, proven connected,
    take a few tenths of a second.

    Parameters
    ----------
    seed : int or numpy.random.Generator
    size : float, metres
    n : int
        Number of obstacles before those near start and goal are dropped.
    coverage : float
        Density: fraction of the domain covered, summed before overlaps.
    clearance : float, metres
    connected : bool

    Returns
    -------
    Scenario
    """
    size = _size(size)
    n = _count(n, "n")
    coverage = _fraction(coverage, "coverage", upper=0.6)
    clearance = _clearance(clearance, size)

    def draw(rng: np.random.Generator) -> _Draft:
        start, goal = _corner_ends(rng, size)
        kind = rng.choice(5, size=n, p=[0.35, 0.25, 0.15, 0.15, 0.10])
        centers = rng.random((n, 2)) * size
        scale = rng.uniform(0.6, 1.4, n)  # relative sizes, rescaled below
        aspect = rng.uniform(0.3, 1.0, n)  # rectangles: height / width
        theta = rng.uniform(0.0, math.pi, n)
        n_vert = rng.integers(5, 9, n)  # convex polygons
        n_points = rng.integers(4, 7, n)  # stars
        inner = rng.uniform(0.35, 0.6, n)
        jitter = rng.uniform(-0.3, 0.3, (n, 12))
        # areas at scale 1: circle pi s^2; rectangle (2s)(2s aspect); regular k-gon (k/2) sin(2 pi/k) s^2;
        # star with 2k points ~ k sin(pi/k) s^2 inner
        s2 = scale**2
        area = np.select(
            [kind == 0, (kind == 1) | (kind == 2), kind == 3, kind == 4],
            [math.pi * s2, 4 * aspect * s2, n_vert / 2 * np.sin(2 * np.pi / n_vert) * s2,
             n_points * np.sin(np.pi / n_points) * inner * s2],
        )
        s = scale * math.sqrt(coverage * size * size / area.sum())
        obstacles: list[Shape] = []
        half = np.c_[s, s * aspect]
        # circles
        m = kind == 0
        bounds = np.c_[centers - s[:, None], centers + s[:, None]]
        keep = clearance + 0.02 * size
        clear = _clear_ends(bounds, start, goal, keep)
        m = (kind == 0) & clear
        obstacles += _circles(centers[m], s[m])
        m = (kind == 1) & clear
        obstacles += _rectangles(np.clip(np.c_[centers[m] - half[m], centers[m] + half[m]], 0.0, size))
        m = np.flatnonzero((kind == 2) & clear)
        if m.size:
            corner = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], dtype=float)
            local = corner[None, :, :] * half[m, None, :]
            c, si = np.cos(theta[m])[:, None], np.sin(theta[m])[:, None]
            rot = np.stack([c * local[..., 0] - si * local[..., 1], si * local[..., 0] + c * local[..., 1]], axis=-1)
            obstacles += _trusted_polygons(centers[m, None, :] + rot)
        for k in range(5, 9):  # convex: points on a circle at jittered angles
            m = np.flatnonzero((kind == 3) & clear & (n_vert == k))
            if m.size:
                ang = theta[m, None] + 2 * np.pi * (np.arange(k)[None, :] + 0.45 * jitter[m, :k]) / k
                ring = centers[m, None, :] + s[m, None, None] * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
                obstacles += _trusted_polygons(ring)
        for k in range(4, 7):  # concave: stars, radii alternating s and inner * s
            m = np.flatnonzero((kind == 4) & clear & (n_points == k))
            if m.size:
                j = np.arange(2 * k)
                ang = theta[m, None] + np.pi * (j[None, :] + 0.3 * jitter[m, : 2 * k]) / k
                rad = s[m, None] * np.where(j % 2 == 0, 1.0, inner[m, None])
                ring = centers[m, None, :] + rad[..., None] * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
                obstacles += _trusted_polygons(ring)
        return _Draft(obstacles, start, goal)

    params = {"n": n, "coverage": coverage}
    return _finish("forest", seed, params, draw, size=size, clearance=clearance, connected=connected)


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
    size = _size(size)
    n = _count(n, "n", at_least=2)
    wall = _positive(wall, "wall")
    if wall > 0.5:
        raise ScenarioError(f"wall must be at most 0.5 (a fraction of the cell), got {wall}")
    if n > 200:
        raise ScenarioError(f"n must be at most 200 cells a side, got {n}")
    clearance = _clearance(clearance, size)
    cell = size / n
    t = wall * cell
    if cell - t <= 2 * clearance:
        raise ScenarioError(
            f"clearance {clearance:g} does not fit the maze's corridors ({cell - t:g} wide); lower n or wall"
        )

    def draw(rng: np.random.Generator) -> _Draft:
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
        return _Draft(_rectangles(np.asarray(rects).reshape(-1, 4)), start, goal)

    params = {"n": n, "wall": wall}
    return _finish("maze", seed, params, draw, size=size, clearance=clearance, connected=connected)


def office(
    *,
    seed: Seed,
    size: float = 10.0,
    n: int = 8,
    door: float = 0.09,
    furniture: int = 3,
    clearance: float = 0.0,
    connected: bool = True,
) -> Scenario:
    """Rooms on both sides of a hallway, door gaps, furniture (boxes and round tables) inside.

    A hallway runs across the domain; ``ceil(n / 2)`` rooms of random widths
    lie above it and the rest below, each with a door onto the hallway and,
    now and then, a door to its neighbour. Each room holds up to
    ``furniture`` desks (rectangles, some turned) and up to ``furniture``
    round tables or plants (circles), kept off its door. Start is in the
    upper-left room, goal in the lower-right one.

    Parameters
    ----------
    seed : int or numpy.random.Generator
    size : float, metres
    n : int
        Number of rooms (>= 2).
    door : float
        Door width as a fraction of ``size`` (widened to fit the clearance).
    furniture : int
        Most desks, and most circles, a room holds.
    clearance : float, metres
    connected : bool

    Returns
    -------
    Scenario
    """
    size = _size(size)
    n = _count(n, "n", at_least=2)
    if n > 40:
        raise ScenarioError(f"n must be at most 40 rooms, got {n}")
    door = _positive(door, "door")
    if door > 0.2:
        raise ScenarioError(f"door must be at most 0.2 (a fraction of size), got {door}")
    furniture = _count(furniture, "furniture", at_least=0)
    clearance = _clearance(clearance, size)
    t = 0.012 * size  # wall thickness
    dw = max(door * size, 2 * clearance + 0.03 * size)
    n_top = (n + 1) // 2
    n_bottom = n - n_top
    # the narrowest room the widths below can draw must hold its door and a valid start/goal
    narrowest = size * 0.7 / (0.7 + 1.3 * (n_top - 1))
    if narrowest < max(dw + 2 * t, 2 * (t + clearance + 0.01 * size)) + 0.01 * size:
        raise ScenarioError(
            f"{n} rooms do not fit a {size:g} m office with doors {dw:g} m wide and clearance {clearance:g}: "
            "lower n or the clearance, or raise size"
        )

    def room_widths(rng: np.random.Generator, k: int) -> FloatArray:
        w = rng.uniform(0.7, 1.3, k)
        edges: FloatArray = np.r_[0.0, np.cumsum(w) / w.sum()] * size
        return edges

    def draw(rng: np.random.Generator) -> _Draft:
        h0 = size * rng.uniform(0.4, 0.46)
        h1 = h0 + size * rng.uniform(0.12, 0.16)  # hallway y in [h0, h1]
        rects: list[list[float]] = []
        rooms: list[tuple[float, float, float, float, float, bool]] = []  # x0, y0, x1, y1, door x, top
        doors: list[tuple[float, float]] = []  # door centres (for keeping furniture off them)
        for top, k in ((True, n_top), (False, n_bottom)):
            if k == 0:
                continue
            edges = room_widths(rng, k)
            # the hallway wall on this side, with one door per room
            wy0, wy1 = (h1, h1 + t) if top else (h0 - t, h0)
            x = 0.0
            for r in range(k):
                a, b = edges[r] + t, edges[r + 1] - t
                dx = float(rng.uniform(a + dw / 2, max(a + dw / 2, b - dw / 2)))
                rects.append([x, wy0, dx - dw / 2, wy1])
                x = dx + dw / 2
                doors.append((dx, (wy0 + wy1) / 2))
                ry0, ry1 = (wy1, size) if top else (0.0, wy0)
                rooms.append((float(edges[r]), ry0, float(edges[r + 1]), ry1, dx, top))
            rects.append([x, wy0, size, wy1])
            # walls between rooms, sometimes with a door
            ry0, ry1 = (h1 + t, size) if top else (0.0, h0 - t)
            for e in edges[1:-1]:
                if rng.random() < 0.3 and ry1 - ry0 > 2 * dw:
                    dy = float(rng.uniform(ry0 + dw, ry1 - dw))
                    rects.append([e - t / 2, ry0, e + t / 2, dy - dw / 2])
                    rects.append([e - t / 2, dy + dw / 2, e + t / 2, ry1])
                    doors.append((float(e), dy))
                else:
                    rects.append([e - t / 2, ry0, e + t / 2, ry1])
        walls = np.asarray(rects)
        walls = walls[(walls[:, 2] - walls[:, 0] > 1e-9 * size) & (walls[:, 3] - walls[:, 1] > 1e-9 * size)]
        # furniture, kept `gap` off the walls and out of the squares in front of the doors
        gap = max(0.04 * size, 2 * clearance + 0.02 * size)
        desks: list[list[float]] = []
        discs: list[tuple[float, float, float]] = []
        for x0, y0, x1, y1, _, _ in rooms:
            ix0, iy0, ix1, iy1 = x0 + t / 2 + gap, y0 + gap, x1 - t / 2 - gap, y1 - gap
            if ix1 - ix0 < 0.1 * size or iy1 - iy0 < 0.1 * size:
                continue
            placed: list[list[float]] = []
            wanted = int(rng.integers(0, furniture + 1)), int(rng.integers(0, furniture + 1))
            for kind, count in enumerate(wanted):
                for _ in range(count):
                    for _ in range(20):
                        if kind == 0:
                            w, hgt = size * rng.uniform(0.06, 0.14), size * rng.uniform(0.04, 0.07)
                            if rng.random() < 0.5:
                                w, hgt = hgt, w
                            cx, cy = rng.uniform(ix0 + w / 2, max(ix0 + w / 2, ix1 - w / 2)), \
                                rng.uniform(iy0 + hgt / 2, max(iy0 + hgt / 2, iy1 - hgt / 2))
                            box = [cx - w / 2, cy - hgt / 2, cx + w / 2, cy + hgt / 2]
                        else:
                            rad = size * rng.uniform(0.015, 0.035)
                            cx, cy = rng.uniform(ix0 + rad, ix1 - rad), rng.uniform(iy0 + rad, iy1 - rad)
                            box = [cx - rad, cy - rad, cx + rad, cy + rad]
                        bb = np.asarray(box)
                        if box[0] < ix0 or box[2] > ix1 or box[1] < iy0 or box[3] > iy1:
                            continue
                        near_door = any(_box_point_distance(bb[None, :], d)[0] < dw + gap for d in doors)
                        near_other = bool(placed) and bool(np.any(_box_box_distance(bb, np.asarray(placed)) < gap))
                        if near_door or near_other:
                            continue
                        placed.append(box)
                        if kind == 0:
                            desks.append(box)
                        else:
                            discs.append((cx, cy, rad))
                        break
        first = rooms[0]
        last = rooms[-1]

        def free_point(room: tuple[float, float, float, float, float, bool]) -> tuple[float, float]:
            x0, y0, x1, y1 = room[:4]
            m = t + clearance + 0.01 * size
            obstacles_b = np.asarray(desks + [[x - r, y - r, x + r, y + r] for x, y, r in discs]).reshape(-1, 4)
            for _ in range(100):
                p = (float(rng.uniform(x0 + m, x1 - m)), float(rng.uniform(y0 + m, y1 - m)))
                if not obstacles_b.size or np.all(_box_point_distance(obstacles_b, p) > clearance + 0.02 * size):
                    return p
            return ((x0 + x1) / 2, (y0 + y1) / 2)

        start = free_point(first)
        goal = free_point(last)
        obstacles = _rectangles(walls) + _rectangles(np.asarray(desks).reshape(-1, 4))
        if discs:
            d = np.asarray(discs)
            obstacles += _circles(d[:, :2], d[:, 2])
        return _Draft(obstacles, start, goal)

    params = {"n": n, "door": door, "furniture": furniture}
    return _finish("office", seed, params, draw, size=size, clearance=clearance, connected=connected)


# ---------------------------------------------------------------------------
# entry point
# ---------------------------------------------------------------------------

#: kind -> generator function (all take ``seed``, ``size``, ``n``, ``clearance``, ``connected``)
GENERATORS: dict[str, Callable[..., Scenario]] = {
    "balls_and_walls": balls_and_walls,
    "narrow_tunnels": narrow_tunnels,
    "branching_corridors": branching_corridors,
    "forest": forest,
    "maze": maze,
    "office": office,
}


def generate(kind: str, *, seed: Seed, size: float | None = None, n: int | None = None, **params: Any) -> Scenario:
    """A world of family ``kind`` from ``seed``: the same seed gives the same scenario.

    Parameters
    ----------
    kind : str
        One of :data:`GENERATORS` (``-`` may stand for ``_``).
    seed : int or numpy.random.Generator
    size : float, metres, optional
        Side of the square domain; the family's default when None.
    n : int, optional
        The family's count (obstacles, walls, segments, cells a side or rooms).
    **params
        Further keywords of the family's function (``clearance``,
        ``connected``, ``coverage``, ...).

    Raises
    ------
    ScenarioError
        Unknown kind or parameter, a value out of range, or no valid world
        within :data:`MAX_ATTEMPTS` draws.
    """
    import inspect

    key = str(kind).replace("-", "_")
    fn = GENERATORS.get(key)
    if fn is None:
        raise ScenarioError(f"unknown generator {kind!r}; choose one of {', '.join(GENERATORS)}")
    if size is not None:
        params["size"] = size
    if n is not None:
        params["n"] = n
    accepted = set(inspect.signature(fn).parameters)
    unknown = sorted(set(params) - accepted)
    if unknown:
        raise ScenarioError(
            f"{key} has no parameter {', '.join(map(repr, unknown))}; "
            f"it takes {', '.join(sorted(accepted - {'seed'}))}"
        )
    return fn(seed=seed, **params)
