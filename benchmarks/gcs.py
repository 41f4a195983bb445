"""Drake's GCS beside the certified method on the six bundled scenarios.

    python benchmarks/gcs.py [--repeats 5] [--csv benchmarks/results/gcs.csv]

Needs the ``gcs`` extra (``pip install -e '.[gcs]'``). For each scenario and
clearance (0; 0.02 m square, where rectangles grow into rectangles; 0.02 m
Euclidean), warm (one untimed run first, then ``--repeats`` timed runs,
medians):

* **GCS** (``splinepath.planners.peers.gcs``, default settings): the regions (exact
  free boxes, or IRIS regions with the share of the free area they cover),
  the time of building them, GCS's solve time (``SolvePath``: convex
  relaxation + rounding) and the planner's whole time (regions, solve, our
  certificate, its polyline); its continuous curve's length over the exact
  optimum (``splinepath.planners.exact.optimum.shortest_path``), whether our certificate
  proves it collision-free, its largest curvature (sampled).
* **Ours**: ``plan()`` with its defaults (the certified method, default
  ``fit_turn_radius`` 0.003 x diagonal) and with ``fit_turn_radius=0``
  (the like-for-like on length: GCS has no turn radius): time, length over
  the optimum, certified, largest curvature.
* **GCS as the fit's seed**: ``plan(..., planner="gcs")``: certified, length
  over the optimum.

Prints one Markdown table, Drake's version, the solver that ran and the load
average before and after; writes every row to a CSV.

    python benchmarks/gcs.py --coverage 0.99

GCS alone (lengths over the optimum) on the six at the Euclidean
clearance 0.02 m, with IRIS asked for that coverage.

    python benchmarks/gcs.py --generated [--seeds 3] [--budget 40] [--families maze ...]

GCS alone (one run each, default settings, clearance 0) on the generated
families (``splinepath.world.generate``, seeds 0..N-1): status, regions, coverage,
time, length over the optimum.
"""

from __future__ import annotations

import argparse
import csv
import os
import platform
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np

from splinepath import CollisionChecker, bundled, bundled_names, plan, shortest_path
from splinepath.curves.piecewise import PiecewiseCubic
from splinepath.planners import get_planner

CONFIGS = ((0.0, "disc"), (0.02, "square"), (0.02, "disc"))


def max_curvature(curve: PiecewiseCubic, n: int = 20001) -> float:
    t = np.linspace(curve.breakpoints[0], curve.breakpoints[-1], n)
    d1, d2 = curve(t, 1), curve(t, 2)
    speed = np.hypot(d1[:, 0], d1[:, 1])
    k = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.maximum(speed, 1e-300) ** 3
    return float(k.max())


def run(name: str, clearance: float, shape: str, repeats: int) -> dict[str, Any]:
    sc = bundled(name)
    checker = CollisionChecker(sc, clearance=clearance, clearance_shape=shape)
    opt = shortest_path(sc, clearance=clearance, shape=shape).length
    row: dict[str, Any] = {"scenario": name, "clearance": clearance, "shape": shape, "optimum": opt}
    gcs = get_planner("gcs")
    gcs(checker, sc.start, sc.goal, rng=0)  # warm
    runs = [gcs(checker, sc.start, sc.goal, rng=0) for _ in range(repeats)]
    res = runs[-1]
    row.update(
        gcs_status=res.status.value, gcs_regions=res.info.get("regions"), gcs_n_regions=res.info.get("n_regions"),
        gcs_coverage=res.info.get("coverage"), gcs_solver=res.info.get("solver", "-"), drake=res.info.get("drake"),
        gcs_solve_s=statistics.median(r.info.get("solve_s", np.nan) for r in runs),
        gcs_regions_s=statistics.median(r.info.get("regions_s", np.nan) for r in runs),
        gcs_time_s=statistics.median(r.time_s for r in runs),
        gcs_ratio=res.info.get("curve_length", np.inf) / opt,
        gcs_certified=res.certificate is not None and res.certificate.collision_free,
        gcs_max_curvature=max_curvature(res.curve) if isinstance(res.curve, PiecewiseCubic) else np.nan,
        gcs_reason=res.reason,
    )
    for label, extra in (("ours", {}), ("ours_r0", {"fit_turn_radius": 0.0})):
        plan(sc, seed=0, clearance=clearance, clearance_shape=shape, **extra)  # warm
        outs = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            out = plan(sc, seed=0, clearance=clearance, clearance_shape=shape, **extra)
            outs.append((time.perf_counter() - t0, out))
        out = outs[-1][1]
        row.update({
            f"{label}_time_s": statistics.median(t for t, _ in outs),
            f"{label}_ratio": out.metrics.length / opt,
            f"{label}_certified": out.collision_free,
            f"{label}_max_curvature": out.metrics.max_curvature,
        })
    seeded = plan(sc, seed=0, clearance=clearance, clearance_shape=shape, planner="gcs")
    row.update(fit_gcs_ratio=seeded.metrics.length / opt, fit_gcs_certified=seeded.collision_free)
    return row


