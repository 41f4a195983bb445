"""splinepath against OMPL's and pathplanning's RRT*, on the same scenarios and seeds.

    python benchmarks/compare.py                      # all methods, all peers found
    python benchmarks/compare.py --seeds 3 --scenarios 1,4 --peers ompl
    splinepath benchmark --seeds 3                    # the same, from the CLI

For every scenario it prints, per splinepath method, the median wall time of
each stage (min-max over seeds), the spline's length over the exact optimum,
how many seeds gave a path certified collision-free and the deepest point of
any seed's path inside an obstacle; then, per peer, the same for its
polyline (checked with splinepath's exact segment test), and the
time that peer needs to reach the same length ratio as each splinepath method
(and the fixed ratios of ``--ratios``, 1.01 and 1.02 by default), and the
ratio to it of the time of every splinepath method at least that good
(< 1: splinepath is faster).

"Time to reach a length" is the smallest wall time at which the median, over
the seeds, of the peer's best length so far is no longer. For OMPL one run
per seed records every improvement (stopping at the hardest target or the
time cap); for pathplanning, whose RRT* only has an iteration budget, the
budgets double until the median length reaches the target, and the time is
that budget's median wall time.

BLAS runs single-threaded, as in the CLI. A peer that is not installed is
skipped, and the output says so (``pip install -e '.[compare]'`` installs
both). Raw runs (one flat row per run, with seed, host and status) and the
summary go to CSV files beside the table (``--out``).

The peers:

* ``ompl`` (``pip install ompl``): OMPL's ``geometric::RRTstar`` with its
  default settings (k-nearest rewiring, range 0.2 x the space's extent,
  motions checked every 1 % of the extent) and a plain-Python validity
  checker. One run per seed records every improvement (a termination
  condition reads ``RRTstar.bestCost()`` before each iteration), so one run
  gives the whole time-to-length curve; it stops at a target length or a
  time cap.
* ``pathplanning`` (``pip install pathplanning``): its C-core RRT* on a
  ``Grid2DSamplingSpace`` with the scenario's rectangles (exact, analytic
  motion checks), run at increasing iteration budgets.

Both return polylines; :func:`exact_check` tells whether every edge is free
by splinepath's exact segment test.
"""

from __future__ import annotations

import argparse
import csv
import datetime as _dt
import importlib.util
import math
import platform
import statistics
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import splinepath
from splinepath import CollisionChecker, bundled, plan
from splinepath.pipeline import METHODS
from splinepath.world.scenario import Scenario, bundled_names

# ---------------------------------------------------------------------------
# The peers. Each adapter takes a splinepath Scenario and returns plain data
# (seconds, polylines as arrays).
# ---------------------------------------------------------------------------
PEERS = ("ompl", "pathplanning")


def available(name: str) -> bool:
    """Is the peer's package importable?"""
    return importlib.util.find_spec(name) is not None


def peer_version(name: str) -> str:
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as _version

    try:
        return _version(name)
    except PackageNotFoundError:
        return "?"


def polyline_length(path: np.ndarray) -> float:
    seg = np.diff(path, axis=0)
    return float(np.hypot(seg[:, 0], seg[:, 1]).sum())


def exact_check(scenario: Scenario, path: np.ndarray) -> bool:
    """Is every edge of ``path`` collision-free (exact segment test)?"""
    if path.shape[0] < 2:
        return False
    checker = CollisionChecker(scenario)
    ok = bool(checker.segments_valid(path[:-1], path[1:]).all())
    ends = np.allclose(path[0], scenario.start) and np.allclose(path[-1], scenario.goal)
    return ok and ends


def deepest_cut(scenario: Scenario, path: np.ndarray, *, per_edge: int = 2000) -> float:
    """Deepest point of ``path`` inside an obstacle, metres (dense sampling of every edge; 0 if none)."""
    if path.shape[0] < 2:
        return math.nan
    t = np.linspace(0.0, 1.0, per_edge)[None, :, None]
    dense = (path[:-1, None, :] + t * (path[1:, None, :] - path[:-1, None, :])).reshape(-1, 2)
    return float(CollisionChecker(scenario).obstacle_penetration_max(dense).max(initial=0.0))


