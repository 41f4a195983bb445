"""Issue 25's targets through `plan`: a robot with a polygon footprint, the whole plan timed.

    python benchmarks/footprint_plan.py [--depot-queries 12] [--seed 0] [--repeat 3]

The same worlds as `benchmarks/footprint.py` (the aisle, two routes, the slots, Nav2's depot with a
0.6 x 0.9 m robot), and the room of `tests/test_turns_mid_path.py` (a corner only a turn in place
takes: by default "no path at resolution", with `turn_in_place="anywhere"` two drives), planned by `splinepath.plan(scenario, footprint=..., start_yaw=..., goal_yaw=...)`:
the route (`covering_disc` or `pose_search`), the curve's length against the inscribed disc's
exact length (a lower bound) and the covering disc's, the swept-area certificate, the whole plan's
wall time (warm: the median of `--repeat` runs after a first, every kernel compiled; the depot on
one prepared world, as a robot's planner asks it), and an independent check of every certified
plan (`splinepath.verify.check.check_result` on its JSON: shapely's swept hulls).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

import splinepath as sp  # noqa: E402
from splinepath.errors import NoPathFound  # noqa: E402
from splinepath.io.files import result_to_dict  # noqa: E402
from splinepath.verify.check import check_files  # noqa: E402
from tests.test_pose_search import aisle, slot, two_routes  # noqa: E402
from tests.test_turns_mid_path import room  # noqa: E402

RECT = [[0.45, 0.25], [-0.45, 0.25], [-0.45, -0.25], [0.45, -0.25]]
DEPOT_FP = [[0.45, 0.3], [-0.45, 0.3], [-0.45, -0.3], [0.45, -0.3]]


def one(name: str, sc: sp.Scenario, fp: list[list[float]], yaws: dict[str, Any], repeat: int,
        world: sp.PreparedWorld | None, source: Path, tmp: Path) -> dict[str, object]:
    row: dict[str, object] = {"world": name}
    times = []
    res = None
    for k in range(repeat + 1):
        t0 = time.perf_counter()
        try:
            res = sp.plan(sc, footprint=fp, seed=0, world=world, **yaws)
        except NoPathFound as exc:  # NoPathExists too
            row.update(status=f"exit {exc.__class__.__name__}", reason=str(exc))
            times.append(time.perf_counter() - t0)
            res = None
            continue
        if k:
            times.append(time.perf_counter() - t0)
    row["wall_s"] = statistics.median(times) if times else math.nan
    if res is None:
        return row
    foot = res.footprint
    assert foot is not None
    out = tmp / "result.json"
    out.write_text(json.dumps(result_to_dict(res)))
    ends = {"start": list(sc.start), "goal": list(sc.goal)} if world is not None else {}
    report = check_files(source, out, **ends)
    if res.curvature is not None:
        row["curvature"] = f"{res.curvature.status.value} ({res.curvature.max_curvature * res.curvature.min_turn_radius:.3f} x 1/R)"
    row.update(status=res.status.value, route=foot.route, length=res.metrics.length, inscribed=foot.inscribed_length,
               covering=foot.covering_length, proven=foot.certificate.min_clearance_lower,
               independent=report.footprint.min_clearance if report.footprint is not None else math.nan,
               check="ok" if report.ok else "FAIL", expansions=foot.search.get("expansions", "-"))
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depot-queries", type=int, default=12)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--min-turn-radius", type=float, default=0.0,
                    help="every plan with this turn radius (m; 0: none), its curvature certified")
    args = ap.parse_args()
    from maps import random_queries
    from splinepath.world.maps import load_map, scenario_from_map

    cases: list[tuple[str, sp.Scenario, list[list[float]], dict[str, Any], sp.PreparedWorld | None]] = []
    a_sc, centreline = aisle()
    cases.append(("aisle", a_sc, RECT, {"start_yaw": 0.0}, None))
    cases.append(("two routes", two_routes(), RECT, {}, None))
    cases.append(("slot 0.62", slot(0.62), RECT, {"start_yaw": 0.0, "goal_yaw": math.pi}, None))
    cases.append(("slot 0.45", slot(0.45), RECT, {"start_yaw": 0.0, "goal_yaw": math.pi}, None))
    room_yaws: dict[str, Any] = {"start_yaw": math.pi / 2, "goal_yaw": 0.0}
    cases.append(("room, turns at the ends", room(), RECT, room_yaws, None))
    cases.append(("room, turns anywhere", room(), RECT, {**room_yaws, "turn_in_place": "anywhere"}, None))
    depot_yaml = HERE.parent / "tests/data/maps/nav2-depot/depot.yaml"
    m = load_map(depot_yaml)
    queries = random_queries(m, sp.Footprint(DEPOT_FP).inscribed_radius + 0.01, args.depot_queries, args.seed)
    if queries:
        base = scenario_from_map(m, queries[0][0], queries[0][1])
        world = sp.prepare(base)
        for k, (s, g) in enumerate(queries):
            cases.append((f"depot {k + 1}", dataclasses.replace(base, start=s, goal=g), DEPOT_FP, {}, world))
    sp.plan(slot(0.7), footprint=RECT, seed=0, start_yaw=0.0)  # every kernel compiled
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; aisle centreline "
          f"{centreline:.3f} m; warm medians of {args.repeat}")
    print("\n| world | status | route | expanded | plan, s | length, m | inscribed disc, m | covering disc, m | "
          "proven clearance, m | independent check |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    rows = []
    tmp = Path(tempfile.mkdtemp(prefix="footprint_plan_"))
    for name, sc, fp, yaws, w in cases:
        source = depot_yaml
        if w is None:
            source = tmp / "scenario.json"
            source.write_text(json.dumps(sc.to_dict()))
        turn = {"min_turn_radius": args.min_turn_radius} if args.min_turn_radius else {}
        row = one(name, sc, fp, {**yaws, **turn}, args.repeat, w, source, tmp)
        rows.append(row)

        def f(key: str, fmt: str) -> str:
            v = row.get(key)
            return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, fmt)

        print(f"| {name} | {row['status']}{' ' + str(row['curvature']) if 'curvature' in row else ''} | {row.get('route', '-')} | {row.get('expansions', '-')} | {f('wall_s', '.3f')} | "
              f"{f('length', '.3f')} | {f('inscribed', '.3f')} | {f('covering', '.3f')} | {f('proven', '.4f')} | "
              f"{row.get('check', '-')} ({f('independent', '.4f')}) |")
    done = [r for r in rows if r["status"] == "collision_free"]
    depot = [float(r["wall_s"]) for r in rows if str(r["world"]).startswith("depot") and "wall_s" in r]
    print(f"\ncertified {len(done)}/{len(rows)}; independent check failed on "
          f"{sum(r.get('check') == 'FAIL' for r in rows)}"
          + (f"; depot plan median {statistics.median(depot):.3f} s, max {max(depot):.3f} s" if depot else ""))


if __name__ == "__main__":
    main()
