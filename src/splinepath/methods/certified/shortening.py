"""Shortening a collision-free polyline within its corridor.

Two steps, both through the checker only:

* :func:`shortcut` greedily replaces runs of vertices by the longest valid
  straight segment (from each kept vertex, jump to the farthest visible one);
* :func:`taut_path` pulls the polyline taut: the shortest path on the
  visibility graph of the polyline's vertices and the obstacle corners that
  lie within a tube around it. In a world of polygons the shortest path bends
  only at obstacle corners, so this reaches the locally shortest path of the
  corridor the planner found (the tube keeps it near that corridor).
"""

from __future__ import annotations

import numpy as np

from ...world.collision import CollisionChecker
from ..._types import FloatArray



def shortcut(path: FloatArray, checker: CollisionChecker) -> FloatArray:
    """Greedy shortcutting: from each kept vertex jump to the farthest visible one.

    Parameters
    ----------
    path : ndarray, shape (K, 2)
        A valid polyline.

    Returns
    -------
    ndarray, shape (K', 2), K' <= K
        Same ends; every segment valid; never longer than ``path``.
    """
    path = np.asarray(path, dtype=float)
    kept = [0]
    i = 0
    k = path.shape[0]
    while i < k - 1:
        later = np.arange(i + 1, k)
        ok = checker.segments_valid(np.broadcast_to(path[i], (later.size, 2)), path[later])
        j = int(later[np.flatnonzero(ok)].max()) if ok.any() else i + 1
        kept.append(j)
        i = j
    return path[kept]


def taut_path(
    path: FloatArray,
    checker: CollisionChecker,
    *,
    tube: float,
    margin: float,
) -> FloatArray:
    """Shortest polyline through the path's vertices and nearby corners.

    Parameters
    ----------
    path : ndarray, shape (K, 2)
        A valid polyline from start to goal.
    checker : CollisionChecker
    tube : float, metres
        Corners farther than this from ``path`` are not considered.
    margin : float, metres
        Bend points lie ``clearance + margin`` out from the obstacles
        (:meth:`CollisionChecker.bend_points`).

    Returns
    -------
    ndarray, shape (P, 2)
        Valid, same ends, never longer than ``path``.
    """
    path = np.asarray(path, dtype=float)
    corners = checker.bend_points(margin, near=path, within=tube)
    nodes = np.vstack([path, corners])
    n = nodes.shape[0]
    ii, jj = np.triu_indices(n, k=1)
    ok = checker.segments_valid(nodes[ii], nodes[jj])
    ii, jj = ii[ok], jj[ok]
    w = np.hypot(*(nodes[ii] - nodes[jj]).T)
    from scipy.sparse import csr_matrix  # imported when a path is shortened, not with the pipeline
    from scipy.sparse.csgraph import dijkstra

    graph = csr_matrix((np.concatenate([w, w]), (np.concatenate([ii, jj]), np.concatenate([jj, ii]))), shape=(n, n))
    goal = path.shape[0] - 1
    dist, pred = dijkstra(graph, directed=False, indices=0, return_predecessors=True)
    if not np.isfinite(dist[goal]):
        return path
    chain = [goal]
    while chain[-1] != 0:
        chain.append(int(pred[chain[-1]]))
    result: FloatArray = nodes[chain[::-1]]
    return result
