"""Fuzz car plans (issue 26): no plan called certified while its body collides or turns tighter than R.

    python benchmarks/car_plan_fuzz.py [--worlds 100] [--seed 0] [--budget 3000]

World ``k`` of seed ``S`` is :func:`car_world` ``(S, k)``, every random choice drawn from
``np.random.default_rng([S, k])``. Two robots, alternating:

* **car**: the 4.0 x 1.8 m car of ``_car_worlds.CAR`` (origin at the rear axle), R = 4 m, in a
  domain 22-30 x 14-20 m;
* **small**: a 0.9 x 0.5 m car (origin at its rear axle, 0.15 m ahead of the rear bumper),
  R = 0.8 m, in a domain 5-7 x 3.5-5 m;

each world one family: **clutter** (3-6 rectangles and convex polygons, a few small obstacles),
**gap** (a wall across the domain with a gap 1.15-2.2 x the car's width, start on one side, goal on
the other) or **corridor** (two walls as far apart as 1.3-2.5 x that width, the car driving along).
Start and goal are random poses where the body is at least 2 % of its length off everything;
``reverse`` is True in worlds of even index / 2, False otherwise.

For each plan that says certified, every check is made from the result's JSON alone
(:func:`splinepath.result_to_dict`):

1. each drive of ``stretches`` rebuilt (scipy ``CubicSpline`` through ``knots`` at ``knot_params``,
   the end conditions of ``knot_end_tangents``: clamped first derivative, or natural);
2. the footprint posed along it with the robot's real heading (the tangent's; in reverse turned by
   pi) at parameters so close that no footprint vertex moves more than 2 mm between two poses, and
   judged by shapely: every posed polygon, and the convex hull of every two consecutive ones,
   against the obstacles (a hull's overlap counts only deeper than :data:`HULL_SLACK`, the hull's
   own error about the true sweep) and the domain;
3. ``|kappa|`` at the same parameters (and 8 per piece) against ``1 / R``;
4. the joins: each drive starts where the one before ends, the car's heading the same on both
   sides (cusps and joins on one direction alike); the heading at the ends equals
   ``start_yaw`` / ``goal_yaw``; the start and goal positions;
5. the JSON's own bookkeeping: the top-level ``knot_params`` equal the drives' with the durations
   before them added (each join once), ``cusps`` the arc lengths where the direction changes,
   ``directions`` one per pose, and every pose's heading the robot's heading at its position;
6. with ``--check``, ``splinepath check``'s own verdict (:func:`splinepath.verify.check.check_result`)
   on the same JSON, which must be ok too.

Reported: the outcomes (certified, certified but colliding, certified but over the curvature,
other problems, no path proven / at resolution / budget, not certified), the length over the
free-space Reeds–Shepp (Dubins, forward only) bound, the cusps, the times.
"""

from __future__ import annotations

import argparse
import math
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

from _car_worlds import CAR, RADIUS  # noqa: E402

#: no footprint vertex moves more than this (metres) between two oracle poses
STEP = 2e-3
#: a hull of two consecutive poses overlapping an obstacle less deep than this (metres) is the hull's
#: own error (it differs from the true sweep by a vertex's sag over STEP: STEP^2 / (8 r) ~ 1e-6 m)
HULL_SLACK = 1e-5
#: headings at joins and ends agree to this (radians)
HEADING_TOL = 1e-6
#: the small car: 0.9 x 0.5 m, origin at its rear axle
SMALL = [[0.75, 0.25], [-0.15, 0.25], [-0.15, -0.25], [0.75, -0.25]]
SMALL_RADIUS = 0.8


# -- the worlds ---------------------------------------------------------------------------------------
def _body(fp: np.ndarray, pose: tuple[float, float, float]) -> Any:
    import shapely

    c, s = math.cos(pose[2]), math.sin(pose[2])
    return shapely.Polygon(np.column_stack([pose[0] + c * fp[:, 0] - s * fp[:, 1], pose[1] + s * fp[:, 0] + c * fp[:, 1]]))


