"""The benchmarks' query files (MovingAI ``.scen``) planned as a batch on a navigation mesh.

A ``.scen`` file is ``version 1`` and then one query a line, nine fields
separated by whitespace::

    bucket  map  width  height  start_x  start_y  goal_x  goal_y  optimal_length

For the grid benchmarks ``optimal_length`` is the 8-connected (octile) grid
optimum; for the mesh benchmarks the any-angle optimum. Either way the
any-angle shortest path is no longer: :func:`run_scen` plans every query on
one prepared world and :func:`summarize` counts the queries whose exact
front-end length exceeds the file's length, beyond the file's rounding
(half a unit of its last printed digit) and ``rtol`` relative, as failures.
Coordinates are the mesh's (Polyanya reads them so: no offset, no flip).
"""

from __future__ import annotations

import dataclasses
import math
import os
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import NoPathExists, NoPathFound, ScenarioError, SplinepathError
from ..world.validation import read_text

if TYPE_CHECKING:
    from ..world.collision import PreparedWorld
    from ..world.navmesh import NavMesh
    from ..world.scenario import Scenario

#: the relative slack of the length test, beyond the file's rounding: the exact front-end rounds
#: corners at 1e-9 of the diagonal, so its lengths are exact to about 1e-8 (iron harvest: 98 of 100
#: queries about 1e-8 over the polyline through the mesh's vertices)
DEFAULT_RTOL = 1e-7

#: the columns of the CSV, in order
CSV_COLUMNS = ("id", "start_x", "start_y", "goal_x", "goal_y", "scen_length", "front_end_length",
               "certified_length", "status", "within_scen", "time_s", "reason")


@dataclass(frozen=True)
class ScenQuery:
    """One line of a ``.scen`` file.

    Attributes
    ----------
    id : int
        Its index among the queries, from 0.
    bucket : int
    map : str
    start, goal : (x, y)
    length : float
        The file's optimal length.
    rounding : float
        Half a unit of the length's last printed digit (0 when it is printed with an exponent).
    """

    id: int
    bucket: int
    map: str
    start: tuple[float, float]
    goal: tuple[float, float]
    length: float
    rounding: float


def _rounding(word: str) -> float:
    if "e" in word.lower() or "." not in word:
        return 0.5 if word.lstrip("+-").isdigit() else 0.0
    return 0.5 * 10.0 ** -len(word.split(".", 1)[1])


def read_scen(text: str, *, source: str = "") -> list[ScenQuery]:
    """Parse a ``.scen`` file's text (see the module).

    Raises
    ------
    ScenarioError
        One sentence naming the line and what is wrong with it.
    """
    where = f"scen {source}" if source else "scen"
    lines = text.splitlines()
    head = lines[0].split() if lines else []
    if len(head) != 2 or head[0] != "version" or head[1] not in ("1", "1.0"):
        raise ScenarioError(f"{where} must start with the line 'version 1', got {(lines[0] if lines else '')[:40]!r}")
    out: list[ScenQuery] = []
    for k, line in enumerate(lines[1:], start=2):
        fields = line.split()
        if not fields:
            continue
        if len(fields) != 9:
            raise ScenarioError(f"{where} line {k} has {len(fields)} fields; a query has 9 "
                                "(bucket map width height start_x start_y goal_x goal_y length)")
        try:
            bucket = int(fields[0])
            nums = [float(w) for w in fields[4:]]
        except ValueError:
            raise ScenarioError(f"{where} line {k}: the bucket must be a whole number and the last five fields "
                                "numbers") from None
        if not all(math.isfinite(v) for v in nums) or nums[4] < 0:
            raise ScenarioError(f"{where} line {k}: the coordinates must be finite and the length finite and >= 0")
        out.append(ScenQuery(len(out), bucket, fields[1], (nums[0], nums[1]), (nums[2], nums[3]), nums[4],
                             _rounding(fields[8])))
    if not out:
        raise ScenarioError(f"{where} holds no query")
    return out


def load_scen(path: str | os.PathLike[str]) -> list[ScenQuery]:
    """Read a ``.scen`` file (:func:`read_scen`); an unreadable file is one sentence too."""
    return read_scen(read_text(path, "scen file", ScenarioError), source=os.fspath(path))


