"""The footprint fuzz's worlds (``benchmarks/footprint_fuzz.py``): seeded random scenarios and footprints.

World ``k`` of seed ``S`` is :func:`fuzz_world` ``(S, k)``, every random choice drawn from
``np.random.default_rng([S, k])``; the families and footprints are described in
``footprint_fuzz.py``'s notes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

FAMILIES = ("clutter", "gap", "corridor", "thin", "small")
FOOTPRINTS = ("rect", "convex", "L", "U", "star")


@dataclass(frozen=True)
class FuzzWorld:
    """One fuzz case: the scenario, the footprint (robot frame), its kind, the clearance, yaws."""

    seed: int
    index: int
    family: str
    scenario: Any
    footprint: Any  # Footprint
    kind: str
    clearance: float
    start_yaw: float | None
    goal_yaw: float | None

    @property
    def yaws(self) -> dict[str, float]:
        return {k: v for k, v in (("start_yaw", self.start_yaw), ("goal_yaw", self.goal_yaw)) if v is not None}


def random_footprint(rng: np.random.Generator) -> tuple[str, Any]:
    """A footprint of a random kind and size, its origin (the path's point) off its centre."""
    from splinepath.errors import ScenarioError
    from splinepath.motion.footprint import Footprint

    kind = str(rng.choice(FOOTPRINTS))
    for _ in range(100):
        length, width = float(rng.uniform(0.25, 0.9)), float(rng.uniform(0.15, 0.6))
        front = length * float(rng.uniform(0.3, 0.7))
        back, hw = length - front, width / 2
        dy = float(rng.uniform(-0.15, 0.15)) * width
        if kind == "rect":
            pts = [[front, hw], [-back, hw], [-back, -hw], [front, -hw]]
        elif kind == "convex":
            ang = np.sort(rng.uniform(0, 2 * math.pi, int(rng.integers(5, 10))))
            rad = rng.uniform(0.75, 1.0, ang.size)
            raw = np.column_stack([0.5 * length * rad * np.cos(ang), hw * rad * np.sin(ang)])
            import shapely

            hull = shapely.MultiPoint(raw).convex_hull
            if hull.geom_type != "Polygon":
                continue
            pts = (np.asarray(hull.exterior.coords)[:-1] + [front - 0.5 * length, 0.0]).tolist()
        elif kind == "L":
            x1, y1 = -back + length * float(rng.uniform(0.3, 0.8)), -hw + width * float(rng.uniform(0.3, 0.7))
            pts = [[-back, -hw], [front, -hw], [front, y1], [x1, y1], [x1, hw], [-back, hw]]
        elif kind == "U":  # a fork: open to the front, the gap 0.2-0.6 of the width
            g = hw * float(rng.uniform(0.2, 0.6))
            x1 = -back + length * float(rng.uniform(0.15, 0.7))
            pts = [[front, hw], [-back, hw], [-back, -hw], [front, -hw], [front, -g], [x1, -g], [x1, g], [front, g]]
        else:  # star-shaped about the origin
            n = int(rng.integers(5, 13))
            ang = np.sort(rng.uniform(0, 2 * math.pi, n))
            gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * math.pi]]))
            if gaps.min() < 0.15 or gaps.max() > math.pi - 0.1:
                continue
            rad = rng.uniform(0.35, 1.0, n)
            pts = np.column_stack([front * rad * np.cos(ang), hw * rad * np.sin(ang)]).tolist()
            dy = 0.0
        pts = [[float(x), float(y) - dy] for x, y in pts]
        if rng.random() < 0.85:  # mostly well inside: within half the largest inscribed circle's radius of its centre
            import shapely

            poly = shapely.Polygon(pts)
            if not poly.is_valid:
                continue
            mic = np.asarray(shapely.maximum_inscribed_circle(poly).coords)
            r = 0.5 * float(np.hypot(*(mic[1] - mic[0]))) * math.sqrt(float(rng.random()))
            a = float(rng.uniform(0, 2 * math.pi))
            o = mic[0] + r * np.array([math.cos(a), math.sin(a)])
            pts = [[x - float(o[0]), y - float(o[1])] for x, y in pts]
        try:
            return kind, Footprint(pts)
        except ScenarioError:
            continue
    raise RuntimeError("no footprint drawn")  # pragma: no cover


def body_width(fp: Any) -> float:
    """The footprint's width across its heading (its y extent): what a straight passage must
    exceed for the body, driving forward, to pass it straight."""
    y = fp.points[:, 1]
    return float(y.max() - y.min())


def _random_polygon(rng: np.random.Generator, cx: float, cy: float, size: float) -> list[list[float]]:
    """A convex or star-shaped polygon about (cx, cy), about ``size`` across."""
    n = int(rng.integers(3, 9))
    while True:
        ang = np.sort(rng.uniform(0, 2 * math.pi, n))
        gaps = np.diff(np.concatenate([ang, [ang[0] + 2 * math.pi]]))
        if gaps.min() > 0.2 and gaps.max() < math.pi - 0.1:  # star-shaped about the centre: simple
            break
    rad = 0.5 * size * (rng.uniform(0.8, 1.0, n) if rng.random() < 0.5 else rng.uniform(0.3, 1.0, n))
    return [[cx + r * math.cos(a), cy + r * math.sin(a)] for a, r in zip(ang, rad)]