@dataclass
class AnytimeRun:
    """One anytime run: the best length after each improvement."""

    seed: int
    times: list[float] = field(default_factory=list)
    lengths: list[float] = field(default_factory=list)
    wall: float = math.nan
    path: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    certified: bool = False
    deepest: float = math.nan

    def time_to(self, length: float) -> float:
        """First time the best length was <= ``length`` (inf if never)."""
        for t, c in zip(self.times, self.lengths):
            if c <= length:
                return t
        return math.inf

    @property
    def final_length(self) -> float:
        return self.lengths[-1] if self.lengths else math.inf


# -- OMPL -----------------------------------------------------------------
_OMPL_SEEDED = False


def ompl_rrt_star(
    scenario: Scenario, *, seed: int, target_length: float, time_cap: float,
    resolution: float | None = None,
) -> AnytimeRun:
    """OMPL RRT* until its path is no longer than ``target_length`` or ``time_cap`` s pass.

    ``resolution`` is OMPL's state validity checking resolution, a fraction of
    the space's extent (its default, 0.01, when None): motions are checked at
    states that far apart, so an edge can clip an obstacle's corner between
    two of them, and a path can even come out shorter than the optimum.

    OMPL's random seed is process-wide and can be set only before its first
    random number: the first call sets it to ``seed``; later runs draw fresh
    seeds from it (reproducible for the same sequence of calls).
    """
    global _OMPL_SEEDED
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    if not _OMPL_SEEDED:
        ou.RNG.setSeed(int(seed) + 1)  # OMPL rejects seed 0
        _OMPL_SEEDED = True
    xmin, ymin, xmax, ymax = scenario.domain
    rects = [tuple(map(float, r)) for r in scenario.rects]

    def valid(state: Any) -> bool:
        x = state[0]
        y = state[1]
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            return False
        for x0, y0, x1, y1 in rects:
            if x0 <= x <= x1 and y0 <= y <= y1:
                return False
        return True

    run = AnytimeRun(seed=seed)
    t0 = time.perf_counter()
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, xmin)
    bounds.setLow(1, ymin)
    bounds.setHigh(0, xmax)
    bounds.setHigh(1, ymax)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(valid)
    start = space.allocState()
    start[0], start[1] = scenario.start
    goal = space.allocState()
    goal[0], goal[1] = scenario.goal
    ss.setStartAndGoalStates(start, goal)
    si = ss.getSpaceInformation()
    if resolution is not None:
        si.setStateValidityCheckingResolution(float(resolution))
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = og.RRTstar(si)
    ss.setPlanner(planner)
    deadline = t0 + float(time_cap)
    target = float(target_length)

    def stop() -> bool:
        # Called by RRT* before every iteration: records each improvement.
        now = time.perf_counter()
        best = float(planner.bestCost().value())
        if not run.lengths or best < run.lengths[-1]:
            if math.isfinite(best):
                run.times.append(now - t0)
                run.lengths.append(best)
        return now >= deadline or best <= target

    ss.solve(ob.PlannerTerminationCondition(stop))
    run.wall = time.perf_counter() - t0
    if ss.haveExactSolutionPath():
        path = ss.getSolutionPath()
        run.path = np.array(
            [[path.getState(i)[0], path.getState(i)[1]] for i in range(path.getStateCount())]
        )
        run.certified = exact_check(scenario, run.path)
        run.deepest = deepest_cut(scenario, run.path)
        final = polyline_length(run.path)
        if not run.lengths or final < run.lengths[-1]:
            run.times.append(run.wall)
            run.lengths.append(final)
    ss.clear()
    return run


# -- pathplanning -----------------------------------------------------------
@dataclass
class BudgetRun:
    """One fixed-budget run."""

    seed: int
    budget: int
    wall: float
    length: float
    certified: bool
    path: np.ndarray
    deepest: float = math.nan


