"""Fuzz the footprint pipeline (issue 25's fuzz target): random worlds and footprints, every verdict checked.

    python benchmarks/footprint_fuzz.py --worlds 1000 --seed 0 --jobs 2   # ~1 000 s of CPU: 9 min on 2 free cores
    python benchmarks/footprint_fuzz.py --worlds 20 --seed 7               # a quick look
    python benchmarks/footprint_fuzz.py --summary                          # the figures of --out again

World ``k`` of seed ``S`` is :func:`fuzz_world` ``(S, k)``: every random choice drawn from
``np.random.default_rng([S, k])``, so the same seed gives the same worlds. A world is a bounded
domain (3-6 x 2.5-4.5 m) of one family:

* **clutter**: random rectangles, circles and polygons (convex and star-shaped);
* **gap**: a wall across the domain (thin, 0.01-0.05 m, or thick) with a gap 0.85-1.5 x the
  body's width across its heading (a second gap in some), start on one side, goal on the other;
* **corridor**: two parallel walls as far apart as 0.9-1.6 x that width, its sides closed in half;
* **thin**: thin walls (0.01-0.05 m thick, 0.4-2.5 m long), some of them slanted polygons;
* **small**: many small obstacles (0.005-0.05 m), most of them small enough to sit wholly inside
  the footprint;

a quarter of the worlds turned about the domain's centre (their boxes as polygons), small
obstacles sprinkled into most. The footprint is convex (a rectangle, a random convex polygon)
or concave (an L, a U / fork, a random star-shaped polygon), 0.25-0.9 x 0.15-0.6 m, the path's
point off its centre (within half the largest inscribed circle's radius of that circle's centre;
in 15 % of the footprints anywhere, even outside the body). Start and goal are drawn where the
footprint fits at some heading; ``start_yaw`` / ``goal_yaw`` (a heading it fits at, jittered by
0.01 rad) are given half of the time. Clearance 0 (3 in 4 worlds) or 0.005-0.03 m.

Per world:

1. ``pose_search`` (hybrid A*: ``--max-expansions`` 600, its default resolution floored at
   ``--min-resolution`` 0.025 m, ``--weight`` 2) and its poses checked by the oracle (each pose's
   footprint must keep the clearance: the search's own claim);
2. where it found a path: ``.curve()`` -> ``certify_footprint`` with the same yaws;
3. more curves certified, so that there are collision verdicts to compare too: the straight
   segment start -> goal, and (where a path was found) the found curve bent toward its nearest
   obstacle by its clearance and 0.2-4 cm more ("bent in") or by 30-95 % of it ("bent near"), a
   smooth bump of the knots, and the found curve with its knots jittered by 0.5-5 cm ("wiggle":
   kinks and quick swings of the heading);
4. every certified curve checked independently: the **dense oracle** (shapely: the footprint posed
   every 0.5 mm of the fastest point's motion, in-place turns included, its exact distance to
   each obstacle: boxes and polygons by GEOS, circles as their centre's distance minus the
   radius, the border by the vertices; poses farther than ``20 x 0.5 mm`` of motion from any pose
   within 1 cm of the clearance or of the minimum are skipped, the clearance being 1-Lipschitz in
   the motion) and, on the found curve, ``verify.check_footprint``'s swept hulls;
   a CERTIFIED curve must keep the clearance at every oracle pose and its proven lower bound must
   not exceed any pose's clearance; a COLLISION's witness pose must come within the clearance by
   the oracle;
5. a NO_PATH verdict ("no path exists", proven) checked against a flood fill: the inscribed disc
   (grown by the clearance) on a 1 cm grid whose free cells' centres keep it plus half a cell
   from everything (so a grid path is a true path of the disc); a grid path refutes the verdict;
6. an INVALID_START / INVALID_GOAL verdict against the oracle (does the footprint keep the
   clearance at that end, at its yaw or at the best of 3 600 headings?).

The summary: counts per search status, the fraction of found paths certified, the verdicts of
every certified curve against the oracle (``certified-but-colliding`` must be 0), the worst
cases (closest certified, slowest search, largest length over the inscribed disc's lower bound)
and the times. Rows go to ``--out`` (JSON lines, one a world).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import time
import traceback
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _footprint_worlds import FAMILIES, FOOTPRINTS, FuzzWorld, _fits, body_width, fuzz_world  # noqa: E402

__all__ = ["FAMILIES", "FOOTPRINTS", "FuzzWorld", "Oracle", "_fits", "body_width", "check_curve", "disc_path_exists",
           "fuzz_world", "run_world", "summary"]

OUT = Path(__file__).resolve().parent / "results" / "footprint_fuzz.jsonl"
#: the oracle's step: no footprint point moves more than this between two poses (metres)
ORACLE_STEP = 5e-4
#: rounding allowed between the oracle's and the certificate's numbers (metres)
ROUND = 1e-9


# -- the independent checks -----------------------------------------------------------------------
class Oracle:
    """Shapely's exact distance from posed footprints to a scenario's obstacles and border.

    Boxes and polygons as GEOS geometries, circles as their centre points less the radius (exact,
    no polygon of the circle); the border's signed distance from the footprint's vertices (the
    domain is convex). Obstacles farther than ``search`` are not looked at (the value is then
    capped there).
    """

    #: obstacles farther than this (metres) are not looked at by default
    SEARCH = 0.05

    def __init__(self, sc: Any, search: float = SEARCH) -> None:
        import shapely

        import splinepath as sp

        geoms, offsets = [], []
        for o in sc.obstacles:
            if isinstance(o, sp.Circle):
                geoms.append(shapely.Point(o.center))
                offsets.append(o.radius)
            elif isinstance(o, sp.Rectangle):
                geoms.append(shapely.box(*o.bounds))
                offsets.append(0.0)
            else:
                geoms.append(shapely.Polygon(o.vertices, list(o.holes)))
                offsets.append(0.0)
        self.geoms = np.array(geoms, dtype=object)
        self.offsets = np.asarray(offsets, dtype=float)
        self.tree = shapely.STRtree(self.geoms) if geoms else None
        self.domain = sc.domain
        self.search = search

    def clearance(self, verts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Per posed footprint (``verts`` (K, n, 2)): its clearance (K,) and the nearest obstacle
        (K,), -1 the border or none within ``search``."""
        import shapely

        x0, y0, x1, y1 = self.domain
        out = np.minimum.reduce([verts[..., 0].min(axis=1) - x0, x1 - verts[..., 0].max(axis=1),
                                 verts[..., 1].min(axis=1) - y0, y1 - verts[..., 1].max(axis=1)])
        out = np.minimum(out, self.search)
        near = np.full(len(verts), -1, dtype=np.int64)
        if self.tree is None or not len(verts):
            return out, near
        polys = shapely.polygons(verts)
        i, k = self.tree.query(polys, predicate="dwithin", distance=self.search + float(self.offsets.max()))
        if i.size:
            d = shapely.distance(polys[i], self.geoms[k]) - self.offsets[k]
            order = np.lexsort((d, i))
            i, k, d = i[order], k[order], d[order]
            first = np.concatenate([[True], i[1:] != i[:-1]])  # each pose's nearest obstacle
            i, k, d = i[first], k[first], d[first]
            take = d < out[i]
            out[i[take]] = d[take]
            near[i[take]] = k[take]
        return out, near

    def motion_min(self, fp_points: np.ndarray, poses: np.ndarray, clearance: float, step: float = ORACLE_STEP,
                   every: int = 20) -> tuple[float, int, int, int]:
        """The smallest clearance over a motion's poses (K, 3), consecutive ones within ``step`` of
        footprint motion: every ``every``-th pose first, then every pose within ``every`` of one whose
        clearance is within ``every * step`` of ``clearance`` or of the smallest seen (elsewhere the
        clearance, 1-Lipschitz in the motion, cannot drop to either between those poses). Returns
        the smallest clearance, its pose's index, its nearest obstacle and the poses measured."""
        k_n = len(poses)
        coarse = np.unique(np.concatenate([np.arange(0, k_n, every), [k_n - 1]]))
        clr, near = self.clearance(posed(fp_points, poses[coarse]))
        margin = every * step
        close = coarse[(clr < clearance + margin) | (clr < clr.min() + margin)]
        mark = np.zeros(k_n + 1, dtype=np.int64)
        np.add.at(mark, np.maximum(close - every, 0), 1)
        np.add.at(mark, np.minimum(close + every + 1, k_n), -1)
        todo = np.cumsum(mark[:-1]) > 0
        todo[coarse] = False
        fine = np.flatnonzero(todo)
        f_clr, f_near = self.clearance(posed(fp_points, poses[fine]))
        idx, clr, near = np.concatenate([coarse, fine]), np.concatenate([clr, f_clr]), np.concatenate([near, f_near])
        j = int(np.argmin(clr))
        return float(clr[j]), int(idx[j]), int(near[j]), int(idx.size)


