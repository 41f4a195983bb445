"""The certified method's front-end: the corridor the spline is fitted in.

``"visibility"`` (default): the exact shortest path keeping the clearance
(:func:`splinepath.visibility.tangent_search`), or a proof that none exists.
``"rrt_star"``: RRT* (its budget doubled until it finds a path), shortcut,
then pulled taut through the bend points near it (the method before the
exact front-end; it feeds the paper's method too).

Either way the result is a :class:`FrontEnd`: the path found and its
length, and a *seed polyline* a margin away from the obstacles' corners,
valid for the checker, that seeds the spline's knots.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...world.collision import CollisionChecker
from ...errors import NoPathExists, NoPathFound
from ...planners.base import PlannerStatus
from ...curves.spline import polyline_length
from ...curves.arcs import Arc, ArcPath
from ...planners.exact.visibility import tangent_search

FloatArray = NDArray[np.float64]

FRONT_ENDS = ("visibility", "rrt_star")


@dataclass(frozen=True)
class FrontEnd:
    """What the front-end found.

    Attributes
    ----------
    planner : str
    path : ndarray, shape (P, 2)
        The path it found: for ``"visibility"`` the exact shortest path
        (tangent points, arcs sampled on their circles); for ``"rrt_star"``
        p_RRT*.
    length : float, metres
        Its length (for ``"visibility"``: the exact shortest length).
    seed : ndarray, shape (S, 2)
        The valid polyline that seeds the knots (taut, a margin off the corners).
    margin : float, metres
        How far the seed keeps out beyond the clearance at the bends.
    info : dict
        Search figures (expansions, checks, circles).
    time_s : float
    tangent : ArcPath or None
        For ``"visibility"``: the exact path as arcs and segments (the fit
        starts from it, :mod:`splinepath.rounding`); None otherwise.
    """

    planner: str
    path: FloatArray
    length: float
    seed: FloatArray
    margin: float
    info: dict[str, Any] = field(default_factory=dict)
    time_s: float = 0.0
    tangent: ArcPath | None = field(default=None, repr=False, compare=False)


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
    """The length the shortest path gains when its bends are rounded at ``turn_radius`` (metres).

    What a curve that turns no tighter than ``turn_radius`` must add to the
    shortest length: bends joined by a segment shorter than ``2 turn_radius``
    are merged (a hairpin round a thin wall is one 180-degree bend); a bend of
    total turning ``theta`` on a circle of radius ``r < turn_radius`` gains
    ``(turn_radius - r) (theta - 2 sin(theta / 2))`` — exact for a bend whose
    neighbours are far, an estimate where rounded bends interact.
    """
    rho = float(turn_radius)
    if rho <= 0.0:
        return 0.0
    groups: list[list[float]] = []  # [theta, r]
    gap = math.inf
    for piece in path.pieces:
        if isinstance(piece, Arc):
            if abs(piece.sweep) < 1e-12:
                continue
            if groups and gap < 2 * rho:
                groups[-1][0] += abs(piece.sweep)
                groups[-1][1] = min(groups[-1][1], piece.radius)
            else:
                groups.append([abs(piece.sweep), piece.radius])
        else:
            gap = math.dist(piece[0], piece[1])
    return sum(
        (rho - r) * (theta - 2.0 * math.sin(min(theta, 2 * math.pi) / 2.0)) for theta, r in groups if rho > r
    )


def visibility_front_end(
    checker: CollisionChecker, start: tuple[float, float], goal: tuple[float, float], *, margin: float,
    turn_radius: float = 0.0,
) -> FrontEnd:
    """The exact shortest path and its seed polyline; ``info["allowance"]`` is the
    :func:`curvature_allowance` at ``turn_radius`` (what the fit may add to the length).

    Raises
    ------
    NoPathExists
        Start and goal lie in different free regions (proven); the exception
        carries the sealing obstacles as ``witness`` and ``sealed``.
    """
    t0 = time.perf_counter()
    tangent = tangent_search(checker, start, goal)
    if tangent.status is PlannerStatus.BUDGET_EXHAUSTED:
        raise NoPathFound(f"the exact front-end exceeded its {tangent.expansions} expanded states")
    if not tangent.found:
        what = ", ".join("the border" if i < 0 else str(i) for i in tangent.witness)
        how = "proven: they separate the ends" if tangent.proof == "components" else "proven on the tangent-visibility graph"
        raise NoPathExists(
            f"no path exists: the {tangent.sealed} lies in a pocket sealed by obstacles {what} "
            f"(grown by the clearance {checker.clearance:g}; {how})",
            witness=tangent.witness,
            sealed=tangent.sealed,
        )
    seed, kept = seed_polyline(tangent, checker, margin)
    return FrontEnd(
        planner="visibility",
        path=tangent.points,
        length=tangent.length,
        seed=seed,
        margin=kept,
        info={"expansions": tangent.expansions, "checks": tangent.checks, "circles": tangent.n_circles,
              "allowance": curvature_allowance(tangent, turn_radius), "turn_radius": float(turn_radius)},
        time_s=time.perf_counter() - t0,
        tangent=tangent,
    )


def polyline_front_end(planner: str, path: FloatArray, seed: FloatArray, margin: float, time_s: float,
                       info: dict[str, Any] | None = None) -> FrontEnd:
    """A front-end result from a planner's polyline and its taut seed."""
    return FrontEnd(planner, np.asarray(path, dtype=float), polyline_length(path), np.asarray(seed, dtype=float),
                    margin, info or {}, time_s)
