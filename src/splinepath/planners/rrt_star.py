"""RRT* (Karaman & Frazzoli, 2011) over a batched validity checker.

The tree lives in flat arrays (positions, parents, costs); every iteration
asks the checker once for all candidate edges of the new node, and reuses the
answers for choose-parent and rewiring (edges are symmetric).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..collision import CollisionChecker
from ..errors import NoPathFound
from ..results import RRTStarResult, RRTStatus
from ..scenario import Scenario

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class Problem:
    """Start, goal and sampling bounds of a planning query (metres)."""

    start: tuple[float, float]
    goal: tuple[float, float]
    bounds: tuple[float, float, float, float]

    @classmethod
    def from_scenario(cls, scenario: Scenario) -> Problem:
        return cls(scenario.start, scenario.goal, scenario.domain)

    @property
    def diagonal(self) -> float:
        xmin, ymin, xmax, ymax = self.bounds
        return math.hypot(xmax - xmin, ymax - ymin)


def _descendants(parent: IntArray, n: int, root: int) -> IntArray:
    """Every node below ``root`` in the tree ``parent[:n]`` (not ``root`` itself)."""
    out = []
    frontier = np.array([root])
    par = parent[:n]
    while frontier.size:
        kids = np.flatnonzero(np.isin(par, frontier))
        if not kids.size:
            break
        out.append(kids)
        frontier = kids
    return np.concatenate(out) if out else np.empty(0, dtype=np.intp)


def rrt_star(
    problem: Problem,
    checker: CollisionChecker,
    *,
    max_iter: int = 2000,
    step: float | None = None,
    goal_bias: float = 0.05,
    gamma: float | None = None,
    radius_cap: float | None = None,
    time_limit: float | None = None,
    rng: np.random.Generator | int | None = None,
) -> RRTStarResult:
    """Find a near-shortest collision-free polyline from start to goal.

    Parameters
    ----------
    problem : Problem
    checker : CollisionChecker
        Answers point and segment validity in batches.
    max_iter : int
        Iterations (samples drawn); the tree keeps improving after the first
        solution until this budget (or ``time_limit``) is spent.
    step : float, metres, optional
        Steering step; default 0.1 x the domain's diagonal.
    goal_bias : float
        Probability of sampling the goal.
    gamma : float, optional
        Near-radius constant: radius = min(gamma * sqrt(log n / n), radius_cap).
        Default three times Karaman & Frazzoli's bound for 2-D,
        ``gamma* = 2 sqrt(1.5 * area / pi)``, so that paths have about the
        paper's number of points (12 to 25 on a 1 m square).
    radius_cap : float, metres, optional
        Largest near radius; default 0.15 x the domain's diagonal.
    time_limit : float, seconds, optional
        Stop after this wall time even if iterations remain.
    rng : numpy.random.Generator or int or None

    Returns
    -------
    RRTStarResult

    Raises
    ------
    NoPathFound
        No node reached the goal within the budget.
    """
    if max_iter < 1:
        raise ValueError(f"max_iter must be >= 1, got {max_iter}")
    if not 0.0 <= goal_bias < 1.0:
        raise ValueError(f"goal_bias must be in [0, 1), got {goal_bias}")
    rng = np.random.default_rng(rng)
    xmin, ymin, xmax, ymax = problem.bounds
    start = np.asarray(problem.start, dtype=float)
    goal = np.asarray(problem.goal, dtype=float)
    diag = problem.diagonal
    step = 0.1 * diag if step is None else float(step)
    if step <= 0:
        raise ValueError(f"step must be > 0, got {step}")
    area = (xmax - xmin) * (ymax - ymin)
    gamma = 6.0 * math.sqrt(1.5 * area / math.pi) if gamma is None else float(gamma)
    radius_cap = 0.15 * diag if radius_cap is None else float(radius_cap)
    t_start = time.perf_counter()

    cap = max_iter + 1
    pos = np.empty((cap, 2))
    parent = np.full(cap, -1, dtype=np.intp)
    cost = np.empty(cap)
    to_goal = np.full(cap, np.inf)  # edge length to the goal when that edge is free
    pos[0] = start
    cost[0] = 0.0
    n = 1

    if checker.segments_valid(start[None], goal[None])[0]:
        to_goal[0] = float(np.linalg.norm(goal - start))

    samples = rng.random((max_iter, 2)) * [xmax - xmin, ymax - ymin] + [xmin, ymin]
    use_goal = rng.random(max_iter) < goal_bias
    samples[use_goal] = goal
    history = np.full(max_iter, np.inf)
    first = -1
    status = RRTStatus.EXACT_SOLUTION
    it = 0
    for it in range(max_iter):
        if time_limit is not None and (it & 63) == 0 and time.perf_counter() - t_start > time_limit:
            status = RRTStatus.TIMEOUT
            break
        q = samples[it]
        diff = pos[:n] - q
        d2 = np.einsum("ij,ij->i", diff, diff)
        i_near = int(np.argmin(d2))
        dist = math.sqrt(d2[i_near])
        if dist == 0.0:
            history[it] = history[it - 1] if it else np.inf
            continue
        new = pos[i_near] + (q - pos[i_near]) * min(1.0, step / dist)

        # Candidate parents: nodes within the shrinking near radius (and the nearest).
        radius = min(gamma * math.sqrt(math.log(n + 1) / (n + 1)), radius_cap)
        diff = pos[:n] - new
        dn = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        near = np.flatnonzero(dn <= max(radius, dn[i_near] * (1 + 1e-12)))
        free = checker.segments_valid(pos[near], np.broadcast_to(new, (near.size, 2)))
        if not free.any():
            history[it] = history[it - 1] if it else np.inf
            continue
        near = near[free]
        dnear = dn[near]
        through = cost[near] + dnear
        k = int(np.argmin(through))
        j = n
        pos[j] = new
        parent[j] = near[k]
        cost[j] = through[k]
        n += 1

        # Rewire: neighbours that are cheaper through the new node.
        better = cost[j] + dnear < cost[near] - 1e-12
        better[k] = False
        for m in near[better]:
            # Skip if m is an ancestor of j (cannot happen with positive costs, but be safe).
            delta = cost[j] + float(np.linalg.norm(pos[m] - new)) - cost[m]
            if delta >= 0:
                continue
            parent[m] = j
            cost[m] += delta
            sub = _descendants(parent, n, int(m))
            cost[sub] += delta

        dg = float(np.linalg.norm(goal - new))
        if dg <= step and checker.segments_valid(new[None], goal[None])[0]:
            to_goal[j] = dg
        best = cost[:n] + to_goal[:n]
        history[it] = float(best.min())
        if first < 0 and np.isfinite(history[it]):
            first = it
    n_iter = it + 1 if status is RRTStatus.EXACT_SOLUTION else it
    total = cost[:n] + to_goal[:n]
    if not np.isfinite(total).any():
        raise NoPathFound(
            f"RRT* reached no path to the goal in {n_iter} iterations ({n} nodes); "
            "raise the iteration budget (--rrt-iterations) or the time limit"
        )
    last = int(np.argmin(total))
    chain = [last]
    while parent[chain[-1]] >= 0:
        chain.append(int(parent[chain[-1]]))
    path = np.vstack([pos[chain[::-1]], goal[None]])
    if np.array_equal(path[-2], path[-1]):
        path = path[:-1]
    seg = np.diff(path, axis=0)
    length = float(np.hypot(seg[:, 0], seg[:, 1]).sum())
    return RRTStarResult(
        path=path,
        length=length,
        status=status,
        n_iter=n_iter,
        n_nodes=n,
        first_solution_iter=first,
        cost_history=history[:n_iter],
    )
