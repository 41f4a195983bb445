"""Fuzz the certified method over seeded random worlds (issue 9's fuzz target).

    python benchmarks/fuzz.py --worlds 1000 --jobs 2            # seeds 0..999
    python benchmarks/fuzz.py --worlds 500 --start 1000 --jobs 2 # seeds 1000..1499, appended
    python benchmarks/fuzz.py --summary                          # the figures of the CSV so far

World ``seed`` is ``_worlds.fuzz_world(seed)``: families mixed (rectangles, circles, polygons),
narrow (a wall with a slit of free width 1e-4 .. 1e-2 of the diagonal), corner (a start 1e-4 ..
1e-3 of the diagonal off a box corner), thin_walls (walls 1e-4 .. 1e-2 of the diagonal thick),
sealed (the goal in a box, closed or with a gap); clearance 0, 0.005 or 0.01 m (disc).

For each world: ``splinepath.plan`` (certified, default settings, ``seed``), then

* a certified result is checked with ``splinepath.verify.check.check_result`` (shapely, independent);
* NoPathExists is compared with the shapely visibility graph (``splinepath.planners.exact.optimum``);
* length / optimum: the curve's length over the shapely lower bound of the optimum, and over
  the exact optimum (tangent search) plus the estimated curvature allowance
  (``_worlds.allowance`` at the default turn radius).

``--family passages`` plans ``_worlds.passage_world(seed)`` instead (issue 23: rectangle worlds in
metres whose doorways are 2 R (1 + 1e-3 .. 0.2) wide, disc clearance R 0.05 .. 0.3 m) with the
robot ``_worlds.passage_robot(seed, R)`` (length or time objective, no turn radius or 2 R).

Rows go to ``benchmarks/results/fuzz.csv``; seeds already there are skipped (resumable).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import statistics
import sys
import time
import traceback
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

FIELDS = ("seed", "family", "n_obstacles", "clearance", "outcome", "check_ok", "oracle", "oracle_length",
          "oracle_upper", "front_end_length", "length", "allowance", "ratio", "ratio_allowance",
          "degenerate", "plan_s", "problem", "robot")
OUT = Path(__file__).resolve().parent / "results" / "fuzz.csv"


def run_one(seed: int, family_set: str = "fuzz") -> dict[str, Any]:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    import numpy as np

    import splinepath as sp
    from _worlds import allowance, fuzz_world
    from splinepath.verify.check import check_result
    from splinepath.errors import NoPathExists, NoPathFound, SplinepathError
    from splinepath.io import result_to_dict
    from splinepath.planners.exact.optimum import shortest_path
    from splinepath.pipeline import CertifiedSettings

    if family_set == "passages":
        from _worlds import passage_robot, passage_world

        family, sc, clearance = passage_world(seed)
        robot = passage_robot(seed, clearance)
    else:
        family, sc, clearance = fuzz_world(seed)
        robot = {"clearance": clearance}
    row: dict[str, Any] = {"seed": seed, "family": family, "n_obstacles": len(sc.obstacles),
                           "clearance": clearance, "problem": "",
                           "robot": " ".join(f"{k}={v}" for k, v in robot.items() if k != "clearance")}
    try:
        best = shortest_path(sc, clearance=clearance, shape="disc")
        row.update(oracle="path", oracle_length=best.length, oracle_upper=best.length_upper)
    except NoPathFound:
        row.update(oracle="none", oracle_length=math.inf, oracle_upper=math.inf)
    except SplinepathError as exc:
        row.update(oracle=f"error: {exc}", oracle_length=math.nan, oracle_upper=math.nan)
    row["degenerate"] = _degenerate(sc, clearance)
    t0 = time.perf_counter()
    try:
        result = sp.plan(sc, seed=seed, **robot)
    except NoPathExists as exc:
        row.update(outcome="no_path_exists", plan_s=time.perf_counter() - t0, problem=str(exc)[:160])
        return row
    except SplinepathError as exc:
        row.update(outcome=type(exc).__name__, plan_s=time.perf_counter() - t0, problem=str(exc)[:160])
        return row
    except Exception as exc:  # a crash is a finding, not a stop
        row.update(outcome="crash", plan_s=time.perf_counter() - t0,
                   problem=(type(exc).__name__ + ": " + str(exc))[:160] + " | " + traceback.format_exc()[-300:])
        return row
    row["plan_s"] = time.perf_counter() - t0
    # certified: the curve is proven collision-free (a turn radius it did not keep is the status's
    # curvature_bound_not_achieved, still collision-free: outcome "certified_turn_not_met")
    row["outcome"] = ("certified" if result.status.value == "collision_free" else
                      "certified_turn_not_met" if result.collision_free else result.status.value)
    if result.collision_free:
        report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(result))))
        row["check_ok"] = report.ok
        if not report.ok:
            row["problem"] = "; ".join(report.problems)[:200]
    from splinepath.planners.exact.visibility import tangent_search

    tangent = tangent_search(result.checker, sc.start, sc.goal)
    radius = max(CertifiedSettings().fit_turn_radius * sc.diagonal, float(robot.get("min_turn_radius", 0.0)))
    allow = allowance(tangent, radius)
    length = float(result.metrics.length)
    row.update(front_end_length=result.front_end.length, length=length, allowance=allow,
               ratio=length / row["oracle_length"] if row["oracle"] == "path" else math.nan,
               ratio_allowance=length / (tangent.length + allow))
    del np
    return row


def _degenerate(sc: Any, clearance: float, gap: float = 1e-6) -> bool:
    """Two grown obstacles (or one and the border) within ``gap`` without overlapping by more: the
    oracle (opens gaps < 2e-9 of the diagonal) and the tangent search (closes gaps < 1e-9) may differ."""
    import shapely

    x0, y0, x1, y1 = sc.domain
    border = shapely.box(x0 - 1, y0 - 1, x1 + 1, y1 + 1).difference(
        shapely.box(x0 + clearance, y0 + clearance, x1 - clearance, y1 - clearance))
    grown = [o.grown_shapely(clearance, square=False) for o in sc.obstacles] + [border]
    tree = shapely.STRtree(grown)
    left, right = tree.query(grown, predicate="dwithin", distance=gap)
    for i, j in zip(left, right):
        if i < j and grown[i].intersection(grown[j]).buffer(-gap).is_empty:
            return True
    return False


def _read(path: Path) -> list[dict[str, str]]:
    if not path.exists():
        return []
    with path.open() as fh:
        return list(csv.DictReader(fh))


def summary(rows: list[dict[str, str]]) -> str:
    def f(x: str) -> float:
        try:
            return float(x)
        except ValueError:
            return math.nan

    n = len(rows)
    out = [f"worlds: {n}"]
    by: dict[str, int] = {}
    for r in rows:
        by[r["outcome"]] = by.get(r["outcome"], 0) + 1
    out.append("outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(by.items())))
    fams: dict[str, int] = {}
    for r in rows:
        fams[r["family"]] = fams.get(r["family"], 0) + 1
    out.append("families: " + ", ".join(f"{k} {v}" for k, v in sorted(fams.items())))
    proven = ("certified", "certified_turn_not_met")  # the curve proven collision-free
    colliding = [r for r in rows if r["outcome"] in proven and r["check_ok"] != "True"]
    out.append(f"certified but failing splinepath.verify.check: {len(colliding)}"
               + ("" if not colliding else " (seeds " + ", ".join(r["seed"] for r in colliding) + ")"))
    wrong = [r for r in rows if r["outcome"] == "no_path_exists" and r["oracle"] == "path"]
    wrong_nd = [r for r in wrong if r["degenerate"] != "True"]
    out.append(f"wrong 'no path' (oracle found one): {len(wrong)}, of which in worlds with no gap under 1e-6 m: "
               f"{len(wrong_nd)}" + ("" if not wrong else " (seeds " + ", ".join(r["seed"] for r in wrong) + ")"))
    missed = [r for r in rows if r["oracle"] == "none" and r["outcome"] not in ("no_path_exists",)]
    out.append(f"path planned where the oracle finds none: {len(missed)}"
               + ("" if not missed else " (seeds " + ", ".join(r["seed"] + ":" + r["outcome"] for r in missed) + ")"))
    turn = [r for r in rows if r["outcome"] == "certified_turn_not_met"]
    out.append(f"collision-free, the turn radius not proven (curvature_bound_not_achieved): {len(turn)}"
               + ("" if not turn else " (seeds " + ", ".join(r["seed"] for r in turn[:40]) + ")"))
    other = [r for r in rows if r["outcome"] not in (*proven, "no_path_exists")]
    out.append(f"neither certified nor proven unreachable: {len(other)}"
               + ("" if not other else " (" + ", ".join(r["seed"] + ":" + r["outcome"] for r in other[:30]) + ")"))
    cert = [r for r in rows if r["outcome"] == "certified"]
    for key, label in (("ratio", "length / optimum (shapely lower bound)"),
                       ("ratio_allowance", "length / (optimum + allowance)")):
        vals = [f(r[key]) for r in cert if math.isfinite(f(r[key]))]
        if vals:
            q = statistics.quantiles(vals, n=100, method="inclusive") if len(vals) > 1 else [vals[0]] * 99
            out.append(f"{label}: median {statistics.median(vals):.6f}, p90 {q[89]:.6f}, p99 {q[98]:.6f}, "
                       f"max {max(vals):.6f} over {len(vals)} certified; > 1.001: {sum(v > 1.001 for v in vals)}, "
                       f"> 1.005: {sum(v > 1.005 for v in vals)}")
    times = [f(r["plan_s"]) for r in rows if math.isfinite(f(r["plan_s"]))]
    if times:
        out.append(f"plan time: median {statistics.median(times) * 1e3:.0f} ms, max {max(times):.2f} s")
    worst = sorted(cert, key=lambda r: -f(r["ratio_allowance"]))[:10]
    out.append("10 worst (length / (optimum + allowance)):")
    out.append("  seed  family      R      n  optimum    allowance  length     ratio_allow  ratio")
    for r in worst:
        out.append(f"  {r['seed']:>5} {r['family']:<10} {f(r['clearance']):<6g} {r['n_obstacles']:>2} "
                   f"{f(r['front_end_length']):.6f}   {f(r['allowance']):.6f}   {f(r['length']):.6f}   "
                   f"{f(r['ratio_allowance']):.6f}     {f(r['ratio']):.6f}")
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worlds", type=int, default=1000)
    ap.add_argument("--start", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--summary", action="store_true", help="only print the figures of --out")
    ap.add_argument("--family", choices=("fuzz", "passages"), default="fuzz",
                    help="fuzz: the five families of _worlds.fuzz_world; passages: _worlds.passage_world "
                         "(gaps 2 R (1 + 1e-3 .. 0.2), R 0.05 .. 0.3 m, the robots of passage_robot)")
    args = ap.parse_args()
    if args.summary:
        print(summary(_read(args.out)))
        return
    done = {int(r["seed"]) for r in _read(args.out)}
    seeds = [s for s in range(args.start, args.start + args.worlds) if s not in done]
    args.out.parent.mkdir(parents=True, exist_ok=True)
    new = not args.out.exists()
    t0 = time.perf_counter()
    with args.out.open("a", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=FIELDS)
        if new:
            writer.writeheader()
        if args.jobs > 1:
            with ProcessPoolExecutor(max_workers=args.jobs) as pool:
                for i, row in enumerate(pool.map(run_one, seeds, [args.family] * len(seeds), chunksize=4)):
                    writer.writerow(row)
                    fh.flush()
                    if (i + 1) % 50 == 0:
                        print(f"{i + 1}/{len(seeds)} worlds, {time.perf_counter() - t0:.0f} s", flush=True)
        else:
            for i, s in enumerate(seeds):
                writer.writerow(run_one(s, args.family))
                fh.flush()
                if (i + 1) % 50 == 0:
                    print(f"{i + 1}/{len(seeds)} worlds, {time.perf_counter() - t0:.0f} s", flush=True)
    print(f"{len(seeds)} worlds in {time.perf_counter() - t0:.0f} s (skipped {args.worlds - len(seeds)} already done)")
    print(summary(_read(args.out)))


if __name__ == "__main__":
    main()