def _convex(rng: np.random.Generator, centre: np.ndarray, size: float) -> list[list[float]]:
    ang = np.sort(rng.uniform(0.0, 2 * math.pi, int(rng.integers(3, 7))))
    r = size * rng.uniform(0.5, 1.0, ang.size)
    pts = np.column_stack([centre[0] + r * np.cos(ang), centre[1] + r * np.sin(ang)])
    import shapely

    hull = shapely.Polygon(pts).convex_hull
    return [list(map(float, p)) for p in np.asarray(hull.exterior.coords)[:-1]]


def car_world(seed: int, index: int) -> dict[str, Any]:
    """World ``index`` of ``seed`` (module notes): scenario, footprint, R, yaws, reverse, family."""
    import shapely

    import splinepath as sp

    rng = np.random.default_rng([seed, index])
    small = index % 2 == 1
    fp = np.array(SMALL if small else CAR, dtype=float)
    radius = SMALL_RADIUS if small else RADIUS
    length, width = float(fp[:, 0].max() - fp[:, 0].min()), float(fp[:, 1].max() - fp[:, 1].min())
    w, h = (rng.uniform(5.0, 7.0), rng.uniform(3.5, 5.0)) if small else (rng.uniform(22.0, 30.0), rng.uniform(14.0, 20.0))
    family = ("clutter", "gap", "corridor")[int(rng.integers(0, 3))]
    obstacles: list[Any] = []
    if family == "clutter":
        for _ in range(int(rng.integers(3, 7))):
            c = rng.uniform([0.1 * w, 0.1 * h], [0.9 * w, 0.9 * h])
            size = rng.uniform(0.3, 1.2) * length
            if rng.random() < 0.5:
                a, b = size * rng.uniform(0.2, 0.8, 2)
                obstacles.append(sp.Rectangle(c[0] - a, c[1] - b, c[0] + a, c[1] + b))
            else:
                obstacles.append(sp.Polygon(_convex(rng, c, 0.6 * size)))
    elif family == "gap":
        x = rng.uniform(0.4, 0.6) * w
        t = rng.uniform(0.02, 0.3) * width
        g = rng.uniform(1.15, 2.2) * width
        y = rng.uniform(0.25 * h, 0.75 * h - g)
        obstacles += [sp.Rectangle(x - t, 0.0, x + t, y), sp.Rectangle(x - t, y + g, x + t, h)]
    else:
        gap = rng.uniform(1.3, 2.5) * width
        y = rng.uniform(0.3, 0.7) * h
        x0, x1 = rng.uniform(0.15, 0.3) * w, rng.uniform(0.7, 0.85) * w
        t = rng.uniform(0.05, 0.3) * width
        obstacles += [sp.Rectangle(x0, y - 0.5 * gap - t, x1, y - 0.5 * gap),
                      sp.Rectangle(x0, y + 0.5 * gap, x1, y + 0.5 * gap + t)]
    for _ in range(int(rng.integers(0, 4))):  # small obstacles
        c = rng.uniform([0.05 * w, 0.05 * h], [0.95 * w, 0.95 * h])
        obstacles.append(sp.Circle((float(c[0]), float(c[1])), float(rng.uniform(0.01, 0.05) * width)))
    geoms = []
    for o in obstacles:
        if isinstance(o, sp.Circle):
            geoms.append(shapely.Point(o.center).buffer(o.radius, 64))
        elif isinstance(o, sp.Rectangle):
            geoms.append(shapely.box(*o.bounds))
        else:
            geoms.append(shapely.Polygon(o.vertices))
    taken = shapely.union_all(geoms) if geoms else shapely.Polygon()
    room = shapely.box(0.0, 0.0, w, h)
    margin = 0.02 * length

    def pose(xlo: float, xhi: float) -> tuple[float, float, float]:
        for _ in range(2000):
            p = (float(rng.uniform(xlo, xhi)), float(rng.uniform(0.0, h)), float(rng.uniform(-math.pi, math.pi)))
            if family == "corridor" and rng.random() < 0.5:
                p = (p[0], p[1], float(rng.choice([0.0, math.pi]) + rng.normal(0.0, 0.1)))
            b = _body(fp, p)
            if room.buffer(-margin).contains(b) and b.distance(taken) > margin:
                return p
        raise RuntimeError("no free pose")

    if family == "gap":
        start, goal = pose(0.0, x - t), pose(x + t, w)
    elif family == "corridor":
        start, goal = pose(0.0, x0), pose(x1, w)
    else:
        start, goal = pose(0.0, w), pose(0.0, w)
    sc = sp.Scenario((0.0, 0.0, w, h), start[:2], goal[:2], obstacles, name=f"car fuzz {seed}/{index} {family}")
    return {"index": index, "scenario": sc, "footprint": fp, "radius": radius, "start_yaw": start[2],
            "goal_yaw": goal[2], "reverse": (index // 2) % 2 == 0, "family": family, "robot": "small" if small else "car",
            "geoms": geoms}


# -- the checks, from the JSON alone --------------------------------------------------------------------
def _spline(drive: dict[str, Any]) -> tuple[Any, np.ndarray]:
    from scipy.interpolate import CubicSpline

    knots, params = np.asarray(drive["knots"], dtype=float), np.asarray(drive["knot_params"], dtype=float)
    bc = tuple((2, np.zeros(2)) if t is None else (1, np.asarray(t, dtype=float)) for t in drive["knot_end_tangents"])
    return CubicSpline(params, knots, bc_type=bc), params


def _params(spline: Any, params: np.ndarray, rho: float) -> np.ndarray:
    """Parameters where no point within ``rho`` of the origin moves more than STEP between two."""
    fine = np.concatenate([np.linspace(a, b, 9)[:-1] for a, b in zip(params[:-1], params[1:])] + [params[-1:]])
    for _ in range(12):
        xy, v = spline(fine), spline(fine, 1)
        yaw = np.unwrap(np.arctan2(v[:, 1], v[:, 0]))
        move = np.hypot(*np.diff(xy, axis=0).T) + rho * np.abs(np.diff(yaw))
        if move.max() <= STEP:
            return fine
        n = np.ceil(move / STEP * 1.1).astype(np.int64)
        which = np.repeat(np.arange(n.size), n)
        part = (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)) / n[which]
        fine = np.concatenate([fine[:-1][which] + np.diff(fine)[which] * part, fine[-1:]])
    raise RuntimeError("oracle parameters did not converge")


