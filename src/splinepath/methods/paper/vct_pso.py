"""VCT-PSO: inertia-weight particle swarm with a varying cognitive term.

Following Y. Romasevych's reference code: positions start uniform in the
bounds and velocities at zero; every iteration moves the whole swarm, then
updates personal and global bests. On iterations ``t`` with ``t % rc == 0``
each particle's cognitive term pulls toward the personal best of a particle
drawn uniformly at random (possibly itself) instead of its own.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from ...results import OptimizeResult
from ..._types import FloatArray



def _as_bounds(bounds: ArrayLike) -> tuple[FloatArray, FloatArray]:
    b = np.asarray(bounds, dtype=float)
    if b.ndim != 2 or b.shape[1] != 2 or b.shape[0] < 1:
        raise ValueError(f"bounds must have shape (D, 2) as (low, high) rows, got {b.shape}")
    if not np.isfinite(b).all() or (b[:, 1] < b[:, 0]).any():
        raise ValueError("bounds must be finite with low <= high in every row")
    return b[:, 0].copy(), b[:, 1].copy()


def velocity_update(
    v: FloatArray,
    x: FloatArray,
    pbest_m: FloatArray,
    gbest: FloatArray,
    r1: FloatArray,
    r2: FloatArray,
    *,
    w: float,
    c1: float,
    c2: float,
) -> FloatArray:
    """``w v + c1 r1 (pbest_m - x) + c2 r2 (gbest - x)`` for the whole swarm, shape (S, D)."""
    out: FloatArray = w * v + c1 * r1 * (pbest_m - x) + c2 * r2 * (gbest[None, :] - x)
    return out


def clamp_to_bounds(
    x: FloatArray, v: FloatArray, low: FloatArray, high: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Coordinates that left the bounds are set to the bound and their velocity to zero."""
    out = (x < low) | (x > high)
    return np.clip(x, low, high), np.where(out, 0.0, v)


def vct_pso(
    fun: Callable[[FloatArray], ArrayLike],
    bounds: ArrayLike,
    *,
    n_particles: int = 50,
    n_iter: int = 100,
    w: float = 0.72,
    c1: float = 1.19,
    c2: float = 1.19,
    rc: int = 5,
    rng: np.random.Generator | int | None = None,
    callback: Callable[[OptimizeResult], bool | None] | None = None,
) -> OptimizeResult:
    """Minimize ``fun`` over a box with VCT-PSO (defaults: the paper's Table 1).

    Parameters
    ----------
    fun : callable
        ``fun(x)`` with ``x`` of shape (S, D), the whole swarm, returns S costs.
    bounds : array_like, shape (D, 2)
        ``(low, high)`` of each coordinate.
    n_particles : int
        Swarm size S (Table 1: 50).
    n_iter : int
        Iterations (Table 1: 100).
    w, c1, c2 : float
        Inertia, cognitive and social weights (Table 1: 0.72, 1.19, 1.19).
    rc : int
        Every ``rc``-th iteration the cognitive term uses a random particle's
        personal best (Table 1: 5). ``rc = 0`` turns this off (plain PSO).
    rng : numpy.random.Generator or int or None
    callback : callable, optional
        Called after each iteration with the current :class:`OptimizeResult`;
        returning True stops the run.

    Returns
    -------
    OptimizeResult
        ``x`` the best point, ``fun`` its cost, ``history`` the best cost
        after each iteration.

    Examples
    --------
    >>> sphere = lambda x: (x ** 2).sum(axis=1)
    >>> res = vct_pso(sphere, [[-5, 5]] * 3, rng=1)
    >>> bool(res.fun < 1e-6)
    True
    """
    if n_particles < 1 or n_iter < 0:
        raise ValueError("n_particles must be >= 1 and n_iter >= 0")
    if rc < 0:
        raise ValueError(f"rc must be >= 0, got {rc}")
    if not np.isfinite([w, c1, c2]).all():
        raise ValueError(f"w, c1 and c2 must be finite numbers, got {w!r}, {c1!r}, {c2!r}")
    rng = np.random.default_rng(rng)
    low, high = _as_bounds(bounds)
    dim = low.size

    def evaluate(x: FloatArray) -> FloatArray:
        f = np.asarray(fun(x), dtype=float).reshape(-1)
        if f.shape != (x.shape[0],):
            raise ValueError(f"fun must return one cost per particle ({x.shape[0]}), got {f.shape}")
        return np.where(np.isnan(f), np.inf, f)

    x = low + rng.random((n_particles, dim)) * (high - low)
    v = np.zeros_like(x)
    f = evaluate(x)
    pbest, pbest_f = x.copy(), f.copy()
    g = int(np.argmin(pbest_f))
    gbest, gbest_f = pbest[g].copy(), float(pbest_f[g])
    history = np.empty(n_iter)
    nfev = n_particles
    nit = 0
    message = "maximum number of iterations reached"
    rows = np.arange(n_particles)
    for t in range(1, n_iter + 1):
        r1 = rng.random((n_particles, dim))
        r2 = rng.random((n_particles, dim))
        m = rng.integers(0, n_particles, n_particles) if rc and t % rc == 0 else rows
        v = velocity_update(v, x, pbest[m], gbest, r1, r2, w=w, c1=c1, c2=c2)
        x, v = clamp_to_bounds(x + v, v, low, high)
        f = evaluate(x)
        nfev += n_particles
        improved = f < pbest_f
        pbest[improved] = x[improved]
        pbest_f[improved] = f[improved]
        g = int(np.argmin(pbest_f))
        if pbest_f[g] < gbest_f:
            gbest, gbest_f = pbest[g].copy(), float(pbest_f[g])
        history[t - 1] = gbest_f
        nit = t
        if callback is not None:
            state = OptimizeResult(gbest.copy(), gbest_f, nit, nfev, history[:nit].copy())
            if callback(state):
                message = "stopped by the callback"
                break
    return OptimizeResult(
        x=gbest,
        fun=gbest_f,
        nit=nit,
        nfev=nfev,
        history=history[:nit].copy(),
        success=bool(np.isfinite(gbest_f)),
        message=message,
    )