def posed(fp_points: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """The footprint (robot frame, (n, 2)) at poses (K, 3), (K, n, 2): written out here, not the library's."""
    c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
    px, py = fp_points[:, 0][None], fp_points[:, 1][None]
    return np.stack([poses[:, :1] + c * px - s * py, poses[:, 1:2] + s * px + c * py], axis=-1)


def oracle_motion(knots: np.ndarray, params: np.ndarray, rho: float, start_yaw: float | None,
                  goal_yaw: float | None, step: float = ORACLE_STEP,
                  bc_type: Any = "natural") -> tuple[np.ndarray, np.ndarray]:
    """The motion ``certify_footprint`` proves, rebuilt from the knots (scipy's natural spline): the
    turn from ``start_yaw``, the drive heading the tangent, the turn to ``goal_yaw`` (the shorter
    way), as poses (K, 3) between which no footprint point moves more than ``step``, and each
    pose's curve parameter (K,). ``bc_type``: scipy's end conditions (a clamped end's tangent)."""
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(params, knots, bc_type=bc_type)
    fine = np.linspace(params[0], params[-1], 64 * len(params))
    for _ in range(8):
        xy, v = spline(fine), spline(fine, 1)
        yaw = np.unwrap(np.arctan2(v[:, 1], v[:, 0]))
        move = np.hypot(*np.diff(xy, axis=0).T) + rho * np.abs(np.diff(yaw))
        if move.max() <= step:
            break
        n = np.ceil(move / step * 1.1).astype(np.int64)
        which = np.repeat(np.arange(n.size), n)
        part = (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)) / n[which]
        fine = np.concatenate([fine[:-1][which] + np.diff(fine)[which] * part, fine[-1:]])
    xy, v = spline(fine), spline(fine, 1)
    yaw = np.unwrap(np.arctan2(v[:, 1], v[:, 0]))
    rows, at = [np.column_stack([xy, yaw])], [fine]
    for where, fr, to in ((0, start_yaw, yaw[0]), (-1, yaw[-1], goal_yaw)):
        if fr is None or to is None:
            continue
        d = math.remainder(float(to) - float(fr), 2.0 * math.pi)
        d = math.pi if d == -math.pi else d
        k = max(2, int(math.ceil(abs(d) * rho / step)) + 1)
        turn = np.column_stack([np.repeat(xy[where][None], k, axis=0), fr + d * np.linspace(0.0, 1.0, k)])
        if where == 0:
            rows.insert(0, turn)
            at.insert(0, np.full(k, fine[0]))
        else:
            rows.append(turn)
            at.append(np.full(k, fine[-1]))
    return np.vstack(rows), np.concatenate(at)