def generated(seeds: int, budget: int | None, kinds: list[str] | None) -> int:
    from splinepath.world.generate import GENERATORS, generate

    print("| family | seed | obstacles | GCS status | regions | coverage | regions s | solve s | total s "
          "| length / opt | certified |")
    print("|" + "---|" * 11)
    gcs = get_planner("gcs")
    for kind in kinds or sorted(GENERATORS):
        for seed in range(seeds):
            sc = generate(kind, seed=seed)
            res = gcs(CollisionChecker(sc), sc.start, sc.goal, rng=0, budget=budget)
            ratio = res.info.get("curve_length", np.inf) / shortest_path(sc).length
            cert = res.certificate is not None and res.certificate.collision_free
            print(f"| {kind} | {seed} | {len(sc.obstacles)} | {res.status.value} | {res.info.get('n_regions')} "
                  f"{res.info.get('regions')} | {res.info.get('coverage', 0):.3f} | {res.info.get('regions_s', 0):.2f} "
                  f"| {res.info.get('solve_s', 0):.2f} | {res.time_s:.2f} | {ratio:.4f} | {yes(cert)} |", flush=True)
    return 0


def coverage_only(coverage: float) -> int:
    gcs = get_planner("gcs")
    print(f"| scenario (0.02 m disc) | regions | coverage | length / opt (coverage {coverage:g}) |")
    print("|---|---|---|---|")
    for name in bundled_names():
        sc = bundled(name)
        res = gcs(CollisionChecker(sc, clearance=0.02), sc.start, sc.goal, rng=0, coverage=coverage)
        ratio = res.info.get("curve_length", np.inf) / shortest_path(sc, clearance=0.02).length
        print(f"| {name} | {res.info.get('n_regions')} | {res.info.get('coverage', 0):.3f} | {ratio:.4f} |", flush=True)
    return 0


def yes(v: Any) -> str:
    return "yes" if v else "no"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--scenarios", nargs="+", default=None)
    ap.add_argument("--csv", type=Path, default=Path("benchmarks/results/gcs.csv"))
    ap.add_argument("--generated", action="store_true", help="GCS alone on the generated families")
    ap.add_argument("--seeds", type=int, default=3, help="seeds per family (with --generated)")
    ap.add_argument("--budget", type=int, default=None, help="the most IRIS regions (with --generated)")
    ap.add_argument("--families", nargs="+", default=None, help="generated families (with --generated)")
    ap.add_argument("--coverage", type=float, default=None, help="GCS alone, IRIS asked for this coverage")
    args = ap.parse_args(argv)
    if args.coverage is not None:
        return coverage_only(args.coverage)
    if args.generated:
        load = os.getloadavg()
        code = generated(args.seeds, args.budget, args.families)
        print(f"\nload average {tuple(round(x, 2) for x in load)} before, "
              f"{tuple(round(x, 2) for x in os.getloadavg())} after")
        return code
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    rows = [run(n, c, s, args.repeats) for c, s in CONFIGS for n in (args.scenarios or bundled_names())]
    load1 = os.getloadavg()
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    with args.csv.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    solvers = sorted({r["gcs_solver"] for r in rows})
    print(f"drake {rows[0]['drake']}, solver {', '.join(solvers)}; Python {platform.python_version()}, "
          f"{os.cpu_count()} cores; load average (1, 5, 15 min) {tuple(round(x, 2) for x in load0)} before, "
          f"{tuple(round(x, 2) for x in load1)} after; {time.perf_counter() - t0:.0f} s in all; "
          f"medians of {args.repeats} warm runs\n")
    print("| scenario | clearance | GCS regions | coverage | GCS regions ms | GCS solve ms | GCS total ms "
          "| GCS length / opt | GCS certified | GCS max curv. | ours ms | ours length / opt | ours certified "
          "| ours (r=0) ms | ours (r=0) length / opt | ours max curv. (r=0) | fit from GCS: length / opt, certified |")
    print("|" + "---|" * 17)
    for r in rows:
        clr = "0" if r["clearance"] == 0 else f"{r['clearance']:g} {r['shape']}"
        print(
            f"| {r['scenario']} | {clr} | {r['gcs_n_regions']} {r['gcs_regions']} | {r['gcs_coverage']:.3f} "
            f"| {1e3 * r['gcs_regions_s']:.1f} | {1e3 * r['gcs_solve_s']:.0f} | {1e3 * r['gcs_time_s']:.0f} "
            f"| {r['gcs_ratio']:.4f} | {yes(r['gcs_certified'])} | {r['gcs_max_curvature']:.3g} "
            f"| {1e3 * r['ours_time_s']:.1f} | {r['ours_ratio']:.4f} | {yes(r['ours_certified'])} "
            f"| {1e3 * r['ours_r0_time_s']:.1f} | {r['ours_r0_ratio']:.4f} | {r['ours_r0_max_curvature']:.3g} "
            f"| {r['fit_gcs_ratio']:.4f} {yes(r['fit_gcs_certified'])} |"
        )
    bad = [r for r in rows if r["gcs_status"] != "found"]
    for r in bad:
        print(f"\n{r['scenario']} {r['clearance']} {r['shape']}: GCS {r['gcs_status']}: {r['gcs_reason']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
