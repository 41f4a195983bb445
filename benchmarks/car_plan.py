"""Issue 26's targets through `plan`: a car's certified plans (stretches fitted under the turn radius).

    python benchmarks/car_plan.py [--pairs 200] [--seed 0] [--repeat 3]

* **Free space**: `--pairs` random start/goal poses (`benchmarks/_car_worlds.free_pairs`) with the
  4.0 x 1.8 m car, R = 4 m, reversing (Reeds–Shepp) and forward only (Dubins): the certified length
  against the free-space optimum at R (a lower bound for any curvature-bounded path; this
  package's `reeds_shepp_lengths`/`dubins_lengths`, checked against OMPL's in
  `tests/test_reeds_shepp.py`). Target: certified, >= the optimum and <= max(1.03 x, + 0.05 R).
* **Parallel parking** and **1.5 m sideways** (`benchmarks/_car_worlds.py`): the certified plan,
  its stretches and cusps, its wall time (warm: the median of `--repeat` after a first), and the
  independent check (`splinepath.verify.check.check_result`: shapely's swept hulls, the turn
  radius on dense samples, the car's headings at cusps and ends).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import splinepath as sp  # noqa: E402
from splinepath.curves.stretches import Stretches  # noqa: E402
from splinepath.errors import SplinepathError  # noqa: E402
from splinepath.io.files import result_to_dict  # noqa: E402
from splinepath.planners.se2.reeds_shepp import dubins_lengths, reeds_shepp_lengths  # noqa: E402
from splinepath.verify.check import check_result  # noqa: E402
from _car_worlds import CAR, RADIUS, free_pairs, free_world, parking, sideways  # noqa: E402


def plan(sc: sp.Scenario, start: tuple[float, float, float], goal: tuple[float, float, float],
         reverse: bool, world: Any = None) -> tuple[Any, float]:
    scenario = sp.Scenario(sc.domain, start[:2], goal[:2], sc.obstacles, name=sc.name)
    t0 = time.perf_counter()
    res = sp.plan(scenario, footprint=CAR, model="car", min_turn_radius=RADIUS, start_yaw=start[2], goal_yaw=goal[2],
                  reverse=reverse, seed=0, world=world)
    return res, time.perf_counter() - t0


def free_space(pairs: int, seed: int) -> None:
    sc = free_world()
    world = sp.prepare(sc)
    for reverse in (True, False):
        rows = []
        for s, g in free_pairs(pairs, seed):
            optimum = float((reeds_shepp_lengths if reverse else dubins_lengths)(np.array([s]), np.array([g]), RADIUS)[0])
            try:
                res, wall = plan(sc, s, g, reverse, world)
            except SplinepathError as exc:
                rows.append({"ok": False, "why": str(exc)[:60], "optimum": optimum})
                continue
            length = res.metrics.length
            ok = res.certified and optimum - 1e-9 <= length <= max(1.03 * optimum, optimum + 0.05 * RADIUS)
            rows.append({"ok": ok, "certified": res.certified, "ratio": length / optimum, "over": length - optimum,
                         "wall": wall, "cusps": sum(a != b for a, b in zip(res.spline.directions, res.spline.directions[1:]))
                         if isinstance(res.spline, Stretches) else 0})
        done = [r for r in rows if "ratio" in r]
        print(f"\n{'Reeds-Shepp' if reverse else 'Dubins'}: {sum(r['ok'] for r in rows)}/{len(rows)} within the target; "
              f"certified {sum(r.get('certified', False) for r in rows)}; "
              f"length / optimum median {statistics.median(r['ratio'] for r in done):.4f}, "
              f"max {max(r['ratio'] for r in done):.4f}; over the optimum max {max(r['over'] for r in done):.3f} m; "
              f"wall median {statistics.median(r['wall'] for r in done):.3f} s, max {max(r['wall'] for r in done):.2f} s; "
              f"cusps median {statistics.median(r['cusps'] for r in done):g}")
        fails = [r for r in rows if not r["ok"]][:5]
        for r in fails:
            print(f"  not within: {r}")


def worlds(repeat: int) -> None:
    print("\n| world | status | stretches (reverse) | cusps | length, m | Reeds-Shepp optimum, m | plan, s | check |")
    print("|---|---|---|---|---|---|---|---|")
    for w in (parking(), parking(7.0), parking(6.0), sideways()):
        times = []
        for k in range(repeat + 1):
            res, wall = plan(w.scenario, w.start, w.goal, True)
            if k:
                times.append(wall)
        optimum = float(reeds_shepp_lengths(np.array([w.start]), np.array([w.goal]), w.radius)[0])
        dirs = res.spline.directions if isinstance(res.spline, Stretches) else (1,)
        report = check_result(w.scenario.to_dict(), result_to_dict(res))
        print(f"| {w.name} | {res.status.value} | {len(dirs)} ({sum(d < 0 for d in dirs)}) | "
              f"{sum(a != b for a, b in zip(dirs, dirs[1:]))} | {res.metrics.length:.3f} | {optimum:.3f} | "
              f"{statistics.median(times):.3f} | {'ok' if report.ok else 'FAIL'} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    w = sideways()
    plan(w.scenario, w.start, w.goal, True)  # every kernel compiled
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; R = {RADIUS} m, "
          f"4.0 x 1.8 m car (origin at the rear axle)")
    worlds(args.repeat)
    free_space(args.pairs, args.seed)


if __name__ == "__main__":
    main()