def disc_path_exists(sc: Any, radius: float, cell: float = 0.01) -> bool | None:
    """Does a disc of ``radius`` surely have a path from start to goal? True when a 4-connected
    path of grid cells links them, each free cell's centre keeping ``radius + cell / 2`` from every
    obstacle and the border (so the disc slides along the grid path untouched), and each end's
    segment to a free centre keeping ``radius``; False when no such grid path exists (not a proof:
    the grid may be too coarse); None when an end itself is not free."""
    import shapely
    from scipy import ndimage

    import splinepath as sp

    parts = [shapely.Point(o.center).buffer(o.radius, quad_segs=64) if isinstance(o, sp.Circle) else
             shapely.box(*o.bounds) if isinstance(o, sp.Rectangle) else shapely.Polygon(o.vertices, list(o.holes))
             for o in sc.obstacles]
    # a circle's polygon lies inside the circle: grow the needed distance by its sag, so as to keep
    # every grid path true
    sag = max((o.radius * (1 - math.cos(math.pi / 256)) for o in sc.obstacles if isinstance(o, sp.Circle)), default=0.0)
    walls = shapely.union_all(parts) if parts else None
    x0, y0, x1, y1 = sc.domain
    xs, ys = np.arange(x0 + cell / 2, x1, cell), np.arange(y0 + cell / 2, y1, cell)
    gx, gy = np.meshgrid(xs, ys)
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    need = radius + cell / 2 + sag + 1e-9
    border = np.minimum.reduce([pts[:, 0] - x0, x1 - pts[:, 0], pts[:, 1] - y0, y1 - pts[:, 1]])
    free = border > need
    if walls is not None:
        shapely.prepare(walls)
        ask = np.flatnonzero(free)
        free[ask] = ~shapely.dwithin(walls, shapely.points(pts[ask]), need)
    free = free.reshape(gx.shape)
    labels, _ = ndimage.label(free)
    comps = []
    for end in (sc.start, sc.goal):
        ix, iy = int((end[0] - x0) / cell), int((end[1] - y0) / cell)
        found = set()
        for jy in range(max(iy - 3, 0), min(iy + 4, len(ys))):
            for jx in range(max(ix - 3, 0), min(ix + 4, len(xs))):
                if not free[jy, jx]:
                    continue
                seg = shapely.LineString([end, (xs[jx], ys[jy])])
                b = min(min(c[0] - x0, x1 - c[0], c[1] - y0, y1 - c[1]) for c in seg.coords)
                if b > radius + sag and (walls is None or not shapely.dwithin(walls, seg, radius + sag + 1e-9)):
                    found.add(int(labels[jy, jx]))
        if not found:
            return None
        comps.append(found)
    return bool(comps[0] & comps[1])


