"""Issue 25's worlds for a polygon footprint: the search over poses, its C2 curve, the swept-area certificate.

    python benchmarks/footprint.py [--depot-queries 10] [--seed 0] [--figure docs/footprint_worlds.png] [--fit]

Worlds (built here from the issue's descriptions; the test suite's `tests/test_pose_search.py`
builds the same):

* **aisle**: a 0.6 m aisle, 2 m straight, a 60 degree bend on a 3 m radius, 2.5 m straight; a
  0.5 x 0.9 m robot (its covering disc, 1.03 m across, cannot pass);
* **two routes**: a short route of 0.6 m corridors with two right angles, a long one along a
  straight 1.4 m corridor; the inscribed disc's shortest path takes the short one;
* **slot 0.62 / 0.45**: a wall with a slot, the robot turning in place at both ends;
* **depot**: Nav2's depot map (`tests/data/maps/nav2-depot`), a 0.6 x 0.9 m robot, random
  queries between free points the robot fits at (``maps.random_queries`` for the inscribed disc).

Per query: the search's status, time and expanded poses; the curve's length against the
inscribed disc's exact shortest path (a lower bound) and, where it passes, the covering disc's
(what a disc planner would return); the swept-area certificate's status, time and proven
clearance; and an independent check of the certified curve (shapely: the footprint posed every
millimetre of arc along the curve, its distance to the obstacles). All times warm (every kernel
compiled by a first run).

``--fit``: the search's curve is the seed of ``methods.certified.footprint_fit.fit_footprint``,
and the table shows both (the seed's length and certificate time, the fit's length, outcome,
time and independent check); the figure draws the fitted curve.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import shapely

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))

import splinepath as sp  # noqa: E402
from splinepath.planners.base import PlannerStatus  # noqa: E402
from splinepath.planners.exact.visibility import tangent_search  # noqa: E402
from splinepath.methods.certified.footprint_fit import fit_footprint  # noqa: E402
from splinepath.planners.se2.hybrid_astar import pose_search  # noqa: E402
from splinepath.verify.footprint import certify_footprint, curve_heading  # noqa: E402
from splinepath.world.collision import CollisionChecker, prepare  # noqa: E402
from splinepath.motion.footprint import Footprint  # noqa: E402
from test_pose_search import aisle, slot, two_routes  # noqa: E402

RECT = [[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]
DEPOT_FP = [[0.45, 0.3], [-0.45, 0.3], [-0.45, -0.3], [0.45, -0.3]]


def independent(sc: sp.Scenario, curve: sp.PathSpline, fp: Footprint, step: float = 1e-3) -> float:
    """Shapely's distance from the footprint, posed every ``step`` of parameter along the curve,
    to the obstacles and the domain's outside."""
    parts = []
    for o in sc.obstacles:
        parts.append(o._shapely if isinstance(o, sp.Polygon) else shapely.box(*o.bounds))  # type: ignore[attr-defined]
    walls = shapely.union_all(parts + [shapely.box(-1e4, -1e4, 1e4, 1e4).difference(shapely.box(*sc.domain))])
    t = np.linspace(curve.breakpoints[0], curve.breakpoints[-1], int(curve.breakpoints[-1] / step) + 2)
    xy, yaw = curve(t), curve_heading(curve, t)
    shapely.prepare(walls)
    return float(shapely.distance(shapely.polygons(fp.posed(xy[:, 0], xy[:, 1], yaw)), walls).min())


