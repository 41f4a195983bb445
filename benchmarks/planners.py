"""Every planner of ``splinepath.planners.PLANNERS``, raw and as the seed of the certified fit.

    python benchmarks/planners.py [--seeds 3] [--planners rrt prm_star ...] [--out benchmarks/results]

Worlds: the six bundled scenarios and three mixed worlds (discs, polygons,
rectangles). For each planner, world and seed: the status, the raw
polyline's length over the exact optimum (``splinepath.shortest_path``), its
time, and (when the planner found a path) ``splinepath.plan(...,
planner=NAME)``: whether the certified fit's curve is certified and its
length over the optimum. Each planner runs with its documented default
budget. ``chomp+prm_star`` and ``trajopt+prm_star`` start the optimizer from
PRM*'s polyline of the same seed (their time includes PRM*'s; no smoothed
column: the fit's hook runs a planner with its defaults). Writes every run to ``planners_runs.csv`` and prints a Markdown
table per planner and one per world.
"""

from __future__ import annotations

import argparse
import dataclasses
import csv
import platform
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

import splinepath
from splinepath import CollisionChecker, Scenario, bundled, plan, shortest_path
from splinepath.errors import SplinepathError
from splinepath.planners import PLANNERS, PlannerResult, PlannerStatus


def mixed_worlds() -> list[Scenario]:
    """Three small worlds of discs, polygons and rectangles (fixed, hand-placed)."""
    discs = Scenario(
        [0, 0, 1, 1], [0.05, 0.5], [0.95, 0.5],
        [{"type": "circle", "center": c, "radius": r} for c, r in (
            ([0.25, 0.45], 0.1), ([0.45, 0.65], 0.12), ([0.5, 0.3], 0.1), ([0.72, 0.5], 0.11), ([0.85, 0.8], 0.08),
        )],
        name="mixed-discs",
    )
    polys = Scenario(
        [0, 0, 1, 1], [0.1, 0.1], [0.9, 0.9],
        [
            {"type": "polygon", "vertices": [[0.2, 0.3], [0.5, 0.25], [0.45, 0.5]]},
            {"type": "polygon", "vertices": [[0.55, 0.45], [0.8, 0.5], [0.75, 0.75], [0.5, 0.7]]},
            {"type": "polygon", "vertices": [[0.15, 0.6], [0.35, 0.55], [0.3, 0.85]]},
            {"type": "circle", "center": [0.7, 0.2], "radius": 0.08},
        ],
        name="mixed-polygons",
    )
    walls = Scenario(
        [0, 0, 2, 1], [0.1, 0.5], [1.9, 0.5],
        [
            {"type": "rectangle", "bounds": [0.4, 0.0, 0.5, 0.7]},
            {"type": "circle", "center": [0.95, 0.55], "radius": 0.18},
            {"type": "rectangle", "bounds": [1.4, 0.3, 1.5, 1.0]},
            {"type": "polygon", "vertices": [[0.7, 0.9], [0.8, 0.75], [0.9, 0.95]]},
        ],
        name="mixed-walls",
    )
    return [discs, polys, walls]


def worlds() -> list[Scenario]:
    return [bundled(n) for n in range(1, 7)] + mixed_worlds()


#: optimizers started from another planner's polyline (same seed): "optimizer+seed planner"
SEEDED = ("chomp+prm_star", "trajopt+prm_star")


def run_planner(name: str, checker: CollisionChecker, sc: Scenario, seed: int) -> PlannerResult:
    if "+" not in name:
        return PLANNERS[name](checker, sc.start, sc.goal, rng=seed)
    opt, first = name.split("+")
    seed_res = PLANNERS[first](checker, sc.start, sc.goal, rng=seed)
    if not seed_res.found:
        return seed_res
    res = PLANNERS[opt](checker, sc.start, sc.goal, rng=seed, init=seed_res.path)
    return dataclasses.replace(res, time_s=res.time_s + seed_res.time_s)


def run(planners: list[str], seeds: list[int]) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    for sc in worlds():
        checker = CollisionChecker(sc)
        optimum = shortest_path(sc).length
        for name in planners:
            for seed in seeds:
                res = run_planner(name, checker, sc, seed)
                row: dict[str, Any] = {
                    "planner": name, "world": sc.name, "seed": seed, "status": res.status.value,
                    "raw_ratio": res.length / optimum if res.found else float("nan"),
                    "raw_time_s": res.time_s, "iterations": res.iterations, "reason": res.reason,
                    "certified": "", "smoothed_ratio": float("nan"), "smoothed_time_s": float("nan"),
                }
                if res.found and "+" not in name:
                    t0 = time.perf_counter()
                    try:
                        p = plan(sc, seed=seed, planner=name)
                        row["certified"] = p.collision_free
                        row["smoothed_ratio"] = p.metrics.length / optimum
                    except SplinepathError as exc:
                        row["certified"] = f"error: {exc}"
                    row["smoothed_time_s"] = time.perf_counter() - t0
                rows.append(row)
                print(f"{sc.name:24s} {name:16s} seed {seed}: {res.status.value:16s} "
                      f"{row['raw_ratio']:.4f} {res.time_s:.3f}s certified={row['certified']}", flush=True)
    return rows


def _median(values: list[float]) -> str:
    v = [x for x in values if np.isfinite(x)]
    return f"{np.median(v):.4f}" if v else "-"


def _mtime(values: list[float]) -> str:
    v = [x for x in values if np.isfinite(x)]
    return f"{np.median(v):.3f}" if v else "-"


def summarize(rows: list[dict[str, Any]], planners: list[str]) -> str:
    lines = [
        "| planner | found | statuses | raw length / optimum (median) | raw time s (median) | "
        "certified after the fit | smoothed length / optimum (median) | plan() time s (median) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name in planners:
        rs = [r for r in rows if r["planner"] == name]
        counts = Counter(r["status"] for r in rs)
        found = counts.get(PlannerStatus.FOUND.value, 0)
        cert = sum(1 for r in rs if r["certified"] is True)
        statuses = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
        lines.append(
            f"| {name} | {found}/{len(rs)} | {statuses} | {_median([r['raw_ratio'] for r in rs])} | "
            f"{_mtime([r['raw_time_s'] for r in rs])} | {'-' if '+' in name else f'{cert}/{found}'} | "
            f"{_median([r['smoothed_ratio'] for r in rs])} | {_mtime([r['smoothed_time_s'] for r in rs])} |"
        )
    names = list(dict.fromkeys(r["world"] for r in rows))
    lines += ["", "Found / runs, raw length / optimum (median), per world:", "",
              "| world | " + " | ".join(planners) + " |", "|---|" + "---|" * len(planners)]
    for w in names:
        cells = []
        for name in planners:
            rs = [r for r in rows if r["planner"] == name and r["world"] == w]
            found = sum(1 for r in rs if r["status"] == PlannerStatus.FOUND.value)
            cells.append(f"{found}/{len(rs)} {_median([r['raw_ratio'] for r in rs])}")
        lines.append(f"| {w} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--planners", nargs="+", default=[*PLANNERS, *SEEDED], choices=[*PLANNERS, *SEEDED])
    ap.add_argument("--out", type=Path, default=Path(__file__).resolve().parent / "results")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    t0 = time.perf_counter()
    rows = run(args.planners, seeds)
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "planners_runs.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["host", "splinepath", *rows[0].keys()])
        w.writeheader()
        for r in rows:
            w.writerow({"host": platform.node(), "splinepath": splinepath.__version__, **r})
    print()
    print(summarize(rows, args.planners))
    print(f"\n{len(rows)} runs in {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
