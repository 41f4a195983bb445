"""CHOMP (Ratliff, Zucker, Bagnell & Srinivasa, 2009): covariant functional gradient descent.

The trajectory ``xi`` is ``N`` waypoints between the fixed start and goal,
uniform in time ``t`` on ``[0, 1]`` (``dt = 1 / (N + 1)``). Lengths are in
units of the domain's diagonal ``D``. The objective is
``U = f_prior + lam * f_obs`` with

* ``f_prior = 1/2 sum_t |xi'_t|^2 dt``, velocities from finite differences
  ``K xi + e`` (``e`` the fixed ends), so ``f_prior = 1/2 xi^T A xi + b^T xi
  + c`` with the smoothness metric ``A = dt K^T K`` (tridiagonal);
* ``f_obs = sum_t c(x_t) |x'_t| dt``, the obstacle cost integrated over arc
  length, with the paper's cost of the distance ``d`` beyond the clearance
  (from the checker's signed distance, border included)::

      c(d) = -d + eps/2            d < 0
           = (d - eps)^2 / (2 eps)  0 <= d <= eps
           = 0                      d > eps

  and its functional gradient ``|x'| [(I - x^ x^T) grad c - c kappa]``,
  ``kappa = (I - x^ x^T) x'' / |x'|^2`` (the curvature term; ``x^`` the
  unit velocity).

Each iteration takes the covariant step ``xi -= (1/eta) A^-1 grad U`` (one
banded solve), every waypoint through one ``signed_distance`` call. The run
stops when ``U`` changes by less than ``tol`` (relative) over ``patience``
iterations, or at the budget. The result is ``FOUND`` only when every
segment of the final polyline is valid per ``checker.segments_valid``;
otherwise ``DIVERGED`` with the last trajectory (waypoints that cut a corner
between samples, or a local minimum of ``U`` inside an obstacle, as CHOMP
has). ``U`` need not fall at every iteration: the paper's functional
gradient of the arc-length weighted cost is not the exact gradient of its
discretization, and near obstacle boundaries the iterates can settle into a
small cycle (the run then ends at the budget). Deterministic (``rng`` is
accepted for the interface and unused).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
from ..base import PlannerResult, begin_run, check_count, endpoint_failure, found_or_diverged
from ..registry import PLANNERS
from .common import Waypoints, check_positive
from ..._types import FloatArray


NAME = "chomp"
#: its budget when none is given (the registry's record holds it)
DEFAULT_BUDGET = PLANNERS[NAME].default_budget


def obstacle_cost(d: FloatArray, eps: float) -> tuple[FloatArray, FloatArray]:
    """The paper's ``c(d)`` and ``dc/dd`` for distances ``d`` beyond the clearance (diagonal units)."""
    inside = d < 0
    near = (d >= 0) & (d <= eps)
    c = np.where(inside, -d + 0.5 * eps, np.where(near, (d - eps) ** 2 / (2 * eps), 0.0))
    dc = np.where(inside, -1.0, np.where(near, (d - eps) / eps, 0.0))
    return c, dc


class _Chomp(Waypoints):
    """The objective and its pieces for one problem (diagonal units)."""

    def __init__(self, checker: CollisionChecker, a: FloatArray, b: FloatArray, n: int, eps: float,
                 lam: float) -> None:
        super().__init__(checker, a, b, n)
        self.dt = 1.0 / (n + 1)
        self.eps = eps
        self.lam = lam
        # A = dt K^T K = (1/dt) tridiag(-1, 2, -1), banded for solve_banded.
        ab = np.zeros((3, n))
        ab[0, 1:] = -1.0
        ab[1, :] = 2.0
        ab[2, :-1] = -1.0
        self.ab = ab / self.dt

    def evaluate(self, xi: FloatArray) -> tuple[float, FloatArray]:
        """``U`` and ``grad U`` (N, 2) at the waypoints ``xi`` (N, 2)."""
        q = self.full(xi)
        dt = self.dt
        vel_fd = np.diff(q, axis=0) / dt  # K xi + e, (N+1, 2)
        f_prior = 0.5 * dt * float((vel_fd**2).sum())
        g_prior = -(vel_fd[1:] - vel_fd[:-1])  # dt K^T (K xi + e)
        sd, grad = self.checker.signed_distance(self.world(xi))
        d = (sd - self.checker.clearance) / self.diag
        c, dc = obstacle_cost(d, self.eps)
        gc = dc[:, None] * grad
        vel = (q[2:] - q[:-2]) / (2 * dt)  # central x'
        acc = (q[2:] - 2 * q[1:-1] + q[:-2]) / dt**2
        speed = np.maximum(np.hypot(vel[:, 0], vel[:, 1]), 1e-12)
        unit = vel / speed[:, None]
        proj_gc = gc - unit * (unit * gc).sum(axis=1, keepdims=True)
        proj_acc = acc - unit * (unit * acc).sum(axis=1, keepdims=True)
        kappa = proj_acc / speed[:, None] ** 2
        g_obs = dt * speed[:, None] * (proj_gc - c[:, None] * kappa)
        f_obs = float((c * speed).sum() * dt)
        return f_prior + self.lam * f_obs, g_prior + self.lam * g_obs

    def step(self, grad: FloatArray, eta: float) -> FloatArray:
        """``(1/eta) A^-1 grad``."""
        from scipy.linalg import solve_banded  # imported when CHOMP runs, not with the registry

        out: FloatArray = solve_banded((1, 1), self.ab, grad) / eta
        return out


