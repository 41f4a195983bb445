"""A TrajOpt-style SQP (Schulman et al., 2013/2014): convexified collision constraints, l1
penalties and a trust region.

Variables are the ``N`` waypoints between the fixed start and goal; lengths
are in units of the domain's diagonal ``D``. The objective is the sum of
squared segment lengths times ``N + 1`` (the squared length of a uniformly
spaced path). The collision constraints ``sd(p) >= d_safe`` (``sd`` the
signed distance beyond the clearance, border included) are imposed at every
waypoint, at every segment's midpoint, and, on segments the checker finds
not valid at the current iterate, at seven more points along them (the
continuous part: what ``segments_valid`` sees between samples). Each point
``p = (1 - t) x_i + t x_{i+1}`` is linear in the waypoints, and every
obstacle within ``d_check`` of it (:meth:`~splinepath.world.collision.CollisionChecker.proximity`,
one row per obstacle) gives one convexified constraint
``sd(p0) + n^T (p - p0) >= d_safe`` (``n`` the signed distance's gradient).

The constraints enter as an l1 hinge penalty ``mu * sum max(0, d_safe -
sd)``; each convex subproblem (quadratic objective, slack variables for the
hinges, the trust region ``|x - x0|_inf <= Delta`` as bounds) is solved by
a small ADMM solver (:func:`hinge_qp`, OSQP's algorithm). A step is accepted when the true
improvement of the merit is at least ``accept`` of the model's; the trust
region then grows by ``expand``, else shrinks by ``shrink``. When the trust
region collapses or the model improves no more, the penalty grows by
``penalty_growth`` until the constraints hold or ``max_penalty`` is passed.

``FOUND`` only when every segment of the final polyline is valid per
``checker.segments_valid``; else ``DIVERGED`` with the last trajectory
(TrajOpt is local: a straight start through an obstacle may stay stuck).
Deterministic (``rng`` is accepted for the interface and unused).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
from ..base import PlannerResult, begin_run, check_count, endpoint_failure, found_or_diverged
from ..registry import PLANNERS
from .common import Waypoints, check_positive, obstacles_within
from ..._types import FloatArray, IntArray


NAME = "trajopt"
#: its budget when none is given (the registry's record holds it)
DEFAULT_BUDGET = PLANNERS[NAME].default_budget
_DENSE_T = np.arange(1, 8) / 8.0


@dataclass(frozen=True)
class _Model:
    """The convexified constraints at ``x0``: one row per (point, obstacle) pair."""

    seg: IntArray  # segment index i: p = (1 - t) q_i + t q_{i+1}
    t: FloatArray
    sd0: FloatArray  # signed distance beyond the clearance at p0, diagonal units
    normal: FloatArray  # (M, 2)


class _TrajOpt(Waypoints):
    def __init__(self, checker: CollisionChecker, a: FloatArray, b: FloatArray, n: int, d_safe: float,
                 d_check: float) -> None:
        super().__init__(checker, a, b, n)
        self.d_safe = d_safe
        self.d_check = d_check
        self.dense = np.zeros(n + 1, dtype=bool)  # segments ever found not valid: sampled densely
        xmin, ymin, xmax, ymax = checker.domain
        self.lo = (np.array([xmin, ymin]) - self.origin) / self.diag
        # Hessian of length_cost: 2 (N + 1) times the path graph's Laplacian, per coordinate.
        lap = 2.0 * np.eye(n) - np.eye(n, k=1) - np.eye(n, k=-1)
        self.hessian: FloatArray = np.asarray(2.0 * (n + 1) * np.kron(lap, np.eye(2)), dtype=np.float64)
        self.hi = (np.array([xmax, ymax]) - self.origin) / self.diag

    def length_cost(self, x: FloatArray) -> float:
        d = np.diff(self.full(x), axis=0)
        return float((self.n + 1) * (d**2).sum())

    def length_grad(self, x: FloatArray) -> FloatArray:
        d = np.diff(self.full(x), axis=0)
        out: FloatArray = (2.0 * (self.n + 1) * (d[:-1] - d[1:])).ravel()
        return out

    def sample_points(self, x: FloatArray) -> tuple[IntArray, FloatArray]:
        """(segment, t) of every constraint point at ``x``: waypoints, midpoints, and seven more on every
        segment that was not valid at this or an earlier iterate (kept, so the set cannot cycle)."""
        q = self.full(x)
        n_seg = self.n + 1
        seg = [np.arange(1, n_seg), np.arange(n_seg)]
        t = [np.zeros(n_seg - 1), np.full(n_seg, 0.5)]
        self.dense |= ~self.checker.segments_valid(self.world(q[:-1]), self.world(q[1:]))
        bad = np.flatnonzero(self.dense)
        if bad.size:
            seg.append(np.repeat(bad, _DENSE_T.size))
            t.append(np.tile(_DENSE_T, bad.size))
        return np.concatenate(seg).astype(np.int64), np.concatenate(t)

    def points(self, x: FloatArray, seg: IntArray, t: FloatArray) -> FloatArray:
        q = self.full(x)
        out: FloatArray = (1.0 - t)[:, None] * q[seg] + t[:, None] * q[seg + 1]
        return out

    def pairs(self, p: FloatArray, reach: float) -> tuple[IntArray, FloatArray, FloatArray]:
        """(point index, distance beyond the clearance, gradient) of obstacles within ``reach``."""
        return obstacles_within(self.checker, self.world(p), reach)

    def violation(self, x: FloatArray, seg: IntArray, t: FloatArray) -> float:
        """``sum max(0, d_safe - sd)`` over every (point, obstacle) pair, the true hinge."""
        _, d, _ = self.pairs(self.points(x, seg, t), self.d_safe)
        return float(np.maximum(self.d_safe - d, 0.0).sum())

    def convexify(self, x: FloatArray, seg: IntArray, t: FloatArray) -> _Model:
        idx, d, g = self.pairs(self.points(x, seg, t), self.d_check)
        return _Model(seg[idx], t[idx], d, g)

    def model_rows(self, m: _Model) -> FloatArray:
        """Jacobian (M, 2N) of ``n^T p`` with respect to the free waypoints."""
        rows = np.zeros((m.seg.size, self.n, 2))
        r = np.arange(m.seg.size)
        for k, w in ((m.seg - 1, 1.0 - m.t), (m.seg, m.t)):  # free waypoint index of q_i, q_{i+1}
            ok = (k >= 0) & (k < self.n)
            rows[r[ok], k[ok]] += w[ok][:, None] * m.normal[ok]
        out: FloatArray = rows.reshape(m.seg.size, -1)
        return out

    def solve(self, x0: FloatArray, m: _Model, jac: FloatArray, mu: float, trust: float
              ) -> tuple[FloatArray, float]:
        """Minimize the convex model in the trust region: (x, model merit)."""
        lo = np.maximum(x0 - trust, np.tile(self.lo, self.n))
        hi = np.minimum(x0 + trust, np.tile(self.hi, self.n))
        rhs = self.d_safe - m.sd0 + jac @ x0  # hinge max(0, rhs - jac x)
        c = self.length_grad(np.zeros_like(x0))
        x = hinge_qp(self.hessian, c, jac, rhs, mu, lo, hi, x0)
        model = self.length_cost(x) + mu * float(np.maximum(rhs - jac @ x, 0.0).sum())
        return x, model


def hinge_qp(
    h: FloatArray, c: FloatArray, jac: FloatArray, rhs: FloatArray, mu: float, lo: FloatArray,
    hi: FloatArray, x0: FloatArray, *, max_iter: int = 1000, eps: float = 1e-7,
) -> FloatArray:
    """``argmin 1/2 x^T h x + c^T x + mu sum max(0, rhs - jac x)`` over the box ``lo <= x <= hi``.

    ADMM in OSQP's form (Stellato et al., 2020: over-relaxation 1.6, a
    step ``rho`` adapted to balance the residuals) on ``z = [jac x; x]``;
    the hinge's proximal map and the box's projection are closed-form, so
    the only linear algebra is one Cholesky factor of ``h + sigma I + rho
    A^T A`` (size 2N) per ``rho``. At most ``max_iter`` iterations: the
    caller evaluates the model at the returned point exactly, so a loose
    solve makes a step less good, never the ratio test wrong. Returns a
    point of the box.
    """
    from scipy.linalg import cho_factor, cho_solve

    m = jac.shape[0]
    a = np.vstack([jac, np.eye(x0.size)])
    sigma, alpha = 1e-6, 1.6
    rho = 1.0
    x = np.clip(x0, lo, hi)
    z = a @ x
    y = np.zeros(a.shape[0])
    fac = cho_factor(h + sigma * np.eye(x.size) + rho * (a.T @ a))
    scale = max(1.0, float(np.abs(c).max()), mu)
    for k in range(max_iter):
        xt = cho_solve(fac, sigma * x - c + a.T @ (rho * z - y))
        zt = a @ xt
        x = alpha * xt + (1 - alpha) * x
        v = alpha * zt + (1 - alpha) * z
        w = v + y / rho
        z_new = np.empty_like(w)
        g = mu / rho  # hinge prox: mu max(0, rhs - u)
        u = w[:m]
        z_new[:m] = np.where(u < rhs - g, u + g, np.where(u <= rhs, rhs, u))
        z_new[m:] = np.clip(w[m:], lo, hi)
        y = y + rho * (v - z_new)
        dz = z_new - z
        z = z_new
        if k % 10 == 9:
            r_prim = float(np.abs(a @ x - z).max())
            r_dual = float(np.abs(rho * (a.T @ dz)).max())
            if r_prim <= eps * max(1.0, float(np.abs(z).max())) and r_dual <= eps * scale:
                break
            if k % 50 == 49:
                ratio = math.sqrt((r_prim + 1e-300) / (r_dual / scale + 1e-300))
                if ratio > 5 or ratio < 0.2:
                    rho = float(np.clip(rho * ratio, 1e-6, 1e6))
                    fac = cho_factor(h + sigma * np.eye(x.size) + rho * (a.T @ a))
    out: FloatArray = np.clip(x, lo, hi)
    return out


def trajopt(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    n_waypoints: int = 30,
    d_safe: float = 0.005,
    d_check: float = 0.05,
    mu: float = 10.0,
    penalty_growth: float = 10.0,
    max_penalty: float = 1e4,
    trust: float = 0.1,
    min_trust: float = 1e-4,
    expand: float = 1.5,
    shrink: float = 0.5,
    accept: float = 0.25,
    tol: float = 1e-6,
    init: Any = None,
) -> PlannerResult:
    """Optimize waypoints from ``start`` to ``goal`` by sequential convex programming.

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
    rng : ignored (TrajOpt is deterministic)
    budget : int, optional
        Convex subproblems solved (QP solves), over all penalty rounds; default 100.
    n_waypoints : int
        ``N``: free waypoints.
    d_safe : float
        Required signed distance beyond the clearance, x the domain's diagonal.
    d_check : float
        Obstacles within this distance (x diagonal) of a point are linearized.
    mu : float
        First penalty coefficient; multiplied by ``penalty_growth`` up to ``max_penalty``.
    trust : float
        First trust-region half-width, x diagonal; ``min_trust`` ends a round.
    expand, shrink, accept : float
        Trust-region growth and shrink factors, and the ratio of true to
        model improvement above which a step is accepted.
    tol : float
        Model improvement (relative to the merit) below which a round converged.
    init : array_like, shape (M, 2), metres, optional
        Initial polyline (resampled to ``N + 2`` points); default the straight segment.

    Returns
    -------
    PlannerResult
        ``FOUND`` or ``DIVERGED``; ``cost_history`` holds the merit
        (objective + penalty at the current ``mu``) after every accepted step.
    """
    t0, n_qp, a, b = begin_run(budget, DEFAULT_BUDGET, "TrajOpt QP solves", start, goal)
    check_count(n_waypoints, "n_waypoints")
    check_positive(d_check=d_check, mu=mu, max_penalty=max_penalty, trust=trust, min_trust=min_trust, tol=tol)
    if not (math.isfinite(d_safe) and 0 <= d_safe < d_check):
        raise ValueError(f"d_safe must be >= 0 and below d_check, got {d_safe!r}")
    if not (expand > 1 and 0 < shrink < 1 and 0 < accept < 1 and penalty_growth > 1):
        raise ValueError("need expand > 1, 0 < shrink < 1, 0 < accept < 1 and penalty_growth > 1")
    settings: dict[str, Any] = {
        "budget": n_qp, "n_waypoints": n_waypoints, "d_safe": d_safe, "d_check": d_check, "mu": mu,
        "penalty_growth": penalty_growth, "max_penalty": max_penalty, "trust": trust,
        "min_trust": min_trust, "expand": expand, "shrink": shrink, "accept": accept, "tol": tol,
        "init": "straight" if init is None else "polyline",
    }
    bad = endpoint_failure(NAME, checker, a, b, t0, settings)
    if bad is not None:
        return bad
    prob = _TrajOpt(checker, a, b, int(n_waypoints), d_safe, d_check)
    x = prob.initial(init).ravel()

    history: list[float] = []
    solves = 0
    rounds = 0
    delta = trust
    done = False
    while not done:
        rounds += 1
        while solves < n_qp:  # convexify
            seg, t = prob.sample_points(x)
            m = prob.convexify(x, seg, t)
            jac = prob.model_rows(m) if m.seg.size else np.zeros((0, x.size))
            merit = prob.length_cost(x) + mu * prob.violation(x, seg, t)
            if not history:
                history.append(merit)
            converged = False
            while solves < n_qp:  # trust region
                x_new, model = prob.solve(x, m, jac, mu, delta)
                solves += 1
                model_gain = merit - model
                if model_gain <= tol * max(abs(merit), 1e-12):
                    converged = True
                    break
                true_new = prob.length_cost(x_new) + mu * prob.violation(x_new, seg, t)
                if (merit - true_new) / model_gain > accept:
                    x = x_new
                    delta = min(delta * expand, 1.0)
                    history.append(true_new)
                    break
                delta *= shrink
                if delta < min_trust:
                    converged = True
                    break
            if converged:
                break
        q = prob.full(x)
        valid = bool(checker.segments_valid(prob.world(q[:-1]), prob.world(q[1:])).all())
        if valid or solves >= n_qp or mu * penalty_growth > max_penalty:
            done = True
        else:
            mu *= penalty_growth
            delta = max(delta, trust)
    path = prob.polyline(x)
    what = (f"TrajOpt solved {solves} QPs over {rounds} penalty round(s) (mu up to {mu:.3g}), "
            f"merit {history[0]:.4g} -> {history[-1]:.4g}")
    return found_or_diverged(NAME, checker, path, solves, t0, settings, np.asarray(history), what)
