"""Issue 26's car search: free-space optimality, the parallel park, the sideways move, OMPL beside it.

    python benchmarks/car_search.py [--pairs 200] [--repeat 3] [--gaps 9,7,6] [--ompl 60]

Worlds: ``benchmarks/_car_worlds.py`` (the parking world's reading of the issue is in its notes).

* **Free space**: ``--pairs`` random start/goal poses in a free square (seed 0); per pair the car
  search's length against the Reeds–Shepp (Dubins, forward only) optimum, from OMPL's
  ``ReedsSheppStateSpace.distance`` when ``ompl`` imports, else from ours (equal to OMPL's to 1e-9:
  ``tests/test_reeds_shepp.py``). Target: ``optimum <= length <= max(1.03 optimum, optimum + 0.05 R)``.
* **Parallel parking**: the car (4.0 x 1.8 m, R = 4 m) between parked cars ``gap`` m apart
  (``--gaps``; 9 the issue's, the others tighter variants), from the lane 3.1 m out: length,
  cusps, expansions, time (median of ``--repeat`` warm runs; the first, cold in this process,
  shown apart), the free-space RS optimum (a lower bound), and an independent shapely check of
  every returned pose and each consecutive pair's hull.
* **Sideways**: the car 1.5 m sideways in free space, keeping its heading.
* ``--ompl S``: OMPL's BIT* on ``ReedsSheppStateSpace(R)`` with our footprint checker for ``S``
  seconds per parking world (run it with a Python that has ``ompl``).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import shapely

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from _car_worlds import RADIUS, free_pairs, free_world, parking, sideways  # noqa: E402

from splinepath.planners.se2.car_search import CarSearch, car_search  # noqa: E402
from splinepath.planners.se2.reeds_shepp import dubins_lengths, reeds_shepp_lengths  # noqa: E402
from splinepath.world.collision import prepare  # noqa: E402
from splinepath.motion.footprint import Footprint  # noqa: E402


def shapely_clearance(sc: object, r: CarSearch, footprint: list[list[float]]) -> tuple[float, bool]:
    """The least distance of a posed footprint to an obstacle or the domain's outside, and whether
    every consecutive pair's hull misses them (shapely only)."""
    parts = [o.to_shapely() for o in sc.obstacles]  # type: ignore[attr-defined]
    walls = shapely.union_all(parts + [shapely.box(-1e4, -1e4, 1e4, 1e4).difference(shapely.box(*sc.domain))])  # type: ignore[attr-defined]
    shapely.prepare(walls)
    polys = shapely.polygons(Footprint.parse(footprint).posed(r.poses[:, 0], r.poses[:, 1], r.poses[:, 2]))
    hulls = shapely.convex_hull(shapely.multipolygons([[a, b] for a, b in zip(polys[:-1], polys[1:])]))
    return float(shapely.distance(polys, walls).min()), not bool(shapely.intersects(hulls, walls).any())


def optimum(starts: np.ndarray, goals: np.ndarray, radius: float, reverse: bool) -> tuple[np.ndarray, str]:
    try:
        from ompl import base as ob
    except ImportError:
        fn = reeds_shepp_lengths if reverse else dubins_lengths
        return fn(starts, goals, radius), "ours (no ompl here)"
    space = ob.ReedsSheppStateSpace(radius) if reverse else ob.DubinsStateSpace(radius)
    a, b = space.allocState(), space.allocState()
    out = []
    for p, q in zip(starts, goals):
        a.setX(p[0]), a.setY(p[1]), a.setYaw(p[2])
        b.setX(q[0]), b.setY(q[1]), b.setYaw(q[2])
        out.append(space.distance(a, b))
    return np.array(out), "OMPL"