def chomp(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    n_waypoints: int = 64,
    eps: float = 0.05,
    lam: float = 50.0,
    eta: float = 100.0,
    max_step: float = 0.05,
    tol: float = 1e-6,
    patience: int = 10,
    init: Any = None,
) -> PlannerResult:
    """Optimize a trajectory from ``start`` to ``goal`` by CHOMP's covariant gradient.

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
    rng : ignored (CHOMP is deterministic)
    budget : int, optional
        Iterations (gradient steps); default 1000.
    n_waypoints : int
        ``N``: free waypoints between the fixed ends.
    eps : float
        Obstacle cost's reach beyond the clearance, x the domain's diagonal.
    lam : float
        Weight of ``f_obs`` against ``f_prior``.
    eta : float
        Step regularization: the step is ``(1/eta) A^-1 grad U``. Smaller
        steps (eta = 20) made the iterates cycle near obstacle boundaries
        on the mixed worlds of ``benchmarks/planners.py``.
    max_step : float
        A step moving any waypoint farther than this (x diagonal) is scaled
        down to it (a safeguard against the first steps out of deep
        penetration; the paper's fixed ``eta`` otherwise).
    tol : float
        Relative change of ``U`` below which an iteration counts as converged.
    patience : int
        Converged iterations in a row that stop the run.
    init : array_like, shape (M, 2), metres, optional
        Initial polyline from start to goal (resampled to ``N + 2`` points by
        arc length); default the straight segment.

    Returns
    -------
    PlannerResult
        ``FOUND`` or ``DIVERGED``; ``cost_history`` holds ``U`` before each
        iteration and after the last.
    """
    t0, n_iter, a, b = begin_run(budget, DEFAULT_BUDGET, "CHOMP iterations", start, goal)
    check_count(n_waypoints, "n_waypoints")
    check_positive(eps=eps, lam=lam, eta=eta, max_step=max_step, tol=tol)
    settings: dict[str, Any] = {"budget": n_iter, "n_waypoints": n_waypoints, "eps": eps, "lam": lam,
                                "eta": eta, "max_step": max_step, "tol": tol, "patience": patience,
                                "init": "straight" if init is None else "polyline"}
    bad = endpoint_failure(NAME, checker, a, b, t0, settings)
    if bad is not None:
        return bad
    prob = _Chomp(checker, a, b, int(n_waypoints), eps, lam)
    xi = prob.initial(init)
    history = []
    calm = 0
    it = 0
    u_prev = math.inf
    for it in range(1, n_iter + 1):
        u, g = prob.evaluate(xi)
        history.append(u)
        if abs(u_prev - u) <= tol * max(abs(u), 1e-12):
            calm += 1
            if calm >= patience:
                break
        else:
            calm = 0
        u_prev = u
        delta = prob.step(g, eta)
        far = float(np.hypot(delta[:, 0], delta[:, 1]).max())
        if far > max_step:
            delta *= max_step / far
        xi = xi - delta
    else:
        history.append(prob.evaluate(xi)[0])
    return found_or_diverged(NAME, checker, prob.polyline(xi), it, t0, settings, np.asarray(history),
                             f"CHOMP ran {it} iterations, U {history[0]:.4g} -> {history[-1]:.4g}")
