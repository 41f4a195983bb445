"""The certified method's front-end: the path the spline is fitted along.

Any planner of the registry (:data:`splinepath.planners.PLANNERS`) is the
front-end, through the one interface, and its result decides what follows,
not its name:

* an exact planner's answer carries its path as tangent segments and arcs
  (``PlannerResult.arcs``: the default ``"visibility"``, the exact shortest
  path keeping the clearance, or a proof that none exists); the seed polyline
  is that path with its arcs pushed out by a margin (:func:`seed_polyline`),
  and the fit starts from the path itself, rounded at the turn radius;
* any other planner's polyline (RRT*'s, a grid's, ...) is shortcut and pulled
  taut through the bend points near it (:mod:`.shortening`).

A planner that exhausts its budget runs again with it doubled, up to the
ceiling the settings give (:meth:`~.settings.CertifiedSettings.budget_plan`:
RRT* by default from 1000 iterations up to 32000). Either way the result is a
:class:`~splinepath.results.FrontEnd`: the path found and its length, and a
*seed polyline* a margin away from the obstacles' corners, valid for the
checker, that seeds the spline's knots.
"""

from __future__ import annotations

import math
import time
from typing import TYPE_CHECKING, Any

import numpy as np

from ...curves.arcs import Arc, ArcPath
from ...errors import NoPathExists, NoPathFound
from ...planners.base import PlannerResult, PlannerStatus
from ...planners.registry import planner_info
from ...results import FrontEnd
from ...world.collision import CollisionChecker
from .settings import BudgetPlan
from ..._types import FloatArray

if TYPE_CHECKING:
    from ...planners.sampling.rrt_star import RRTStarResult



def __getattr__(name: str) -> object:
    """``FRONT_ENDS``, the front-ends of earlier versions: every registered planner is one now."""
    if name == "FRONT_ENDS":
        from ...planners.registry import PLANNERS

        return tuple(PLANNERS)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def seed_polyline(tangent: ArcPath, checker: CollisionChecker, margin: float) -> tuple[FloatArray, float]:
    """A valid polyline along ``tangent``'s path, its arcs pushed out by at most ``margin``.

    Each arc is replaced by the vertices of the polygon circumscribed about
    the arc of its radius plus the margin (sub-arcs of at most 45 degrees; a
    tight corner by the one point where its two tangents meet), so the
    polyline keeps the clearance. Where a passage is narrower than
    the margin allows, the margin is halved until the polyline is valid.

    Returns
    -------
    polyline : ndarray, shape (S, 2)
    margin : float, metres
        The margin kept.
    """
    pieces = tangent.pieces
    start = np.asarray(pieces[0][0] if not isinstance(pieces[0], Arc) else tangent.points[0], dtype=float)
    goal = tangent.points[-1]

    small = 0.01 * checker.diagonal

    def build(m: float) -> FloatArray:
        pts = [start]
        for piece in pieces:
            if not isinstance(piece, Arc) or abs(piece.sweep) < 1e-12:
                continue
            rho = piece.radius + m
            if rho <= small and abs(piece.sweep) <= 2 * math.pi / 3:
                # A tight corner: one bend where the two tangents, offset to rho, meet.
                a0, a1 = piece.start, piece.start + piece.sweep
                n = np.array([math.cos(a0) + math.cos(a1), math.sin(a0) + math.sin(a1)])
                dot = math.cos(a1 - a0)
                pts.append((np.asarray(piece.center) + rho * n / (1.0 + dot))[None])
                continue
            k = max(int(math.ceil(abs(piece.sweep) / (math.pi / 4) - 1e-12)), 1)
            half = abs(piece.sweep) / (2 * k)
            ang = piece.start + np.linspace(0.0, piece.sweep, k + 1)
            rad = rho / math.cos(half)
            pts.append(np.column_stack([piece.center[0] + rad * np.cos(ang), piece.center[1] + rad * np.sin(ang)]))
        pts.append(goal[None])
        out = np.vstack(pts)
        keep = np.r_[True, np.hypot(*np.diff(out, axis=0).T) > 1e-12 * checker.diagonal]
        kept: FloatArray = out[keep]
        return kept

    m = float(margin)
    for _ in range(40):
        poly = build(m)
        if checker.segments_valid(poly[:-1], poly[1:]).all():
            return poly, m
        m *= 0.5
    poly = build(0.0)
    return poly, 0.0


def curvature_allowance(path: ArcPath, turn_radius: float) -> float:
    """A lower bound of the length a curve turning no tighter than ``turn_radius`` adds to the shortest path (m).

    The bound: cut the shortest path into windows by the perpendicular
    bisectors of its segments, each window holding one bend (a corner, or an
    arc of radius ``r`` about a grown corner) and a leg on each side: the
    halves of the segments next to it, or the whole first and last segments
    (the start and the goal are points). A curve that passes the obstacles
    on the shortest path's sides crosses those bisectors in turn, so its
    length is at least the sum, over the windows, of the shortest curve that
    goes from one window line to the other round the bend. With legs of at
    least ``(rho - r) sin(theta / 2)``, that shortest curve is a line, an arc
    of radius ``rho`` whose circle holds the bend, and a line: it adds
    ``(rho - r) (theta - 2 sin(theta / 2))`` for a bend of turn ``theta``.
    With shorter legs it is bounded by the same formula at the largest radius
    ``rho' < rho`` whose arc fits them (any curve that keeps ``rho`` keeps
    ``rho'``). Free headings at the start and the goal only relax the bound.

    Returns 0 for ``turn_radius <= 0``.
    """
    rho = float(turn_radius)
    if rho <= 0.0:
        return 0.0
    pieces = [p for p in path.pieces if not (isinstance(p, Arc) and abs(p.sweep) < 1e-12)]
    total = 0.0
    for i, piece in enumerate(pieces):
        if not isinstance(piece, Arc) or piece.radius >= rho:
            continue
        theta = min(abs(piece.sweep), 2.0 * math.pi)
        legs = []
        for j in (i - 1, i + 1):
            if 0 <= j < len(pieces) and not isinstance(pieces[j], Arc):
                seg = pieces[j]
                length = math.dist(seg[0], seg[1])  # type: ignore[index]
                legs.append(length if j in (0, len(pieces) - 1) else 0.5 * length)
            else:
                legs.append(0.0)  # the path starts or ends on the bend, or two bends touch
        half = math.sin(0.5 * theta)
        fit = piece.radius + min(legs) / half if half > 1e-12 else rho
        r_eff = min(rho, fit)
        total += max(r_eff - piece.radius, 0.0) * (theta - 2.0 * half)
    return total


