"""What the tree planners (:mod:`.rrt`, :mod:`.rrt_star`) share: the nearest node and the step
towards a sample (compiled, with their numpy twins for the loops over any checker), the test that
picks the compiled loop, and the branch from the root to the goal.

The compiled pieces are inlined into the planners' loops (:func:`~splinepath._jit.jit_inline`):
they run once an iteration, and a call would cost as much as the work.
"""

from __future__ import annotations

import numpy as np

from ..._jit import jit_inline
from ...world.collision import CollisionChecker
from ..._types import FloatArray, IntArray


__all__ = ["branch_to_goal", "nearest", "nearest_numpy", "steer", "steer_numpy", "uses_compiled_loop"]


@jit_inline
def nearest(pos: FloatArray, n: int, qx: float, qy: float) -> tuple[int, float]:
    """The node of ``pos[:n]`` nearest to ``(qx, qy)`` (the first of equal distances) and its
    squared distance."""
    i_near = 0
    d2_best = np.inf
    for i in range(n):
        dx = pos[i, 0] - qx
        dy = pos[i, 1] - qy
        d2 = dx * dx + dy * dy
        if d2 < d2_best:
            d2_best = d2
            i_near = i
    return i_near, d2_best


@jit_inline
def steer(pos: FloatArray, i: int, qx: float, qy: float, dist: float, step: float) -> tuple[float, float]:
    """The point ``step`` from node ``i`` towards ``(qx, qy)``, ``dist`` > 0 away (the sample itself
    when nearer)."""
    f = min(1.0, step / dist)
    px = pos[i, 0]
    py = pos[i, 1]
    return px + (qx - px) * f, py + (qy - py) * f


def nearest_numpy(pos: FloatArray, n: int, q: FloatArray) -> tuple[int, float]:
    """:func:`nearest` in numpy (the same node and squared distance, to the bit)."""
    diff = pos[:n] - q
    d2 = diff[:, 0] * diff[:, 0] + diff[:, 1] * diff[:, 1]
    i = int(np.argmin(d2))
    return i, float(d2[i])


def steer_numpy(pos: FloatArray, i: int, q: FloatArray, dist: float, step: float) -> FloatArray:
    """:func:`steer` in numpy, as an array (2,)."""
    out: FloatArray = pos[i] + (q - pos[i]) * min(1.0, step / dist)
    return out


def uses_compiled_loop(checker: CollisionChecker) -> bool:
    """Can the compiled loop stand in for ``checker.segments_valid``?

    Only for the stock :class:`CollisionChecker` (a subclass that overrides
    ``segments_valid`` gets the generic loop over its own answers).
    """
    return (
        isinstance(checker, CollisionChecker)
        and type(checker).segments_valid is CollisionChecker.segments_valid
    )


def branch_to_goal(pos: FloatArray, parent: IntArray, last: int, goal: FloatArray) -> FloatArray:
    """The tree's positions from the root (``parent -1``) down to node ``last``, then ``goal``
    (once: not repeated when ``last`` stands on it), shape (K, 2)."""
    chain = [last]
    while parent[chain[-1]] >= 0:
        chain.append(int(parent[chain[-1]]))
    path: FloatArray = np.vstack([pos[chain[::-1]], goal[None]])
    if np.array_equal(path[-2], path[-1]):
        path = path[:-1]
    return path
