"""Plain RRT (LaValle, 1998) with goal bias: the tree stops growing at the first path.

The loop is compiled with numba and asks the checker's compiled query
(:func:`~splinepath.world.collision.segment_free` on the opaque world of
:meth:`~splinepath.world.collision.CollisionChecker.compiled`) whether an edge is
free, as :mod:`splinepath.planners.sampling.rrt_star` does; a checker subclass that
overrides ``segments_valid`` gets a numpy loop over its own answers.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..._jit import jit
from ...world.collision import CollisionChecker, scratch_for, segment_free
from ..base import PlannerResult, PlannerStatus, begin_run, finish, straight_or_endpoint_failure
from ..registry import PLANNERS
from .samples import check_goal_bias, goal_biased_samples
from .tree import branch_to_goal, nearest, nearest_numpy, steer, steer_numpy, uses_compiled_loop
from ..._types import FloatArray, IntArray


NAME = "rrt"
#: its budget when none is given (the registry's record holds it)
DEFAULT_BUDGET = PLANNERS[NAME].default_budget


@jit
def _grow(samples: FloatArray, goal: FloatArray, step: float, pos: FloatArray, parent: IntArray,
          state: IntArray, world: Any) -> None:
    """RRT iterations over ``samples``; ``state`` is ``[n_nodes, iterations, goal_parent]``."""
    n = state[0]
    scratch = scratch_for(world)
    gx = goal[0]
    gy = goal[1]
    for it in range(samples.shape[0]):
        qx = samples[it, 0]
        qy = samples[it, 1]
        i_near, d2_best = nearest(pos, n, qx, qy)
        dist = math.sqrt(d2_best)
        if dist == 0.0:
            continue
        nx, ny = steer(pos, i_near, qx, qy, dist, step)
        if not segment_free(pos[i_near, 0], pos[i_near, 1], nx, ny, world, scratch):
            continue
        pos[n, 0] = nx
        pos[n, 1] = ny
        parent[n] = i_near
        n += 1
        dgx = gx - nx
        dgy = gy - ny
        if dgx * dgx + dgy * dgy <= step * step and segment_free(nx, ny, gx, gy, world, scratch):
            state[0] = n
            state[1] = it + 1
            state[2] = n - 1
            return
    state[0] = n
    state[1] = samples.shape[0]
    state[2] = -1


def _grow_generic(checker: CollisionChecker, samples: FloatArray, goal: FloatArray, step: float,
                  pos: FloatArray, parent: IntArray, state: IntArray) -> None:
    """The same iterations as :func:`_grow` over any checker's ``segments_valid``."""
    n = int(state[0])
    for it in range(samples.shape[0]):
        q = samples[it]
        i_near, d2 = nearest_numpy(pos, n, q)
        dist = math.sqrt(d2)
        if dist == 0.0:
            continue
        new = steer_numpy(pos, i_near, q, dist, step)
        if not checker.segments_valid(pos[i_near][None], new[None])[0]:
            continue
        pos[n] = new
        parent[n] = i_near
        n += 1
        if ((goal - new) ** 2).sum() <= step * step and checker.segments_valid(new[None], goal[None])[0]:
            state[:] = (n, it + 1, n - 1)
            return
    state[:] = (n, samples.shape[0], -1)


def rrt(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    step: float | None = None,
    goal_bias: float = 0.05,
) -> PlannerResult:
    """Grow a random tree from ``start`` until an edge reaches ``goal``.

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
    rng : numpy.random.Generator or int or None
    budget : int, optional
        Samples drawn (iterations); default 5000.
    step : float, metres, optional
        Steering step; default 0.05 x the domain's diagonal. The goal is
        joined from any new node within one step whose edge to it is valid.
    goal_bias : float
        Probability that a sample is the goal.

    Returns
    -------
    PlannerResult
        ``FOUND`` with the tree's branch, or ``BUDGET_EXHAUSTED``.
    """
    t0, n_iter, a, b = begin_run(budget, DEFAULT_BUDGET, "RRT samples", start, goal)
    check_goal_bias(goal_bias)
    step = 0.05 * checker.diagonal if step is None else float(step)
    if not step > 0:
        raise ValueError(f"step must be > 0, got {step}")
    settings = {"budget": n_iter, "step": step, "goal_bias": goal_bias}
    done = straight_or_endpoint_failure(NAME, checker, a, b, t0, settings)
    if done is not None:
        return done
    samples = goal_biased_samples(np.random.default_rng(rng), checker.domain, n_iter, b, goal_bias)
    pos = np.empty((n_iter + 1, 2))
    parent = np.full(n_iter + 1, -1, dtype=np.int64)
    pos[0] = a
    state = np.array([1, 0, -1], dtype=np.int64)
    if uses_compiled_loop(checker):
        _grow(samples, b, step, pos, parent, state, checker.compiled())
    else:
        _grow_generic(checker, samples, b, step, pos, parent, state)
    n, iters, last = (int(v) for v in state)
    if last < 0:
        return finish(NAME, PlannerStatus.BUDGET_EXHAUSTED,
                      f"RRT reached no path to the goal in {iters} samples ({n} nodes)",
                      None, iters, t0, settings)
    return finish(NAME, PlannerStatus.FOUND, f"RRT reached the goal after {iters} samples ({n} nodes)",
                  branch_to_goal(pos, parent, last, b), iters, t0, settings)