def _wall(rng: np.random.Generator, x: float, y: float, length: float, thick: float, angle: float) -> tuple:
    """A wall centred at (x, y): an axis-aligned rectangle when ``angle`` is 0, else a polygon."""
    if angle == 0.0:
        return ("rect", x - length / 2, y - thick / 2, x + length / 2, y + thick / 2)
    c, s = math.cos(angle), math.sin(angle)
    corners = [(-length / 2, -thick / 2), (length / 2, -thick / 2), (length / 2, thick / 2), (-length / 2, thick / 2)]
    return ("poly", [[x + c * u - s * v, y + s * u + c * v] for u, v in corners])


def _rotated(ob: tuple, centre: tuple[float, float], angle: float) -> tuple:
    c, s = math.cos(angle), math.sin(angle)

    def rot(x: float, y: float) -> list[float]:
        dx, dy = x - centre[0], y - centre[1]
        return [centre[0] + c * dx - s * dy, centre[1] + s * dx + c * dy]

    if ob[0] == "circle":
        return ("circle", *rot(ob[1], ob[2]), ob[3])
    if ob[0] == "rect":
        _, x0, y0, x1, y1 = ob
        return ("poly", [rot(x0, y0), rot(x1, y0), rot(x1, y1), rot(x0, y1)])
    return ("poly", [rot(x, y) for x, y in ob[1]])


def _shape(ob: tuple) -> Any:
    import splinepath as sp

    if ob[0] == "rect":
        return sp.Rectangle(*(float(v) for v in ob[1:]))
    if ob[0] == "circle":
        return sp.Circle((float(ob[1]), float(ob[2])), float(ob[3]))
    return sp.Polygon([tuple(map(float, v)) for v in ob[1]])


def _obstacles(rng: np.random.Generator, family: str, w: float, h: float, width: float,
               room: float) -> tuple[list[tuple], tuple]:
    """The family's obstacles (as tuples) and the x-ranges of start and goal (those of a wall or a
    corridor ``room`` away from it, or less where the domain is short)."""
    obs: list[tuple] = []
    sides = ((0.2, w - 0.2), (0.2, w - 0.2))

    def clutter(n: int, lo: float = 0.05, hi: float = 0.8) -> None:
        for _ in range(n):
            x, y, size = float(rng.uniform(0, w)), float(rng.uniform(0, h)), float(rng.uniform(lo, hi))
            r = rng.random()
            if r < 0.4:
                a = size * float(rng.uniform(0.2, 1.0))
                obs.append(("rect", x, y, min(x + size, w), min(y + a, h)))
            elif r < 0.7:
                obs.append(("circle", x, y, size / 2))
            else:
                obs.append(("poly", _random_polygon(rng, x, y, size)))

    def small(n: int) -> None:
        for _ in range(n):
            x, y, size = float(rng.uniform(0, w)), float(rng.uniform(0, h)), float(rng.uniform(0.005, 0.05))
            obs.append(("circle", x, y, size / 2) if rng.random() < 0.5 else ("rect", x, y, x + size, y + size))

    thin = lambda: float(rng.uniform(0.01, 0.05))  # noqa: E731
    if family == "clutter":
        clutter(int(rng.integers(3, 11)))
    elif family == "gap":
        xw = float(rng.uniform(0.4, 0.6)) * w
        t = thin() if rng.random() < 0.5 else float(rng.uniform(0.1, 0.4))
        gw = width * float(rng.uniform(0.85, 1.5))
        yg = float(rng.uniform(0.1, 0.9)) * (h - gw)
        obs += [("rect", xw - t / 2, 0.0, xw + t / 2, yg), ("rect", xw - t / 2, yg + gw, xw + t / 2, h)]
        if rng.random() < 0.3:  # a second gap, wider or narrower
            g2 = width * float(rng.uniform(0.7, 1.8))
            y2 = float(rng.uniform(0.0, 1.0)) * (h - g2)
            top = obs.pop()
            bottom = obs.pop()
            for ob in (bottom, top):
                lo, hi = ob[2], ob[4]
                if lo < y2 and y2 + g2 < hi:  # cut it
                    obs += [("rect", ob[1], lo, ob[3], y2), ("rect", ob[1], y2 + g2, ob[3], hi)]
                else:
                    obs.append(ob)
        clutter(int(rng.integers(0, 5)), 0.05, 0.5)
        sides = ((0.2, max(0.25, xw - t / 2 - room)), (min(w - 0.25, xw + t / 2 + room), w - 0.2))
    elif family == "corridor":
        cw = width * float(rng.uniform(0.9, 1.6))
        x0, x1 = float(rng.uniform(0.2, 0.35)) * w, float(rng.uniform(0.65, 0.8)) * w
        yc = float(rng.uniform(0.35, 0.65)) * h
        t = thin() if rng.random() < 0.5 else float(rng.uniform(0.1, 0.5))
        obs += [("rect", x0, yc + cw / 2, x1, min(yc + cw / 2 + t, h)),
                ("rect", x0, max(yc - cw / 2 - t, 0.0), x1, yc - cw / 2)]
        if rng.random() < 0.5:  # close the sides, so that the corridor is the way
            obs += [("rect", x0, yc + cw / 2 + t, x0 + t, h), ("rect", x0, 0.0, x0 + t, yc - cw / 2 - t)]
        clutter(int(rng.integers(0, 4)), 0.05, 0.4)
        sides = ((0.2, max(0.25, x0 - room)), (min(w - 0.25, x1 + room), w - 0.2))
    elif family == "thin":
        for _ in range(int(rng.integers(2, 7))):
            angle = 0.0 if rng.random() < 0.5 else float(rng.uniform(0, math.pi))
            obs.append(_wall(rng, float(rng.uniform(0, w)), float(rng.uniform(0, h)), float(rng.uniform(0.4, 2.5)),
                             thin(), angle))
    else:
        small(int(rng.integers(10, 41)))
        clutter(int(rng.integers(0, 3)), 0.05, 0.4)
    if family != "small" and rng.random() < 0.7:
        small(int(rng.integers(1, 8)))
    if rng.random() < 0.25:  # some worlds turned about the centre (their boxes become polygons)
        angle = float(rng.uniform(-0.6, 0.6))
        obs = [_rotated(ob, (w / 2, h / 2), angle) for ob in obs]
    return obs, sides


