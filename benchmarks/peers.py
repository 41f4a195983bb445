"""Peers side by side on a navigation mesh and its MovingAI queries, every answer checked exactly.

    python benchmarks/peers.py MESH SCEN [--limit N] [--spread] [--cell-centres] [--out DIR]
                               [--planners exact,certified,epf,astar,theta_star,gcs] [--resolution R]

The planners, on the same queries (the scen's; ``--cell-centres`` adds 0.5
to every coordinate: a grid benchmark's cells planned from their centres;
queries whose ends are not strictly inside the mesh's free space are
refused, for all):

* ``exact``: our exact front-end, ``tangent_search(checker, start, goal)`` on
  ``prepare(scenario).checker(0.0)``: the any-angle shortest path, the
  reference of every length here;
* ``certified``: ``splinepath.plan(scenario, world=world, seed=0)``, the
  certified curve (its length is the curve's, with the default turn radius);
* ``epf``: extremitypathfinder (``PolygonEnvironment``; not an extra: 2.7 pins
  numpy < 2, so install it with ``pip install --no-deps 'extremitypathfinder>=2.7.2,<2.9'
  'networkx>=3,<4'``; it runs on numpy 2), its environment stored from the mesh's free space (the union of
  the traversable faces: boundary counter-clockwise + holes clockwise; one
  environment per connected part);
* ``astar`` / ``theta_star``: our grid A* (8-connected) and Lazy Theta* on
  the same checker, at ``--resolution`` (default 1, a grid map's cell, with
  ``--cell-centres``; else the planners' own default, the longer side / 200);
* ``gcs``: Drake's GCS (``splinepath.planners.peers.gcs``, the ``gcs``
  extra) on its own IRIS regions (budget 40); skipped with a line when pydrake is absent;
* ``gcs_faces``: the same GCS on the mesh's own convex faces as its regions (complete: they
  cover the free space), each kept ``1e-4 x`` the domain's diagonal off the walls (the edges it
  shares with no other face), joined where two faces share an edge; for meshes of a few hundred
  faces (Drake's convex relaxation grows with them).

Prepare time: ours is the world (obstacles from the mesh, ``prepare``, the
precision check, the checker) plus the first query (which builds the
front-end's circles); extremitypathfinder's is storing its environment (its
visibility graph) plus its first query; the grid planners have none (each
query lays its grid). The kernels of both are compiled before any timing
(``splinepath warmup``; a tiny extremitypathfinder world). Then every planner
runs the N queries, each timed (median, p90, max).

Every answer is checked: its polyline's length against the exact one (ratio),
its validity by ``benchmarks/_judge.py`` (our exact ``segments_valid``; a
path that only grazes corners or runs along walls is accepted, one that cuts
a wall or slips through a zero-width pinch is wrong), and against the scen's
length (an any-angle path is no longer than the octile one of a grid
benchmark, nor than a mesh benchmark's own optimum). A "no path" where the
exact front-end found one is wrong too. Prints a Markdown table; writes one
row per query and planner (``peers_<mesh>_queries.csv``) and the table's rows
(``peers_<mesh>_summary.csv``) under ``--out`` (default a new temporary folder).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import math
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np
import shapely
from shapely.geometry.polygon import orient

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _judge import Judge  # noqa: E402

import splinepath  # noqa: E402
from splinepath import plan  # noqa: E402
from splinepath.errors import ScenarioError, SplinepathError  # noqa: E402
from splinepath.experiments.scen import ScenQuery, load_scen, mesh_world, within  # noqa: E402
from splinepath.planners import PlannerStatus, get_planner  # noqa: E402
from splinepath.planners.exact.visibility import circumscribed_polyline, tangent_search  # noqa: E402
from splinepath.world.navmesh import check_on_mesh, load_mesh  # noqa: E402

PLANNER_NAMES = ("exact", "certified", "epf", "astar", "theta_star", "gcs", "gcs_faces")
#: a peer's length within this of the exact one (relative) is the same length
LENGTH_RTOL = 1e-6


@dataclasses.dataclass
class Answer:
    status: str  # found, no_path, not_found, error
    length: float = math.nan
    points: Any = None
    time_s: float = 0.0
    reason: str = ""
    certified: bool | None = None
    raw_rejected: int = 0  # exact: segments of TangentPath.points (tangent points) segments_valid rejects


@dataclasses.dataclass
class Runner:
    name: str
    label: str
    version: str
    prepare_s: float
    query: Callable[[ScenQuery], Answer]


def polyline_length(pts: Any) -> float:
    p = np.asarray(pts, dtype=float).reshape(-1, 2)
    return float(np.hypot(*np.diff(p, axis=0).T).sum()) if len(p) > 1 else 0.0


def load_average() -> float:
    try:
        return os.getloadavg()[0]
    except OSError:
        return math.nan


def git_commit() -> str:
    try:
        here = os.path.dirname(os.path.abspath(__file__))
        return subprocess.run(["git", "-C", here, "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def pick(queries: list[ScenQuery], limit: int | None, spread: bool) -> list[ScenQuery]:
    if limit is None or limit >= len(queries):
        return queries
    if not spread:
        return queries[:limit]
    idx = np.unique(np.linspace(0, len(queries) - 1, limit).round().astype(int))
    return [queries[i] for i in idx]


# -- ours ---------------------------------------------------------------------
def ours(mesh: Any, first: ScenQuery) -> tuple[Runner, Runner, Any, Any]:
    t0 = time.perf_counter()
    base, world = mesh_world(mesh)
    checker = world.checker(0.0)
    tangent_search(checker, np.asarray(first.start), np.asarray(first.goal))
    prepare_s = time.perf_counter() - t0

    def exact(q: ScenQuery) -> Answer:
        t = time.perf_counter()
        res = tangent_search(checker, np.asarray(q.start), np.asarray(q.goal))
        dt = time.perf_counter() - t
        if res.status is PlannerStatus.FOUND:
            raw = np.asarray(res.points, dtype=float)
            rejected = int((~checker.segments_valid(raw[:-1], raw[1:])).sum()) if len(raw) > 1 else 0
            return Answer("found", float(res.length), circumscribed_polyline(res), dt, raw_rejected=rejected)
        return Answer("no_path" if res.status is PlannerStatus.NO_PATH else "not_found", time_s=dt,
                      reason=res.status.value)

    def certified(q: ScenQuery) -> Answer:
        t = time.perf_counter()
        try:
            r = plan(base.replace(start=q.start, goal=q.goal), world=world, seed=0)
        except SplinepathError as exc:
            return Answer("no_path" if "no path" in str(exc).lower() else "error", time_s=time.perf_counter() - t,
                          reason=str(exc)[:200])
        dt = time.perf_counter() - t
        return Answer("found", float(r.metrics.length), None, dt, certified=bool(r.collision_free))

    # the certified plan's first query builds what the front-end's did not (the fit's kernels are warm)
    t0 = time.perf_counter()
    certified(first)
    cert_first = time.perf_counter() - t0
    v = splinepath.__version__
    return (Runner("exact", "splinepath exact front-end (tangent_search)", v, prepare_s, exact),
            Runner("certified", "splinepath certified plan (plan, seed 0)", v, prepare_s + cert_first, certified),
            world, checker)


# -- extremitypathfinder ------------------------------------------------------
def epf_runner(free: Any, first: ScenQuery) -> Runner | str:
    try:
        from importlib.metadata import version

        from extremitypathfinder import PolygonEnvironment
    except ImportError:
        return ("extremitypathfinder: skipped (not installed: pip install --no-deps 'extremitypathfinder>=2.7.2,<2.9' "
                "'networkx>=3,<4'; not an extra: 2.7 pins numpy < 2, and 2.8 needs Python 3.12)")
    warm = PolygonEnvironment()  # compile its numba kernels outside the timing (cache=True: loaded if cached)
    warm.store([(0.0, 0.0), (4.0, 0.0), (4.0, 4.0), (0.0, 4.0)], [[(1.0, 1.0), (1.0, 2.0), (2.0, 2.0), (2.0, 1.0)]])
    warm.find_shortest_path((0.5, 0.5), (3.5, 3.5))
    t0 = time.perf_counter()
    parts = [orient(p, sign=1.0) for p in shapely.get_parts(free)]  # exterior counter-clockwise, holes clockwise
    envs = []
    for p in parts:
        env = PolygonEnvironment()
        env.store(np.asarray(p.exterior.coords)[:-1], [np.asarray(r.coords)[:-1] for r in p.interiors])
        envs.append(env)
    shapely.prepare(parts)

    def query(q: ScenQuery) -> Answer:
        t = time.perf_counter()
        home = np.flatnonzero(shapely.covers(parts, shapely.Point(q.start)))
        if home.size == 0 or not shapely.covers(parts[home[0]], shapely.Point(q.goal)):
            return Answer("no_path", time_s=time.perf_counter() - t, reason="start and goal in different parts")
        try:
            path, length = envs[home[0]].find_shortest_path(q.start, q.goal)
        except Exception as exc:  # a peer's failure is data  # noqa: BLE001
            return Answer("error", time_s=time.perf_counter() - t, reason=f"{type(exc).__name__}: {exc}"[:200])
        dt = time.perf_counter() - t
        if not path:
            return Answer("no_path", time_s=dt)
        return Answer("found", polyline_length(path), np.asarray(path, dtype=float), dt,
                      reason=f"its length {length!r}")

    query(first)
    prepare_s = time.perf_counter() - t0
    n_v = sum(len(p.exterior.coords) - 1 + sum(len(r.coords) - 1 for r in p.interiors) for p in parts)
    return Runner("epf", f"extremitypathfinder ({len(parts)} part(s), {n_v} vertices)", version("extremitypathfinder"),
                  prepare_s, query)


# -- grid planners and GCS ------------------------------------------------------
def registry_runner(name: str, label: str, checker: Any, planner: str | None = None, **kw: Any) -> Runner:
    planner_fn = get_planner(planner or name)

    def query(q: ScenQuery) -> Answer:
        t = time.perf_counter()
        res = planner_fn(checker, np.asarray(q.start), np.asarray(q.goal), **kw)
        dt = time.perf_counter() - t
        if res.status is PlannerStatus.FOUND:
            return Answer("found", polyline_length(res.path), res.path, dt)
        status = "no_path" if res.status is PlannerStatus.NO_PATH else "not_found"
        return Answer(status, time_s=dt, reason=f"{res.status.value}: {res.reason}"[:200])

    return Runner(name, label, splinepath.__version__, 0.0, query)


def gcs_runner(checker: Any) -> Runner | str:
    try:
        import pydrake  # noqa: F401
    except ImportError:
        return "GCS: skipped (pydrake not installed: pip install -e '.[gcs]')"
    from importlib.metadata import version

    r = registry_runner("gcs", "Drake GCS (IRIS regions, budget 40)", checker, rng=0)
    r.version = version("drake")
    return r


def face_regions(mesh: Any, margin: float) -> tuple[list[Any], Any]:
    """The traversable faces, each kept ``margin`` off its walls, and the pairs that share an edge."""
    idx = np.flatnonzero(mesh.traversable)
    sides: dict[tuple[int, int], list[int]] = {}
    loops = []
    for k, f in enumerate(idx):
        vs = mesh.face_vertices[mesh.face_start[f]:mesh.face_start[f + 1]]
        loops.append(vs)
        for a, b in zip(vs, np.roll(vs, -1)):
            sides.setdefault((min(int(a), int(b)), max(int(a), int(b))), []).append(k)
    on_wall = {v for key, ks in sides.items() if len(ks) == 1 for v in key}
    regions = []

    def cut(poly: Any, o: Any, n: Any, big: float) -> Any:  # keep the side of the line through o that n points to
        d = np.array([n[1], -n[0]])
        return poly.intersection(shapely.Polygon([o - big * d, o + big * d, o + big * d + big * n, o - big * d + big * n]))

    for vs in loops:
        pts = mesh.vertices[vs]
        if shapely.Polygon(pts).exterior.is_ccw is False:
            vs, pts = vs[::-1], pts[::-1]
        poly = shapely.Polygon(pts)
        big = 10.0 * (np.ptp(pts, axis=0).max() + margin)
        centre = pts.mean(axis=0)
        walls = [len(sides[(min(int(a), int(b)), max(int(a), int(b)))]) == 1 for a, b in zip(vs, np.roll(vs, -1))]
        for k, (p, q) in enumerate(zip(pts, np.roll(pts, -1, axis=0))):
            if walls[k]:  # shared with no other face: a wall, kept off by the margin
                d = (q - p) / np.hypot(*(q - p))
                n = np.array([-d[1], d[0]])  # inward (counter-clockwise outline)
                poly = cut(poly, p + margin * n, n, big)
            if int(vs[k]) in on_wall and not walls[k] and not walls[k - 1]:  # a wall touches this corner only
                n = (centre - p) / np.hypot(*(centre - p))
                poly = cut(poly, p + margin * n, n, big)
        if poly.area > 0:
            regions.append(np.asarray(orient(poly, 1.0).exterior.coords)[:-1])
        else:
            regions.append(None)
    keep = [k for k, r in enumerate(regions) if r is not None]
    renum = {k: i for i, k in enumerate(keep)}
    pairs = sorted({(renum[ks[0]], renum[ks[1]]) for ks in sides.values() if len(ks) == 2
                    and ks[0] in renum and ks[1] in renum})
    return [regions[k] for k in keep], np.array(pairs, dtype=np.int64).reshape(-1, 2)


def gcs_faces_runner(checker: Any, mesh: Any) -> Runner | str:
    try:
        import pydrake  # noqa: F401
    except ImportError:
        return "GCS on the faces: skipped (pydrake not installed: pip install -e '.[gcs]')"
    from importlib.metadata import version

    t = time.perf_counter()
    regions, pairs = face_regions(mesh, 1e-4 * checker.diagonal)
    r = registry_runner("gcs_faces", f"Drake GCS on the mesh's {len(regions)} faces", checker, rng=0,
                        regions=regions, region_edges=pairs, planner="gcs")
    r.version, r.prepare_s = version("drake"), time.perf_counter() - t
    return r


# -- the run --------------------------------------------------------------------
def judge_row(ans: Answer, exact: Answer, q: ScenQuery, judge: Judge, rtol: float) -> dict[str, Any]:
    row: dict[str, Any] = {"status": ans.status, "length": ans.length, "time_s": ans.time_s, "reason": ans.reason,
                           "raw_rejected": ans.raw_rejected,
                           "verdict": "", "depth": 0.0, "where": "", "ratio": math.nan, "within_scen": ""}
    if ans.status == "found":
        if ans.certified is not None:
            row["verdict"] = "certified" if ans.certified else "not_certified"
        else:
            v = judge(ans.points)
            row.update(verdict=v.kind, depth=v.depth, where="" if v.where is None else f"{v.where[0]!r} {v.where[1]!r}")
        if exact.status == "found" and exact.length > 0:
            row["ratio"] = ans.length / exact.length
        elif exact.status == "found":
            row["ratio"] = 1.0 if ans.length == 0 else math.inf
        row["within_scen"] = int(within(ans.length, q, rtol))
    wrong = ""
    if ans.status == "found" and row["verdict"] in ("wall", "pinch"):
        wrong = row["verdict"]
    elif ans.status == "found" and exact.status == "no_path":
        wrong = "path where none exists"
    elif ans.status != "found" and exact.status == "found":
        wrong = "missed"
    row["wrong"] = wrong
    row["longer"] = int(ans.status == "found" and row["ratio"] > 1 + LENGTH_RTOL)
    row["shorter"] = int(ans.status == "found" and row["ratio"] < 1 - LENGTH_RTOL)
    return row


def summarize(runner: Runner, rows: list[dict[str, Any]]) -> dict[str, Any]:
    times = np.array([r["time_s"] for r in rows])
    found = [r for r in rows if r["status"] == "found"]
    ratios = np.array([r["ratio"] for r in found if not math.isnan(r["ratio"])])
    wrong = [r for r in rows if r["wrong"]]
    worst = ""
    if wrong:
        walls = [r for r in wrong if r["wrong"] == "wall"]
        w = max(walls, key=lambda r: r["depth"]) if walls else min(wrong, key=lambda r: r["ratio"] if
                                                                  not math.isnan(r["ratio"]) else math.inf)
        worst = (f"q{w['id']}: {w['wrong']}" + (f" {w['depth']:.3g} deep" if w["wrong"] == "wall" else "")
                 + (f", length x{w['ratio']:.4f}" if not math.isnan(w["ratio"]) else "")
                 + (f" at ({w['where']})" if w["where"] else ""))
    verdicts = {k: sum(r["verdict"] == k for r in found) for k in ("valid", "touches", "certified", "not_certified")}
    return {
        "planner": runner.name, "label": runner.label, "version": runner.version,
        "prepare_s": runner.prepare_s, "queries": len(rows), "found": len(found),
        "no_path": sum(r["status"] == "no_path" for r in rows),
        "not_found_or_error": sum(r["status"] in ("not_found", "error") for r in rows),
        "median_s": float(np.median(times)), "p90_s": float(np.percentile(times, 90)), "max_s": float(times.max()),
        "ratio_median": float(np.median(ratios)) if ratios.size else math.nan,
        "ratio_min": float(ratios.min()) if ratios.size else math.nan,
        "ratio_max": float(ratios.max()) if ratios.size else math.nan,
        "longer": sum(r["longer"] for r in rows), "shorter": sum(r["shorter"] for r in rows),
        **verdicts, "wrong": len(wrong),
        "wrong_wall": sum(r["wrong"] == "wall" for r in wrong), "wrong_pinch": sum(r["wrong"] == "pinch" for r in wrong),
        "wrong_missed": sum(r["wrong"] == "missed" for r in wrong), "worst": worst,
        "within_scen": sum(r["within_scen"] == 1 for r in found),
    }


def table(summaries: list[dict[str, Any]]) -> str:
    head = ("| planner | prepare, s | answered | median / p90 / max per query, s | length / exact: median (min-max) "
            "| longer / shorter than exact | valid / grazing | wrong (wall, pinch, missed) | worst wrong | <= scen length |")
    lines = [head, "|" + "---|" * 10]
    for s in summaries:
        check = (f"{s['certified']} certified" if s["planner"] == "certified" else
                 f"{s['valid']} / {s['touches']}")
        ratio = (f"{s['ratio_median']:.6f} ({s['ratio_min']:.6f}-{s['ratio_max']:.6f})"
                 if not math.isnan(s["ratio_median"]) else "-")
        lines.append(
            f"| {s['label']} {s['version']} | {s['prepare_s']:.3g} | {s['found']}/{s['queries']} "
            f"| {s['median_s']:.3g} / {s['p90_s']:.3g} / {s['max_s']:.3g} | {ratio} | {s['longer']} / {s['shorter']} | {check} "
            f"| {s['wrong']} ({s['wrong_wall']}, {s['wrong_pinch']}, {s['wrong_missed']}) | {s['worst'] or '-'} "
            f"| {s['within_scen']}/{s['found']} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("mesh", type=Path)
    ap.add_argument("scen", type=Path)
    ap.add_argument("--limit", type=int, default=None, help="plan only N queries (the first N, or --spread)")
    ap.add_argument("--spread", action="store_true", help="with --limit: N queries evenly through the file")
    ap.add_argument("--cell-centres", action="store_true", help="add 0.5 to every query coordinate")
    ap.add_argument("--resolution", type=float, default=None, help="the grid planners' cell side")
    ap.add_argument("--planners", default=",".join(PLANNER_NAMES), help="comma-separated subset of " +
                    ", ".join(PLANNER_NAMES) + " (exact always runs: it is the reference)")
    ap.add_argument("--rtol", type=float, default=1e-7, help="relative slack of '<= scen length'")
    ap.add_argument("--out", type=Path, default=None, help="folder of the CSVs (default: a new temporary one)")
    args = ap.parse_args(argv)
    chosen = [p.strip() for p in args.planners.split(",") if p.strip()]
    unknown = sorted(set(chosen) - set(PLANNER_NAMES))
    if unknown:
        ap.error(f"unknown planner(s) {', '.join(unknown)}; choose among {', '.join(PLANNER_NAMES)}")
    if args.limit is not None and args.limit < 1:
        ap.error(f"--limit must be >= 1, got {args.limit}")
    try:
        mesh = load_mesh(args.mesh)
        queries = load_scen(args.scen)
    except SplinepathError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    free = mesh.free_space()
    union_s = time.perf_counter() - t0
    off = 0.5 if args.cell_centres else 0.0
    picked = pick(queries, args.limit, args.spread)
    todo, refused = [], 0
    for q in picked:
        q = dataclasses.replace(q, start=(q.start[0] + off, q.start[1] + off), goal=(q.goal[0] + off, q.goal[1] + off))
        try:
            check_on_mesh(mesh, "start", q.start)
            check_on_mesh(mesh, "goal", q.goal)
        except ScenarioError:
            refused += 1
            continue
        if q.start != q.goal:
            todo.append(q)
    if not todo:
        print("error: no query with both ends strictly inside the free space", file=sys.stderr)
        return 2
    load_before = load_average()
    subprocess.run([sys.executable, "-m", "splinepath", "warmup"], check=True, stdout=subprocess.DEVNULL)
    exact_r, cert_r, world, checker = ours(mesh, todo[0])
    resolution = args.resolution if args.resolution is not None else (1.0 if args.cell_centres else None)
    runners: list[Runner] = [exact_r]
    notes: list[str] = []
    for name in chosen:
        if name == "certified":
            runners.append(cert_r)
        elif name == "epf":
            r = epf_runner(free, todo[0])
            runners.append(r) if isinstance(r, Runner) else notes.append(r)
        elif name in ("astar", "theta_star"):
            label = "grid A* (8-connected)" if name == "astar" else "grid Lazy Theta*"
            res = "default" if resolution is None else f"{resolution:g}"
            kw = {} if resolution is None else {"resolution": resolution}
            get_planner(name)(checker, np.asarray(todo[0].start), np.asarray(todo[0].goal), budget=10, **kw)  # warm
            runners.append(registry_runner(name, f"{label}, cell {res}", checker, **kw))
        elif name == "gcs":
            r = gcs_runner(checker)
            runners.append(r) if isinstance(r, Runner) else notes.append(r)
        elif name == "gcs_faces":
            r = gcs_faces_runner(checker, mesh)
            runners.append(r) if isinstance(r, Runner) else notes.append(r)
    judge = Judge(free, checker)
    answers: dict[str, list[Answer]] = {r.name: [] for r in runners}
    for r in runners:
        for q in todo:
            answers[r.name].append(r.query(q))
        print(f"{r.name}: {len(todo)} queries, {sum(a.time_s for a in answers[r.name]):.1f} s", file=sys.stderr)
    load_after = load_average()
    rows_by: dict[str, list[dict[str, Any]]] = {}
    flat: list[dict[str, Any]] = []
    for r in runners:
        rows_by[r.name] = []
        for q, ans, ex in zip(todo, answers[r.name], answers["exact"]):
            row = {"planner": r.name, "id": q.id, "start_x": q.start[0], "start_y": q.start[1], "goal_x": q.goal[0],
                   "goal_y": q.goal[1], "scen_length": q.length, "exact_length": ex.length,
                   **judge_row(ans, ex, q, judge, args.rtol)}
            rows_by[r.name].append(row)
            flat.append(row)
    summaries = [summarize(r, rows_by[r.name]) for r in runners]
    stem = args.mesh.name.removesuffix(".mesh")
    host = f"{platform.node()} ({platform.machine()}, {os.cpu_count()} cpu, Python {platform.python_version()})"
    head = [
        f"splinepath {splinepath.__version__} (commit {git_commit()}) | {datetime.now(timezone.utc).isoformat(timespec='seconds')} | {host}",
        f"mesh {args.mesh}: {mesh.vertices.shape[0]} vertices, {mesh.n_faces} faces; free space: "
        f"{len(shapely.get_parts(free))} part(s), {sum(len(p.interiors) for p in shapely.get_parts(free))} holes, "
        f"union of the faces {union_s:.3g} s",
        f"scen {args.scen}: {len(picked)} of {len(queries)} queries{' (spread)' if args.spread and args.limit else ''}"
        f"{', cell centres (+0.5)' if off else ''}: {len(todo)} planned, {refused} refused (an end not strictly "
        f"inside the free space), {len(picked) - refused - len(todo)} with start = goal",
        f"load average (1 min) {load_before:.2f} before, {load_after:.2f} after",
    ]
    raw = [r for r in rows_by["exact"] if r["raw_rejected"]]
    notes.append(f"exact front-end: lengths are TangentPath.length; the polyline judged is circumscribed_polyline "
                 f"(what the 'visibility' planner returns); its raw tangent-point polyline (TangentPath.points) has "
                 f"segments that segments_valid rejects in {len(raw)} of {len(todo)} queries"
                 + (f" ({', '.join('q' + str(r['id']) for r in raw[:8])})" if raw else ""))
    text = "\n".join(head + notes + ["", table(summaries)])
    print(text)
    out = args.out or Path(tempfile.mkdtemp(prefix="splinepath-peers-"))
    out.mkdir(parents=True, exist_ok=True)
    qpath, spath = out / f"peers_{stem}_queries.csv", out / f"peers_{stem}_summary.csv"
    with open(qpath, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(flat[0]))
        w.writeheader()
        w.writerows(flat)
    with open(spath, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["mesh", "host", "date"] + list(summaries[0]))
        w.writeheader()
        for s in summaries:
            w.writerow({"mesh": stem, "host": platform.node(), "date": head[0].split(" | ")[1], **s})
    print(f"\nwrote {qpath} and {spath}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
