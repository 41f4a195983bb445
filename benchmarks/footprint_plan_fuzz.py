"""The footprint fuzz through `plan`: the same seeded worlds, planned whole, every certified plan judged.

    python benchmarks/footprint_plan_fuzz.py [--worlds 200] [--seed 0] [--budget 2000] [--turn-in-place anywhere]
        [--rotation-penalty 1.0]

`benchmarks/footprint_fuzz.py` fuzzes the stages (the search, its curve, the certificate); this
runs `splinepath.plan(scenario, footprint=..., padding=clearance, start_yaw=..., goal_yaw=...)` on
its worlds (`benchmarks/_footprint_worlds.py`), so the route choice (the covering disc's plan or
the search over poses) and the footprint fit are in the loop. Each certified plan's motion is
rebuilt from its JSON-able knots and parameters (scipy) and judged by the fuzz's dense shapely
oracle: 0 certified-but-colliding is the requirement. Reported: the outcomes (certified, exit 4,
exit 5, an end refused, not certified), the routes, the length over the inscribed disc's bound,
times.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import splinepath as sp  # noqa: E402
from splinepath.errors import GoalInCollision, NoPathExists, NoPathFound, StartInCollision  # noqa: E402
from _footprint_worlds import fuzz_world  # noqa: E402
from footprint_fuzz import Oracle, colliding, oracle_motion  # noqa: E402


def _oracle_poses(res: Any, world: Any) -> np.ndarray:
    """The certified motion as the oracle rebuilds it (scipy), drive by drive for a motion of several
    (each with the turn in place from the heading the one before it arrived with)."""
    curves = list(res.spline.curves) if isinstance(res.spline, sp.Stretches) else [res.spline]
    parts, before = [], world.start_yaw
    for i, c in enumerate(curves):
        ends = tuple((2, np.zeros(2)) if t is None else (1, np.asarray(t, dtype=float))
                     for t in (c.start_tangent, c.end_tangent))
        poses, _ = oracle_motion(np.asarray(c.knots), np.asarray(c.breakpoints), world.footprint.radius, before,
                                 world.goal_yaw if i == len(curves) - 1 else None, bc_type=ends)
        parts.append(poses)
        before = float(poses[-1, 2])
    return np.vstack(parts)


def one(seed: int, index: int, budget: int, turns: str = "ends", penalty: float = 1.0) -> dict[str, Any]:
    world = fuzz_world(seed, index)
    row: dict[str, Any] = {"index": index, "family": world.family, "kind": world.kind}
    t0 = time.perf_counter()
    try:
        res = sp.plan(world.scenario, footprint=world.footprint, padding=world.clearance, seed=0, pose_budget=budget,
                      turn_in_place=turns, rotation_penalty=penalty, **world.yaws)
    except NoPathExists:
        row["outcome"] = "no path (proven)"
    except NoPathFound as exc:
        row["outcome"] = "no path at resolution" if "resolution" in str(exc) else "budget"
    except (StartInCollision, GoalInCollision):
        row["outcome"] = "end refused"
    else:
        foot = res.footprint
        assert foot is not None
        row.update(outcome="certified" if res.certified else f"not certified ({res.status.value})", route=foot.route,
                   length=res.metrics.length, inscribed=foot.inscribed_length,
                   drives=len(res.spline.curves) if isinstance(res.spline, sp.Stretches) else 1)
        if res.certified:
            poses = _oracle_poses(res, world)
            low, *_ = Oracle(world.scenario).motion_min(world.footprint.points, poses, world.clearance)
            row.update(oracle=low, proven=foot.certificate.min_clearance_lower, colliding=colliding(low, world.clearance))
    row["time_s"] = time.perf_counter() - t0
    return row


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=int, default=2000, help="pose_budget: the search's expanded poses at most")
    ap.add_argument("--turn-in-place", default="ends", choices=("ends", "anywhere"),
                    help="where the robot may turn on the spot (anywhere: motions of several drives)")
    ap.add_argument("--rotation-penalty", type=float, default=1.0, help="metres a radian turned on the spot mid-path")
    args = ap.parse_args()
    sp.plan(sp.Scenario((0, 0, 4, 4), (2.0, 0.8), (2.0, 3.2), [sp.Rectangle(0, 1.9, 1.6, 2.1)]),
            footprint=[[0.3, 0.2], [-0.3, 0.2], [-0.3, -0.2], [0.3, -0.2]], seed=0)  # kernels compiled
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; seed {args.seed}, "
          f"{args.worlds} worlds, pose_budget {args.budget}", flush=True)
    rows = [one(args.seed, k, args.budget, args.turn_in_place, args.rotation_penalty) for k in range(args.worlds)]
    outcomes: dict[str, int] = {}
    for r in rows:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
    done = [r for r in rows if r["outcome"] == "certified"]
    bad = [r for r in done if r["colliding"]]
    print("\n| outcome | worlds |\n|---|---|")
    for k, v in sorted(outcomes.items(), key=lambda kv: -kv[1]):
        print(f"| {k} | {v} |")
    routes = {r["route"]: sum(1 for q in done if q["route"] == r["route"]) for r in done}
    over = [r["length"] / r["inscribed"] for r in done if np.isfinite(r["inscribed"])]
    print(f"\ncertified {len(done)}/{len(rows)}; certified but colliding by the oracle: {len(bad)}"
          f"{'' if not bad else ' ' + str([r['index'] for r in bad])}; routes {routes}; "
          f"motions of several drives {sum(1 for r in done if r.get('drives', 1) > 1)}")
    if done:
        closest = min(done, key=lambda r: r["oracle"])
        print(f"length / inscribed disc's: median {statistics.median(over):.4f}, max {max(over):.4f}; closest certified "
              f"world {closest['index']} ({closest['oracle']:.3g} m by the oracle, proven >= {closest['proven']:.3g} m); "
              f"plan time median {statistics.median(r['time_s'] for r in rows):.2f} s, max "
              f"{max(r['time_s'] for r in rows):.1f} s")


if __name__ == "__main__":
    main()
