"""Occupancy-grid maps: load time, merged rectangles, grid A* and Theta* times and lengths.

    python benchmarks/maps.py [MAP.yaml ...] [--radius 0.2] [--repeat 3] [--maps-dir DIR] [--no-synthetic]

It writes the synthetic depot (600 x 300 cells at 5 cm) and warehouse
(1000 x 1700 at 3 cm) of ``benchmarks/make_maps.py`` into ``--maps-dir`` (a
temporary folder by default) and measures those, then Nav2's planner-benchmark
map ``100by100_20`` (2000 x 2000 cells at 5 cm, 20 % obstacles, from
navigation2's ``tools/planner_benchmarking``, in ``tests/data/maps/nav2-planner-benchmark``),
then every ROS map_server YAML named (e.g. the TurtleBot3 map); ``--no-synthetic``
skips the first three (``--no-planner-benchmark`` the third).
For each map:

- load: ``load_map`` + ``rectangles()`` in a fresh map object, best of ``--repeat``;
- the number of obstacle cells and of merged rectangles;
- a start and goal picked far apart in the largest region where a disc of
  ``--radius`` fits (or ``--start X Y --goal X Y`` with a single map);
- grid A* and Theta* at the map's resolution with the checker's clearance
  ``--radius`` (Euclidean): length (and over the exact optimum), expansions,
  segment checks, time (warm: the numba kernels are compiled and cached
  first, then best of ``--repeat``);

- the certified plan (``splinepath.plan``, default method, the same
  clearance), warm: time, length over the exact optimum (the front-end's
  tangent search, exact with the disc clearance), circles of the tangent
  graph, nodes expanded and edges checked; cut after ``--certified-cap``
  seconds (the row says so). "Warm" is the second plan of the same query
  on the prepared map (a robot replanning to its goal: the goal's lattice
  bound is kept); "new goal" the query with its ends swapped, next, on the
  same prepared map (the bound for that goal computed);
- ``--queries N`` random queries on each prepared map, next (ends drawn
  uniformly among the cells of the largest region where the disc fits,
  seeded by ``--seed``): each a new goal, planned once; their time,
  expansions, length over the optimum and certificate, summarized per map
  and written one row each to ``results/maps_queries.csv``;
- peak resident memory of the process.

One row per map and planner goes to ``benchmarks/results/maps.csv``; a
Markdown table is printed.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import os
import platform
import resource
import sys
import tempfile
import time
from typing import Any

import numpy as np
from scipy import ndimage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from make_maps import make_maps  # noqa: E402

from splinepath import CollisionChecker  # noqa: E402
from splinepath.world.maps import OccupancyMap, load_map, scenario_from_map  # noqa: E402
from splinepath.planners import grid_astar, theta_star  # noqa: E402
from splinepath.world.scenario import Scenario  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
#: Nav2's planner-benchmark map (tools/planner_benchmarking/100by100_20, Apache-2.0, re-encoded as a PNG)
PLANNER_BENCHMARK = os.path.join(HERE, "..", "tests", "data", "maps", "nav2-planner-benchmark", "100by100_20.yaml")


def _largest_room(m: OccupancyMap, radius: float) -> tuple[np.ndarray, np.ndarray]:
    """The cells (rows, columns) of the largest region a disc of ``radius`` fits in, off the border."""
    free = ~m.occupied
    free[0, :] = free[-1, :] = free[:, 0] = free[:, -1] = False  # keep off the map's border
    room = ndimage.distance_transform_edt(free) * m.resolution > radius + 1.5 * m.resolution
    labels, n = ndimage.label(room)
    if n == 0:
        raise SystemExit(f"{m.source}: no free region wide enough for radius {radius}")
    sizes = np.bincount(labels.ravel())[1:]
    rows, cols = np.nonzero(labels == 1 + int(np.argmax(sizes)))
    return rows, cols


def pick_ends(m: OccupancyMap, radius: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """Two cell centres far apart (lowest and highest x + y) in the largest region a disc of ``radius`` fits in."""
    rows, cols = _largest_room(m, radius)
    key = rows + cols
    cells = np.array([[rows[np.argmin(key)], cols[np.argmin(key)]], [rows[np.argmax(key)], cols[np.argmax(key)]]])
    a, b = m.cell_center(cells)
    return (float(a[0]), float(a[1])), (float(b[0]), float(b[1]))


def random_queries(m: OccupancyMap, radius: float, n: int, seed: int) -> list[tuple[tuple[float, float], ...]]:
    """``n`` (start, goal) pairs of cell centres drawn uniformly from the largest region a disc of
    ``radius`` fits in."""
    rows, cols = _largest_room(m, radius)
    rng = np.random.default_rng(seed)
    pick = rng.integers(0, rows.size, (n, 2))
    out = []
    for a, b in pick:
        ends = m.cell_center(np.array([[rows[a], cols[a]], [rows[b], cols[b]]]))
        out.append(((float(ends[0][0]), float(ends[0][1])), (float(ends[1][0]), float(ends[1][1]))))
    return out


class _Timeout(Exception):
    pass


def certified_plan(scenario: Scenario, radius: float, cap_s: float,
                   queries: list[tuple[tuple[float, float], ...]] = ()) -> dict[str, Any]:
    """The certified plan with a ``radius`` disc clearance, warm (second plan on the prepared
    world), and the exact optimum from the same front-end; a cap of ``cap_s`` seconds on each
    (SIGALRM), past which the row says so. Node and edge counts are the front-end's. Then each of
    ``queries`` on the same prepared world, once (``out["queries"]``, one dict each)."""
    import signal

    import splinepath as sp
    from splinepath.world.collision import prepare

    def alarm(*_: Any) -> None:
        raise _Timeout

    old = signal.signal(signal.SIGALRM, alarm)
    world = prepare(scenario)
    out: dict[str, Any] = {}
    try:
        signal.setitimer(signal.ITIMER_REAL, cap_s)
        t, c = time.perf_counter(), time.process_time()
        sp.plan(scenario, seed=0, clearance=radius, world=world)  # cold: builds the circles and components
        out["first_s"] = time.perf_counter() - t
        sp.forget(world)  # "warm": searched and fitted again, its caches kept (not the kept answer)
        t, c = time.perf_counter(), time.process_time()
        res = sp.plan(scenario, seed=0, clearance=radius, world=world)
        out.update(time=time.perf_counter() - t, cpu=time.process_time() - c)
        # a new query on the prepared map: the ends swapped (a new goal: its lattice bound is computed)
        swapped = dataclasses.replace(scenario, start=scenario.goal, goal=scenario.start)
        t, c = time.perf_counter(), time.process_time()
        back = sp.plan(swapped, seed=0, clearance=radius, world=world)
        out.update(new_goal_s=time.perf_counter() - t, new_goal_cpu=time.process_time() - c,
                   new_goal_certified=back.collision_free, new_goal_ratio=back.metrics.length / back.front_end.length)
        out.update(length=res.metrics.length,
                   certified=res.collision_free, optimum=res.front_end.length,
                   front_end_s=res.timings_s.get("front_end", float("nan")),
                   nodes=res.front_end.info.get("expansions"), edges=res.front_end.info.get("checks"),
                   circles=res.front_end.info.get("circles"))
        out["queries"] = []
        for start, goal in queries:
            q = dataclasses.replace(scenario, start=start, goal=goal)
            signal.setitimer(signal.ITIMER_REAL, cap_s)
            t, c = time.perf_counter(), time.process_time()
            row: dict[str, Any] = {"start": f"{start[0]:.3f} {start[1]:.3f}", "goal": f"{goal[0]:.3f} {goal[1]:.3f}"}
            try:
                r = sp.plan(q, seed=0, clearance=radius, world=world)
            except sp.NoPathExists:
                row.update(status="no_path_exists")
            except sp.errors.SplinepathError as e:  # an end the exact geometry refuses: said, not hidden
                row.update(status=type(e).__name__)
            else:
                row.update(status="certified" if r.collision_free else "not_certified",
                           optimum_m=round(r.front_end.length, 5),
                           over_optimum=round(r.metrics.length / r.front_end.length, 6),
                           nodes_expanded=r.front_end.info.get("expansions"),
                           edges_checked=r.front_end.info.get("checks"))
            row.update(time_s=round(time.perf_counter() - t, 4), cpu_s=round(time.process_time() - c, 4))
            out["queries"].append(row)
    except _Timeout:
        out["timeout"] = cap_s
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    return out


def best_time(fn: Any, repeat: int) -> tuple[float, float, Any]:
    """Best wall time and best CPU time of this process (less sensitive to a shared machine's load)."""
    best, cpu, out = float("inf"), float("inf"), None
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        best = min(best, time.perf_counter() - t)
        cpu = min(cpu, time.process_time() - c)
    return best, cpu, out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("maps", nargs="*", help="ROS map_server YAML files (default: the synthetic depot and warehouse)")
    ap.add_argument("--radius", type=float, default=0.2, help="robot radius, metres (checker clearance)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--maps-dir", default=None, help="where to write the synthetic maps")
    ap.add_argument("--no-synthetic", action="store_true", help="measure only the maps named")
    ap.add_argument("--no-planner-benchmark", action="store_true",
                    help="leave out Nav2's planner-benchmark map 100by100_20")
    ap.add_argument("--start", type=float, nargs=2, default=None)
    ap.add_argument("--goal", type=float, nargs=2, default=None)
    ap.add_argument("--csv", default=os.path.join(HERE, "results", "maps.csv"))
    ap.add_argument("--certified-cap", type=float, default=120.0,
                    help="seconds allowed to each certified plan (the row says when it was cut)")
    ap.add_argument("--queries", type=int, default=0,
                    help="random queries planned on each prepared map after the fixed one")
    ap.add_argument("--seed", type=int, default=0, help="seed of the random queries")
    ap.add_argument("--queries-csv", default=os.path.join(HERE, "results", "maps_queries.csv"))
    args = ap.parse_args()
    paths = list(args.maps)
    tmp = None
    if not args.no_synthetic:
        folder = args.maps_dir or (tmp := tempfile.mkdtemp(prefix="splinepath-maps-"))
        synth = make_maps(folder, seed=0)
        paths = [synth["depot"], synth["warehouse"]] + ([] if args.no_planner_benchmark else [PLANNER_BENCHMARK]) + paths
    if not paths:
        raise SystemExit("no map to measure")
    if (args.start or args.goal) and len(paths) != 1:
        raise SystemExit("--start / --goal need exactly one map")

    # Compile (or load from the cache) the kernels once, outside the timings: every kernel of the
    # package (the fit's too: a random query may need it), then the grid planners'.
    import subprocess

    subprocess.run([sys.executable, "-m", "splinepath", "warmup"], check=True, stdout=subprocess.DEVNULL)
    warm = paths[0]
    wm = load_map(warm)
    ws, wg = pick_ends(wm, args.radius)
    wc = CollisionChecker(scenario_from_map(wm, ws, wg), clearance=args.radius)
    grid_astar(wc, ws, wg, resolution=wm.resolution, budget=100)
    theta_star(wc, ws, wg, resolution=wm.resolution, budget=100)

    rows: list[dict[str, Any]] = []
    query_rows: list[dict[str, Any]] = []
    for path in paths:
        t_load, c_load, m = best_time(lambda: _load(path), args.repeat)
        rects = m.rectangles()
        start, goal = (tuple(args.start), tuple(args.goal)) if args.start else pick_ends(m, args.radius)
        t = time.perf_counter()
        scenario = scenario_from_map(m, start, goal)
        checker = CollisionChecker(scenario, clearance=args.radius)
        t_world = time.perf_counter() - t
        name = os.path.splitext(os.path.basename(path))[0]
        cert = certified_plan(scenario, args.radius, args.certified_cap,
                              random_queries(m, args.radius, args.queries, args.seed) if args.queries else [])
        for q in cert.get("queries", []):
            query_rows.append({"map": os.path.splitext(os.path.basename(path))[0], "radius_m": args.radius, **q})
        if "timeout" in cert:
            print(f"{os.path.basename(path)} certified: cut after {cert['timeout']:.0f} s", file=sys.stderr)
        else:
            print(f"{os.path.basename(path)} certified: {cert['length']:.4f} m (optimum {cert['optimum']:.4f} m, "
                  f"{cert['length'] / cert['optimum']:.5f} x), {cert['time']:.3f} s warm ({cert['cpu']:.3f} s CPU; "
                  f"first {cert['first_s']:.2f} s; new goal {cert['new_goal_s']:.3f} s), front-end {cert['front_end_s']:.3f} s, {cert['circles']} circles, "
                  f"{cert['nodes']} nodes expanded, {cert['edges']} edges checked, certified {cert['certified']}",
                  file=sys.stderr)
        optimum = cert.get("optimum", float("nan"))
        for planner in (grid_astar, theta_star):
            t_plan, c_plan, res = best_time(lambda: planner(checker, start, goal, resolution=m.resolution), args.repeat)
            rows.append({
                "map": name, "cells": f"{m.shape[1]}x{m.shape[0]}", "resolution_m": m.resolution,
                "obstacle_cells": int(m.occupied.sum()), "rectangles": len(rects),
                "load_s": round(t_load, 4), "load_cpu_s": round(c_load, 4), "world_s": round(t_world, 4),
                "start": f"{start[0]:.3f} {start[1]:.3f}", "goal": f"{goal[0]:.3f} {goal[1]:.3f}",
                "radius_m": args.radius, "planner": planner.__name__, "status": res.status.value,
                "length_m": round(res.length, 4), "expansions": res.iterations,
                "segment_checks": res.info["segment_checks"], "plan_s": round(t_plan, 4), "plan_cpu_s": round(c_plan, 4),
                "length_over_optimum": round(res.length / optimum, 5),
                "optimum_m": round(optimum, 5),
                "certified_length_m": round(cert.get("length", float("nan")), 5),
                "certified_over_optimum": round(cert.get("length", float("nan")) / optimum, 6),
                "certified": cert.get("certified", ""),
                "certified_s": round(cert.get("time", float("nan")), 4),
                "certified_cpu_s": round(cert.get("cpu", float("nan")), 4),
                "certified_first_s": round(cert.get("first_s", float("nan")), 3),
                "new_goal_s": round(cert.get("new_goal_s", float("nan")), 4),
                "new_goal_cpu_s": round(cert.get("new_goal_cpu", float("nan")), 4),
                "new_goal_certified": cert.get("new_goal_certified", ""),
                "new_goal_over_optimum": round(cert.get("new_goal_ratio", float("nan")), 6),
                "front_end_s": round(cert.get("front_end_s", float("nan")), 4),
                "circles": cert.get("circles", ""), "nodes_expanded": cert.get("nodes", ""),
                "edges_checked": cert.get("edges", ""), "certified_cut_s": cert.get("timeout", ""),
            })
            print(f"{name} {planner.__name__}: {res.status.value} length {res.length:.3f} m, "
                  f"{res.iterations} expansions, {t_plan:.3f} s", file=sys.stderr)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    os.makedirs(os.path.dirname(args.csv), exist_ok=True)
    with open(args.csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]) + ["peak_rss_mb", "host"])
        w.writeheader()
        for r in rows:
            w.writerow({**r, "peak_rss_mb": round(peak_mb), "host": platform.node()})
    print("| map | cells | obstacle cells | rectangles | load, s (CPU) | world, s | planner | length, m "
          "| / optimum | expansions | segment checks | time, s (CPU) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['map']} | {r['cells']} at {r['resolution_m']} m | {r['obstacle_cells']} | {r['rectangles']} | "
              f"{r['load_s']:.3f} ({r['load_cpu_s']:.3f}) | {r['world_s']:.3f} | {r['planner']} | {r['length_m']:.3f} | "
              f"{r['length_over_optimum']} | {r['expansions']} | {r['segment_checks']} | "
              f"{r['plan_s']:.3f} ({r['plan_cpu_s']:.3f}) |")
    print("\n| map | certified plan, s warm (CPU) | new goal, s (CPU) | first plan, s | front-end, s | circles "
          "| nodes expanded | edges checked | length / optimum | certified |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows[::2]:
        if r["certified_cut_s"] != "":
            print(f"| {r['map']} | cut after {r['certified_cut_s']:.0f} s | | | | | | | | |")
            continue
        print(f"| {r['map']} | {r['certified_s']:.3f} ({r['certified_cpu_s']:.3f}) | {r['new_goal_s']:.3f} "
              f"({r['new_goal_cpu_s']:.3f}) | {r['certified_first_s']:.2f} | "
              f"{r['front_end_s']:.3f} | {r['circles']} | {r['nodes_expanded']} | {r['edges_checked']} | "
              f"{r['certified_over_optimum']} | {r['certified']} and {r['new_goal_certified']} |")
    if query_rows:
        with open(args.queries_csv, "w", newline="") as f:
            keys = list(dict.fromkeys(k for r in query_rows for k in r))
            w = csv.DictWriter(f, fieldnames=keys + ["host"])
            w.writeheader()
            for r in query_rows:
                w.writerow({**r, "host": platform.node()})
        print(f"\n{args.queries} random queries per map (seed {args.seed}), each a new goal on the prepared map, planned once")
        print("\n| map | queries | certified | no path | time median, s | p90 | max | <= 0.5 s "
              "| nodes median | max | / optimum median | max | <= 1.002 |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for name in dict.fromkeys(r["map"] for r in query_rows):
            qs = [r for r in query_rows if r["map"] == name]
            ok = [r for r in qs if r["status"] == "certified"]
            ts = np.array([r["time_s"] for r in qs])
            nodes = np.array([r["nodes_expanded"] for r in ok]) if ok else np.zeros(1)
            ratio = np.array([r["over_optimum"] for r in ok]) if ok else np.full(1, np.nan)
            print(f"| {name} | {len(qs)} | {len(ok)} | {sum(r['status'] == 'no_path_exists' for r in qs)} | "
                  f"{np.median(ts):.3f} | {np.percentile(ts, 90):.3f} | {ts.max():.3f} | {np.mean(ts <= 0.5):.0%} | "
                  f"{np.median(nodes):.0f} | {nodes.max():.0f} | {np.median(ratio):.5f} | {ratio.max():.5f} | "
                  f"{np.mean(ratio <= 1.002):.0%} |")
    print(f"\npeak RSS {peak_mb:.0f} MB; radius {args.radius} m; best of {args.repeat}; "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; start/goal per map in {args.csv}")
    if tmp:
        print(f"synthetic maps in {tmp}")


def _load(path: str) -> OccupancyMap:
    m = load_map(path)
    m.rectangles()
    return m


if __name__ == "__main__":
    main()