def pathplanning_rrt_star(scenario: Scenario, *, seed: int, iterations: int) -> BudgetRun:
    """pathplanning's native RRT* with ``iterations`` samples.

    Step 0.1 x the domain's diagonal (as splinepath's RRT*), goal bias 0.05,
    its own near-radius defaults.
    """
    from pathplanning.core.contracts import ContinuousProblem, GoalState
    from pathplanning.core.params import RrtParams
    from pathplanning.planners.sampling.rrt_star import plan_rrt_star
    from pathplanning.spaces.grid2d import Grid2DSamplingSpace

    xmin, ymin, xmax, ymax = scenario.domain
    t0 = time.perf_counter()
    space = Grid2DSamplingSpace(
        (xmin, xmax),
        (ymin, ymax),
        obs_rectangle=[(r[0], r[1], r[2] - r[0], r[3] - r[1]) for r in scenario.rects],
        delta=0.0,
    )
    problem = ContinuousProblem(
        space=space, start=np.array(scenario.start), goal=GoalState(np.array(scenario.goal))
    )
    params = RrtParams(
        max_iters=int(iterations), step_size=0.1 * scenario.diagonal, goal_sample_rate=0.05
    )
    result = plan_rrt_star(problem, params=params, rng=np.random.default_rng(seed))
    wall = time.perf_counter() - t0
    if not result.success or result.path is None:
        return BudgetRun(seed, iterations, wall, math.inf, False, np.empty((0, 2)))
    path = np.asarray(result.path, dtype=float)
    return BudgetRun(seed, iterations, wall, polyline_length(path), exact_check(scenario, path), path,
                     deepest_cut(scenario, path))


# ---------------------------------------------------------------------------
# The harness
# ---------------------------------------------------------------------------

#: exact shortest lengths of the bundled scenarios (scenarios/README.md), used
#: when splinepath.planners.exact.optimum is not there
FALLBACK_OPTIMUM = {
    "scenario-1-bent": 2.2885,
    "scenario-2-spiral": 2.3900,
    "scenario-3-serpentine": 2.9511,
    "scenario-4-slit": 1.5256,
    "scenario-5-zigzag": 1.6896,
    "scenario-6-gap": 1.3416,
}

PATHPLANNING_BUDGETS = (250, 500, 1000, 2000, 4000, 8000, 16000, 32000)


def optimum_length(scenario: Scenario) -> tuple[float, str]:
    """Exact shortest length and where it came from."""
    try:
        from splinepath.planners.exact.optimum import shortest_path
    except ImportError:
        return FALLBACK_OPTIMUM[scenario.name], "table"
    return float(shortest_path(scenario).length), "optimum.shortest_path"


def host() -> str:
    return f"{platform.node()} ({platform.machine()}, {_cpu_count()} cpu, Python {platform.python_version()})"


def _cpu_count() -> int:
    import os

    return os.cpu_count() or 0


def med(values: Sequence[float]) -> float:
    finite = [v for v in values]
    return statistics.median(finite) if finite else math.nan


def spread(values: Sequence[float], fmt: str = "{:.3f}") -> str:
    """``median (min-max)``."""
    if not values:
        return "-"
    m, lo, hi = med(values), min(values), max(values)
    return f"{fmt.format(m)} ({fmt.format(lo)}-{fmt.format(hi)})"


def fmt_time(t: float) -> str:
    if math.isinf(t):
        return "never"
    if t < 1.0:
        return f"{t * 1e3:.0f} ms"
    return f"{t:.2f} s"


@dataclass
class MethodSummary:
    method: str
    runs: list[dict[str, Any]] = field(default_factory=list)

    @property
    def ratio(self) -> float:
        return med([r["length_ratio"] for r in self.runs])

    @property
    def total(self) -> float:
        return med([r["t_total"] for r in self.runs])