def _swept_check(sc: Any, curve: Any, fp: Any, clearance: float, yaws: dict[str, float]) -> Any:
    """``verify.check_footprint``'s swept hulls on the curve (its own shapely world)."""
    from splinepath.verify.check import TOL, _Distances, _world
    from splinepath.verify.check_footprint import check_swept_footprint

    world = _world(json.loads(json.dumps(sc.to_dict())), clearance, "disc")
    dist = _Distances(world, clearance, TOL * world.diagonal)
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(np.asarray(curve.params), np.asarray(curve.knots), bc_type="natural")
    return check_swept_footprint(world, dist, spline, np.asarray(curve.params), fp.points, **yaws)


# -- the judge: the oracle's numbers against a verdict --------------------------------------------
def colliding(oracle_min: float, clearance: float) -> bool:
    """Does a pose the oracle measured ``oracle_min`` fail the clearance? (GEOS says 0 for any
    overlap, whatever its depth: 0 fails, as touching does at clearance 0.)"""
    return oracle_min <= clearance - ROUND or oracle_min <= 0.0


def lower_above(lower: float, oracle_min: float) -> bool:
    """Is a proven lower bound above the clearance of a pose of the motion (uncapped)?"""
    return lower > oracle_min + ROUND and oracle_min < Oracle.SEARCH


def witness_holds(witness_oracle: float, clearance: float) -> bool:
    """Does the witness pose come within the clearance by the oracle (up to rounding)?"""
    return witness_oracle <= clearance + ROUND


def end_check(world: FuzzWorld, oracle: Oracle, status: str) -> dict[str, Any]:
    """An ``invalid_start`` / ``invalid_goal`` verdict against the oracle: the footprint's
    clearance at that end at its yaw (or, with none, at the best of 3 600 headings) and whether it
    keeps the clearance there after all (the search asks half a move more: a conservative "the
    footprint comes within the clearance")."""
    sc, fp = world.scenario, world.footprint
    end, yaw = (sc.start, world.start_yaw) if status == "invalid_start" else (sc.goal, world.goal_yaw)
    heads = np.array([yaw]) if yaw is not None else np.linspace(-math.pi, math.pi, 3600, endpoint=False)
    poses = np.column_stack([np.full(heads.size, end[0]), np.full(heads.size, end[1]), heads])
    clr, _ = oracle.clearance(posed(fp.points, poses))
    return {"end_oracle": float(clr.max()), "end_fits": bool(clr.max() > world.clearance),
            "end_yaw_given": yaw is not None}


# -- one world ------------------------------------------------------------------------------------
def _bent(curve: Any, centre: float, direction: np.ndarray, amount: float, sigma: float) -> Any:
    """``curve``'s knots moved by ``amount`` along ``direction``, a Gaussian bump about parameter
    ``centre`` (width ``sigma``), the ends kept."""
    from splinepath.curves.spline import PathSpline

    knots, params = np.asarray(curve.knots, dtype=float), np.asarray(curve.params, dtype=float)
    if len(knots) < 4:  # too few knots to bend: put some in
        params_new = np.linspace(params[0], params[-1], 9)
        knots, params = curve(params_new), params_new
    w = np.exp(-(((params - centre) / sigma) ** 2))
    w[0] = w[-1] = 0.0
    return PathSpline(knots + amount * w[:, None] * direction[None, :])


