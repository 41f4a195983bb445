"""The clearance field the search over poses reads (:class:`~.pose_kernels.Field`), a tile at a time.

The margin checker's exact :meth:`~splinepath.world.collision.CollisionChecker.clearance_of_points`
on lattice points ``h`` apart over the domain (one ring of points beyond it), computed by tiles of
:data:`TILE` x :data:`TILE` points when the search first needs one and kept per checker (weakly)
while its world is the same: a later query on the same prepared world reads the tiles computed
before. The values are exact, so a query answers the same with them kept or computed again.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from ...world.collision import CollisionChecker
from .pose_kernels import Field

#: lattice cells a tile side (a tile holds their corners: one more point a side, shared with the next)
TILE = 16
#: the field's points at most (8 bytes each): a finer side asked for a large domain is widened
MAX_POINTS = 1 << 22

_FIELDS: weakref.WeakKeyDictionary[CollisionChecker, dict[float, tuple[object, Field]]] = weakref.WeakKeyDictionary()


def field_for(checker: CollisionChecker, h: float) -> Field:
    """The field of ``checker`` (its clearance is the margin ``m``) at lattice side ``h`` (wider
    when the domain would need more than :data:`MAX_POINTS`): the kept one while the checker's
    world is the same, else a new one with no tile computed. The side changes no answer, only how
    often the exact query is asked."""
    world = checker.compiled()
    kept = _FIELDS.setdefault(checker, {})
    got = kept.get(h)
    if got is not None and got[0] is world:
        return got[1]
    asked = h
    x0, y0, x1, y1 = checker.domain
    h = max(h, math.sqrt((x1 - x0 + 3 * h) * (y1 - y0 + 3 * h) / MAX_POINTS))
    nx, ny = int(math.ceil((x1 - x0) / h)) + 3, int(math.ceil((y1 - y0) / h)) + 3
    tx, ty = -(-(nx - 1) // TILE), -(-(ny - 1) // TILE)
    field = Field(np.full((nx, ny), np.nan), np.zeros((tx, ty), dtype=bool), float(x0 - h), float(y0 - h),
                  float(h), TILE, float(checker.clearance))
    kept[asked] = (world, field)
    return field


def fill(checker: CollisionChecker, field: Field, tile: int) -> int:
    """Compute tile ``tile`` (flat index) of ``field`` and the tiles about it not computed yet (its
    eight neighbours: the search asks for them soon); the number of tiles computed."""
    tx, ty = field.done.shape
    ti, tj = divmod(int(tile), ty)
    todo = [(a, b) for a in range(max(ti - 1, 0), min(ti + 2, tx)) for b in range(max(tj - 1, 0), min(tj + 2, ty))
            if not field.done[a, b]]
    nx, ny = field.values.shape
    blocks, points = [], []
    for a, b in todo:
        i0, j0 = a * field.tile, b * field.tile
        i1, j1 = min(i0 + field.tile + 1, nx), min(j0 + field.tile + 1, ny)  # and the next tile's first
        ii, jj = np.meshgrid(np.arange(i0, i1), np.arange(j0, j1), indexing="ij")
        blocks.append((i0, i1, j0, j1))
        points.append(np.column_stack([field.ox + ii.ravel() * field.h, field.oy + jj.ravel() * field.h]))
    if not todo:
        return 0
    values = checker.clearance_of_points(np.vstack(points))
    at = 0
    for (a, b), (i0, i1, j0, j1) in zip(todo, blocks):
        size = (i1 - i0) * (j1 - j0)
        field.values[i0:i1, j0:j1] = values[at:at + size].reshape(i1 - i0, j1 - j0)
        field.done[a, b] = True
        at += size
    return len(todo)