@dataclass(frozen=True)
class ScenRow:
    """The outcome of one query.

    Attributes
    ----------
    query : ScenQuery
    status : str
        ``certified`` (a curve certified collision-free), ``not_certified`` (a curve, not proven),
        ``front_end`` (``front_end_only``: the exact path found), ``no_path`` (proven none),
        ``not_found``, ``refused`` (an end off the free space or on its edge) or ``error``.
    front_end_length, certified_length : float
        NaN where there is none (the certified length: the curve's, also when not certified).
    within_scen : bool or None
        Whether the front-end length is within the file's length (see the module); None without one.
    time_s : float
        The query's wall time: the scenario, the plan and its checks.
    reason : str
        Why there is no length, or ''.
    """

    query: ScenQuery
    status: str
    front_end_length: float
    certified_length: float
    within_scen: bool | None
    time_s: float
    reason: str = ""

    @property
    def failed(self) -> bool:
        """The query has a path in the file but not here, or a longer one here."""
        return self.within_scen is False or self.status in ("no_path", "not_found", "error")


def within(length: float, query: ScenQuery, rtol: float = DEFAULT_RTOL) -> bool:
    """Whether ``length`` is no longer than the query's length, beyond its rounding and ``rtol``."""
    return length <= query.length + query.rounding + rtol * max(query.length, 1.0)


@dataclass(frozen=True)
class ScenBatch:
    """A batch's outcome: one row per query, and the time to prepare the world once (seconds)."""

    rows: list[ScenRow]
    prepare_s: float


def mesh_world(mesh: NavMesh) -> tuple[Scenario, PreparedWorld]:
    """A scenario of ``mesh`` (its ends two points inside it, for queries to replace) and its world,
    prepared, its coordinates' precision checked once for every query."""
    from ..world.collision import prepare
    from ..world.navmesh import scenario_from_mesh

    inside = mesh.interior_points(2)
    base = scenario_from_mesh(mesh, inside[0], inside[1])
    world = prepare(base)
    base.check_precision()
    world.precision_checked = True
    return base, world


def run_scen(
    mesh: object,
    queries: Sequence[ScenQuery],
    *,
    front_end_only: bool = False,
    seed: int = 0,
    rtol: float = DEFAULT_RTOL,
    offset: float = 0.0,
) -> ScenBatch:
    """Plan every query on ``mesh`` (a :class:`~splinepath.world.navmesh.NavMesh`), one prepared world.

    ``front_end_only`` runs the exact front-end alone (the tangent search, clearance 0); otherwise
    the certified method (:func:`splinepath.plan`, ``seed``). A query whose end is not strictly
    inside the free space is ``refused``, not failed: the benchmarks' ends may lie on a wall, a
    closed obstacle's border here. ``offset`` is added to every coordinate of the queries: 0.5 plans a
    grid benchmark's queries from the centres of their cells (strictly inside the free space, and the
    any-angle path between the centres is no longer than the octile one), where Polyanya reads the
    cells' corners.
    """
    from ..pipeline import plan
    from ..planners.base import PlannerStatus
    from ..planners.registry import planner_info
    from ..world.navmesh import NavMesh, check_on_mesh

    if not isinstance(mesh, NavMesh):
        raise ScenarioError(f"run_scen needs a NavMesh, got {type(mesh).__name__}")
    t0 = time.perf_counter()
    base, world = mesh_world(mesh)
    checker = world.checker(0.0)
    prepare_s = time.perf_counter() - t0
    rows: list[ScenRow] = []
    exact = planner_info("visibility")
    nan = float("nan")
    for q in queries:
        if offset:
            q = dataclasses.replace(q, start=(q.start[0] + offset, q.start[1] + offset),
                                    goal=(q.goal[0] + offset, q.goal[1] + offset))
        t0 = time.perf_counter()
        try:
            check_on_mesh(mesh, "start", q.start)
            check_on_mesh(mesh, "goal", q.goal)
            if q.start == q.goal:
                rows.append(ScenRow(q, "front_end" if front_end_only else "certified", 0.0, 0.0, True,
                                    time.perf_counter() - t0))
                continue
            sc = base.replace(start=q.start, goal=q.goal)
        except ScenarioError as exc:
            rows.append(ScenRow(q, "refused", nan, nan, None, time.perf_counter() - t0, str(exc)))
            continue
        try:
            if front_end_only:
                res = exact(checker, np.asarray(q.start), np.asarray(q.goal))
                if res.status is PlannerStatus.FOUND and res.arcs is not None:
                    fe = float(res.arcs.length)
                    rows.append(ScenRow(q, "front_end", fe, nan, within(fe, q, rtol), time.perf_counter() - t0))
                else:
                    status = "no_path" if res.status is PlannerStatus.NO_PATH else "not_found"
                    rows.append(ScenRow(q, status, nan, nan, None, time.perf_counter() - t0, res.reason))
                continue
            r = plan(sc, world=world, seed=seed)
            fe = float(r.front_end.length)
            status = "certified" if r.collision_free else "not_certified"
            rows.append(ScenRow(q, status, fe, float(r.metrics.length), within(fe, q, rtol),
                                time.perf_counter() - t0, "" if r.collision_free else r.certificate.status.value))
        except NoPathExists as exc:
            rows.append(ScenRow(q, "no_path", nan, nan, None, time.perf_counter() - t0, str(exc)))
        except NoPathFound as exc:
            rows.append(ScenRow(q, "not_found", nan, nan, None, time.perf_counter() - t0, str(exc)))
        except SplinepathError as exc:
            rows.append(ScenRow(q, "error", nan, nan, None, time.perf_counter() - t0, str(exc)))
    return ScenBatch(rows, prepare_s)