def check_curve(name: str, curve: Any, world: FuzzWorld, checker: Any, oracle: Oracle, *,
                swept: bool = False) -> dict[str, Any]:
    """Certify ``curve`` for the world's footprint and yaws; judge the verdict by the dense oracle
    (and the witness pose by the oracle); ``swept``: check a certified curve by
    ``verify.check_footprint``'s swept hulls too."""
    from splinepath.verify.footprint import certify_footprint

    fp, c = world.footprint, world.clearance
    t0 = time.perf_counter()
    cert = certify_footprint(curve, checker, fp, **world.yaws)
    row: dict[str, Any] = {"curve": name, "status": cert.status.value, "cert_s": time.perf_counter() - t0,
                           "lower": cert.min_clearance_lower, "seen": cert.min_clearance,
                           "intervals": cert.n_intervals, "length": float(curve.length())}
    t0 = time.perf_counter()
    poses, at = oracle_motion(np.asarray(curve.knots), np.asarray(curve.params), fp.radius,
                              world.start_yaw, world.goal_yaw)
    low, j, near, measured = oracle.motion_min(fp.points, poses, c)
    row.update(oracle=low, oracle_s=time.perf_counter() - t0, oracle_poses=int(len(poses)), oracle_measured=measured,
               oracle_at=[float(v) for v in poses[j]], oracle_param=float(at[j]), oracle_near=near)
    problems = []
    if cert.status.value == "certified":
        if colliding(low, c):
            problems.append(f"certified but the oracle's pose {poses[j].tolist()} keeps only {low:.6g} m "
                            f"(clearance {c:g}; 0: it meets an obstacle)")
        if lower_above(cert.min_clearance_lower, low):
            problems.append(f"proven lower bound {cert.min_clearance_lower:.9g} above the oracle's {low:.9g}")
        if swept:
            t0 = time.perf_counter()
            hulls = _swept_check(world.scenario, curve, fp, c, world.yaws)
            row.update(check_ok=bool(hulls.ok), check_min=float(hulls.min_clearance), check_s=time.perf_counter() - t0)
    elif cert.status.value == "collision":
        wit = cert.witness
        assert wit is not None
        wc, _ = oracle.clearance(posed(fp.points, np.array([[wit.x, wit.y, wit.yaw]])))
        row["witness_oracle"] = float(wc[0])
        if not witness_holds(float(wc[0]), c):
            problems.append(f"witness pose ({wit.x:.6g}, {wit.y:.6g}, {wit.yaw:.6g}) keeps {wc[0]:.6g} m by the oracle")
    row["problems"] = problems
    return row