def _posed(fp: np.ndarray, x: np.ndarray, y: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    return np.stack([x[:, None] + c * fp[:, 0] - s * fp[:, 1], y[:, None] + s * fp[:, 0] + c * fp[:, 1]], axis=-1)


def _gap(a: float, b: float) -> float:
    return abs(math.remainder(a - b, 2 * math.pi))


def judge(out: dict[str, Any], world: dict[str, Any]) -> dict[str, Any]:
    """The checks of the module's notes on a plan's JSON ``out``: collision, curvature, other problems."""
    import shapely

    fp, radius = world["footprint"], world["radius"]
    rho = float(np.hypot(fp[:, 0], fp[:, 1]).max())
    geoms = np.array(world["geoms"], dtype=object)
    tree = shapely.STRtree(geoms) if len(geoms) else None
    x0, y0, x1, y1 = world["scenario"].domain
    problems: list[str] = []
    colliding = False
    peak = 0.0
    drives = out["stretches"]
    heads: list[tuple[float, float]] = []
    ends: list[tuple[np.ndarray, np.ndarray]] = []
    n_poses = 0
    depth = 0.0
    for i, drive in enumerate(drives):
        spline, params = _spline(drive)
        flip = 0.0 if drive["direction"] > 0 else math.pi
        u = _params(spline, params, rho)
        xy, d1, d2 = spline(u), spline(u, 1), spline(u, 2)
        yaw = np.arctan2(d1[:, 1], d1[:, 0]) + flip
        heads.append((float(yaw[0]), float(yaw[-1])))
        ends.append((xy[0], xy[-1]))
        kappa = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.maximum(np.hypot(*d1.T) ** 3, 1e-300)
        peak = max(peak, float(kappa.max()))
        verts = _posed(fp, xy[:, 0], xy[:, 1], yaw)
        n_poses += len(verts)
        out_of = np.minimum.reduce([verts[..., 0].min(1) - x0, x1 - verts[..., 0].max(1), verts[..., 1].min(1) - y0,
                                    y1 - verts[..., 1].max(1)])
        if out_of.min() < 0:
            colliding = True
            problems.append(f"drive {i} leaves the domain by {-out_of.min():.3g} m")
        if tree is not None:
            polys = shapely.polygons(verts)
            a, _ = tree.query(polys, predicate="intersects")
            if a.size:
                colliding = True
                j = int(a[0])
                problems.append(f"drive {i}: the body at ({xy[j, 0]:.4f}, {xy[j, 1]:.4f}, {yaw[j]:.4f}) hits an obstacle")
            hulls = shapely.convex_hull(shapely.multipoints(np.concatenate([verts[:-1], verts[1:]], axis=1)))
            a, b = tree.query(hulls, predicate="intersects")
            if a.size:
                inner = shapely.buffer(hulls[a], -HULL_SLACK, join_style="mitre")
                deep = shapely.intersects(inner, geoms[b])
                if deep.any():
                    colliding = True
                    j = int(a[np.flatnonzero(deep)[0]])
                    problems.append(f"drive {i}: the body's sweep near ({xy[j, 0]:.4f}, {xy[j, 1]:.4f}) hits an obstacle")
                depth = max(depth, HULL_SLACK if deep.any() else 0.0)
    over = peak > (1.0 + 1e-6) / radius
    if over:
        problems.append(f"|kappa| {peak:.6g} > 1/R {1 / radius:.6g}")
    other: list[str] = []
    for i in range(len(drives) - 1):
        if np.hypot(*(ends[i][1] - ends[i + 1][0])) > 1e-9 * max(1.0, world["scenario"].diagonal):
            other.append(f"drive {i + 1} does not start where drive {i} ends")
        if _gap(heads[i][1], heads[i + 1][0]) > HEADING_TOL:
            other.append(f"heading jumps {_gap(heads[i][1], heads[i + 1][0]):.3g} rad between drives {i} and {i + 1}")
    sc = world["scenario"]
    if np.hypot(*(ends[0][0] - sc.start)) > 1e-9 * sc.diagonal or np.hypot(*(ends[-1][1] - sc.goal)) > 1e-9 * sc.diagonal:
        other.append("the motion does not run from the start to the goal")
    if _gap(heads[0][0], world["start_yaw"]) > HEADING_TOL:
        other.append(f"start heading {heads[0][0]:.6g} != start_yaw {world['start_yaw']:.6g}")
    if _gap(heads[-1][1], world["goal_yaw"]) > HEADING_TOL:
        other.append(f"goal heading {heads[-1][1]:.6g} != goal_yaw {world['goal_yaw']:.6g}")
    other += _bookkeeping(out, drives, fp)
    return {"colliding": colliding, "over_curvature": over, "max_curvature": peak, "problems": problems + other,
            "other": bool(other), "oracle_poses": n_poses}


def _bookkeeping(out: dict[str, Any], drives: list[dict[str, Any]], fp: np.ndarray) -> list[str]:
    """The JSON's own numbers agree (module notes, 5)."""
    bad: list[str] = []
    offsets = np.concatenate([[0.0], np.cumsum([d["knot_params"][-1] - d["knot_params"][0] for d in drives])])
    want = np.concatenate([np.asarray(drives[0]["knot_params"])] +
                          [offsets[i] + np.asarray(d["knot_params"][1:]) for i, d in enumerate(drives) if i])
    got = np.asarray(out["knot_params"], dtype=float)
    if got.shape != want.shape or not np.allclose(got, want, rtol=0, atol=1e-9):
        bad.append("top-level knot_params are not the drives' in turn")
    knots = np.vstack([drives[0]["knots"]] + [d["knots"][1:] for d in drives[1:]])
    if np.asarray(out["knots"]).shape != knots.shape or not np.allclose(out["knots"], knots, atol=1e-12):
        bad.append("top-level knots are not the drives' in turn")
    lengths = np.concatenate([[0.0], np.cumsum([d["length"] for d in drives])])
    cusps = [float(lengths[i + 1]) for i in range(len(drives) - 1) if drives[i]["direction"] != drives[i + 1]["direction"]]
    if not np.allclose(out.get("cusps", []), cusps, atol=1e-9):
        bad.append(f"cusps {out.get('cusps')} != {cusps}")
    poses = np.asarray(out["poses"], dtype=float)
    dirs = np.asarray(out.get("directions", []))
    if dirs.shape != (len(poses),):
        bad.append(f"{dirs.size} directions for {len(poses)} poses")
    else:
        # each pose's heading against the rebuilt drive it belongs to, at its nearest point (poses sit on the
        # curve): the poses in runs of one direction, a run per drive when every join is a cusp, else each
        # pose against the nearest drive of its direction
        from scipy.spatial import cKDTree

        cut = np.flatnonzero(np.diff(dirs) != 0) + 1
        runs = np.split(np.arange(len(poses)), cut)
        if len(runs) == len(drives):
            owner = np.concatenate([np.full(len(r), i) for i, r in enumerate(runs)])
        else:
            owner = np.full(len(poses), -1)
        worst, far = 0.0, np.full(len(poses), np.inf)
        diffs = np.full(len(poses), np.inf)
        for i, drive in enumerate(drives):
            spline, params = _spline(drive)
            flip = 0.0 if drive["direction"] > 0 else math.pi
            u = np.linspace(params[0], params[-1], 20000)
            mine = np.flatnonzero((owner == i) if owner[0] >= 0 else dirs == drive["direction"])
            if not mine.size:
                continue
            dist, j = cKDTree(spline(u)).query(poses[mine, :2])
            t = spline(u[j], 1)
            diff = np.abs(np.remainder(poses[mine, 2] - np.arctan2(t[:, 1], t[:, 0]) - flip + math.pi, 2 * math.pi) - math.pi)
            take = dist < far[mine]
            far[mine[take]], diffs[mine[take]] = dist[take], diff[take]
        if np.isfinite(diffs).all():
            worst = float(diffs.max())
        if not np.isfinite(diffs).all() or far.max() > 1e-3:
            bad.append(f"a pose lies {far.max():.3g} m off its drive")
        elif worst > 1e-2:
            bad.append(f"a pose's heading differs from its drive's by {worst:.3g} rad")
    return bad


# -- one world -------------------------------------------------------------------------------------------
def scenario_mapping(sc: Any) -> dict[str, Any]:
    """The scenario as ``splinepath check`` reads it (a scenario file's mapping)."""
    import splinepath as sp

    def one(o: Any) -> dict[str, Any]:
        if isinstance(o, sp.Circle):
            return {"type": "circle", "center": list(o.center), "radius": o.radius}
        if isinstance(o, sp.Rectangle):
            return {"type": "rectangle", "bounds": list(o.bounds)}
        return {"type": "polygon", "vertices": [list(v) for v in o.vertices]}

    return {"domain": list(sc.domain), "start": list(sc.start), "goal": list(sc.goal),
            "obstacles": [one(o) for o in sc.obstacles]}


def run_world(seed: int, index: int, budget: int, check: bool = False) -> dict[str, Any]:
    import splinepath as sp
    from splinepath.errors import GoalInCollision, NoPathExists, NoPathFound, StartInCollision
    from splinepath.planners.se2.reeds_shepp import dubins_lengths, reeds_shepp_lengths

    world = car_world(seed, index)
    sc = world["scenario"]
    row: dict[str, Any] = {k: world[k] for k in ("index", "family", "robot", "reverse")}
    ends = (np.array([[*sc.start, world["start_yaw"]]]), np.array([[*sc.goal, world["goal_yaw"]]]))
    row["bound"] = float((reeds_shepp_lengths if world["reverse"] else dubins_lengths)(*ends, world["radius"])[0])
    t0 = time.perf_counter()
    try:
        res = sp.plan(sc, model="car", footprint=world["footprint"].tolist(), min_turn_radius=world["radius"],
                      start_yaw=world["start_yaw"], goal_yaw=world["goal_yaw"], reverse=world["reverse"], seed=0,
                      pose_budget=budget)
    except NoPathExists:
        row["outcome"] = "no path (proven)"
    except NoPathFound as exc:
        row["outcome"] = "budget" if "expanded poses" in str(exc) else "no path at resolution"
    except (StartInCollision, GoalInCollision):
        row["outcome"] = "end refused"
    else:
        row["plan_s"] = time.perf_counter() - t0
        row["outcome"] = "certified" if res.certified else f"not certified ({res.status.value})"
        if res.certified:
            out = sp.result_to_dict(res)
            t1 = time.perf_counter()
            row.update(judge(out, world))
            row["judge_s"] = time.perf_counter() - t1
            if check:
                import json

                from splinepath.verify.check import check_result

                rep = check_result(scenario_mapping(sc), json.loads(json.dumps(out)))
                row["check_ok"], row["check_problems"] = bool(rep.ok), list(rep.problems)
            row["length"] = float(res.metrics.length)
            row["drives"] = len(out["stretches"])
            row["cusps"] = len(out.get("cusps", []))
    row["time_s"] = time.perf_counter() - t0
    return row


def summarize(rows: list[dict[str, Any]]) -> str:
    lines = []
    outcomes: dict[str, int] = {}
    for r in rows:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
    lines.append("| outcome | worlds |\n|---|---|")
    lines += [f"| {k} | {v} |" for k, v in sorted(outcomes.items(), key=lambda kv: -kv[1])]
    done = [r for r in rows if r["outcome"] == "certified"]
    bad = [r["index"] for r in done if r["colliding"]]
    curv = [r["index"] for r in done if r["over_curvature"]]
    other = [(r["index"], r["problems"]) for r in done if r["other"]]
    lines.append(f"\ncertified {len(done)}/{len(rows)}: certified but colliding {len(bad)} {bad or ''}; certified but "
                 f"over 1/R {len(curv)} {curv or ''}; other problems {len(other)} {other or ''}")
    checked = [r for r in done if "check_ok" in r]
    if checked:
        refused = [(r["index"], r["check_problems"]) for r in checked if not r["check_ok"]]
        lines.append(f"splinepath check on the same JSON: ok {len(checked) - len(refused)}/{len(checked)} {refused or ''}")
    if done:
        ratio = [r["length"] / r["bound"] for r in done if r["bound"] > 0]
        lines.append(f"length / the free-space bound (Reeds-Shepp; Dubins when forward only): median {statistics.median(ratio):.4f}, "
                     f"max {max(ratio):.4f}; max |kappa| R: {max(r['max_curvature'] * (4.0 if r['robot'] == 'car' else 0.8) for r in done):.6f}; "
                     f"motions with cusps {sum(1 for r in done if r['cusps'])} (most {max(r['cusps'] for r in done)}); "
                     f"oracle poses median {statistics.median(r['oracle_poses'] for r in done):.0f}")
        for who in ("car", "small"):
            part = [r for r in done if r["robot"] == who]
            if part:
                lines.append(f"  {who}: {len(part)} certified / {sum(1 for r in rows if r['robot'] == who)}, plan median "
                             f"{statistics.median(r['plan_s'] for r in part):.2f} s, max {max(r['plan_s'] for r in part):.1f} s")
    lines.append(f"time per world: median {statistics.median(r['time_s'] for r in rows):.2f} s, max "
                 f"{max(r['time_s'] for r in rows):.1f} s, total {sum(r['time_s'] for r in rows):.0f} s")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--budget", type=int, default=3000, help="pose_budget: the search's expanded poses at most")
    ap.add_argument("--check", action="store_true", help="also run splinepath check on every certified plan's JSON")
    ap.add_argument("--verbose", action="store_true")
    args = ap.parse_args()
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; seed {args.seed}, "
          f"{args.worlds} worlds, pose_budget {args.budget}", flush=True)
    rows = []
    for k in range(args.worlds):
        rows.append(run_world(args.seed, k, args.budget, args.check))
        if args.verbose:
            r = rows[-1]
            print(k, r["robot"], r["family"], r["reverse"], r["outcome"], f"{r['time_s']:.2f}s",
                  r.get("problems", ""), flush=True)
    print(summarize(rows))
    print(f"# load {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
