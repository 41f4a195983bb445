"""The paper's three families: balls and walls, narrow tunnels, branching corridors.

Its conclusions name them ("randomly set balls and walls, multiple narrow
tunnels, multiple branching corridors"); each lives in a domain of side 1 m
by default.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from ...errors import ScenarioError
from ..scenario import Scenario
from ..shapes import Polygon, Shape
from .builders import FloatArray, box_box_distance, circles, disc_boxes, rectangles, ring, with_area
from .checks import Seed, check_clearance, check_count, check_fraction, check_positive, check_share, check_size
from .drafts import Draft, clear_of_ends, corner_ends, finish

__all__ = ["balls_and_walls", "branching_corridors", "narrow_tunnels"]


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
        Guarantee that start and goal are connected (see
        :mod:`~splinepath.world.generate.connectivity`).

    Returns
    -------
    Scenario
    """
    size = check_size(size)
    n = check_count(n, "n")
    coverage = check_fraction(coverage, "coverage", upper=0.6)
    wall_fraction = check_fraction(wall_fraction, "wall_fraction")
    touching = check_fraction(touching, "touching")
    clearance = check_clearance(clearance, size)
    n_walls = int(round(n * wall_fraction))
    n_balls = n - n_walls

    def draw(rng: np.random.Generator) -> Draft:
        start, goal = corner_ends(rng, size)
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
        walls = with_area(walls, size)
        bm = clear_of_ends(disc_boxes(centers, radii), start, goal, clearance, size)
        wm = clear_of_ends(walls, start, goal, clearance, size)
        obstacles = circles(centers[bm], radii[bm]) + rectangles(walls[wm])
        return Draft(obstacles, start, goal)

    params = {"n": n, "coverage": coverage, "wall_fraction": wall_fraction, "touching": touching}
    return finish("balls_and_walls", seed, params, draw, size=size, clearance=clearance, connected=connected)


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
    size = check_size(size)
    n = check_count(n, "n")
    max_tunnels = check_count(max_tunnels, "max_tunnels")
    min_width = check_positive(min_width, "min_width")
    max_width = check_positive(max_width, "max_width")
    if not min_width <= max_width <= 0.2:
        raise ScenarioError(f"need min_width <= max_width <= 0.2, got {min_width} and {max_width}")
    closed = check_fraction(closed, "closed")
    clearance = check_clearance(clearance, size)
    if n > 20:
        raise ScenarioError(f"n (walls) must be at most 20 to leave room between them, got {n}")
    spacing = 0.7 * size / n

    def draw(rng: np.random.Generator) -> Draft:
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
        return Draft(rectangles(np.asarray(rects)), start, goal)

    params = {"n": n, "max_tunnels": max_tunnels, "min_width": min_width, "max_width": max_width, "closed": closed}
    return finish("narrow_tunnels", seed, params, draw, size=size, clearance=clearance, connected=connected)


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
    size = check_size(size)
    n = check_count(n, "n")
    width = check_share(width, "width", upper=0.2, of="size")
    clearance = check_clearance(clearance, size)
    w = max(width * size, 2 * clearance + 0.01 * size)
    margin = w
    lo_lim, hi_lim = margin, size - margin

    def draw(rng: np.random.Generator) -> Draft:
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
            if length <= 3.0 * w or np.any(box_box_distance(tail, boxes) < w / 2):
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
                holes = tuple(ring(r.coords) for r in part.interiors)
                obstacles.append(Polygon(ring(part.exterior.coords), holes))
        return Draft(obstacles, (float(a0[0]), float(a0[1])), (float(goal_pt[0]), float(goal_pt[1])))

    params = {"n": n, "width": width}
    return finish("branching_corridors", seed, params, draw, size=size, clearance=clearance, connected=connected)

