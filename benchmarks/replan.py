"""Replanning on a prepared world that changes (issue 24): edits + replans against planning from scratch.

    python benchmarks/replan.py [--map warehouse] [--radius 0.2] [--edits 10] [--seed 0] [--flicker]

The map: the synthetic warehouse (or depot) of ``benchmarks/make_maps.py``, written to a
temporary folder. A start and goal far apart in its largest room; the world is prepared and the
query planned once (cold), then again (warm). Then ``--edits`` times: one edit (alternately an
obstacle of 0.4 x 0.4 m added in free space near the current path's middle, and the last one
added removed), then the same query replanned on the updated world, timed; every replan's
front-end length is compared with a plan from scratch on a fresh world with the same obstacles
(its time too, so the saving shows). Prints a Markdown table and the medians.

``--flicker``: the edits are instead a costmap cell that flickers: alternately the map's obstacle
nearest the current path removed (free space grows: the path may shorten), and that one put back
exactly as it was (``world.update`` gives it its id back, and the answers of the world it was in
hold again).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import numpy as np  # noqa: E402

import splinepath as sp  # noqa: E402
from maps import _load, pick_ends  # noqa: E402
from splinepath.world.collision import prepare  # noqa: E402
from splinepath.world.maps import scenario_from_map  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", default="warehouse", choices=["warehouse", "depot"])
    ap.add_argument("--radius", type=float, default=0.2)
    ap.add_argument("--edits", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-scratch", action="store_true", help="skip the plans from scratch (their times)")
    ap.add_argument("--flicker", action="store_true", help="remove the map's obstacle nearest the path, then put it back")
    args = ap.parse_args()
    import subprocess

    tmp = tempfile.mkdtemp()
    subprocess.run([sys.executable, str(Path(__file__).with_name("make_maps.py")), tmp], check=True,
                   stdout=subprocess.DEVNULL)
    m = _load(os.path.join(tmp, f"{args.map}.yaml"))
    start, goal = pick_ends(m, args.radius)
    sc = scenario_from_map(m, start, goal)
    rng = np.random.default_rng(args.seed)
    t0 = time.perf_counter()
    world = prepare(sc)
    cold = sp.plan(sc, seed=0, clearance=args.radius, world=world)
    t_cold = time.perf_counter() - t0
    t0 = time.perf_counter()
    sp.plan(sc, seed=0, clearance=args.radius, world=world)  # asked again: the kept answer and curve
    t_again = time.perf_counter() - t0
    sp.forget(world)
    t0 = time.perf_counter()
    sp.plan(sc, seed=0, clearance=args.radius, world=world)  # searched and fitted again on the warm world
    t_warm = time.perf_counter() - t0
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}; {args.map} map, "
          f"{len(sc.obstacles)} obstacles, radius {args.radius} m; cold {t_cold:.2f} s, warm {t_warm * 1e3:.0f} ms, "
          f"asked again unchanged {t_again * 1e3:.0f} ms, "
          f"{cold.front_end.length:.3f} m")
    print("\n| edit | update, ms | replan, ms | from scratch, s | front-end length, m | equal | certified |")
    print("|---|---|---|---|---|---|---|")
    added: list[int] = []
    away: list[tuple[int, object]] = []
    rows = []
    path = cold.path
    checker = world.checker(args.radius)
    for k in range(args.edits):
        t0 = time.perf_counter()
        if args.flicker and k % 2 == 0:
            pts = np.asarray(path)[:: max(1, len(path) // 400)]
            every = np.asarray(world.ids)
            mine = every < len(sc.obstacles)  # the map's own obstacles
            ids, lo = every[mine], world.scenario.obstacle_bounds()[mine]
            gap = np.full(len(ids), np.inf)
            for q in pts:  # box-to-point distances, the nearest over the path's points
                d = np.hypot(np.maximum(0, np.maximum(lo[:, 0] - q[0], q[0] - lo[:, 2])),
                             np.maximum(0, np.maximum(lo[:, 1] - q[1], q[1] - lo[:, 3])))
                gap = np.minimum(gap, d)
            i = int(ids[int(np.argmin(gap))])
            away.append((i, world.obstacle(i)))
            world.update(remove=[i])
            what = "remove a map obstacle"
        elif args.flicker:
            i, shape = away.pop()
            (back,) = world.update(add=[shape])
            assert back == i
            what = "put it back"
        elif k % 2 == 0 or not added:
            for _ in range(200):  # a free spot beside the path's middle, clear of the ends
                c = path[len(path) // 2] + rng.uniform(-1.5, 1.5, 2)
                box = sp.Rectangle(float(c[0]) - 0.2, float(c[1]) - 0.2, float(c[0]) + 0.2, float(c[1]) + 0.2)
                if (min(np.hypot(*(np.asarray(start) - c)), np.hypot(*(np.asarray(goal) - c))) > 1.5
                        and checker.points_valid(c[None])[0]):
                    break
            added += world.update(add=[box])
            what = "add"
        else:
            world.update(remove=[added.pop()])
            what = "remove"
        t_update = time.perf_counter() - t0
        t0 = time.perf_counter()
        res = sp.plan(sc, seed=0, clearance=args.radius, world=world)
        t_replan = time.perf_counter() - t0
        path = res.path
        t_scratch = float("nan")
        equal = ""
        if not args.no_scratch:
            fresh_sc = dataclasses.replace(sc, obstacles=world.scenario.obstacles)
            t0 = time.perf_counter()
            fresh = sp.plan(fresh_sc, seed=0, clearance=args.radius, world=prepare(fresh_sc))
            t_scratch = time.perf_counter() - t0
            equal = "yes" if abs(fresh.front_end.length - res.front_end.length) <= 1e-9 * fresh.front_end.length else "NO"
        rows.append((t_update, t_replan, t_scratch))
        print(f"| {k + 1} {what} | {t_update * 1e3:.1f} | {t_replan * 1e3:.0f} | {t_scratch:.2f} | "
              f"{res.front_end.length:.4f} | {equal} | {res.status.value == 'collision_free'} |")
    up, re_, sc_ = zip(*rows)
    print(f"\nmedian: update {statistics.median(up) * 1e3:.1f} ms, replan {statistics.median(re_) * 1e3:.0f} ms, "
          f"update + replan {statistics.median([a + b for a, b in zip(up, re_)]) * 1e3:.0f} ms"
          + ("" if args.no_scratch else f", from scratch {statistics.median(sc_):.2f} s"))


if __name__ == "__main__":
    main()