def run_world(seed: int, index: int, max_expansions: int = 600, min_resolution: float = 0.025,
              weight: float = 2.0) -> dict[str, Any]:
    """The pipeline on world ``(seed, index)`` and every check; a crash is recorded, not raised."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    row: dict[str, Any] = {"seed": seed, "index": index}
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        _run_world(seed, index, max_expansions, min_resolution, weight, row)
    except Exception as exc:  # a crash is a finding
        row.update(crash=f"{type(exc).__name__}: {exc}", trace=traceback.format_exc()[-1500:])
    row["total_s"], row["cpu_s"] = time.perf_counter() - t0, time.process_time() - c0
    return row


def _run_world(seed: int, index: int, max_expansions: int, min_resolution: float, weight: float,
               row: dict[str, Any]) -> dict[str, Any]:
    import shapely

    from splinepath.curves.spline import PathSpline
    from splinepath.planners.se2.hybrid_astar import pose_search
    from splinepath.world.collision import CollisionChecker

    t0 = time.perf_counter()
    world = fuzz_world(seed, index)
    sc, fp, c = world.scenario, world.footprint, world.clearance
    row.update(family=world.family, footprint=world.kind, vertices=[list(v) for v in fp.vertices], clearance=c,
               start_yaw=world.start_yaw, goal_yaw=world.goal_yaw, n_obstacles=len(sc.obstacles),
               inscribed_radius=fp.inscribed_radius, radius=fp.radius, width=body_width(fp),
               world_s=time.perf_counter() - t0)
    checker = CollisionChecker(sc, clearance=c)
    oracle = Oracle(sc)
    t0 = time.perf_counter()
    res = max(fp.inscribed_radius / 4.0, 1e-3 * sc.diagonal, min_resolution)  # the default, floored
    found = pose_search(checker, fp, sc.start, sc.goal, resolution=res, max_expansions=max_expansions, weight=weight,
                        **world.yaws)
    row.update(status=found.status.value, reason=found.reason, search_s=time.perf_counter() - t0,
               expansions=found.expansions, inscribed=found.inscribed_length, resolution=list(found.resolution))
    problems: list[str] = []
    curves: list[tuple[str, Any]] = [("line", PathSpline(np.array([sc.start, sc.goal])))]
    if found.found:
        clr, _ = oracle.clearance(posed(fp.points, found.poses))
        row["search_poses_min"] = float(clr.min())
        if colliding(float(clr.min()), c):
            problems.append(f"a pose of the search's motion keeps only {clr.min():.6g} m (clearance {c:g})")
        curve = found.curve()
        row.update(length=float(curve.length()), ratio=float(curve.length()) / found.inscribed_length)
        curves.insert(0, ("search", curve))
    elif found.status.value == "no_path":
        t0 = time.perf_counter()
        refuted = disc_path_exists(sc, fp.inscribed_radius + c)
        row.update(no_path_refuted=refuted, no_path_check_s=time.perf_counter() - t0)
        if refuted:
            problems.append("no path exists, but the inscribed disc has a grid path")
    elif found.status.value in ("invalid_start", "invalid_goal"):
        row.update(end_check(world, oracle, found.status.value))
    row["curves"] = []
    rng = np.random.default_rng([seed, index, 1])
    for name, curve in curves:
        rec = check_curve(name, curve, world, checker, oracle, swept=name == "search")
        if name == "search":
            rec["knots"] = np.asarray(curve.knots).tolist()
        row["curves"].append(rec)
        if name != "search":
            continue
        # bend the found curve toward its nearest obstacle: by its clearance and a little more (a
        # collision, mostly), and by a part of it (closer, still clear)
        poses, at = oracle_motion(np.asarray(curve.knots), np.asarray(curve.params), fp.radius, None, None)
        _, j, near, _ = oracle.motion_min(fp.points, poses, c)
        poly = shapely.Polygon(posed(fp.points, poses[j:j + 1])[0])
        if near < 0 and len(oracle.geoms):
            near = int(np.argmin(shapely.distance(poly, oracle.geoms) - oracle.offsets))
        if near >= 0:
            line = np.asarray(shapely.shortest_line(poly, oracle.geoms[near]).coords)
            gap = float(shapely.distance(poly, oracle.geoms[near]) - oracle.offsets[near])
            u = line[1] - line[0]
            u = u / np.hypot(*u) if np.hypot(*u) > 0 else rng.normal(size=2)
        else:
            gap, u = 0.3, rng.normal(size=2)
        u = u / np.hypot(*u)
        sigma = float(rng.uniform(0.2, 0.8))
        for tag, amount in (("bent in", gap - c + float(rng.uniform(0.002, 0.04))),
                            ("bent near", (gap - c) * float(rng.uniform(0.3, 0.95)))):
            if amount > 0:
                row["curves"].append(check_curve(tag, _bent(curve, float(at[j]), u, amount, sigma), world, checker,
                                                 oracle))
        # its knots jittered by 0.5-5 cm: kinks, quick swings of the heading (the rotation bound's test)
        knots = np.asarray(curve.knots, dtype=float).copy()
        if len(knots) < 4:
            knots = curve(np.linspace(0.0, curve.duration, 9))
        knots[1:-1] += rng.normal(0.0, float(rng.uniform(0.005, 0.05)), knots[1:-1].shape)
        row["curves"].append(check_curve("wiggle", PathSpline(knots), world, checker, oracle))
    for rec in row["curves"]:
        problems += [f"{rec['curve']}: {p}" for p in rec["problems"]]
    row["problems"] = problems
    return row


# -- the report -----------------------------------------------------------------------------------
def _q(values: list[float], q: float) -> float:
    return float(np.quantile(values, q)) if values else math.nan


def summary(rows: list[dict[str, Any]]) -> str:
    """The figures of ``rows`` (``run_world``'s), as Markdown."""
    out = []
    ok = [r for r in rows if "crash" not in r]
    crashes = [r for r in rows if "crash" in r]
    status: dict[str, int] = {}
    for r in ok:
        status[r["status"]] = status.get(r["status"], 0) + 1
    out.append(f"{len(rows)} worlds; search status: " + ", ".join(f"{k} {v}" for k, v in sorted(status.items()))
               + (f"; crashes {len(crashes)}" if crashes else ""))
    fam: dict[str, dict[str, int]] = {}
    for r in ok:
        d = fam.setdefault(f"{r['family']}", {})
        d[r["status"]] = d.get(r["status"], 0) + 1
    out.append("\n| family | " + " | ".join(sorted(status)) + " |\n|---|" + "---|" * len(status))
    for f, d in sorted(fam.items()):
        out.append(f"| {f} | " + " | ".join(str(d.get(s, 0)) for s in sorted(status)) + " |")
    found = [r for r in ok if r["status"] == "found"]
    search_curves = [c for r in found for c in r["curves"] if c["curve"] == "search"]
    n_cert = sum(c["status"] == "certified" for c in search_curves)
    out.append(f"\nfound paths certified: {n_cert}/{len(search_curves)}"
               + (f" ({100 * n_cert / len(search_curves):.1f} %)" if search_curves else "")
               + "; not certified: " + ", ".join(f"{s} {sum(c['status'] == s for c in search_curves)}"
                                                 for s in ("collision", "undecided")))
    hull = [c for c in search_curves if "check_ok" in c]
    out.append(f"swept hulls (verify.check_footprint) on the certified found curves: {sum(c['check_ok'] for c in hull)}"
               f"/{len(hull)} pass")
    # every certified curve against the oracle
    out.append("\n| curve | certified | collision | undecided | certified but colliding | "
               "lower bound above the oracle | false witness | clear by > 2 mm, not certified | "
               "colliding by > 2 mm, not a collision |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    for name in ("search", "bent near", "bent in", "wiggle", "line"):
        cs = [(r, c) for r in ok for c in r["curves"] if c["curve"] == name]
        cnt = {s: sum(c["status"] == s for _, c in cs) for s in ("certified", "collision", "undecided")}
        # judged again from the numbers (rows of an older judge too)
        bad = sum(c["status"] == "certified" and colliding(c["oracle"], r["clearance"]) for r, c in cs)
        above = sum(c["status"] == "certified" and lower_above(c["lower"], c["oracle"]) for r, c in cs)
        wit = sum(c["status"] == "collision" and not witness_holds(c["witness_oracle"], r["clearance"]) for r, c in cs)
        shy = sum(c["status"] != "certified" and c["oracle"] > r["clearance"] + 2e-3 for r, c in cs)
        blind = sum(c["status"] != "collision" and c["oracle"] < r["clearance"] - 2e-3 for r, c in cs)
        out.append(f"| {name} | {cnt['certified']} | {cnt['collision']} | {cnt['undecided']} | {bad} | {above} | "
                   f"{wit} | {shy} | {blind} |")
    search_bad = sum(colliding(r["search_poses_min"], r["clearance"]) for r in found)
    out.append(f"\nsearch motions with a pose the oracle finds within the clearance: {search_bad}/{len(found)}")
    np_rows = [r for r in ok if r["status"] == "no_path"]
    out.append(f"no path exists (proven): {len(np_rows)}; refuted by the inscribed disc's grid flood fill: "
               f"{sum(r.get('no_path_refuted') is True for r in np_rows)}; consistent (no grid path): "
               f"{sum(r.get('no_path_refuted') is False for r in np_rows)}; an end not free on the grid: "
               f"{sum(r.get('no_path_refuted') is None for r in np_rows)}")
    ends = [r for r in ok if r["status"] in ("invalid_start", "invalid_goal")]
    if ends and all("end_fits" in r for r in ends):
        fits = [r for r in ends if r["end_fits"]]
        out.append(f"invalid start / goal: {len(ends)}; the footprint keeps the clearance there by the oracle (at the "
                   f"given yaw or some heading): {len(fits)} (yaw given in {sum(r['end_yaw_given'] for r in fits)}; "
                   f"the search asks half a move more than the clearance)")
    problems = [(r["seed"], r["index"], p) for r in ok for p in r["problems"]]
    out.append(f"\nproblems: {len(problems)}" + "".join(f"\n  world {s}/{i}: {p}" for s, i, p in problems[:20]))
    for r in crashes[:5]:
        out.append(f"  crash in world {r['seed']}/{r['index']}: {r['crash']}")
    # worst cases
    cert = [(r, c) for r in ok for c in r["curves"] if c["status"] == "certified"]
    if cert:
        r, c = min(cert, key=lambda rc: rc[1]["oracle"] - rc[0]["clearance"])
        out.append(f"\nclosest certified: world {r['seed']}/{r['index']} ({r['family']}, {r['footprint']}), "
                   f"curve {c['curve']}: oracle {c['oracle']:.6f} m, proven >= {c['lower']:.6f} m, "
                   f"clearance {r['clearance']:g}")
        gaps = [c["oracle"] - c["lower"] for _, c in cert if c["oracle"] < 0.05]
        out.append(f"oracle minus proven lower bound (certified curves within 5 cm): median {_q(gaps, 0.5):.2e} m, "
                   f"max {max(gaps, default=math.nan):.2e} m")
    if ok:
        r = max(ok, key=lambda r: r["search_s"])
        out.append(f"slowest search: world {r['seed']}/{r['index']} ({r['family']}, {r['footprint']}), {r['status']}, "
                   f"{r['expansions']} poses, {r['search_s']:.2f} s")
    ratios = [(r["ratio"], r) for r in found if math.isfinite(r.get("ratio", math.nan))]
    if ratios:
        v, r = max(ratios, key=lambda x: x[0])
        out.append(f"found curve / inscribed disc's shortest path: median {_q([x for x, _ in ratios], 0.5):.4f}, "
                   f"90 % {_q([x for x, _ in ratios], 0.9):.4f}, max {v:.4f} (world {r['seed']}/{r['index']}, "
                   f"{r['family']}, {r['footprint']})")
    times = {"search_s": [r["search_s"] for r in ok], "total_s": [r["total_s"] for r in ok],
             "total CPU_s": [r["cpu_s"] for r in ok if "cpu_s" in r],
             "certificate_s": [c["cert_s"] for r in ok for c in r["curves"]],
             "oracle_s": [c["oracle_s"] for r in ok for c in r["curves"]]}
    out.append("\n| time, s | median | 90 % | max | sum |\n|---|---|---|---|---|")
    for k, v in times.items():
        out.append(f"| {k[:-2]} | {_q(v, 0.5):.3f} | {_q(v, 0.9):.3f} | {max(v, default=math.nan):.3f} | "
                   f"{sum(v):.1f} |")
    return "\n".join(out)


def _warm() -> None:
    """Compile every kernel once in this process (a small world through the whole pipeline)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    run_world(0, 5, 50)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--max-expansions", type=int, default=600, help="the search's budget of expanded poses")
    ap.add_argument("--min-resolution", type=float, default=0.025,
                    help="the search's cells at least this (metres; its default, r_in / 4, floored)")
    ap.add_argument("--weight", type=float, default=2.0,
                    help="the search's heuristic weight (its default 1.05 expands ~10 x more poses here)")
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument("--summary", action="store_true", help="only print the figures of --out")
    args = ap.parse_args()
    if args.summary:
        print(summary([json.loads(line) for line in args.out.read_text().splitlines() if line.strip()]))
        return
    args.out.parent.mkdir(parents=True, exist_ok=True)
    print(f"# {platform.machine()}, {os.cpu_count()} cores, load {os.getloadavg()[0]:.2f}; seed {args.seed}, "
          f"{args.worlds} worlds, max_expansions {args.max_expansions}, resolution >= {args.min_resolution} m, "
          f"weight {args.weight}, "
          f"jobs {args.jobs}", flush=True)
    t0 = time.perf_counter()
    rows: list[dict[str, Any]] = []
    idx = list(range(args.worlds))
    with args.out.open("w") as fh:
        def keep(row: dict[str, Any]) -> None:
            rows.append(row)
            fh.write(json.dumps(row) + "\n")
            fh.flush()
            if len(rows) % 50 == 0:
                print(f"{len(rows)}/{args.worlds} worlds, {time.perf_counter() - t0:.0f} s", flush=True)

        n = [args.max_expansions] * len(idx)
        res = [args.min_resolution] * len(idx)
        wts = [args.weight] * len(idx)
        if args.jobs > 1:
            with ProcessPoolExecutor(max_workers=args.jobs, initializer=_warm) as pool:
                for row in pool.map(run_world, [args.seed] * len(idx), idx, n, res, wts, chunksize=4):
                    keep(row)
        else:
            _warm()
            for row in map(run_world, [args.seed] * len(idx), idx, n, res, wts):
                keep(row)
    print(f"{len(rows)} worlds in {time.perf_counter() - t0:.0f} s (load {os.getloadavg()[0]:.2f})\n")
    print(summary(rows))


if __name__ == "__main__":
    sys.exit(main())
