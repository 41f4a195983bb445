"""Issue 25 beside OMPL: our search over poses + certified curve against OMPL's BIT* on SE(2).

    python benchmarks/footprint_peers.py [--budgets 1 5] [--depot-queries 10] [--seed 0] [--step 0.01] [--plan]

Needs OMPL (``pip install "splinepath[compare]"``); run it from a venv that has it.

The worlds and queries are :mod:`footprint`'s (aisle, two routes, slot 0.62 and Nav2's depot with
``maps.random_queries``). Per query:

* **ours**: ``pose_search`` + its C2 curve + ``certify_footprint`` (``--fit``: the curve
  shortened by ``fit_footprint``, which certifies its answer; warm; the time is the search's
  plus the curve's, the fit's and the certificate's), the length of the certified curve, the
  certificate's status, and :mod:`footprint`'s shapely check of it (the footprint posed every
  millimetre of arc, its distance to the obstacles); ``--plan``: the whole ``splinepath.plan``
  for the footprint instead (the covering disc's route where it serves, the search otherwise,
  the fit, the certificate; the depot's queries on one prepared world);
* **OMPL**: :func:`~splinepath.planners.peers.ompl_se2.ompl_se2_bit_star`, BIT* on
  ``SE2StateSpace`` asking our checker (``polygons_valid``) at states and along motions posed
  ``--step`` of footprint motion apart, for each time cap in ``--budgets`` (then OMPL's path
  simplifier with ``--simplify``); the length of its
  path (translation), its wall time, and an **independent** check of its swept area
  (:func:`splinepath.verify.check.check_footprint_poses`: shapely hulls between poses 1 mm of
  footprint motion apart on its SE(2) linear interpolation). OMPL's path is holonomic (the robot
  slides sideways, turns while driving) and not certified. Where the world leaves an end's
  heading free, OMPL is given the heading of our curve there (an SE(2) goal has one); where we
  found none, the straight line's.

OMPL's seed is set once for the process (by the warm-up run, from ``--seed``); a time-capped run
repeats only as far as the machine's speed does.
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

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent / "tests"))

import splinepath as sp  # noqa: E402
from footprint import DEPOT_FP, RECT, independent  # noqa: E402
from splinepath.methods.certified.footprint_fit import fit_footprint  # noqa: E402
from splinepath.planners.peers.ompl_se2 import ompl_se2_bit_star  # noqa: E402
from splinepath.planners.se2.hybrid_astar import pose_search  # noqa: E402
from splinepath.verify.check import check_footprint_poses  # noqa: E402
from splinepath.verify.footprint import certify_footprint, curve_heading  # noqa: E402
from splinepath.motion.footprint import Footprint  # noqa: E402
from splinepath.world.collision import CollisionChecker, prepare  # noqa: E402
from test_pose_search import aisle, slot, two_routes  # noqa: E402


def run(sc: sp.Scenario, fp_pts: list[list[float]], checker: CollisionChecker, search: dict[str, float],
        fit: bool = False, plan_world: object = False, **yaws: float) -> dict[str, object]:
    """Ours: the search over poses, its curve (``fit``: shortened by ``fit_footprint``), the
    certificate, and the shapely check of the curve; with ``plan_world`` (a PreparedWorld, or None
    for a world of its own) the whole ``splinepath.plan`` instead (its route, fit and certificate)."""
    fp = Footprint(fp_pts)
    t0 = time.perf_counter()
    if plan_world is not False:
        try:
            res = sp.plan(sc, footprint=fp_pts, seed=0, world=plan_world, **yaws)  # type: ignore[arg-type]
        except sp.NoPathFound as exc:
            return {"status": type(exc).__name__, "search_s": time.perf_counter() - t0}
        return {"status": "found", "search_s": time.perf_counter() - t0, "cert_s": 0.0,
                "length": float(res.metrics.length), "certified": res.certificate.status.value,
                "independent": independent(sc, res.spline, fp), "curve": res.spline}
    found = pose_search(checker, fp, sc.start, sc.goal, **search, **yaws)
    row: dict[str, object] = {"status": found.status.value, "search_s": time.perf_counter() - t0}
    if found.found:
        t0 = time.perf_counter()
        curve = found.curve()
        if fit:
            fitted = fit_footprint(curve, checker, fp, **yaws)
            curve, status = fitted.curve, fitted.certificate.status.value
        else:
            status = certify_footprint(curve, checker, fp, **yaws).status.value
        row.update(cert_s=time.perf_counter() - t0, length=float(curve.length()), certified=status,
                   independent=independent(sc, curve, fp), curve=curve)
    return row


def end_yaws(sc: sp.Scenario, row: dict[str, object], yaws: dict[str, float]) -> tuple[float, float]:
    """The end headings OMPL is given: the world's, else our curve's, else the straight line's."""
    line = math.atan2(sc.goal[1] - sc.start[1], sc.goal[0] - sc.start[0])
    curve = row.get("curve")
    ours = (line, line)
    if curve is not None:
        t = np.asarray(curve.breakpoints)
        h = curve_heading(curve, [t[0], t[-1]])
        ours = (float(h[0]), float(h[1]))
    return yaws.get("start_yaw", ours[0]), yaws.get("goal_yaw", ours[1])


