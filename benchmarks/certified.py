"""Length over the exact optimum, certificate and time of both methods on the six scenarios.

    python benchmarks/certified.py [--seeds 10] [--clearance 0 0.02] [--jobs 2] [--csv FILE]

For each method, clearance, scenario and seed: the continuous spline's
length over the exact shortest length with that clearance
(``splinepath.planners.exact.optimum.shortest_path``), whether the certificate holds, whether
the independent checker ``splinepath check`` (splinepath.verify.check) passes
the written result, and the wall time. Prints medians with min-max per
scenario and writes every run to a CSV.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from splinepath import bundled, bundled_names, plan, result_to_dict
from splinepath.verify.check import check_result
from splinepath.errors import SplinepathError
from splinepath.planners.exact.optimum import shortest_path



def run_one(task: tuple[str, str, float, int]) -> dict[str, Any]:
    method, name, clearance, seed = task
    sc = bundled(name)
    row: dict[str, Any] = {"method": method, "scenario": name, "clearance": clearance, "seed": seed}
    t0 = time.perf_counter()
    try:
        res = plan(sc, method=method, seed=seed, clearance=clearance)
    except SplinepathError as exc:
        row.update(status=f"failed: {exc}", length=np.nan, certified=False, check_path="-",
                   time_s=time.perf_counter() - t0)
        return row
    row.update(
        status=res.status.value,
        length=res.metrics.length,
        certified=res.collision_free,
        min_clearance=res.certificate.min_clearance,
        max_curvature=res.metrics.max_curvature,
        time_s=res.timings_s["total"],
        **{f"t_{k}": v for k, v in res.timings_s.items() if k != "total"},
    )
    # The independent checker shipped in the package (shapely + scipy, not the planner's kernels).
    report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(res))))
    row["check_path"] = "ok" if report.ok else "FAIL"
    return row


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--clearance", type=float, nargs="+", default=[0.0, 0.02])
    ap.add_argument("--methods", nargs="+", default=["certified", "paper"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--csv", type=Path, default=Path("results/benchmark_certified.csv"))
    args = ap.parse_args(argv)
    names = bundled_names()
    optimum = {(n, c): shortest_path(bundled(n), clearance=c).length for n in names for c in args.clearance}
    tasks = [(m, n, c, s) for m in args.methods for c in args.clearance for n in names for s in range(args.seeds)]
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run_one, tasks))
    for row in rows:
        row["optimum"] = optimum[(row["scenario"], row["clearance"])]
        row["ratio"] = row["length"] / row["optimum"]
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    keys = sorted({k for r in rows for k in r}, key=lambda k: (k not in tasks_keys(), k))
    with args.csv.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    print(f"| method | clearance | scenario | optimum | length/optimum median [min-max] | certified | check_path ok | time s median [min-max] |")
    print("|---|---|---|---|---|---|---|---|")
    for m in args.methods:
        for c in args.clearance:
            for n in names:
                sel = [r for r in rows if r["method"] == m and r["clearance"] == c and r["scenario"] == n]
                ratio = np.array([r["ratio"] for r in sel], dtype=float)
                t = np.array([r["time_s"] for r in sel])
                ok = sum(r["certified"] for r in sel)
                chk = sum(r["check_path"] == "ok" for r in sel)
                fin = ratio[np.isfinite(ratio)]
                rtxt = f"{np.median(fin):.4f} [{fin.min():.4f}-{fin.max():.4f}]" if fin.size else "n/a"
                fails = len(sel) - fin.size
                rtxt += f" ({fails} failed)" if fails else ""
                print(f"| {m} | {c:g} | {n} | {optimum[(n, c)]:.4f} | {rtxt} | {ok}/{len(sel)} | {chk}/{len(sel)} | "
                      f"{np.median(t):.2f} [{t.min():.2f}-{t.max():.2f}] |")
    print(f"\nper-run rows: {args.csv}")
    return 0


def tasks_keys() -> tuple[str, ...]:
    return ("method", "clearance", "scenario", "seed", "status", "ratio", "length", "optimum", "certified", "check_path")


if __name__ == "__main__":
    sys.exit(main())
