"""PRM* (Karaman & Frazzoli, 2011) with k-nearest neighbours.

``n`` uniform samples (the budget) are drawn; the valid ones, the start and
the goal become the roadmap's nodes. Each node is joined to its
``k = ceil(e (1 + 1/d) log n)`` nearest neighbours (d = 2; the bound above
which the k-nearest PRM is asymptotically optimal) through a KD-tree, every
candidate edge is checked in one batched ``segments_valid`` call, and
Dijkstra on the sparse graph gives the shortest roadmap path.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
from ..base import PlannerResult, PlannerStatus, begin_run, check_count, finish, straight_or_endpoint_failure
from ..registry import PLANNERS
from ..._types import FloatArray as FloatArray  # its name of earlier versions
from .samples import uniform_samples


NAME = "prm_star"
#: its budget when none is given (the registry's record holds it)
DEFAULT_BUDGET = PLANNERS[NAME].default_budget


def k_prm_star(n: int, dimension: int = 2) -> int:
    """PRM*'s neighbour count ``ceil(e (1 + 1/d) log n)`` for ``n`` nodes (at least 1)."""
    return max(1, math.ceil(math.e * (1.0 + 1.0 / dimension) * math.log(max(n, 2))))


def prm_star(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    k: int | None = None,
) -> PlannerResult:
    """Shortest path on a k-nearest PRM* roadmap.

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
    rng : numpy.random.Generator or int or None
    budget : int, optional
        Samples drawn, valid or not; default 1000.
    k : int, optional
        Neighbours per node; default PRM*'s ``ceil(e (1 + 1/2) log n)``
        with ``n`` the number of roadmap nodes.

    Returns
    -------
    PlannerResult
        ``FOUND`` with the roadmap's shortest path, or ``BUDGET_EXHAUSTED``
        when start and goal lie in different roadmap components.
    """
    t0, n_samples, a, b = begin_run(budget, DEFAULT_BUDGET, "PRM* samples", start, goal)
    if k is not None:
        check_count(k, "k")
    settings: dict[str, Any] = {"budget": n_samples, "k": k}
    done = straight_or_endpoint_failure(NAME, checker, a, b, t0, settings)
    if done is not None:
        return done
    samples = uniform_samples(np.random.default_rng(rng), checker.domain, n_samples)
    nodes = np.vstack([a, b, samples[checker.points_valid(samples)]])
    n = nodes.shape[0]
    kk = min(k_prm_star(n) if k is None else int(k), n - 1)
    settings["k"] = kk
    from scipy.sparse import coo_matrix  # imported when PRM* runs, not with the registry
    from scipy.sparse.csgraph import dijkstra
    from scipy.spatial import cKDTree

    _, nbr = cKDTree(nodes).query(nodes, k=kk + 1)
    i = np.repeat(np.arange(n), kk)
    j = np.asarray(nbr)[:, 1:].reshape(-1)
    keep = j < n  # cKDTree pads missing neighbours with n
    i, j = i[keep], j[keep]
    lo, hi = np.minimum(i, j), np.maximum(i, j)
    pairs = np.unique(np.column_stack([lo, hi]), axis=0)
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    free = checker.segments_valid(nodes[pairs[:, 0]], nodes[pairs[:, 1]])
    edges = pairs[free]
    w = np.hypot(*(nodes[edges[:, 0]] - nodes[edges[:, 1]]).T)
    # Zero-length edges (duplicate samples) would vanish from a sparse matrix.
    w = np.maximum(w, 1e-300)
    graph = coo_matrix((w, (edges[:, 0], edges[:, 1])), shape=(n, n)).tocsr()
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    what = f"{n} nodes ({n - 2} valid of {n_samples} samples), k = {kk}, {edges.shape[0]} valid edges"
    if not np.isfinite(dist[1]):
        return finish(NAME, PlannerStatus.BUDGET_EXHAUSTED,
                      f"the roadmap does not join start and goal: {what}", None, n_samples, t0, settings)
    chain = [1]
    while chain[-1] != 0:
        chain.append(int(pred[chain[-1]]))
    path = nodes[chain[::-1]].copy()
    return finish(NAME, PlannerStatus.FOUND, f"shortest roadmap path over {what}", path, n_samples, t0,
                  settings)