def ompl_row(sc: sp.Scenario, fp_pts: list[list[float]], checker: CollisionChecker, yaw0: float, yaw1: float,
             budget: float, step: float, seed: int, simplify: bool = False) -> dict[str, object]:
    t0 = time.perf_counter()
    res = ompl_se2_bit_star(checker, fp_pts, sc.start, sc.goal, start_yaw=yaw0, goal_yaw=yaw1, budget=budget,
                            step=step, rng=seed, simplify=simplify)
    row: dict[str, object] = {"status": res.status.value, "time_s": time.perf_counter() - t0,
                              "length": res.length, "turn": res.turn, "states": res.info.get("states")}
    if res.found:
        chk = check_footprint_poses(sc.to_dict(), res.poses, fp_pts, shape="disc", step=1e-3)
        row.update(free=chk.ok, clearance=chk.min_clearance)
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--budgets", type=float, nargs="+", default=[1.0, 5.0], help="OMPL's time caps, seconds")
    ap.add_argument("--depot-queries", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--step", type=float, default=0.01, help="OMPL's motion check: footprint motion between states, m")
    ap.add_argument("--simplify", action="store_true", help="OMPL's path simplifier after BIT* (its time counted)")
    ap.add_argument("--fit", action="store_true", help="ours: the search's curve shortened by fit_footprint")
    ap.add_argument("--plan", action="store_true", help="ours: the whole splinepath.plan (route, fit, certificate)")
    ap.add_argument("--weight", type=float, default=None, help="pose_search's heuristic weight (default its own)")
    ap.add_argument("--slack", type=float, default=None, help="pose_search's slack (default its own)")
    args = ap.parse_args()
    from maps import random_queries
    from splinepath.world.maps import load_map, scenario_from_map

    search = {k: v for k, v in (("weight", args.weight), ("slack", args.slack)) if v is not None}
    cases: list[tuple[str, sp.Scenario, list[list[float]], dict[str, float]]] = []
    cases.append(("aisle", aisle()[0], RECT, {"start_yaw": 0.0}))
    cases.append(("two routes", two_routes(), RECT, {}))
    cases.append(("slot 0.62", slot(0.62), RECT, {"start_yaw": 0.0, "goal_yaw": math.pi}))
    m = load_map(HERE.parent / "tests/data/maps/nav2-depot/depot.yaml")
    queries = random_queries(m, Footprint(DEPOT_FP).inscribed_radius + 0.01, args.depot_queries, args.seed)
    base = scenario_from_map(m, queries[0][0], queries[0][1])
    world = prepare(base)
    for k, (s, g) in enumerate(queries):
        cases.append((f"depot {k + 1}", dataclasses.replace(base, start=s, goal=g), DEPOT_FP, {}))
    warm = slot(0.62)  # every kernel compiled, OMPL loaded and seeded
    run(warm, RECT, CollisionChecker(warm), search, args.fit, None if args.plan else False, start_yaw=0.0)
    ompl_row(warm, RECT, CollisionChecker(warm), 0.0, math.pi, 0.2, args.step, args.seed)
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; OMPL motion step "
          f"{args.step:g} m{', simplified' if args.simplify else ''}; OMPL's independent check at 1 mm; pose_search {search or 'defaults'}{', fit_footprint' if args.fit else ''}{'; ours: plan' if args.plan else ''}")
    head = "| world | ours: length, m | ours: time, s | ours: certificate | ours: shapely clearance, m |"
    rule = "|---|---|---|---|---|"
    for b in args.budgets:
        head += f" OMPL {b:g} s: length, m | time, s | swept area (shapely), clearance m |"
        rule += "---|---|---|"
    print("\n" + head + "\n" + rule)
    rows = []
    for name, sc, fp_pts, yaws in cases:
        checker = world.checker(0.0) if name.startswith("depot") else CollisionChecker(sc)
        ours = run(sc, fp_pts, checker, search, args.fit,
                   (world if name.startswith("depot") else None) if args.plan else False, **yaws)
        yaw0, yaw1 = end_yaws(sc, ours, yaws)
        peers = [ompl_row(sc, fp_pts, checker, yaw0, yaw1, b, args.step, args.seed, args.simplify)
                 for b in args.budgets]
        rows.append((ours, peers))
        t_ours = float(ours["search_s"]) + float(ours.get("cert_s", 0.0))
        line = (f"| {name} | {float(ours.get('length', math.nan)):.3f} | {t_ours:.3f} | "
                f"{ours.get('certified', ours['status'])} | {float(ours.get('independent', math.nan)):.4f} |")
        for p in peers:
            if p["status"] == "found":
                verdict = "free" if p["free"] else "**collides**"
                line += (f" {float(p['length']):.3f} | {float(p['time_s']):.2f} | "
                         f"{verdict}, {float(p['clearance']):.4f} |")
            else:
                line += f" {p['status']} | {float(p['time_s']):.2f} | - |"
        print(line, flush=True)
    print()
    both = [(o, p) for o, p in rows if o["status"] == "found"]
    for j, b in enumerate(args.budgets):
        pairs = [(o, p[j]) for o, p in both if p[j]["status"] == "found"]
        if not pairs:
            print(f"OMPL {b:g} s: found none of ours' {len(both)}")
            continue
        ratio = [float(o["length"]) / float(p["length"]) for o, p in pairs]
        speed = [float(p["time_s"]) / (float(o["search_s"]) + float(o["cert_s"])) for o, p in pairs]
        print(f"OMPL {b:g} s: found {len(pairs)}/{len(both)}; ours / OMPL length median {statistics.median(ratio):.3f} "
              f"(max {max(ratio):.3f}, ours shorter or equal in {sum(r <= 1.0 for r in ratio)}); OMPL time / ours "
              f"median {statistics.median(speed):.1f}x; OMPL's swept area free in "
              f"{sum(bool(p['free']) for _, p in pairs)}/{len(pairs)}")
    print(f"ours certified {sum(o.get('certified') == 'certified' for o, _ in both)}/{len(both)}")


if __name__ == "__main__":
    main()