def run_splinepath(scenarios: Sequence[Scenario], methods: Sequence[str], seeds: Sequence[int], *,
                   store: Path | None, jobs: int, dask: str | None) -> dict[tuple[str, str], MethodSummary]:
    """Every (scenario, method, seed) through the experiment engine; rows as the tables below read them.

    The seeds go to ``plan`` as they are (0 .. N-1, as for the peers). The
    engine warms its workers first (no numba compile in a timing), writes
    every run to an SQLite store (``--store``, resumable; default a temporary
    file) and gives back the lengths over the exact optimum it computed once
    per world.
    """
    import tempfile

    from splinepath.experiments import Grid, PlannerSpec, Store, run_grid

    grid = Grid(tuple(scenarios), tuple(PlannerSpec.splinepath(m) for m in methods), tuple(seeds),
                seed_policy="as_given")
    tasks = grid.tasks()
    with tempfile.TemporaryDirectory(prefix="splinepath-compare-") as tmp:
        with Store(store or Path(tmp) / "compare.sqlite") as db:
            run = run_grid(grid, db, jobs=jobs, dask=dask)
            stored = db.runs([t.key for t in tasks])
    if len(stored) != len(tasks):
        why = run.lost[0][1] if run.lost else "?"
        raise SystemExit(f"{len(tasks) - len(stored)} splinepath runs did not finish ({why}); run again to resume")
    out: dict[tuple[str, str], MethodSummary] = {}
    for task, r in zip(tasks, stored):
        summary = out.setdefault((task.world.name, task.planner.name), MethodSummary(task.planner.name))
        if not r.ok:
            summary.runs.append({"seed": r.seed, "status": f"error: {r.error}",
                                 "t_total": r.time_total if r.time_total is not None else math.nan,
                                 "length": math.inf, "length_ratio": math.inf, "certified": False,
                                 "deepest_cut_m": math.nan})
            continue
        row: dict[str, Any] = {"seed": r.seed, "status": r.status}
        for stage, t in r.times.items():
            row[f"t_{stage}"] = t
        row["length"] = r.length
        row["length_ratio"] = r.ratio if r.ratio is not None else math.nan
        row["certified"] = bool(r.certified)
        row["deepest_cut_m"] = r.details.get("max_penetration", math.nan)
        summary.runs.append(row)
    return out


def ompl_block(scenario: Scenario, optimum: float, targets: dict[str, float], seeds: Sequence[int],
               cap: float, resolution: float | None
               ) -> tuple[list[dict[str, Any]], dict[str, float], list[AnytimeRun]]:
    """Runs, and for each target ratio the time at which the seeds' median length reaches it."""
    hardest = min(targets.values())
    runs = [ompl_rrt_star(scenario, seed=s, target_length=hardest * optimum, time_cap=cap,
                                resolution=resolution)
            for s in seeds]
    reach = {name: med([r.time_to(q * optimum) for r in runs]) for name, q in targets.items()}
    rows = [{"seed": r.seed, "budget_s": cap, "t_total": r.wall, "length": r.final_length,
             "length_ratio": r.final_length / optimum, "certified": r.certified, "deepest_cut_m": r.deepest,
             "status": "exact" if r.path.size else "no path",
             **{f"t_reach_{name}": r.time_to(q * optimum) for name, q in targets.items()}}
            for r in runs]
    return rows, reach, runs


def pathplanning_block(scenario: Scenario, optimum: float, targets: dict[str, float],
                       seeds: Sequence[int], budgets: Sequence[int]
                       ) -> tuple[list[dict[str, Any]], dict[str, float], list[BudgetRun]]:
    rows: list[dict[str, Any]] = []
    reach = {name: math.inf for name in targets}
    last: list[BudgetRun] = []
    for budget in budgets:
        runs = [pathplanning_rrt_star(scenario, seed=s, iterations=budget) for s in seeds]
        last = runs
        rows += [{"seed": r.seed, "budget_iter": budget, "t_total": r.wall, "length": r.length,
                  "length_ratio": r.length / optimum, "certified": r.certified, "deepest_cut_m": r.deepest,
                  "status": "exact" if r.path.size else "no path"} for r in runs]
        median_ratio = med([r.length for r in runs]) / optimum
        median_wall = med([r.wall for r in runs])
        for name, q in targets.items():
            if math.isinf(reach[name]) and median_ratio <= q:
                reach[name] = median_wall
        if all(not math.isinf(v) for v in reach.values()):
            break
    return rows, reach, last


