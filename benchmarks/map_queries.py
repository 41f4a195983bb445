"""New queries on a prepared map, one by one: time, CPU, expansions, length, and where it went.

    python benchmarks/map_queries.py MAP.yaml [--queries 40] [--seed 0] [--corners] [--radius 0.2]
                                     [--out rows.json] [--first]

The map (a ROS map_server YAML: ``benchmarks/make_maps.py``'s warehouse, or
``tests/data/maps/nav2-planner-benchmark/100by100_20.yaml``) is prepared once and
planned on once (its far query, ``maps.pick_ends``: warm), then each query is
planned once on the same prepared world, a new goal each: ``--queries N`` random
ones (``maps.random_queries``, seeded) or, with ``--corners``, the 12 ordered pairs
of the four corner cells (least and most ``x + y`` and ``x - y``) of the largest
region where the disc fits. Per query: wall and CPU time of this process, the
front-end's expansions and length, whether certified, and the CPU time spent in
the goal's lattice bound (``goal_bound``), the rest of the front-end's preparation
(``_prepare``) and the fit with its certificate (``fit_objective``), where the
installed version has them. ``--first``: the first query on a new clearance (a
random query at ``--radius`` after the far query at ``--radius + 0.1``), timed alone.
Compare commits by running this with each on ``PYTHONPATH``, alternating.
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import json
import os
import sys
import time
from typing import Any

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from maps import _largest_room, _load, pick_ends, random_queries  # noqa: E402

import splinepath as sp  # noqa: E402
from splinepath.methods.certified import method  # noqa: E402
from splinepath.planners.exact import visibility  # noqa: E402
from splinepath.world.collision import prepare  # noqa: E402
from splinepath.world.maps import scenario_from_map  # noqa: E402

SPENT: collections.Counter[str] = collections.Counter()


def _timed(module: Any, name: str, key: str) -> None:
    """Count the CPU time spent in ``module.name`` under ``key`` (when the version has it)."""
    fn = getattr(module, name, None)
    if fn is None:
        return

    def wrapper(*args: Any, **kw: Any) -> Any:
        t = time.process_time()
        try:
            return fn(*args, **kw)
        finally:
            SPENT[key] += time.process_time() - t

    setattr(module, name, wrapper)


def corner_queries(m: Any, radius: float) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """The ordered pairs of the four corner cells of the largest region where the disc fits."""
    rows, cols = _largest_room(m, radius)
    ends = []
    for key in (rows + cols, rows - cols):
        for k in (int(np.argmin(key)), int(np.argmax(key))):
            c = m.cell_center(np.array([[rows[k], cols[k]]]))[0]
            ends.append((float(c[0]), float(c[1])))
    return [(p, q) for p in ends for q in ends if p != q]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("map")
    ap.add_argument("--queries", type=int, default=40)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--corners", action="store_true")
    ap.add_argument("--radius", type=float, default=0.2)
    ap.add_argument("--out", default=None, help="write the rows as JSON")
    ap.add_argument("--first", action="store_true", help="time the first query on a new clearance")
    args = ap.parse_args()
    _timed(visibility, "goal_bound", "bound")
    _timed(visibility, "_prepare", "prepare")
    _timed(method, "fit_objective", "fit")
    m = _load(args.map)
    r = args.radius
    start, goal = pick_ends(m, r + 0.1 if args.first else r)
    scenario = scenario_from_map(m, start, goal)
    world = prepare(scenario)
    sp.plan(scenario, seed=0, clearance=r + 0.1 if args.first else r, world=world)
    if args.first:
        p, q = random_queries(m, r, 1, args.seed + 1)[0]
        t, c = time.perf_counter(), time.process_time()
        sp.plan(dataclasses.replace(scenario, start=p, goal=q), seed=0, clearance=r, world=world)
        print(f"first query at a new clearance {r}: {time.perf_counter() - t:.3f} s, CPU {time.process_time() - c:.3f} s; "
              f"load {os.getloadavg()[0]:.1f}")
        return
    queries = corner_queries(m, r) if args.corners else random_queries(m, r, args.queries, args.seed)
    rows = []
    for i, (p, q) in enumerate(queries):
        SPENT.clear()
        t, c = time.perf_counter(), time.process_time()
        try:
            res = sp.plan(dataclasses.replace(scenario, start=p, goal=q), seed=0, clearance=r, world=world)
            row: dict[str, Any] = {"length": res.front_end.length, "certified": res.collision_free,
                                   "expansions": res.front_end.info.get("expansions")}
        except sp.NoPathExists:
            row = {"length": float("inf"), "certified": None, "expansions": None}
        row.update(query=i, time_s=time.perf_counter() - t, cpu_s=time.process_time() - c,
                   **{f"{k}_cpu_s": v for k, v in SPENT.items()})
        rows.append(row)
        print(f"{i:3d} {row['cpu_s'] * 1e3:7.1f} ms CPU  {row['length']:.9f} m  {row['expansions']} expansions  "
              + "  ".join(f"{k} {v * 1e3:.1f}" for k, v in SPENT.items()), flush=True)
    cpu = np.array([row["cpu_s"] for row in rows])
    wall = np.array([row["time_s"] for row in rows])
    print(f"CPU median {np.median(cpu) * 1e3:.1f} ms, p95 {np.percentile(cpu, 95) * 1e3:.1f}, max {cpu.max() * 1e3:.1f}; "
          f"wall median {np.median(wall) * 1e3:.1f} ms, p95 {np.percentile(wall, 95) * 1e3:.1f}; "
          f"{sum(row['certified'] is True for row in rows)}/{len(rows)} certified; load {os.getloadavg()[0]:.1f}")
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(rows, fh)


if __name__ == "__main__":
    main()