def _fits(checker: Any, fp: Any, p: np.ndarray, heads: np.ndarray) -> np.ndarray:
    """The headings (of ``heads``) at which the footprint at ``p`` keeps the checker's clearance."""
    return heads[checker.polygons_valid(fp.posed(np.full(heads.size, p[0]), np.full(heads.size, p[1]), heads))]


def fuzz_world(seed: int, index: int) -> FuzzWorld:
    """World ``index`` of ``seed`` (see the module's notes): the same numbers give the same world."""
    import shapely

    import splinepath as sp
    from splinepath.world.collision import CollisionChecker

    rng = np.random.default_rng([seed, index])
    family = str(rng.choice(FAMILIES))
    kind, fp = random_footprint(rng)
    w, h = float(rng.uniform(3.0, 6.0)), float(rng.uniform(2.5, 4.5))
    clearance = 0.0 if rng.random() < 0.75 else float(rng.uniform(0.005, 0.03))
    obs, sides = _obstacles(rng, family, w, h, body_width(fp), fp.radius + 0.1)
    shapes = [_shape(ob) for ob in obs]
    # the ends: drawn where the footprint fits at some heading, away from every obstacle
    geoms = shapely.union_all([shapely.Polygon(s.vertices) if isinstance(s, sp.Polygon) else
                               shapely.box(*s.bounds) if isinstance(s, sp.Rectangle) else
                               shapely.Point(s.center).buffer(s.radius) for s in shapes]) if shapes else None
    anchor = next(q for q in ((float(rng.uniform(0, w)), float(rng.uniform(0, h))) for _ in range(10_000))
                  if geoms is None or shapely.distance(shapely.Point(q), geoms) > 1e-3)
    checker = CollisionChecker(sp.Scenario((0.0, 0.0, w, h), anchor, anchor, shapes), clearance=clearance)
    heads = np.linspace(-math.pi, math.pi, 24, endpoint=False)
    ends: list[tuple[np.ndarray, np.ndarray]] = []
    for lo, hi in sides:
        best: tuple[float, np.ndarray, np.ndarray] = (-math.inf, np.array([lo, h / 2]), heads[:0])
        for _ in range(60):
            p = np.array([rng.uniform(lo, hi), rng.uniform(0.2, h - 0.2)])
            if ends and math.dist(p, ends[0][0]) < 0.5:
                continue
            d = float(shapely.distance(shapely.Point(p), geoms)) if geoms is not None else 1.0
            if d <= fp.inscribed_radius + clearance + 1e-3:
                if d > best[0] and d > 1e-3:
                    best = (d, p, heads[:0])
                continue
            ok = _fits(checker, fp, p, heads)
            if ok.size:
                best = (math.inf, p, ok)
                break
        ends.append((best[1], best[2]))
    yaws = []
    for _, ok in ends:  # a yaw the footprint fits at (jittered by less than a heading step), half of the time
        yaws.append(float(rng.choice(ok) + rng.uniform(-0.01, 0.01)) if ok.size and rng.random() < 0.5 else None)
    sc = sp.Scenario((0.0, 0.0, w, h), tuple(map(float, ends[0][0])), tuple(map(float, ends[1][0])), shapes,
                     name=f"footprint fuzz {seed}/{index} ({family})")
    return FuzzWorld(seed, index, family, sc, fp, kind, clearance, yaws[0], yaws[1])