def main(argv: Sequence[str] | None = None) -> int:
    # As the CLI does: BLAS single-threaded. Its threads only add overhead to
    # the small products here, and on a busy 2-core machine they spin
    # (the certified method's L-BFGS runs ~5x slower with two).
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        return _main(argv)


def _main(argv: Sequence[str] | None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenarios", default="1,2,3,4,5,6", help="bundled scenarios, e.g. 1,3,6")
    ap.add_argument("--seeds", type=int, default=5, help="seeds 0 .. N-1 for every tool")
    ap.add_argument("--methods", default=",".join(METHODS), help="splinepath methods")
    ap.add_argument("--peers", default=",".join(PEERS), help="peers to run if installed ('' for none)")
    ap.add_argument("--ratios", default="1.01,1.02",
                    help="fixed length/optimum targets for the peers, besides each method's own")
    ap.add_argument("--ompl-cap", type=float, default=5.0, help="OMPL time cap per run, s")
    ap.add_argument("--ompl-resolution", type=float, default=None,
                    help="OMPL's motion checking step as a fraction of the extent (default: OMPL's 0.01)")
    ap.add_argument("--pathplanning-max", type=int, default=PATHPLANNING_BUDGETS[-1],
                    help="largest pathplanning iteration budget")
    ap.add_argument("--out", type=Path, default=Path("benchmarks/results"), help="folder for the CSV files")
    ap.add_argument("--jobs", type=int, default=1,
                    help="worker processes for splinepath's runs (default 1: serial, as the peers run)")
    ap.add_argument("--dask", default=None, help="run splinepath's runs on Dask: 'local' or tcp://HOST:8786")
    ap.add_argument("--store", type=Path, default=None,
                    help="SQLite store of splinepath's runs (resumed when it exists; default a temporary file)")
    args = ap.parse_args(argv)

    names = bundled_names()
    scenarios = [bundled(k) for k in args.scenarios.split(",") if k]
    methods = [m for m in args.methods.split(",") if m]
    for m in methods:
        if m not in METHODS:
            ap.error(f"unknown method {m!r}; known: {', '.join(METHODS)}")
    seeds = list(range(args.seeds))
    wanted = [p for p in args.peers.split(",") if p]
    run_peers = []
    for p in wanted:
        if p not in PEERS:
            ap.error(f"unknown peer {p!r}; known: {', '.join(PEERS)}")
        if available(p):
            run_peers.append(p)
        else:
            print(f"skipped {p}: not installed (pip install -e '.[compare]')")
    budgets = [b for b in PATHPLANNING_BUDGETS if b <= args.pathplanning_max]
    fixed = [float(q) for q in args.ratios.split(",") if q]

    stamp = _dt.datetime.now().astimezone().isoformat(timespec="seconds")
    print(f"splinepath {splinepath.__version__} | {stamp} | {host()}")
    print("peers: " + (", ".join(f"{p} {peer_version(p)}" for p in run_peers) or "none"))
    print(f"seeds {seeds[0]}..{seeds[-1]}; medians over seeds with (min-max)\n")
    # The engine warms its workers (numba kernels loaded) before any timed run.
    spline_runs = run_splinepath(scenarios, methods, seeds, store=args.store, jobs=args.jobs, dask=args.dask)

    raw: list[dict[str, Any]] = []
    summary: list[dict[str, Any]] = []
    for sc in scenarios:
        optimum, source = optimum_length(sc)
        print(f"== {sc.name}: {len(sc.obstacles)} obstacles, optimum {optimum:.4f} m ({source})")
        sums = [spline_runs[(sc.name, m)] for m in methods]
        stages = sorted({k for s in sums for r in s.runs for k in r if k.startswith("t_") and k != "t_total"})
        head = f"  {'tool':28s} {'total s':>22s} " + " ".join(f"{k[2:]:>9s}" for k in stages)
        print(head + f" {'length/optimum':>24s} certified  deepest")
        for s in sums:
            cells = " ".join(f"{fmt_time(med([r.get(k, 0.0) for r in s.runs])):>9s}" for k in stages)
            tot = [r["t_total"] for r in s.runs]
            print(f"  {'splinepath ' + s.method:28s} {spread(tot):>22s} {cells} "
                  f"{spread([r['length_ratio'] for r in s.runs], '{:.4f}'):>24s} "
                  f"{sum(r['certified'] for r in s.runs)}/{len(s.runs):<6d} "
                  f"{max(r['deepest_cut_m'] for r in s.runs) * 1e3:.2f} mm")
            for r in s.runs:
                raw.append({"scenario": sc.name, "tool": "splinepath", "method": s.method, **r})
            summary.append({"scenario": sc.name, "tool": "splinepath", "method": s.method,
                            "t_total_median": s.total, "t_total_min": min(tot), "t_total_max": max(tot),
                            "length_ratio_median": s.ratio,
                            "certified": f"{sum(r['certified'] for r in s.runs)}/{len(s.runs)}"})
        targets = {s.method: s.ratio for s in sums if math.isfinite(s.ratio)}
        targets.update({f"{q:g} x": q for q in fixed})
        for peer in run_peers:
            if peer == "ompl":
                rows, reach, runs = ompl_block(sc, optimum, targets, seeds, args.ompl_cap, args.ompl_resolution)
                final = [r.final_length / optimum for r in runs]
                cert = sum(r.certified for r in runs)
                cut = max((r.deepest for r in runs), default=math.nan)
                res = "" if args.ompl_resolution is None else f", res {args.ompl_resolution:g}"
                label = f"ompl RRT* (cap {args.ompl_cap:g} s{res})"
            else:
                rows, reach, last = pathplanning_block(sc, optimum, targets, seeds, budgets)
                final = [r.length / optimum for r in last]
                cert = sum(r.certified for r in last)
                cut = max((r.deepest for r in last), default=math.nan)
                label = f"pathplanning RRT* (<= {budgets[-1]} it)"
            print(f"  {label:28s} final {spread(final, '{:.4f}')}, polyline certified {cert}/{len(seeds)}"
                  f" (deepest point inside an obstacle {cut * 1e3:.2f} mm)")
            longest = args.ompl_cap if peer == "ompl" else max(r["t_total"] for r in rows)
            for name, q in targets.items():
                t_peer = reach[name]
                when = fmt_time(t_peer) if math.isfinite(t_peer) else "not reached"
                # splinepath's methods that reach this quality, and their time over the peer's
                better = [x for x in sums if x.ratio <= q * (1 + 1e-12)]
                cells = []
                for x in better:
                    r = x.total / t_peer if math.isfinite(t_peer) else x.total / longest
                    cells.append(f"{x.method} {'' if math.isfinite(t_peer) else '< '}{r:.3f}")
                    summary.append({"scenario": sc.name, "tool": peer, "target": name, "target_ratio": q,
                                    "t_reach_median": t_peer, "splinepath_method": x.method,
                                    "splinepath_t_total_median": x.total,
                                    "splinepath_time_over_peer": r if math.isfinite(t_peer) else f"< {r:.4g}",
                                    "peer_certified": f"{cert}/{len(seeds)}"})
                label = f"to {q:.4f} x optimum ({name})"
                print(f"    {label:34s} {when:>11s}   splinepath/{peer} time: {', '.join(cells) or '-'}")
            for r in rows:
                raw.append({"scenario": sc.name, "tool": peer, "method": "RRT*", **r})
        print()

    args.out.mkdir(parents=True, exist_ok=True)
    for name, rows in (("compare_runs.csv", raw), ("compare_summary.csv", summary)):
        keys: list[str] = []
        for r in rows:
            keys += [k for k in r if k not in keys]
        with open(args.out / name, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=["host", "date", *keys])
            w.writeheader()
            for r in rows:
                w.writerow({"host": platform.node(), "date": stamp, **r})
    kept = f" and the store of splinepath's runs {args.store}" if args.store is not None else ""
    print(f"wrote {args.out / 'compare_runs.csv'}, {args.out / 'compare_summary.csv'}{kept}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
