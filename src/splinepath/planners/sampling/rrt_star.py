"""RRT* (Karaman & Frazzoli, 2011) over a validity checker.

The tree lives in flat arrays: positions, parents, costs, children as linked
lists (a rewire moves a subtree's cost in time proportional to its size); no
Python object per node. Nearest and near nodes come from a scan of all nodes
(a node grid was tried: ~15 % faster at 20 000 iterations, no faster at the
default 2000, and 3 s more first-run compilation). The loop is compiled with numba and asks the
:class:`~splinepath.world.collision.CollisionChecker`'s own compiled kernel whether
an edge is free through the checker's compiled query
(:func:`~splinepath.world.collision.segment_free` on the opaque world that
:meth:`~splinepath.world.collision.CollisionChecker.compiled` hands out): the planner
never reads obstacles, nor knows their kinds. Edges are checked lazily: choose-parent tries the
candidates in order of cost through them until one is free, rewiring checks
only the neighbours it would improve, and each answer serves both (edges
are symmetric). The tree is the one the eager version builds; any other
checker gets that version, a numpy loop over its ``segments_valid``, and the
tests check both give the same tree.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker, scratch_for, segment_free
from ..._jit import jit
from ...curves.arcs import polyline_length
from ...errors import NoPathFound
from ...world.scenario import Scenario
from ..base import PlannerResult, PlannerStatus, begin_run, endpoint_failure, finish
from ..registry import PLANNERS
from .samples import check_goal_bias, goal_biased_samples
from .tree import branch_to_goal, nearest, nearest_numpy, steer, steer_numpy, uses_compiled_loop
from ..._types import FloatArray, IntArray



NAME = "rrt_star"
#: its budget when none is given (the registry's record holds it)
DEFAULT_BUDGET = PLANNERS[NAME].default_budget


@dataclass(frozen=True)
class RRTStarResult:
    """What :func:`rrt_star` found.

    Attributes
    ----------
    path : ndarray, shape (K, 2)
        Start to goal, every segment collision-free.
    length : float
        Length of ``path``, metres.
    status : PlannerStatus
        ``FOUND`` (a run that finds no path raises :class:`~splinepath.errors.NoPathFound`).
    n_iter : int
        Iterations run.
    n_nodes : int
        Nodes in the tree.
    first_solution_iter : int
        Iteration at which the goal was first reached.
    cost_history : ndarray, shape (n_iter,)
        Best start-goal cost after each iteration (inf before the first solution).
    time_limited : bool
        The time limit stopped the iterations before the budget was spent.
    """

    path: FloatArray
    length: float
    status: PlannerStatus
    n_iter: int
    n_nodes: int
    first_solution_iter: int
    cost_history: FloatArray = field(repr=False)
    time_limited: bool = False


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


_GAPS = (701, 301, 132, 57, 23, 10, 4, 1)  # Ciura's shell-sort gaps


@jit
def _order_by(key: FloatArray, k: int, out: IntArray) -> None:
    """``out[:k]``: positions ``0 .. k-1`` ordered by ``(key, position)``, as a stable argsort."""
    for i in range(k):
        out[i] = i
    for gap in _GAPS:
        for i in range(gap, k):
            v = out[i]
            j = i
            while j >= gap and (key[out[j - gap]] > key[v] or (key[out[j - gap]] == key[v] and out[j - gap] > v)):
                out[j] = out[j - gap]
                j -= gap
            out[j] = v


@jit
def _grow(
    samples: FloatArray, it0: int, it1: int, goal: FloatArray, step: float, gamma: float,
    radius_cap: float, pos: FloatArray, parent: IntArray, cost: FloatArray, to_goal: FloatArray,
    child: IntArray, sibling: IntArray, prev: IntArray, goal_nodes: IntArray, state: IntArray,
    history: FloatArray, world: Any,
) -> None:
    """Run RRT* iterations ``it0 .. it1 - 1`` on the tree held in the arrays.

    ``state`` is ``[n_nodes, first_solution_iter, n_goal_nodes]``. Children
    are kept as linked lists (``child`` first child, ``sibling``/``prev`` the
    next and previous sibling) so that a rewire moves a whole subtree's cost
    in time proportional to its size.
    """
    n = state[0]
    n_goal = state[2]
    near = np.empty(pos.shape[0], dtype=np.int64)
    cand = np.empty(pos.shape[0], dtype=np.int64)
    through = np.empty(pos.shape[0])
    order = np.empty(pos.shape[0], dtype=np.int64)
    free = np.empty(pos.shape[0], dtype=np.int8)
    dn = np.empty(pos.shape[0])
    stack = np.empty(pos.shape[0], dtype=np.int64)
    scratch = scratch_for(world)
    gx = goal[0]
    gy = goal[1]
    for it in range(it0, it1):
        carry = history[it - 1] if it else np.inf
        qx = samples[it, 0]
        qy = samples[it, 1]
        i_near, d2_best = nearest(pos, n, qx, qy)  # the first of ties
        dist = math.sqrt(d2_best)
        if dist == 0.0:
            history[it] = carry
            continue
        newx, newy = steer(pos, i_near, qx, qy, dist, step)

        # Candidate parents: nodes within the shrinking near radius (and the nearest), ascending.
        radius = min(gamma * math.sqrt(math.log(n + 1) / (n + 1)), radius_cap)
        for i in range(n):
            dx = pos[i, 0] - newx
            dy = pos[i, 1] - newy
            dn[i] = math.sqrt(dx * dx + dy * dy)
        r_near = max(radius, dn[i_near] * (1 + 1e-12))
        n_cand = 0
        for i in range(n):
            if dn[i] <= r_near:
                cand[n_cand] = i
                n_cand += 1

        # Choose-parent, lazily: candidates in order of cost through them (ties
        # to the smaller index), edges checked until one is free. The same
        # parent as checking every edge first and taking the first minimum.
        for q in range(n_cand):
            through[q] = cost[cand[q]] + dn[cand[q]]
            free[q] = -1  # unknown
        k = -1
        tries = 0
        while k < 0 and tries < 8:  # the cheapest few, one by one: usually the first is free
            pick = -1
            for q in range(n_cand):
                if free[q] < 0 and (pick < 0 or through[q] < through[pick]):
                    pick = q
            if pick < 0:
                break
            i = cand[pick]
            if segment_free(pos[i, 0], pos[i, 1], newx, newy, world, scratch):
                k = pick
            free[pick] = 1 if k >= 0 else 0
            tries += 1
        if k < 0 and tries == 8:  # many blocked: sort what is left
            _order_by(through, n_cand, order)
            for q in range(n_cand):
                o = order[q]
                if free[o] >= 0:
                    continue
                i = cand[o]
                if segment_free(pos[i, 0], pos[i, 1], newx, newy, world, scratch):
                    free[o] = 1
                    k = o
                    break
                free[o] = 0
        if k < 0:
            history[it] = carry
            continue
        j = n
        pos[j, 0] = newx
        pos[j, 1] = newy
        p = cand[k]
        parent[j] = p
        cost[j] = through[k]
        child[j] = -1
        sibling[j] = child[p]
        prev[j] = -1
        if child[p] >= 0:
            prev[child[p]] = j
        child[p] = j
        n += 1

        # Rewire: neighbours that are cheaper through the new node. Whether a
        # neighbour qualifies is decided on the costs before any rewiring (as
        # a vectorized test would), its edge checked only then; the gain uses
        # its current cost.
        n_better = 0
        for q in range(n_cand):
            m = cand[q]
            if q == k or not cost[j] + dn[m] < cost[m] - 1e-12:
                continue
            if free[q] < 0:
                free[q] = segment_free(pos[m, 0], pos[m, 1], newx, newy, world, scratch)
            if free[q] == 1:
                near[n_better] = m
                n_better += 1
        for q in range(n_better):
            m = near[q]
            delta = cost[j] + dn[m] - cost[m]
            if delta >= 0:
                continue
            # Unlink m from its parent's children, link it under j.
            if prev[m] >= 0:
                sibling[prev[m]] = sibling[m]
            else:
                child[parent[m]] = sibling[m]
            if sibling[m] >= 0:
                prev[sibling[m]] = prev[m]
            parent[m] = j
            prev[m] = -1
            sibling[m] = child[j]
            if child[j] >= 0:
                prev[child[j]] = m
            child[j] = m
            cost[m] += delta
            top = 0
            c = child[m]
            while c >= 0:
                stack[top] = c
                top += 1
                c = sibling[c]
            while top:
                top -= 1
                d = stack[top]
                cost[d] += delta
                c = child[d]
                while c >= 0:
                    stack[top] = c
                    top += 1
                    c = sibling[c]

        dx = gx - newx
        dy = gy - newy
        dg = math.sqrt(dx * dx + dy * dy)
        if dg <= step and segment_free(newx, newy, gx, gy, world, scratch):
            to_goal[j] = dg
            goal_nodes[n_goal] = j
            n_goal += 1
        best = np.inf
        for q in range(n_goal):
            g = goal_nodes[q]
            t = cost[g] + to_goal[g]
            if t < best:
                best = t
        history[it] = best
        if state[1] < 0 and best < np.inf:
            state[1] = it
    state[0] = n
    state[2] = n_goal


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


def _grow_generic(
    checker: CollisionChecker, samples: FloatArray, goal: FloatArray, step: float, gamma: float,
    radius_cap: float, pos: FloatArray, parent: IntArray, cost: FloatArray, to_goal: FloatArray,
    history: FloatArray, n: int, t_start: float, time_limit: float | None,
) -> tuple[int, int, int, bool]:
    """The same iterations as :func:`_grow`, over any checker's ``segments_valid``.

    Slower (numpy calls per iteration); it gives the same tree as the
    compiled loop, which the tests check.
    """
    max_iter = samples.shape[0]
    first = -1
    timed_out = False
    it = 0
    for it in range(max_iter):
        if time_limit is not None and (it & 63) == 0 and time.perf_counter() - t_start > time_limit:
            timed_out = True
            break
        carry = history[it - 1] if it else np.inf
        q = samples[it]
        i_near, d2 = nearest_numpy(pos, n, q)
        dist = math.sqrt(d2)
        if dist == 0.0:
            history[it] = carry
            continue
        new = steer_numpy(pos, i_near, q, dist, step)
        radius = min(gamma * math.sqrt(math.log(n + 1) / (n + 1)), radius_cap)
        diff = pos[:n] - new
        dn = np.sqrt(np.einsum("ij,ij->i", diff, diff))
        near = np.flatnonzero(dn <= max(radius, dn[i_near] * (1 + 1e-12)))
        free = checker.segments_valid(pos[near], np.broadcast_to(new, (near.size, 2)))
        if not free.any():
            history[it] = carry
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
        better = cost[j] + dnear < cost[near] - 1e-12
        better[k] = False
        for m in near[better]:
            delta = cost[j] + dn[m] - cost[m]
            if delta >= 0:
                continue
            parent[m] = j
            cost[m] += delta
            cost[_descendants(parent, n, int(m))] += delta
        dx, dy = goal - new
        dg = math.sqrt(dx * dx + dy * dy)
        if dg <= step and checker.segments_valid(new[None], goal[None])[0]:
            to_goal[j] = dg
        history[it] = float((cost[:n] + to_goal[:n]).min())
        if first < 0 and np.isfinite(history[it]):
            first = it
    n_iter = it if timed_out else it + 1
    return n, n_iter, first, timed_out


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
    check_goal_bias(goal_bias)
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
    parent = np.full(cap, -1, dtype=np.int64)
    cost = np.empty(cap)
    to_goal = np.full(cap, np.inf)  # edge length to the goal when that edge is free
    pos[0] = start
    cost[0] = 0.0
    n = 1

    goal_nodes = np.empty(cap, dtype=np.int64)
    n_goal = 0
    if checker.segments_valid(start[None], goal[None])[0]:
        dx, dy = goal - start
        to_goal[0] = math.sqrt(dx * dx + dy * dy)
        goal_nodes[0] = 0
        n_goal = 1

    samples = goal_biased_samples(rng, problem.bounds, max_iter, goal, goal_bias)
    history = np.full(max_iter, np.inf)
    timed_out = False

    if uses_compiled_loop(checker):
        child = np.full(cap, -1, dtype=np.int64)
        sibling = np.full(cap, -1, dtype=np.int64)
        prev = np.full(cap, -1, dtype=np.int64)
        state = np.array([n, -1, n_goal], dtype=np.int64)
        world = checker.compiled()
        # Chunks of 64 iterations: the time limit is checked between them.
        chunk = max_iter if time_limit is None else 64
        n_iter = 0
        for it0 in range(0, max_iter, chunk):
            if time_limit is not None and time.perf_counter() - t_start > time_limit:
                timed_out = True
                break
            it1 = min(it0 + chunk, max_iter)
            _grow(
                samples, it0, it1, goal, step, gamma, radius_cap, pos, parent, cost, to_goal,
                child, sibling, prev, goal_nodes, state, history, world,
            )
            n_iter = it1
        n = int(state[0])
        first = int(state[1])
    else:
        n, n_iter, first, timed_out = _grow_generic(
            checker, samples, goal, step, gamma, radius_cap, pos, parent, cost, to_goal,
            history, n, t_start, time_limit,
        )
    total = cost[:n] + to_goal[:n]
    if not np.isfinite(total).any():
        raise NoPathFound(
            f"RRT* reached no path to the goal in {n_iter} iterations ({n} nodes); "
            "raise the iteration budget (--rrt-iterations) or the time limit"
        )
    path = branch_to_goal(pos, parent, int(np.argmin(total)), goal)
    return RRTStarResult(
        path=path,
        length=polyline_length(path),
        status=PlannerStatus.FOUND,
        n_iter=n_iter,
        n_nodes=n,
        first_solution_iter=first,
        cost_history=history[:n_iter],
        time_limited=timed_out,
    )


def rrt_star_planner(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    **settings: Any,
) -> PlannerResult:
    """RRT* through the planners' one interface: :func:`rrt_star` once with ``max_iter = budget``
    (default 2000).

    ``settings`` are :func:`rrt_star`'s keywords (``step``, ``goal_bias``, ``gamma``,
    ``radius_cap``, ``time_limit``). The tree keeps improving after its first
    solution until the budget is spent. ``BUDGET_EXHAUSTED`` when no node
    reached the goal. ``info`` holds the tree's figures (``nodes``,
    ``first_solution_iteration``, ``time_limited``).
    """
    t0, n_iter, a, b = begin_run(budget, DEFAULT_BUDGET, "RRT* iterations", start, goal)
    used = {"budget": n_iter, **settings}
    bad = endpoint_failure(NAME, checker, a, b, t0, used)
    if bad is not None:
        return bad
    problem = Problem((float(a[0]), float(a[1])), (float(b[0]), float(b[1])), checker.domain)
    try:
        res = rrt_star(problem, checker, max_iter=n_iter, rng=rng, **settings)
    except NoPathFound as exc:
        return finish(NAME, PlannerStatus.BUDGET_EXHAUSTED, str(exc), None, n_iter, t0, used)
    out = finish(
        NAME, PlannerStatus.FOUND,
        f"RRT* first reached the goal at iteration {res.first_solution_iter}, best after {res.n_iter} "
        f"iterations ({res.n_nodes} nodes{', stopped by its time limit' if res.time_limited else ''})",
        res.path, res.n_iter, t0, used, res.cost_history,
    )
    return dataclasses.replace(out, info={"nodes": res.n_nodes, "first_solution_iteration": res.first_solution_iter,
                                          "time_limited": res.time_limited}, record=res)
