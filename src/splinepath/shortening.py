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
from numpy.typing import NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from . import geometry
from .collision import CollisionChecker

FloatArray = NDArray[np.float64]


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


def corner_waypoints(checker: CollisionChecker, *, margin: float) -> FloatArray:
    """Candidate bend points around each obstacle corner, shape (C, 2); only valid ones.

    With no clearance: each corner moved diagonally outward by ``margin``.
    With a (Euclidean) clearance ``R``: three points around each corner, at
    0, 45 and 90 degrees of its outer quadrant, on the polygon circumscribed
    about the circle of radius ``R + margin``, so that the segments joining
    them keep the clearance.
    """
    rects = checker.scenario.rects
    if rects.size == 0:
        return np.zeros((0, 2))
    corners = np.stack(
        [rects[:, [0, 1]], rects[:, [2, 1]], rects[:, [2, 3]], rects[:, [0, 3]]], axis=1
    )  # (M, 4, 2)
    outward = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    rho = checker.clearance + margin
    if checker.clearance == 0.0:
        pts = (corners + rho * outward[None]).reshape(-1, 2)
    else:
        scale = rho / np.cos(np.pi / 8.0)
        fans = np.stack(
            [outward * [1.0, 0.0], outward / np.sqrt(2.0), outward * [0.0, 1.0]], axis=1
        )  # (4, 3, 2): the three directions of each corner's quadrant
        pts = (corners[:, :, None, :] + scale * fans[None]).reshape(-1, 2)
    result: FloatArray = pts[checker.points_valid(pts)]
    return result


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
        Corners are moved outward by ``clearance + margin``.

    Returns
    -------
    ndarray, shape (P, 2)
        Valid, same ends, never longer than ``path``.
    """
    path = np.asarray(path, dtype=float)
    corners = corner_waypoints(checker, margin=margin)
    if corners.size:
        d = geometry.point_segment_distance(corners, path[:-1], path[1:]).min(axis=0)
        corners = corners[d <= tube]
    nodes = np.vstack([path, corners])
    n = nodes.shape[0]
    ii, jj = np.triu_indices(n, k=1)
    ok = checker.segments_valid(nodes[ii], nodes[jj])
    ii, jj = ii[ok], jj[ok]
    w = np.hypot(*(nodes[ii] - nodes[jj]).T)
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