def rows_csv(rows: Sequence[ScenRow]) -> str:
    """The rows as CSV text, a header of :data:`CSV_COLUMNS` first."""
    import csv
    import io

    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for r in rows:
        q = r.query
        w.writerow([q.id, repr(q.start[0]), repr(q.start[1]), repr(q.goal[0]), repr(q.goal[1]), repr(q.length),
                    _num(r.front_end_length), _num(r.certified_length), r.status,
                    "" if r.within_scen is None else int(r.within_scen), f"{r.time_s:.6f}", r.reason])
    return buf.getvalue()


def _num(v: float) -> str:
    return "" if math.isnan(v) else repr(v)


def summarize(rows: Sequence[ScenRow]) -> dict[str, float | int]:
    """Counts and times of a batch: ``queries``, ``certified``, ``not_certified``, ``refused``,
    ``no_path``, ``not_found``, ``error``, ``with_length`` (a front-end length), ``within_scen``
    (of those, no longer than the file's), ``failures`` (:attr:`ScenRow.failed`), ``max_excess``
    (largest front-end length over the file's, relative; NaN without a length) and ``median_s``, ``p90_s``
    (times of the queries planned, not refused)."""
    times = np.array([r.time_s for r in rows if r.status != "refused"], dtype=float)
    lengths = [(r.front_end_length, r.query.length) for r in rows if not math.isnan(r.front_end_length)]
    excess = max(((a - b) / max(b, 1e-300) for a, b in lengths), default=float("nan"))
    out: dict[str, float | int] = {"queries": len(rows)}
    for s in ("certified", "not_certified", "front_end", "refused", "no_path", "not_found", "error"):
        out[s] = sum(r.status == s for r in rows)
    out["with_length"] = len(lengths)
    out["within_scen"] = sum(r.within_scen is True for r in rows)
    out["failures"] = sum(r.failed for r in rows)
    out["max_excess"] = float(excess)
    out["median_s"] = float(np.median(times)) if times.size else float("nan")
    out["p90_s"] = float(np.percentile(times, 90)) if times.size else float("nan")
    return out


def summary_text(summary: dict[str, float | int], *, front_end_only: bool = False) -> str:
    """The summary as a few lines, for the command line."""
    s = summary
    planned = s["queries"] - s["refused"]
    head = (f"{s['queries']} queries: {s['front_end']} exact paths" if front_end_only else
            f"{s['queries']} queries: {s['certified']} certified, {s['not_certified']} not certified")
    return "\n".join([
        f"{head}, {s['refused']} refused (an end not strictly inside the free space), {s['no_path']} no path, "
        f"{s['not_found']} not found, {s['error']} errors",
        f"front-end length within the scen's: {s['within_scen']} of {s['with_length']} "
        f"(largest excess {s['max_excess']:.3g} relative); failures: {s['failures']}",
        f"time per planned query ({planned}): median {s['median_s']:.4g} s, p90 {s['p90_s']:.4g} s",
    ])