def free_space(n: int) -> None:
    from _car_worlds import CAR

    checker = prepare(free_world()).checker(0.0)
    pairs = free_pairs(n)
    s = np.array([p for p, _ in pairs])
    g = np.array([q for _, q in pairs])
    car_search(checker, CAR, pairs[0][0], pairs[0][1], min_turn_radius=RADIUS)  # warm
    print("| space | pairs | optimum from | length / optimum: min, max | within target | cusps: median, max | time (ms): median, max |")
    print("|---|---|---|---|---|---|---|")
    for reverse in (True, False):
        best, source = optimum(s, g, RADIUS, reverse)
        ratio, ok, cusps, times = [], 0, [], []
        for (p, q), opt in zip(pairs, best):
            t = time.perf_counter()
            r = car_search(checker, CAR, p, q, min_turn_radius=RADIUS, reverse=reverse)
            times.append(time.perf_counter() - t)
            ratio.append(r.length / opt)
            ok += int(r.found and opt - 1e-9 <= r.length <= max(1.03 * opt, opt + 0.05 * RADIUS))
            cusps.append(len(r.cusps))
        print(f"| {'Reeds–Shepp' if reverse else 'Dubins'} | {n} | {source} | {min(ratio):.9f}, {max(ratio):.9f} | "
              f"{ok}/{n} | {statistics.median(cusps):g}, {max(cusps)} | {1e3 * statistics.median(times):.2f}, "
              f"{1e3 * max(times):.2f} |")


def park_table(gaps: list[float], repeat: int) -> None:
    print("| world | found | length (m) | RS optimum (m) | cusps | reverse (m) | expansions | cold (s) | warm (s): median | shapely: min distance (m), hulls clear |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    worlds = [parking(gap=gap) for gap in gaps] + [sideways()]
    for w in worlds:
        checker = prepare(w.scenario).checker(0.0)
        times = []
        for k in range(repeat + 1):
            t = time.perf_counter()
            r = car_search(checker, w.footprint, w.start, w.goal, min_turn_radius=w.radius)
            times.append(time.perf_counter() - t)
        if not r.found:
            print(f"| {w.name} | {r.status.value} | | {r.free_length:.3f} | | | {r.expansions} | {times[0]:.3f} | "
                  f"{statistics.median(times[1:]):.3f} | |")
            continue
        back = sum(float(np.hypot(*np.diff(p[:, :2], axis=0).T).sum()) for p, d in r.stretches if d < 0)
        dist, hulls = shapely_clearance(w.scenario, r, w.footprint)
        print(f"| {w.name} | yes | {r.length:.3f} | {r.free_length:.3f} | {len(r.cusps)} | {back:.2f} | "
              f"{r.expansions} | {times[0]:.3f} | {statistics.median(times[1:]):.3f} | {dist:.3f}, {hulls} |")


def ompl_table(gaps: list[float], budget: float) -> None:
    from splinepath.planners.peers.ompl_car import ompl_car_bit_star

    print(f"| world | OMPL BIT* {budget:g} s: length (m) | cusps | BIT* solve time (s) | our length (m) | ours / OMPL |")
    print("|---|---|---|---|---|---|")
    for gap in gaps:
        w = parking(gap=gap)
        checker = prepare(w.scenario).checker(0.0)
        ours = car_search(checker, w.footprint, w.start, w.goal, min_turn_radius=w.radius)
        r = ompl_car_bit_star(checker, w.footprint, w.start, w.goal, min_turn_radius=w.radius, budget=budget, rng=1)
        if not r.found:
            print(f"| {w.name} | {r.status.value} | | | {ours.length:.3f} | |")
            continue
        from splinepath.planners.se2.reeds_shepp import reeds_shepp

        cusps = 0
        last = 0
        for p, q in zip(r.poses, r.poses[1:]):
            for d in reeds_shepp(p, q, w.radius).directions:
                cusps += int(last != 0 and d != last)
                last = d
        print(f"| {w.name} | {r.length:.3f} | {cusps} | {r.info.get('solve_s', math.nan):.1f} | "
              f"{ours.length:.3f} | {ours.length / r.length:.3f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pairs", type=int, default=200)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--gaps", default="9,7,6")
    ap.add_argument("--ompl", type=float, default=0.0, help="OMPL BIT*'s seconds per parking world (0: none)")
    args = ap.parse_args()
    gaps = [float(v) for v in args.gaps.split(",") if v]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else math.nan
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {load:.2f}; R = {RADIUS:g} m, 4.0 x 1.8 m car, "
          f"72 heading bins")
    print()
    free_space(args.pairs)
    print()
    park_table(gaps, args.repeat)
    if args.ompl > 0:
        print()
        ompl_table(gaps, args.ompl)
    print()
    print(f"# load at the end {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
