"""Issue 14's comparison: every registered planner x 32 worlds x seeds, raw and smoothed, into a store.

    python benchmarks/comparison.py --seeds 10 --store benchmarks/results/comparison.sqlite
    python benchmarks/comparison.py --seeds 10 --store ... --dask local            # a Dask LocalCluster
    python benchmarks/comparison.py --seeds 10 --store ... --dask tcp://HOST:8786  # spread on a cluster
    python benchmarks/comparison.py --store ... --report-only                      # the tables, nothing run
    python benchmarks/comparison.py --seeds 1 --ompl-discrete      # OMPL with its own motion check, statuses

Worlds (clearance 0): the six bundled scenarios; ``--per-family`` (4) seeded
worlds of each generated family (``balls_and_walls``, ``narrow_tunnels``,
``branching_corridors``, ``forest`` with 120 obstacles, ``maze`` of 6 x 6
cells, ``office``: :data:`splinepath.experiments.comparison.FAMILIES`); and
``--maps`` (2) depot maps: the synthetic depot of ``make_maps.py`` (30 m x
15 m) read at 0.25 m cells (5 x 5 of its 5 cm cells pooled: a cell is an
obstacle when any of its 25 is occupied or unknown), each with its own start
and goal (the start in the left hall, x < -6 m, the
goal among the shelves, x > 2 m: through a door; 0.5 m or more from any
obstacle, connected).

Planners: every one of ``splinepath.planners.PLANNERS`` that runs here; one
whose optional extra is missing (OMPL: ``pip install -e '.[compare]'``; GCS:
drake) is left out and the output says why. Budgets: see
``splinepath.experiments.comparison.comparison_budget``, from the planners' records (printed).

The store is resumed: a second call runs only the missing rows (so a run
with ``--seeds 3`` then ``--seeds 10`` adds seeds 3..9). The summary
(Markdown, per family x planner and per planner) goes to stdout and to
``comparison.md`` beside the store.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy import ndimage

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from make_maps import FREE, depot  # noqa: E402

import splinepath  # noqa: E402
from splinepath.experiments import Store, StoredRun, run_grid  # noqa: E402
from splinepath.experiments.comparison import (  # noqa: E402
    FAMILIES,
    PAPER_FAMILY,
    available_planners,
    budget_note,
    comparison_grid,
    comparison_markdown,
    comparison_worlds,
    status_markdown,
    summarize_comparison,
    versions_line,
)
from splinepath.experiments.progress import progress_bar  # noqa: E402
from splinepath.world.maps import OccupancyMap, scenario_from_map  # noqa: E402
from splinepath.world.scenario import Scenario  # noqa: E402

#: pooled cell of the depot maps, metres (5 x 5 of make_maps' 5 cm cells)
MAP_CELL = 0.25
#: how far start and goal keep from any obstacle cell, metres
MAP_ROOM = 0.5


def depot_map() -> OccupancyMap:
    """make_maps' depot (seed 0) at :data:`MAP_CELL`: any occupied or unknown 5 cm cell makes a pooled one occupied."""
    img = depot(np.random.default_rng(0))
    blocked = img != FREE
    k = int(round(MAP_CELL / 0.05))
    h, w = blocked.shape
    pooled = blocked[: h - h % k, : w - w % k].reshape(h // k, k, w // k, k).any(axis=(1, 3))
    occ = pooled[::-1].copy()  # row 0 is the map's bottom
    return OccupancyMap(occ, np.zeros_like(occ), MAP_CELL, (-15.0, -7.5), source="make_maps depot (seed 0), pooled")


def depot_worlds(count: int) -> list[Scenario]:
    """``count`` depot worlds ``depot-<i>``: start and goal drawn with seed i, the start in the left hall
    (x < -6 m), the goal among the shelves (x > 2 m), so the path goes through a door of the inner wall."""
    m = depot_map()
    room = ndimage.distance_transform_edt(~m.occupied) * m.resolution > MAP_ROOM + 0.5 * m.resolution
    labels, _ = ndimage.label(~m.occupied)
    big = int(np.argmax(np.bincount(labels.ravel())[1:])) + 1
    rows, cols = np.nonzero((labels == big) & room)
    xy = np.column_stack([m.origin[0] + (cols + 0.5) * m.resolution, m.origin[1] + (rows + 0.5) * m.resolution])
    out = []
    for i in range(count):
        rng = np.random.default_rng(i)
        a = xy[xy[:, 0] < -6.0][rng.integers(int((xy[:, 0] < -6.0).sum()))]
        b = xy[xy[:, 0] > 2.0][rng.integers(int((xy[:, 0] > 2.0).sum()))]
        sc = scenario_from_map(m, tuple(a), tuple(b), name=f"depot-{i}")
        out.append(replace(sc, description=f"{m.source}, ends drawn with seed {i}"))
    return out


def checks(runs: Sequence[StoredRun]) -> list[str]:
    """What the rows say about honesty and the fit, in sentences."""
    dishonest = [r for r in runs if not r.details.get("raw_status_honest", True)]
    fitted = [r for r in runs if r.details.get("smoothed_status") not in (None, "no_seed")]
    reran_empty = [r for r in runs if r.details.get("raw_certified") and r.details.get("smoothed_status") == "no_seed"]
    same = [r for r in fitted if r.details.get("smoothed_same_seed")]
    core = sum(r.time_total or 0.0 for r in runs)
    return [
        f"Checks: {len(dishonest)} of {len(runs)} raw statuses disagree with the exact re-check "
        "(FOUND without a certified polyline, or the reverse).",
        f"{len(fitted)} runs reached the fit; {sum(bool(r.certified) for r in fitted)} of them certified, "
        f"{sum(not r.certified for r in fitted)} not ({', '.join(sorted({str(r.details['smoothed_status']) for r in fitted if not r.certified})) or 'none'}); "
        f"{len(same)} fitted exactly the raw polyline (same seed), {len(fitted) - len(same)} a new run of the planner "
        "(OMPL: process-wide random stream).",
        f"{len(reran_empty)} runs had a certified raw polyline but plan()'s own run of the planner found none "
        "(OMPL's second run in its time cap).",
        f"Time in the runs (planner + plan(), summed over rows): {core:.0f} s.",
    ]


def ompl_discrete(worlds: Sequence[Scenario], planners: Sequence[str], seeds: int) -> str:
    """OMPL's planners raw with OMPL's own discrete motion check (``motions="discrete"``, its default
    resolution): status counts and how many "diverged" paths are shorter than the exact optimum."""
    from splinepath import CollisionChecker, shortest_path
    from splinepath.experiments.comparison import budget_of
    from splinepath.planners import get_planner

    lines = ["| planner | runs | found | diverged | budget_exhausted | diverged shorter than the optimum |",
             "|---|---|---|---|---|---|"]
    optima = {w.name: shortest_path(w).length for w in worlds}
    for name in (p for p in planners if p.startswith("ompl_")):
        counts = {"found": 0, "diverged": 0, "budget_exhausted": 0}
        shorter = 0
        for w in worlds:
            checker = CollisionChecker(w)
            for seed in range(seeds):
                res = get_planner(name)(checker, w.start, w.goal, rng=seed, budget=budget_of(name), motions="discrete")
                counts[res.status.value] = counts.get(res.status.value, 0) + 1
                shorter += res.status.value == "diverged" and res.length < optima[w.name]
        n = len(worlds) * seeds
        lines.append(f"| {name} | {n} | {counts['found']} | {counts['diverged']} | {counts['budget_exhausted']} | {shorter} |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seeds", type=int, default=10, help="seeds 0 .. N-1 for every (world, planner)")
    ap.add_argument("--per-family", type=int, default=4, help="worlds of each generated family")
    ap.add_argument("--maps", type=int, default=2, help="depot worlds")
    ap.add_argument("--planners", default=None, help="comma-separated (default: every registered one that runs)")
    ap.add_argument("--store", type=Path, default=Path("benchmarks/results/comparison.sqlite"))
    ap.add_argument("--jobs", type=int, default=None, help="worker processes (default: all cores)")
    ap.add_argument("--dask", default=None, help="'local' or a scheduler address tcp://HOST:8786")
    ap.add_argument("--report-only", action="store_true", help="summarize the store's rows of this grid, run nothing")
    ap.add_argument("--no-progress", action="store_true")
    ap.add_argument("--ompl-discrete", action="store_true",
                    help="only: OMPL's planners raw with OMPL's own discrete motion check, status counts (no store)")
    args = ap.parse_args(argv)

    names = None if args.planners is None else [p for p in args.planners.split(",") if p]
    planners, skipped = available_planners(names)
    for name, why in skipped.items():
        print(f"skipped {name}: {why}")
    worlds = comparison_worlds(args.per_family, depot_worlds(args.maps))
    if args.ompl_discrete:
        print(ompl_discrete(worlds, planners, args.seeds))
        return 0
    grid = comparison_grid(worlds, planners, range(args.seeds))
    print(f"grid: {len(worlds)} worlds x {len(planners)} planners x {args.seeds} seeds = {len(grid)} runs")
    for p in planners:
        print(f"  {p}: {budget_note(p)}")
    load0 = os.getloadavg()
    t0 = time.perf_counter()
    with Store(args.store) as db:
        if not args.report_only:
            todo = len(grid) - len(db.finished_keys() & {t.key for t in grid.tasks()})
            with progress_bar(todo, enabled=not args.no_progress, label="comparison") as tick:
                run = run_grid(grid, db, jobs=args.jobs, dask=args.dask, callback=tick)
            wall = time.perf_counter() - t0
            print(f"ran {run.ran}, resumed {run.skipped}, lost {len(run.lost)} on {run.where} in {wall:.0f} s; "
                  f"load average (1, 5, 15 min) before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, "
                  f"after {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
        runs = db.runs([t.key for t in grid.tasks()])
    fams = [PAPER_FAMILY, *FAMILIES, "depot"]
    per_planner = summarize_comparison(runs, by_family=False, planners=planners)
    text = "\n".join([
        f"# Issue 14's comparison: {len(runs)} of {len(grid)} runs",
        "",
        f"splinepath {splinepath.__version__}, {platform.node()} ({os.cpu_count()} cpu, Python "
        f"{platform.python_version()}); peers in the rows: {versions_line(runs)}.",
        "",
        "Per planner, every world:",
        "",
        comparison_markdown(per_planner, family_column=False),
        "",
        "Statuses (raw) per planner:",
        "",
        status_markdown(per_planner),
        "",
        "Per family and planner:",
        "",
        comparison_markdown(summarize_comparison(runs, families=fams, planners=planners)),
        "",
        *checks(runs),
        "",
        "Budgets: " + "; ".join(f"{p} {budget_note(p)}" for p in planners) + ".",
        *([f"Left out: {'; '.join(f'{k} ({v})' for k, v in skipped.items())}."] if skipped else []),
        "",
    ])
    print(text)
    out = args.store.with_name("comparison.md")
    out.write_text(text)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
