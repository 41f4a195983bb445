"""The experiment engine's throughput: a grid of scenarios x methods x seeds into a fresh store.

    python benchmarks/engine.py                          # 6 scenarios x 2 methods x 100 seeds, all cores
    python benchmarks/engine.py --seeds 20 --jobs 1
    python benchmarks/engine.py --dask local             # the same grid on a Dask LocalCluster
    python benchmarks/engine.py --dask tcp://HOST:8786 --seeds 1000   # on a cluster

Prints the wall time of the whole grid (warm-up, exact optima, every run and
every store write included), the runs per second, the 1-minute load average
before and after (the machine may be shared), and per method the median
time and length over the exact optimum. ``--store`` keeps the store (and
resumes it: a second call runs only what is missing); by default it is a
temporary file, so every call measures the whole grid.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import splinepath
from splinepath import bundled
from splinepath.experiments import Grid, PlannerSpec, Store, run_grid
from splinepath.experiments.progress import progress_bar


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenarios", default="1,2,3,4,5,6", help="bundled scenarios, e.g. 1,3,6")
    ap.add_argument("--methods", default="paper,certified", help="splinepath methods")
    ap.add_argument("--seeds", type=int, default=100, help="seeds 0 .. N-1")
    ap.add_argument("--jobs", type=int, default=None, help="workers (default: all cores)")
    ap.add_argument("--dask", default=None, help="'local' or a scheduler address tcp://HOST:8786")
    ap.add_argument("--store", type=Path, default=None, help="keep the store here (resumed when it exists)")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = ap.parse_args(argv)

    grid = Grid(
        tuple(bundled(k) for k in args.scenarios.split(",") if k),
        tuple(PlannerSpec.splinepath(m) for m in args.methods.split(",") if m),
        tuple(range(args.seeds)),
    )
    load0 = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="splinepath-engine-") as tmp:
        path = args.store or Path(tmp) / "engine.sqlite"
        with Store(path) as db:
            todo = len(grid) - len(db.finished_keys() & {t.key for t in grid.tasks()})
            t0 = time.perf_counter()
            with progress_bar(todo, enabled=not args.no_progress, label="grid") as tick:
                run = run_grid(grid, db, jobs=args.jobs, dask=args.dask, callback=tick)
            wall = time.perf_counter() - t0
            runs = db.runs([t.key for t in grid.tasks()])
    load1 = os.getloadavg()[0]
    print(f"splinepath {splinepath.__version__} | {platform.node()} ({platform.machine()}, "
          f"{os.cpu_count()} cpu, Python {platform.python_version()})")
    print(f"grid: {len(grid.worlds)} scenarios x {len(grid.planners)} methods x {len(grid.seeds)} seeds "
          f"= {len(grid)} runs; ran {run.ran}, resumed {run.skipped}, lost {len(run.lost)}; on {run.where}")
    print(f"wall time {wall:.1f} s ({run.ran / wall:.1f} runs/s); load average (1 min) {load0:.2f} before, "
          f"{load1:.2f} after")
    for p in grid.planners:
        mine = [r for r in runs if r.planner == p.name]
        ok = [r for r in mine if r.ok]
        times = [r.time_total for r in ok if r.time_total is not None]
        ratios = [r.ratio for r in ok if r.ratio is not None]
        print(f"  {p.name:10s} {len(ok)}/{len(mine)} ok, {sum(bool(r.certified) for r in ok)} certified, "
              f"time median {statistics.median(times):.3f} s (sum {sum(times):.1f} s), "
              f"length/optimum median {statistics.median(ratios):.4f}")
    return 0


if __name__ == "__main__":
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        raise SystemExit(main())