def run_planner(
    name: str, checker: CollisionChecker, start: Any, goal: Any, *, budget: BudgetPlan,
    rng: np.random.Generator | int | None = None,
) -> PlannerResult:
    """Run registered planner ``name`` at ``budget.first``, doubling it up to ``budget.ceiling``
    while it ends ``BUDGET_EXHAUSTED`` (one run when they are equal)."""
    info = planner_info(name)
    amount = budget.first
    while True:
        res = info(checker, start, goal, rng=rng, budget=info.budget_value(amount), **budget.settings)
        if (res.status is not PlannerStatus.BUDGET_EXHAUSTED or amount is None or budget.ceiling is None
                or amount >= budget.ceiling):
            return res
        amount = min(2 * amount, budget.ceiling)


def find_front_end(
    checker: CollisionChecker,
    start: tuple[float, float],
    goal: tuple[float, float],
    *,
    planner: str = "visibility",
    budget: BudgetPlan = BudgetPlan(None, None, {}),
    rng: np.random.Generator | int | None = None,
    margin: float,
    tube: float,
    turn_radius: float = 0.0,
) -> tuple[FrontEnd, RRTStarResult | None, dict[str, float]]:
    """The front-end's path and its seed polyline, by registered planner ``planner`` (see the module).

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
    planner : str
    budget : BudgetPlan
        How the planner runs (first budget, ceiling, its own settings).
    rng : Generator, int or None
    margin : float, metres
        How far the seed keeps off the corners, beyond the clearance.
    tube : float, metres
        Corners within it of a shortcut polyline may become bends of the taut path.
    turn_radius : float, metres
        For an exact path: ``info["allowance"]`` is its :func:`curvature_allowance` there.

    Returns
    -------
    front_end : FrontEnd
    rrt : RRTStarResult or None
        RRT*'s record, when the planner kept one (``PlannerResult.record``).
    times : dict of str to float, seconds
        ``planner`` (the planner's runs), ``shortening`` (for a polyline), ``front_end`` (all).

    Raises
    ------
    NoPathExists
        The planner proved that no path exists (the exception carries the
        sealing obstacles as ``witness`` and ``sealed`` when it names them).
    NoPathFound
        The planner found none within its budget (or at its resolution).
    """
    t0 = time.perf_counter()
    res = run_planner(planner, checker, start, goal, budget=budget, rng=rng)
    times = {"planner": time.perf_counter() - t0}
    if res.status is PlannerStatus.NO_PATH and planner_info(planner).proves_no_path:
        raise NoPathExists(f"no path exists: {res.reason}", witness=tuple(res.info.get("witness", ())),
                           sealed=str(res.info.get("sealed", "")))
    if res.status is not PlannerStatus.FOUND:
        raise NoPathFound(f"planner {planner} gave no path ({res.status.value}): {res.reason}")
    rrt = None
    if res.record is not None:  # a planner's own record: RRT*'s tree is kept as the plan's rrt
        from ...planners.sampling.rrt_star import RRTStarResult

        rrt = res.record if isinstance(res.record, RRTStarResult) else None
    if res.arcs is not None:  # an exact path: its arcs pushed out by the margin
        seed, kept = seed_polyline(res.arcs, checker, margin)
        info = {"iterations": res.iterations, "status": res.status.value, **res.info,
                "allowance": curvature_allowance(res.arcs, turn_radius), "turn_radius": float(turn_radius)}
        times["front_end"] = time.perf_counter() - t0
        return FrontEnd(planner, np.asarray(res.arcs.points, dtype=float), float(res.arcs.length), seed, kept, info,
                        times["front_end"], tangent=res.arcs), rrt, times
    from .shortening import shortcut, taut_path  # a polyline front-end's, not the exact one's

    t1 = time.perf_counter()
    taut = taut_path(shortcut(res.path, checker), checker, tube=tube, margin=margin)
    times["shortening"] = time.perf_counter() - t1
    times["front_end"] = time.perf_counter() - t0
    info = {"iterations": res.iterations, "status": res.status.value, **res.info}
    return FrontEnd(planner, np.asarray(res.path, dtype=float), float(res.length), np.asarray(taut, dtype=float),
                    margin, info, times["front_end"]), rrt, times


def visibility_front_end(
    checker: CollisionChecker, start: tuple[float, float], goal: tuple[float, float], *, margin: float,
    turn_radius: float = 0.0,
) -> FrontEnd:
    """The exact shortest path and its seed polyline (:func:`find_front_end` with ``"visibility"``);
    ``info["allowance"]`` is the :func:`curvature_allowance` at ``turn_radius``."""
    return find_front_end(checker, start, goal, margin=margin, tube=0.0, turn_radius=turn_radius)[0]
