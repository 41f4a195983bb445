"""Seeded random worlds for benchmarks/frontend.py and benchmarks/fuzz.py, and the curvature
allowance of issue 9 (an estimate; see :func:`allowance`).

Every world is a function of its seed only (``numpy.random.default_rng(seed)``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import splinepath as sp
from splinepath.world.collision import CollisionChecker
from splinepath.planners.exact.visibility import Arc, TangentPath

FAMILIES = ("mixed", "narrow", "corner", "thin_walls", "sealed")
CLEARANCES = (0.0, 0.0, 0.005, 0.01)
#: the passages family's (issue 23): gaps of width 2 R (1 + slack), slack log-uniform in this range
PASSAGE_SLACK = (1e-3, 0.2)


def _polygon(rng: np.random.Generator, x: float, y: float, size: float) -> sp.Polygon:
    """A star-shaped (often non-convex) polygon about (x, y)."""
    while True:
        n = int(rng.integers(3, 8))
        ang = np.sort(rng.uniform(0.0, 2 * math.pi, n))
        gaps = np.diff(np.r_[ang, ang[0] + 2 * math.pi])
        if gaps.min() < 0.05 or gaps.max() > 0.9 * math.pi:
            continue
        rad = rng.uniform(0.3, 1.0, n) * size
        try:
            return sp.Polygon([(x + r * math.cos(a), y + r * math.sin(a)) for a, r in zip(ang, rad)])
        except sp.SplinepathError:
            continue


def mixed_obstacles(rng: np.random.Generator, count: int, side: float, size: float) -> list[Any]:
    """``count`` rectangles, circles and polygons in a ``side`` square, typical size ``size``."""
    out: list[Any] = []
    for _ in range(count):
        kind = int(rng.integers(3))
        x, y = rng.uniform(0.0, side, 2)
        s = size * rng.uniform(0.3, 1.0)
        if kind == 0:
            w, h = s * rng.uniform(0.4, 1.6, 2)
            out.append(sp.Rectangle(x, y, min(x + w, side), min(y + h, side)) if x + w > x and y + h > y else None)
        elif kind == 1:
            out.append(sp.Circle((x, y), 0.5 * s))
        else:
            out.append(_polygon(rng, x, y, 0.6 * s))
    return [o for o in out if o is not None and _inside(o, side)]


def _inside(o: Any, side: float) -> bool:
    x0, y0, x1, y1 = o.bounds
    return x1 > x0 and y1 > y0 and x0 < side and y0 < side and x1 > 0 and y1 > 0


def _ends(rng: np.random.Generator, checker: CollisionChecker, side: float, tries: int = 200
          ) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """A valid start near the left and a valid goal near the right (or None)."""
    for _ in range(tries):
        s = (float(rng.uniform(0.02, 0.3) * side), float(rng.uniform(0.02, 0.98) * side))
        g = (float(rng.uniform(0.7, 0.98) * side), float(rng.uniform(0.02, 0.98) * side))
        if checker.points_valid(np.array([s, g])).all():
            return s, g
    return None


def fuzz_world(seed: int) -> tuple[str, sp.Scenario, float]:
    """(family, scenario, clearance) for fuzz seed ``seed``; always valid ends."""
    rng = np.random.default_rng(seed)
    family = FAMILIES[seed % len(FAMILIES)]
    clearance = float(rng.choice(CLEARANCES))
    unit = (0.0, 0.0, 1.0, 1.0)
    diag = math.sqrt(2.0)
    while True:
        obs: list[Any] = mixed_obstacles(rng, int(rng.integers(1, 13)), 1.0, 0.2)
        fixed_ends: tuple[tuple[float, float], tuple[float, float]] | None = None
        if family == "narrow":
            # A wall across the domain with one slit of free width 1e-4 .. 1e-2 of the diagonal.
            free = diag * 10 ** rng.uniform(-4, -2)
            x = float(rng.uniform(0.4, 0.6))
            t = float(rng.uniform(0.005, 0.05))
            y = float(rng.uniform(0.2, 0.8))
            half = clearance + free / 2
            obs = [o for o in obs if o.bounds[2] < x - 0.05 or o.bounds[0] > x + t + 0.05]
            obs += [sp.Rectangle(x, 0.0, x + t, y - half), sp.Rectangle(x, y + half, x + t, 1.0)]
        elif family == "corner":
            # A box; the start 1e-4 .. 1e-3 of the diagonal off one of its corners, outside.
            x0, y0 = rng.uniform(0.2, 0.45, 2)
            w, h = rng.uniform(0.1, 0.3, 2)
            box = sp.Rectangle(x0, y0, x0 + w, y0 + h)
            obs = [o for o in obs if not _overlap(o.bounds, (x0 - 0.05, y0 - 0.05, x0 + w + 0.05, y0 + h + 0.05))]
            obs.append(box)
            cx, cy = (x0, x0 + w)[int(rng.integers(2))], (y0, y0 + h)[int(rng.integers(2))]
            d = clearance + diag * 10 ** rng.uniform(-4, -3)
            sx, sy = np.sign(cx - (x0 + w / 2)), np.sign(cy - (y0 + h / 2))
            a = rng.uniform(0.1, 1.47)
            start = (float(cx + sx * d * math.cos(a)), float(cy + sy * d * math.sin(a)))
            goal = (float(rng.uniform(0.75, 0.98)), float(rng.uniform(0.02, 0.98)))
            fixed_ends = (start, goal)
        elif family == "thin_walls":
            # Walls of thickness 1e-4 .. 1e-2 of the diagonal, alternating from bottom and top.
            k = int(rng.integers(1, 5))
            t = diag * 10 ** rng.uniform(-4, -2)
            xs = np.linspace(0.2, 0.8, k)
            obs = [o for o in obs if all(o.bounds[2] < x - 0.03 or o.bounds[0] > x + t + 0.03 for x in xs)]
            for i, x in enumerate(xs):
                reach = float(rng.uniform(0.5, 0.85))
                obs.append(sp.Rectangle(x, 0.0, x + t, reach) if i % 2 == 0 else sp.Rectangle(x, 1 - reach, x + t, 1.0))
        elif family == "sealed":
            # The goal in a box of walls, closed or with a gap (open, or closed by the clearance).
            x0, y0 = rng.uniform(0.55, 0.65, 2)
            t = float(rng.uniform(0.005, 0.03))
            gap = float(rng.choice([0.0, 0.0, 2 * clearance + 1e-3, max(2 * clearance - 1e-3, 0.0), 0.05]))
            x1 = y1 = 0.95
            obs = [o for o in obs if not _overlap(o.bounds, (x0 - 0.02, y0 - 0.02, 1.0, 1.0))]
            obs += [sp.Rectangle(x0, y0, x1, y0 + t), sp.Rectangle(x0, y1 - t, x1, y1),
                    sp.Rectangle(x0, y0, x0 + t, y1)]
            if gap > 0:
                mid = (y0 + y1) / 2
                obs += [sp.Rectangle(x1 - t, y0, x1, mid - gap / 2), sp.Rectangle(x1 - t, mid + gap / 2, x1, y1)]
            else:
                obs.append(sp.Rectangle(x1 - t, y0, x1, y1))
            start = (float(rng.uniform(0.05, 0.4)), float(rng.uniform(0.05, 0.95)))
            fixed_ends = (start, ((x0 + x1) / 2, (y0 + y1) / 2))
        try:
            probe = sp.Scenario(unit, (0.5, 0.5), (0.5, 0.5), obs) if fixed_ends is None else sp.Scenario(
                unit, fixed_ends[0], fixed_ends[1], obs)
        except sp.SplinepathError:
            continue
        checker = CollisionChecker(probe, clearance=clearance)
        ends = fixed_ends if fixed_ends is not None else _ends(rng, checker, 1.0)
        if ends is None or not checker.points_valid(np.array(ends)).all():
            continue
        return family, sp.Scenario(unit, ends[0], ends[1], obs, name=f"fuzz-{seed}"), clearance


def passage_world(seed: int) -> tuple[str, sp.Scenario, float]:
    """(``"passages"``, scenario, clearance) for seed ``seed``: a rectangle world in metres whose
    passages are barely wider than the robot (issue 23).

    A domain of 4 .. 10 m by 3 .. 8 m, crossed by 1 .. 4 walls (vertical, 0.05 .. 0.4 m thick,
    so a gap is a doorway or a short corridor), each with 1 .. 2 gaps of width
    ``2 R (1 + slack)``, ``slack`` log-uniform in ``PASSAGE_SLACK``; disc clearance ``R``
    0.05 .. 0.3 m; 0 .. 8 random rectangles (benches, tables) off the walls; the start left of the
    first wall, the goal right of the last. Every coordinate is rounded to 0.1 mm, as a user's
    file would have it (the gap's width is then ``2 R (1 + slack)`` to 1e-4 m).
    """
    rng = np.random.default_rng(seed)
    clearance = float(round(rng.uniform(0.05, 0.3), 3))
    w = float(round(rng.uniform(4.0, 10.0), 1))
    h = float(round(rng.uniform(3.0, 8.0), 1))

    def r4(v: float) -> float:
        return float(round(v, 4))

    while True:
        k = int(rng.integers(1, 5))
        xs = np.sort(rng.uniform(0.2 * w, 0.8 * w, k))
        if k > 1 and np.diff(xs).min() < 4 * clearance + 0.5:
            continue
        obs: list[Any] = []
        for x in xs:
            t = float(rng.uniform(0.05, 0.4))
            n_gaps = int(rng.integers(1, 3))
            cuts = np.sort(rng.uniform(2 * clearance + 0.1, h - 2 * clearance - 0.1, n_gaps))
            if n_gaps > 1 and cuts[1] - cuts[0] < 4 * clearance + 0.2:
                cuts = cuts[:1]
            y = 0.0
            for c in cuts:
                gap = 2 * clearance * (1 + 10 ** rng.uniform(*np.log10(PASSAGE_SLACK)))
                lo = r4(c - gap / 2)
                obs.append(sp.Rectangle(r4(x), r4(y), r4(x + t), lo))
                y = r4(lo + gap)
            obs.append(sp.Rectangle(r4(x), r4(y), r4(x + t), h))
        for _ in range(int(rng.integers(0, 9))):
            bw, bh = rng.uniform(0.3, 1.5, 2)
            bx, by = rng.uniform(0.0, w - bw), rng.uniform(0.0, h - bh)
            box = (r4(bx), r4(by), r4(bx + bw), r4(by + bh))
            if any(_overlap(box, (x - 4 * clearance, -1.0, x + 0.4 + 4 * clearance, h + 1.0)) for x in xs):
                continue
            obs.append(sp.Rectangle(*box))
        s = (r4(rng.uniform(0.02, 0.9) * xs[0]), r4(rng.uniform(0.05, 0.95) * h))
        g = (r4(xs[-1] + 0.4 + rng.uniform(0.1, 0.98) * (w - xs[-1] - 0.4)), r4(rng.uniform(0.05, 0.95) * h))
        if g[0] >= w:
            continue
        try:
            sc = sp.Scenario((0.0, 0.0, w, h), s, g, obs, name=f"passages-{seed}")
        except sp.SplinepathError:
            continue
        if CollisionChecker(sc, clearance=clearance).points_valid(np.array([s, g])).all():
            return "passages", sc, clearance


#: the passages family's robots, by seed % 4: (objective, turn radius / clearance)
PASSAGE_ROBOTS = (("length", 0.0), ("time", 0.0), ("length", 2.0), ("time", 2.0))


def passage_robot(seed: int, clearance: float) -> dict[str, Any]:
    """The robot of passages world ``seed``: disc ``clearance``; the length or time objective
    (``v_max`` 0.5 m/s); no turn radius or one of 2 x the clearance (the lab's 0.15 / 0.3)."""
    objective, turn = PASSAGE_ROBOTS[seed % len(PASSAGE_ROBOTS)]
    out: dict[str, Any] = {"clearance": clearance}
    if objective == "time":
        out.update(objective="time", v_max=0.5)
    if turn:
        out["min_turn_radius"] = round(turn * clearance, 4)
    return out


def lab_world(variant: int = 0) -> sp.Scenario:
    """A 6 x 4 m lab (issue 23): outer walls, a partition with a doorway, benches along the walls,
    two tables in the middle; ``variant`` > 0 moves the door, the tables and the ends by a seeded
    few centimetres (a seeded search for the lab's failures)."""
    rng = np.random.default_rng(variant)
    j = (lambda s: float(round(rng.uniform(-s, s), 3))) if variant else (lambda s: 0.0)
    t = 0.1  # wall thickness
    door_y, door_w = 1.2 + j(0.6), 0.8 + j(0.3)
    px = 3.0 + j(0.4)
    obs = [
        sp.Rectangle(0.0, 0.0, 6.0, t), sp.Rectangle(0.0, 4.0 - t, 6.0, 4.0),  # outer walls
        sp.Rectangle(0.0, 0.0, t, 4.0), sp.Rectangle(6.0 - t, 0.0, 6.0, 4.0),
        sp.Rectangle(px, t, px + t, door_y), sp.Rectangle(px, door_y + door_w, px + t, 4.0 - t),  # partition
        sp.Rectangle(t, 4.0 - t - 0.6, 2.2 + j(0.2), 4.0 - t),  # bench along the top wall, left room
        sp.Rectangle(px + t, t, px + t + 1.6 + j(0.2), t + 0.6),  # bench along the bottom wall, right room
        sp.Rectangle(1.0 + j(0.2), 1.0 + j(0.2), 2.2 + j(0.2), 1.8 + j(0.2)),  # table, left room
        sp.Rectangle(4.2 + j(0.2), 2.0 + j(0.2), 5.2 + j(0.2), 2.8 + j(0.2)),  # table, right room
        sp.Rectangle(6.0 - t - 0.5, 3.0 + j(0.1), 6.0 - t, 4.0 - t),  # a cabinet
    ]
    start = (0.5 + j(0.2), 0.5 + j(0.2))
    goal = (5.5 + j(0.2), 1.2 + j(0.3))
    return sp.Scenario((0.0, 0.0, 6.0, 4.0), start, goal, obs, name=f"lab-{variant}")


def _overlap(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def random_world(seed: int, count: int, side: float = 10.0, coverage: float = 0.12) -> sp.Scenario:
    """``count`` mixed obstacles covering about ``coverage`` of a ``side`` square; valid ends near
    opposite corners."""
    rng = np.random.default_rng(seed)
    size = math.sqrt(coverage * side * side / count / 0.55)
    obs = mixed_obstacles(rng, count, side, size)
    while True:
        s = tuple(float(v) for v in rng.uniform(0.02, 0.12, 2) * side)
        g = tuple(float(v) for v in rng.uniform(0.88, 0.98, 2) * side)
        try:
            sc = sp.Scenario((0.0, 0.0, side, side), s, g, obs, name=f"random-{count}-{seed}")
        except sp.SplinepathError:  # an end inside an obstacle
            continue
        if CollisionChecker(sc).points_valid(np.array([s, g])).all():
            return sc


def allowance(path: TangentPath, turn_radius: float) -> float:
    """The curvature allowance of ``path`` at ``turn_radius`` (:func:`splinepath.methods.certified.front_end.curvature_allowance`)."""
    from splinepath.methods.certified.front_end import curvature_allowance

    return curvature_allowance(path, turn_radius)
