"""Artificial potential fields (Khatib, 1986): descend an attractive plus repulsive potential.

Lengths are measured in units of the domain's diagonal ``D`` (so one tuning
serves a 1 m and a 1 km world). With ``u`` the position over ``D``, ``g``
the goal over ``D`` and ``rho_i`` the distance to obstacle ``i`` (or a side
of the border) beyond the clearance, over ``D``:

* attractive: ``U_att = |u - g|^2 / 2`` within ``d_star`` of the goal,
  conic beyond (``d_star |u - g| - d_star^2 / 2``);
* repulsive: ``U_rep = sum_i gain (1/rho_i - 1/rho_0)^2 / 2`` for every
  obstacle with ``rho_i < rho_0`` (the influence distance), from the
  checker's per-obstacle signed distance and gradient
  (:meth:`~splinepath.world.collision.CollisionChecker.proximity`).

The robot moves a fixed ``step`` along the force ``-grad U``; a move whose
segment is not valid is halved (up to 6 times). The descent ends
``FOUND`` when the goal is within one step and that segment is valid, and
``LOCAL_MINIMUM`` when the force vanishes, when the move is blocked, or when
the distance to the goal has not improved by ``progress`` over the last
``window`` steps: the classic failure of potential fields, reported, never
hidden. Deterministic (``rng`` is accepted for the interface and unused).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
from ..base import PlannerResult, PlannerStatus, begin_run, endpoint_failure, finish
from ..registry import PLANNERS
from .common import check_positive, obstacles_within
from ..._types import FloatArray


NAME = "potential_field"
#: its budget when none is given (the registry's record holds it)
DEFAULT_BUDGET = PLANNERS[NAME].default_budget


def potential_force(
    checker: CollisionChecker, u: FloatArray, goal: FloatArray, *, d_star: float, influence: float,
    gain: float,
) -> FloatArray:
    """``-grad U`` at the points ``u`` (N, 2), in diagonal units (see the module)."""
    diag = checker.diagonal
    e = u - goal
    r = np.hypot(e[:, 0], e[:, 1])
    scale = np.where(r <= d_star, 1.0, d_star / np.maximum(r, 1e-300))
    force = -e * scale[:, None]
    point, beyond, gradient = obstacles_within(checker, u * diag, influence)
    if point.size:
        rho = np.maximum(beyond, 1e-9)
        mag = gain * (1.0 / rho - 1.0 / influence) / rho**2
        np.add.at(force, point, mag[:, None] * gradient)
    return force


def potential_field(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    step: float = 0.002,
    d_star: float = 0.1,
    influence: float = 0.03,
    gain: float = 1e-5,
    window: int = 200,
    progress: float = 0.01,
) -> PlannerResult:
    """Descend the potential from ``start`` towards ``goal``.

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
    rng : ignored (the descent is deterministic)
    budget : int, optional
        Descent steps; default 5000.
    step : float
        Step length, x the domain's diagonal.
    d_star : float
        Radius of the quadratic attractive well, x diagonal.
    influence : float
        ``rho_0``: obstacles farther than this beyond the clearance do not
        repel, x diagonal.
    gain : float
        Repulsive gain (diagonal units cubed).
    window : int
        Steps over which the distance to the goal must improve by ``progress``.
    progress : float
        x diagonal.

    Returns
    -------
    PlannerResult
        ``FOUND`` with the descent's polyline, ``LOCAL_MINIMUM`` with the
        polyline up to where it stalled, or ``BUDGET_EXHAUSTED``.
    """
    t0, n_steps, a, b = begin_run(budget, DEFAULT_BUDGET, "potential-field steps", start, goal)
    check_positive(step=step, d_star=d_star, influence=influence, progress=progress)
    if not (math.isfinite(gain) and gain >= 0):
        raise ValueError(f"gain must be a finite number >= 0, got {gain!r}")
    if window < 1:
        raise ValueError(f"window must be >= 1, got {window!r}")
    settings = {"budget": n_steps, "step": step, "d_star": d_star, "influence": influence, "gain": gain,
                "window": window, "progress": progress}
    bad = endpoint_failure(NAME, checker, a, b, t0, settings)
    if bad is not None:
        return bad
    diag = checker.diagonal
    g = b / diag
    pts = [a]
    x = a.copy()
    best = [float(np.hypot(*(a - b)))]  # distance to the goal after each step
    h = step * diag
    for it in range(1, n_steps + 1):
        dist = float(np.hypot(*(x - b)))
        if dist <= h and checker.segments_valid(x[None], b[None])[0]:
            pts.append(b)
            return finish(NAME, PlannerStatus.FOUND, f"the descent reached the goal in {it - 1} steps",
                          np.vstack(pts), it, t0, settings)
        f = potential_force(checker, (x / diag)[None], g, d_star=d_star, influence=influence, gain=gain)[0]
        fn = float(np.hypot(f[0], f[1]))
        where = f"at {np.round(x, 6).tolist()}, {dist:.4g} m from the goal, after {it - 1} steps"
        if fn < 1e-12:
            return finish(NAME, PlannerStatus.LOCAL_MINIMUM, f"the force vanishes {where}",
                          np.vstack(pts), it, t0, settings)
        move = min(h, dist)
        for _ in range(7):
            new = x + move * f / fn
            if checker.segments_valid(x[None], new[None])[0]:
                break
            move *= 0.5
        else:
            return finish(NAME, PlannerStatus.LOCAL_MINIMUM, f"every move along the force is blocked {where}",
                          np.vstack(pts), it, t0, settings)
        x = new
        pts.append(x)
        best.append(min(best[-1], float(np.hypot(*(x - b)))))
        if it > window and best[-1 - window] - best[-1] < progress * diag:
            return finish(
                NAME, PlannerStatus.LOCAL_MINIMUM,
                f"no progress towards the goal over {window} steps (local minimum) {where}",
                np.vstack(pts), it, t0, settings,
            )
    return finish(NAME, PlannerStatus.BUDGET_EXHAUSTED,
                  f"the descent did not reach the goal within {n_steps} steps", np.vstack(pts), n_steps, t0,
                  settings)
