"""The office family: rooms along a hallway, with doors and furniture, in a domain of side 10 m by default."""

from __future__ import annotations

import numpy as np

from ...errors import ScenarioError
from ..scenario import Scenario
from .builders import FloatArray, box_box_distance, box_point_distance, circles, rectangles, with_area
from .checks import Seed, check_clearance, check_count, check_share, check_size
from .drafts import Draft, finish

__all__ = ["office"]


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
    size = check_size(size)
    n = check_count(n, "n", at_least=2)
    if n > 40:
        raise ScenarioError(f"n must be at most 40 rooms, got {n}")
    door = check_share(door, "door", upper=0.2, of="size")
    furniture = check_count(furniture, "furniture", at_least=0)
    clearance = check_clearance(clearance, size)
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

    def draw(rng: np.random.Generator) -> Draft:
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
        walls = with_area(walls, size)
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
                        near_door = any(box_point_distance(bb[None, :], d)[0] < dw + gap for d in doors)
                        near_other = bool(placed) and bool(np.any(box_box_distance(bb, np.asarray(placed)) < gap))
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
                if not obstacles_b.size or np.all(box_point_distance(obstacles_b, p) > clearance + 0.02 * size):
                    return p
            return ((x0 + x1) / 2, (y0 + y1) / 2)

        start = free_point(first)
        goal = free_point(last)
        obstacles = rectangles(walls) + rectangles(np.asarray(desks).reshape(-1, 4))
        if discs:
            d = np.asarray(discs)
            obstacles += circles(d[:, :2], d[:, 2])
        return Draft(obstacles, start, goal)

    params = {"n": n, "door": door, "furniture": furniture}
    return finish("office", seed, params, draw, size=size, clearance=clearance, connected=connected)

