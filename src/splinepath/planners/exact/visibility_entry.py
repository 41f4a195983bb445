"""The exact front-end (:func:`splinepath.visibility.tangent_search`) behind the common planner interface.

Its answer is the shortest path keeping the clearance: tangent segments and
arcs about the grown corners and discs. As a polyline, each arc becomes the
polygon circumscribed about it (its edges tangent to the circle every
``ARC_STEP`` at most), so every segment keeps the clearance and the checker
accepts it; the polyline is longer than the exact length by under 0.1 % of
the arcs' length. It is the only planner of the registry that proves "no
path" (``NO_PATH``). ``budget`` caps the states it expands (default: no cap
in practice); the seed is not used (it draws no random numbers).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ...world.collision import CollisionChecker
from .visibility import Arc, SearchStatus, TangentPath, tangent_search
from ..base import PlannerResult, PlannerStatus, as_point, endpoint_failure, finish, positive_budget

NAME = "visibility"
#: radians between the tangents of an arc's circumscribed polygon
ARC_STEP = math.pi / 32
DEFAULT_BUDGET = 1_000_000

FloatArray = NDArray[np.float64]


def circumscribed_polyline(path: TangentPath) -> FloatArray:
    """The path as a polyline whose arcs are polygons circumscribed about them (shape (K, 2))."""
    pts: list[FloatArray] = [np.asarray(path.points[0], dtype=float)[None]]
    for piece in path.pieces:
        if isinstance(piece, Arc):
            n = int(math.ceil(abs(piece.sweep) / ARC_STEP - 1e-12))
            if n == 0 or piece.radius == 0.0:
                continue
            step = piece.sweep / n
            # vertices where consecutive tangents meet: mid-angles, at radius r / cos(step / 2)
            ang = piece.start + step * (np.arange(n) + 0.5)
            r = piece.radius / math.cos(0.5 * abs(step))
            c = piece.center
            pts.append(np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)]))
        else:
            pts.append(np.asarray(piece[1], dtype=float)[None])
    out = np.vstack(pts)
    keep = np.r_[True, np.hypot(*np.diff(out, axis=0).T) > 0.0]
    return np.ascontiguousarray(out[keep])


def visibility(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    **settings: Any,
) -> PlannerResult:
    """Run the exact tangent search once; ``FOUND`` with the circumscribed polyline, or ``NO_PATH`` (proven)."""
    t0 = time.perf_counter()
    cap = positive_budget(budget, DEFAULT_BUDGET, "expanded states")
    a = as_point(start, "start")
    b = as_point(goal, "goal")
    used = {"budget": cap, **settings}
    bad = endpoint_failure(NAME, checker, a, b, t0, used)
    if bad is not None:
        return bad
    try:
        res = tangent_search(checker, a, b, max_expansions=cap)
    except RuntimeError as exc:  # the cap on expansions
        return finish(NAME, PlannerStatus.BUDGET_EXHAUSTED, str(exc), None, cap, t0, used)
    if res.status is SearchStatus.NO_PATH:
        what = ", ".join("the border" if i < 0 else str(i) for i in res.witness)
        return finish(NAME, PlannerStatus.NO_PATH,
                      f"proven: the {res.sealed} is sealed by obstacles {what} ({res.proof})",
                      None, res.expansions, t0, used)
    line = circumscribed_polyline(res)
    if not checker.segments_valid(line[:-1], line[1:]).all():  # never expected: said, not passed off
        return finish(NAME, PlannerStatus.DIVERGED, "the circumscribed polyline left the free space",
                      line, res.expansions, t0, used)
    return finish(NAME, PlannerStatus.FOUND,
                  f"exact shortest length {res.length:.9g} m ({res.expansions} states expanded, "
                  f"{res.checks} segments checked)", line, res.expansions, t0, used)