def run(name: str, sc: sp.Scenario, fp_pts: list[list[float]], checker: CollisionChecker, fit: bool = False,
        **yaws: float) -> dict[str, object]:
    fp = Footprint(fp_pts)
    t0 = time.perf_counter()
    found = pose_search(checker, fp, sc.start, sc.goal, **yaws)
    t_search = time.perf_counter() - t0
    row: dict[str, object] = {"world": name, "status": found.status.value, "search_s": t_search,
                              "expansions": found.expansions, "inscribed": found.inscribed_length}
    cover = tangent_search(checker.with_clearance(fp.radius), sc.start, sc.goal) if checker.points_valid(
        np.asarray([sc.start, sc.goal]), ).all() else None
    row["covering"] = cover.length if cover is not None and cover.status is PlannerStatus.FOUND else math.nan
    if not found.found:
        row["reason"] = found.reason
        return row
    t0 = time.perf_counter()
    curve = found.curve()
    cert = certify_footprint(curve, checker, fp, **yaws)
    row.update(cert_s=time.perf_counter() - t0, length=float(curve.length()), certified=cert.status.value,
               proven=cert.min_clearance_lower, independent=independent(sc, curve, fp), curve=curve)
    if fit:
        t0 = time.perf_counter()
        done = fit_footprint(curve, checker, fp, **yaws)
        row.update(fit_s=time.perf_counter() - t0, fit_length=done.length, fit_outcome=done.outcome.value,
                   fit_certified=done.certificate.status.value, fit_proven=done.certificate.min_clearance_lower,
                   fit_nfev=done.nfev, fit_opt_s=done.fit_s, fit_cert_s=done.certify_s,
                   fit_independent=independent(sc, done.curve, fp), seed_curve=curve, curve=done.curve,
                   seed_certified=cert.status.value)
        row["certified"] = done.certificate.status.value
        row["proven"] = done.certificate.min_clearance_lower
        row["seed_length"], row["length"] = row["length"], done.length
    return row


