"""How splinepath's costs grow with the obstacle count and the domain's size, and its peak memory.

    python benchmarks/scale.py                  # counts 10..10000 on 1 m, domains 1 m..1 km
    python benchmarks/scale.py --quick          # fewer repetitions

Worlds are random axis-aligned rectangles covering about 15 % of a square
domain (sides ~ sqrt(0.15 L^2 / M), aspect ratios 1:3 to 3:1), start and
goal near opposite corners; the same seed gives the same world. For each it
times, per query, the checker's batched methods on 10^4 random queries
(short segments are 2 % of the diagonal, like the certificate's chords;
long ones 15 %, like RRT*'s edges), then RRT* with 2000 iterations and the
paper's whole pipeline. "brute" is the numpy all-pairs reference on the same
queries, as the checker worked before it had an index.

Then the peak memory of planning each bundled scenario: Python allocations
(tracemalloc, numpy's arrays included) and the peak resident set (VmHWM) of
a fresh process that plans them all, which also counts the interpreter,
numba's compiler and every import.
"""

from __future__ import annotations

import argparse
import csv
import math
import platform
import statistics
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from splinepath import CollisionChecker, NoPathFound, bundled, plan
from splinepath import geometry as g
from splinepath.pipeline import METHODS
from splinepath.planners import Problem, rrt_star
from splinepath.world.scenario import Rectangle, Scenario, bundled_names


def random_world(n_obstacles: int, size: float, *, seed: int = 0, coverage: float = 0.15) -> Scenario:
    """``n_obstacles`` random rectangles in a ``size`` x ``size`` domain (metres)."""
    rng = np.random.default_rng(seed)
    side = math.sqrt(coverage * size * size / n_obstacles)
    aspect = np.exp(rng.uniform(-math.log(3), math.log(3), n_obstacles))
    w = side * np.sqrt(aspect)
    h = side / np.sqrt(aspect)
    x = rng.uniform(0, size, n_obstacles) - w / 2
    y = rng.uniform(0, size, n_obstacles) - h / 2
    start = (0.05 * size, 0.05 * size)
    goal = (0.95 * size, 0.95 * size)
    keep = np.ones(n_obstacles, dtype=bool)
    margin = 0.02 * size
    for px, py in (start, goal):
        keep &= ~((x - margin <= px) & (px <= x + w + margin) & (y - margin <= py) & (py <= y + h + margin))
    rects = tuple(Rectangle(float(a), float(b), float(a + c), float(b + d))
                  for a, b, c, d in zip(x[keep], y[keep], w[keep], h[keep]))
    return Scenario((0.0, 0.0, size, size), start, goal, rects, name=f"random-{n_obstacles}-{size:g}m")