def draw(path: Path, cases: list, rows: list[dict[str, object]]) -> None:
    """The aisle, two routes, slot 0.62 and the longest depot query found: footprint every 0.5 m, swept area."""
    from splinepath.io.footprint_plots import plot_footprint_motion
    from splinepath.io.plotting import new_figure, save_figure
    from splinepath.verify.footprint import motion_poses

    depot = max((k for k, r in enumerate(rows) if str(r["world"]).startswith("depot") and r["status"] == "found"),
                key=lambda k: float(rows[k]["length"]), default=None)
    picks = [k for k, r in enumerate(rows) if r["world"] in ("aisle", "two routes", "slot 0.62")] + (
        [depot] if depot is not None else [])
    fig, axes = new_figure(2, 2, panel_size=5.0)
    for ax, k in zip(axes, picks):
        name, sc, fp_pts, yaws = cases[k]
        r = rows[k]
        poses = motion_poses(r["curve"], step=0.01, **yaws)
        plot_footprint_motion(sc, fp_pts, poses, ax, every=0.5 if not name.startswith("depot") else 1.5,
                              title=f"{name}: {float(r['length']):.3f} m, {r['certified']} "
                                    f"(>= {float(r['proven']):.3f} m)", label="certified curve")
        if name.startswith("depot"):
            xy = poses[:, :2]
            lo, hi = xy.min(axis=0) - 1.5, xy.max(axis=0) + 1.5
            ax.set_xlim(lo[0], hi[0])
            ax.set_ylim(lo[1], hi[1])
    axes[0].legend(loc="upper left", fontsize=7)
    save_figure(fig, path)
    print(f"wrote {path}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depot-queries", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--figure", type=Path, default=None, help="draw the aisle, two routes, slot 0.62 and a depot query")
    ap.add_argument("--fit", action="store_true", help="fit the search's curve (fit_footprint) and show seed vs fitted")
    args = ap.parse_args()
    from maps import random_queries
    from splinepath.world.maps import load_map, scenario_from_map

    cases: list[tuple[str, sp.Scenario, list[list[float]], dict[str, float]]] = []
    a_sc, centreline = aisle()
    cases.append(("aisle", a_sc, RECT, {"start_yaw": 0.0}))
    cases.append(("two routes", two_routes(), RECT, {}))
    cases.append(("slot 0.62", slot(0.62), RECT, {"start_yaw": 0.0, "goal_yaw": math.pi}))
    cases.append(("slot 0.45", slot(0.45), RECT, {"start_yaw": 0.0, "goal_yaw": math.pi}))
    m = load_map(HERE.parent / "tests/data/maps/nav2-depot/depot.yaml")
    fp = Footprint(DEPOT_FP)
    queries = random_queries(m, fp.inscribed_radius + 0.01, args.depot_queries, args.seed)
    base = scenario_from_map(m, queries[0][0], queries[0][1])
    world = prepare(base)
    for k, (s, g) in enumerate(queries):
        cases.append((f"depot {k + 1}", dataclasses.replace(base, start=s, goal=g), DEPOT_FP, {}))
    # warm: every kernel compiled
    run("warm", slot(0.62), RECT, CollisionChecker(slot(0.62)), fit=args.fit, start_yaw=0.0)
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; "
          f"aisle centreline {centreline:.3f} m")
    if args.fit:
        print("\n| world | search, s | seed, m | seed certificate | seed certificate, s | fitted, m | inscribed disc, m | "
              "seed over | fitted over | outcome | certificate | proven clearance, m | independent, m | nfev | "
              "optimize, s | certify, s | fit, s |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    else:
        print("\n| world | search | expanded | search, s | curve length, m | inscribed disc, m | covering disc, m | "
              "certificate | proven clearance, m | independent, m | certificate, s |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    for name, sc, fp_pts, yaws in cases:
        checker = world.checker(0.0) if name.startswith("depot") else CollisionChecker(sc)
        row = run(name, sc, fp_pts, checker, fit=args.fit, **yaws)
        rows.append(row)

        def f(key: str, fmt: str) -> str:
            v = row.get(key)
            return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, fmt)

        if args.fit:
            lb = float(row["inscribed"]) if row["status"] == "found" else math.nan

            def over(key: str) -> str:
                v = row.get(key)
                return "-" if v is None or not math.isfinite(lb) else f"{100.0 * (float(v) / lb - 1.0):.2f} %"

            print(f"| {name} | {f('search_s', '.3f')} | {f('seed_length', '.3f')} | {row.get('seed_certified', '-')} | "
                  f"{f('cert_s', '.3f')} | {f('fit_length', '.3f')} | {f('inscribed', '.3f')} | {over('seed_length')} | "
                  f"{over('fit_length')} | {row.get('fit_outcome', '-')} | {row.get('fit_certified', '-')} | "
                  f"{f('fit_proven', '.4f')} | {f('fit_independent', '.4f')} | {row.get('fit_nfev', '-')} | "
                  f"{f('fit_opt_s', '.3f')} | {f('fit_cert_s', '.3f')} | {f('fit_s', '.3f')} |")
            continue
        print(f"| {name} | {row['status']} | {row['expansions']} | {f('search_s', '.3f')} | {f('length', '.3f')} | "
              f"{f('inscribed', '.3f')} | {f('covering', '.3f')} | {row.get('certified', '-')} | {f('proven', '.4f')} | "
              f"{f('independent', '.4f')} | {f('cert_s', '.3f')} |")
    if args.figure is not None:
        draw(args.figure, cases, rows)
    done = [r for r in rows if r["status"] == "found"]
    if done:
        print(f"\nsearch median {statistics.median(float(r['search_s']) for r in done):.3f} s, certificate median "
              f"{statistics.median(float(r['cert_s']) for r in done):.3f} s; certified {sum(r['certified'] == 'certified' for r in done)}"
              f"/{len(done)}; independent check below 0 in {sum(float(r['independent']) <= 0 for r in done)}")
        if args.fit:
            print(f"fit median {statistics.median(float(r['fit_s']) for r in done):.3f} s (max "
                  f"{max(float(r['fit_s']) for r in done):.3f} s); fitted certified "
                  f"{sum(r['fit_certified'] == 'certified' for r in done)}/{len(done)}, fitted curve below 0 by the "
                  f"independent check in {sum(float(r['fit_independent']) <= 0 for r in done)}; aisle fitted "
                  f"{float(rows[0].get('length', math.nan)):.3f} m (centreline {centreline:.3f} m)")


if __name__ == "__main__":
    main()