def per_call(fn: Callable[[], Any], *, min_time: float = 0.2, max_reps: int = 50) -> float:
    """Median wall time of ``fn()``, seconds (after one warm-up call)."""
    fn()
    times = []
    t_end = time.perf_counter() + min_time
    while len(times) < 3 or (time.perf_counter() < t_end and len(times) < max_reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def queries(sc: Scenario, n: int, seed: int = 1) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    size = sc.extent[0]
    diag = sc.diagonal
    pts = rng.uniform(0, size, (n, 2))
    ang = rng.uniform(0, 2 * np.pi, n)
    unit = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    return {"points": pts, "short": pts + 0.02 * diag * unit, "long": pts + 0.15 * diag * unit}


def scale_row(sc: Scenario, *, n_queries: int, brute_max_pairs: float, quick: bool) -> dict[str, Any]:
    t0 = time.perf_counter()
    checker = CollisionChecker(sc)
    build = time.perf_counter() - t0
    q = queries(sc, n_queries)
    p, s, lg = q["points"], q["short"], q["long"]
    row: dict[str, Any] = {"world": sc.name, "obstacles": len(sc.obstacles), "domain_m": sc.extent[0],
                           "grid": f"{checker.grid.nx}x{checker.grid.ny}", "build_ms": build * 1e3}
    us = 1e6 / n_queries
    row["points_valid_us"] = per_call(lambda: checker.points_valid(p)) * us
    row["segments_short_us"] = per_call(lambda: checker.segments_valid(p, s)) * us
    row["segments_long_us"] = per_call(lambda: checker.segments_valid(p, lg)) * us
    row["clearance_points_us"] = per_call(lambda: checker.clearance_of_points(p)) * us
    row["clearance_segments_us"] = per_call(lambda: checker.clearance_of_segments(p, s)) * us
    # The all-pairs numpy reference on as many queries as keep N x M moderate.
    m = max(len(sc.obstacles), 1)
    nb = int(max(10, min(n_queries, brute_max_pairs // m)))
    rects = sc.rects
    row["brute_segments_long_us"] = per_call(
        lambda: g.segment_rect_intersects(p[:nb], lg[:nb], rects).any(axis=1), min_time=0.1, max_reps=5
    ) * 1e6 / nb
    row["brute_clearance_points_us"] = per_call(
        lambda: g.point_rect_distance(p[:nb], rects).min(axis=1), min_time=0.1, max_reps=5
    ) * 1e6 / nb
    problem = Problem.from_scenario(sc)
    times = []
    found = True
    for rep in range(2 if quick else 4):
        t0 = time.perf_counter()
        try:
            rrt_star(problem, checker, max_iter=2000, rng=rep)
        except NoPathFound:
            found = False
        times.append(time.perf_counter() - t0)
    row["rrt_2000_ms"] = statistics.median(times) * 1e3
    row["rrt_found"] = "yes" if found else "not always"
    t0 = time.perf_counter()
    try:
        result = plan(sc, method="paper", seed=0)
        row["paper_plan_ms"] = result.timings_s["total"] * 1e3
        row["paper_status"] = result.status.value
    except NoPathFound:
        row["paper_plan_ms"] = (time.perf_counter() - t0) * 1e3
        row["paper_status"] = "no path (2000 it)"
    return row


def scaled(scenario: Scenario, factor: float) -> Scenario:
    """``scenario`` with every coordinate multiplied by ``factor``."""
    f = float(factor)
    return Scenario(
        tuple(v * f for v in scenario.domain),  # type: ignore[arg-type]
        (scenario.start[0] * f, scenario.start[1] * f),
        (scenario.goal[0] * f, scenario.goal[1] * f),
        tuple(Rectangle(o.x0 * f, o.y0 * f, o.x1 * f, o.y1 * f) for o in scenario.obstacles),
        name=f"{scenario.name}-x{factor:g}",
    )


def scaled_rows(names: list[str], factors: list[float], methods: list[str], seeds: int) -> list[dict[str, Any]]:
    """The bundled scenarios blown up: length over optimum should not depend on the scale."""
    from splinepath.planners.exact.optimum import shortest_path

    rows = []
    for name in names:
        base = bundled(name)
        opt = shortest_path(base).length
        for factor in factors:
            sc = scaled(base, factor)
            for method in methods:
                ratios, certified, totals = [], 0, []
                for seed in range(seeds):
                    r = plan(sc, method=method, seed=seed)
                    ratios.append(r.metrics.length / (opt * factor))
                    certified += r.collision_free
                    totals.append(r.timings_s["total"])
                rows.append({"scenario": name, "factor": factor, "method": method,
                             "length_ratio_median": statistics.median(ratios),
                             "certified": f"{certified}/{seeds}",
                             "total_ms_median": statistics.median(totals) * 1e3})
    return rows


def memory_rows(methods: list[str]) -> list[dict[str, Any]]:
    rows = []
    for name in bundled_names():
        sc = bundled(name)
        for method in methods:
            plan(sc, method=method, seed=0)  # compile and warm caches outside the measurement
            tracemalloc.start()
            plan(sc, method=method, seed=1)
            _, peak = tracemalloc.get_traced_memory()
            tracemalloc.stop()
            rows.append({"scenario": name, "method": method, "python_peak_mb": peak / 2**20})
    return rows


def planning_process_rss() -> float:
    """Peak resident set, MB, of a new interpreter that plans all bundled scenarios."""
    import subprocess
    import sys

    # VmHWM, not getrusage: ru_maxrss survives fork and exec, so a child would
    # report this (larger) benchmark's own peak.
    code = (
        "from threadpoolctl import threadpool_limits\n"
        "threadpool_limits(limits=1)\n"
        "from splinepath import bundled, plan\n"
        "from splinepath.pipeline import METHODS\n"
        "from splinepath.world.scenario import bundled_names\n"
        "for n in bundled_names():\n"
        "    for m in METHODS:\n"
        "        plan(bundled(n), method=m, seed=0)\n"
        "for line in open('/proc/self/status'):\n"
        "    if line.startswith('VmHWM'):\n"
        "        print(int(line.split()[1]) / 1024)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    return float(out.stdout.split()[-1])


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["host", *keys])
        w.writeheader()
        for r in rows:
            w.writerow({"host": platform.node(), **r})


def _width(head: str) -> int:
    return max(len(head), 8)


def print_header(cols: list[tuple[str, str, str]]) -> None:
    print("  ".join(f"{h:>{_width(h)}s}" for _, h, _ in cols))


def print_row(row: dict[str, Any], cols: list[tuple[str, str, str]]) -> None:
    cells = []
    for key, head, fmt in cols:
        v = row.get(key, "")
        text = fmt.format(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else str(v)
        cells.append(f"{text:>{_width(head)}s}")
    print("  ".join(cells), flush=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--counts", default="10,100,1000,10000")
    ap.add_argument("--sizes", default="1,10,100,1000", help="domain sides, metres (at --size-count obstacles)")
    ap.add_argument("--size-count", type=int, default=1000)
    ap.add_argument("--queries", type=int, default=10_000)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--no-memory", action="store_true")
    ap.add_argument("--no-scaled", action="store_true")
    ap.add_argument("--out", type=Path, default=Path("benchmarks/results"))
    args = ap.parse_args()

    print(f"{platform.node()} ({platform.machine()}, Python {platform.python_version()})")
    # Compile and load the kernels before timing anything.
    plan(bundled(1), method="paper", seed=0)
    worlds = [random_world(int(m), 1.0) for m in args.counts.split(",")]
    worlds += [random_world(args.size_count, float(s)) for s in args.sizes.split(",") if float(s) != 1.0]
    cols = [("obstacles", "obstacles", "{:d}"), ("domain_m", "domain m", "{:g}"), ("grid", "grid", "{}"),
            ("build_ms", "build ms", "{:.1f}"), ("points_valid_us", "pts us", "{:.3f}"),
            ("segments_short_us", "seg2% us", "{:.3f}"), ("segments_long_us", "seg15% us", "{:.3f}"),
            ("clearance_points_us", "clr pts us", "{:.3f}"), ("clearance_segments_us", "clr seg us", "{:.3f}"),
            ("brute_segments_long_us", "brute seg15% us", "{:.2f}"),
            ("brute_clearance_points_us", "brute clr us", "{:.2f}"),
            ("rrt_2000_ms", "RRT* 2000 ms", "{:.1f}"), ("rrt_found", "found", "{}"),
            ("paper_plan_ms", "paper plan ms", "{:.0f}"),
            ("paper_status", "paper status", "{}")]
    rows = []
    print("\nper-query times (us), median of repeated batches of", args.queries)
    print_header(cols)
    for sc in worlds:
        row = scale_row(sc, n_queries=args.queries, brute_max_pairs=1e6 if args.quick else 5e6,
                        quick=args.quick)
        rows.append(row)
        print_row(row, cols)
    write_csv(args.out / "scale.csv", rows)

    if not args.no_scaled:
        print("\nbundled scenarios scaled from 1 m to 1 km (seeds 0..2): length / optimum should not move")
        srows = scaled_rows(["scenario-3-serpentine", "scenario-4-slit"], [1.0, 1000.0], list(METHODS), 3)
        for r in srows:
            print(f"  {r['scenario']:24s} x{r['factor']:<6g} {r['method']:10s} length/optimum "
                  f"{r['length_ratio_median']:.4f}  certified {r['certified']}  {r['total_ms_median']:.0f} ms")
        write_csv(args.out / "scaled.csv", srows)

    if not args.no_memory:
        mem = memory_rows(list(METHODS))
        print("\npeak memory while planning (tracemalloc: Python and numpy allocations)")
        for r in mem:
            print(f"  {r['scenario']:24s} {r['method']:10s} {r['python_peak_mb']:7.1f} MB")
        rss = planning_process_rss()
        print(f"peak resident set of a fresh process that plans every bundled scenario with every method "
              f"(interpreter, numpy, scipy, numba included): {rss:.0f} MB")
        for r in mem:
            r["planning_process_peak_rss_mb"] = rss
        write_csv(args.out / "memory.csv", mem)
    print(f"\nwrote {args.out / 'scale.csv'}" + ("" if args.no_memory else f" and {args.out / 'memory.csv'}"))
    return 0


if __name__ == "__main__":
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):  # as the CLI does
        raise SystemExit(main())
