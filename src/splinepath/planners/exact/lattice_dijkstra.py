"""The lattice bound's Dijkstra (:mod:`splinepath.planners.exact.lattice_bound`): Dial's buckets
over the lattice points, an A* toward the start when there is one, that stops at a reach and can go
on to a larger one (:class:`_Settling`), and the bound it writes."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..._jit import jit, jit_inline
from ..._types import FloatArray

#: the Dijkstra's buckets per cell side (finer buckets take fewer points twice, see :func:`_dijkstra`)
BUCKETS_PER_CELL = 4


def _dijkstra(nx: int, ny: int, seeds: NDArray[np.int64], seed_keys: FloatArray, side: float,
              moves: NDArray[np.int64], lengths: FloatArray, masks: NDArray[np.int64],
              stops: NDArray[np.int64], reach: float, ox: float, oy: float, ax: float, ay: float,
              aimed: bool) -> tuple[FloatArray, float]:
    """Distances on the lattice points of an ``nx`` x ``ny``-cell lattice from the points ``seeds``
    (flat indices ``i (ny + 1) + j``, distinct) at distances ``seed_keys``, by the moves each point's
    ``masks`` allows (:func:`_move_masks`: each move only through kept cells).

    The points are taken in order of their keys, in buckets of width ``h / BUCKETS_PER_CELL``
    (``h`` the cell side): ``D(v)``, a Dijkstra, or with ``aimed`` ``D(v) + |v - a|`` (``a = (ax,
    ay)``, the start; the lattice's origin at ``(ox, oy)``), an A* toward the start, whose
    straight line is a consistent heuristic (a move is as long as its displacement): a key never
    falls along a move. A point lowered after it was taken is taken again (label correcting), so
    once the buckets up to ``b`` are empty every point whose key lies below their end has its
    exact distance (the points of its shortest path have keys no larger, by consistency, and each
    was taken at its exact distance, lowering the next): the order within a bucket changes the
    work, never the answer (the full Dijkstra: 0.14 -> 0.09 s on 2^20 cells with buckets rather
    than a heap).

    ``aimed`` with ``stops`` (flat indices, the corners of the start's cell): once one of them is
    taken, at key ``d``, the search ends when its buckets pass ``F = reach d`` (about): every
    point whose key is below ``F`` has its exact distance, every other one ``max(F - |v - a|,
    0)``, a lower bound (its key is at least ``F``). Before a stop is taken the A* keeps to the
    points with ``D(v) + |v - a| <= D(a)`` about (the near-shortest paths to the start), not the
    disc ``D(v) <= D(a)`` of a Dijkstra. Returns the distances and ``F`` (inf: it went everywhere
    it could; the points it did not reach are cut off, inf). :class:`_Settling` holds a search
    that can go on to a larger ``F`` (:meth:`DistanceBound.extend`).

    The buckets are a ring (a move raises a key by at most twice its length) of doubly linked
    lists through the points; a point lowered moves to its new bucket."""
    run = _Settling(nx, ny, seeds, seed_keys, side, moves, lengths, masks, stops, ox, oy, ax, ay, aimed)
    out = np.empty((nx + 1) * (ny + 1))
    far = run.settle(reach, out)
    return out.reshape(nx + 1, ny + 1), far


class _Settling:
    """A goal's Dijkstra (A*) in progress (see :func:`_dijkstra`): its work arrays, to go on."""

    def __init__(self, nx: int, ny: int, seeds: NDArray[np.int64], seed_keys: FloatArray, side: float,
                 moves: NDArray[np.int64], lengths: FloatArray, masks: NDArray[np.int64], stops: NDArray[np.int64],
                 ox: float, oy: float, ax: float, ay: float, aimed: bool) -> None:
        self.args = (nx, ny, side, moves, lengths, masks, stops, ox, oy, ax, ay, aimed)
        self.work = _settle_start(nx, ny, seeds, seed_keys, side, lengths, ox, oy, ax, ay, aimed)
        self.first: float = math.nan  # the key of the first stop taken, once taken

    def settle(self, reach: float, out: FloatArray) -> float:
        """Go on until the buckets pass ``reach`` times the first stop's key (all the way without
        a start), then write the bound into ``out`` (flat); return its ``F`` (inf: complete)."""
        dist, nxt, prv, slot_of, head, state = self.work
        _settle_run(dist, nxt, prv, slot_of, head, state, *self.args, reach)
        nx, ny, side, _, _, _, _, ox, oy, ax, ay, aimed = self.args
        if state[1] == 0 or not aimed or state[2] == _NOT_YET:  # the queue ran out: all exact
            out[:] = dist
            return math.inf
        self.first = float(state[4]) / (1 << 20) * side  # (kept as a fixed-point integer)
        far = float(state[2]) * side / BUCKETS_PER_CELL  # the start of bucket ``last``: below it, all exact
        _publish(dist, out, ny + 1, ox, oy, side, ax, ay, far)
        return far


#: ``state[2]`` of a search whose stop is not taken yet
_NOT_YET = 1 << 62


@jit
def _settle_start(nx: int, ny: int, seeds: NDArray[np.int64], seed_keys: FloatArray, side: float,
                  lengths: FloatArray, ox: float, oy: float, ax: float, ay: float, aimed: bool,
                  ) -> tuple[FloatArray, NDArray[np.int32], NDArray[np.int32], NDArray[np.int32], NDArray[np.int32],
                             NDArray[np.int64]]:
    """The work arrays of :func:`_dijkstra`, its seeds in their buckets: distances, the buckets'
    links (next, previous, slot), the ring's heads, and ``state``: the bucket to take next, the
    points queued, the last bucket to take (:data:`_NOT_YET` until a stop is taken), whether one
    is, the first stop's key in 2^-20 cells."""
    stride = ny + 1
    total = (nx + 1) * stride
    dist = np.full(total, np.inf)
    nxt = np.full(total, -1, dtype=np.int32)
    prv = np.full(total, -1, dtype=np.int32)
    slot_of = np.full(total, -1, dtype=np.int32)  # the bucket slot a point is in; -1: none
    inv = BUCKETS_PER_CELL / side
    lo_b, hi_b = 1 << 62, 0
    for s in range(seeds.shape[0]):
        k = seed_keys[s] + (_aim(seeds[s], stride, ox, oy, side, ax, ay) if aimed else 0.0)
        lo_b, hi_b = min(lo_b, int(k * inv)), max(hi_b, int(k * inv))
    longest = 0.0
    for m in range(lengths.shape[0]):  # (not .max(): it would load numba's linear algebra, and scipy.linalg)
        longest = max(longest, lengths[m])
    ring = 1
    while ring < hi_b - lo_b + int(math.ceil(2.0 * longest * BUCKETS_PER_CELL)) + 2:
        ring *= 2
    head = np.full(ring, -1, dtype=np.int32)
    for s in range(seeds.shape[0]):
        v = seeds[s]
        dist[v] = seed_keys[s]
        k = seed_keys[s] + (_aim(v, stride, ox, oy, side, ax, ay) if aimed else 0.0)
        sl = int(k * inv) & (ring - 1)
        nxt[v], prv[v], slot_of[v] = head[sl], -1, sl
        if head[sl] >= 0:
            prv[head[sl]] = v
        head[sl] = v
    state = np.array([lo_b, seeds.shape[0], _NOT_YET, 0, 0], dtype=np.int64)
    return dist, nxt, prv, slot_of, head, state


@jit
def _settle_run(dist: FloatArray, nxt: NDArray[np.int32], prv: NDArray[np.int32], slot_of: NDArray[np.int32],
                head: NDArray[np.int32], state: NDArray[np.int64], nx: int, ny: int, side: float,
                moves: NDArray[np.int64], lengths: FloatArray, masks: NDArray[np.int64], stops: NDArray[np.int64],
                ox: float, oy: float, ax: float, ay: float, aimed: bool, reach: float) -> None:
    """Take :func:`_dijkstra`'s buckets in order from ``state[0]`` until the queue is empty or, once
    a stop is taken (now or before), the buckets pass ``reach`` times its key."""
    stride = ny + 1
    ring = head.shape[0]
    steps = np.empty(moves.shape[0], dtype=np.int64)
    step_len = np.empty(moves.shape[0])
    for m in range(moves.shape[0]):
        steps[m] = moves[m, 0] * stride + moves[m, 1]
        step_len[m] = side * lengths[m]
    inv = BUCKETS_PER_CELL / side
    bucket, queued = state[0], state[1]
    last = _NOT_YET
    if state[3]:
        last = max(int(reach * (state[4] / (1 << 20)) * BUCKETS_PER_CELL) + 1, bucket - 1)
    while queued > 0 and bucket <= last:
        sl = bucket & (ring - 1)
        while head[sl] >= 0:
            v = head[sl]
            head[sl] = nxt[v]
            if nxt[v] >= 0:
                prv[nxt[v]] = -1
            slot_of[v] = -1
            queued -= 1
            d = dist[v]
            if aimed and not state[3]:
                for k in range(stops.shape[0]):
                    if stops[k] == v:
                        state[3] = 1
                        key = d + _aim(v, stride, ox, oy, side, ax, ay)
                        state[4] = int(key * inv / BUCKETS_PER_CELL * (1 << 20))
                        last = max(int(reach * (state[4] / (1 << 20)) * BUCKETS_PER_CELL) + 1, bucket)
            bits = masks[v]
            for m in range(moves.shape[0]):
                if not (bits >> m) & 1:
                    continue
                u = v + steps[m]
                nd = d + step_len[m]
                if not nd < dist[u]:
                    continue
                key = nd + _aim(u, stride, ox, oy, side, ax, ay) if aimed else nd
                if slot_of[u] >= 0:  # in a bucket: unlink it
                    if prv[u] >= 0:
                        nxt[prv[u]] = nxt[u]
                    else:
                        head[slot_of[u]] = nxt[u]
                    if nxt[u] >= 0:
                        prv[nxt[u]] = prv[u]
                else:
                    queued += 1
                dist[u] = nd
                nb = max(int(key * inv), bucket) & (ring - 1)
                nxt[u], prv[u], slot_of[u] = head[nb], -1, nb
                if head[nb] >= 0:
                    prv[head[nb]] = u
                head[nb] = u
        bucket += 1
    state[0], state[1], state[2] = bucket, queued, last if state[3] else _NOT_YET


@jit
def _publish(dist: FloatArray, out: FloatArray, stride: int, ox: float, oy: float, side: float, ax: float,
             ay: float, far: float) -> None:
    """The bound of a search stopped at ``far`` (see :func:`_dijkstra`): ``dist`` where the key is
    below it, ``max(far - |v - a|, 0)`` elsewhere, into ``out``."""
    far2 = far * far
    for v in range(dist.shape[0]):
        dx, dy = ox + (v // stride) * side - ax, oy + (v % stride) * side - ay
        r2 = dx * dx + dy * dy
        if r2 >= far2:
            out[v] = 0.0
        else:
            h_v = math.sqrt(r2)
            out[v] = dist[v] if dist[v] + h_v < far else max(far - h_v, 0.0)


@jit_inline
def _aim(v: int, stride: int, ox: float, oy: float, side: float, ax: float, ay: float) -> float:
    """The straight line from lattice point ``v`` (flat index) to ``(ax, ay)``."""
    dx, dy = ox + (v // stride) * side - ax, oy + (v % stride) * side - ay
    return math.sqrt(dx * dx + dy * dy)
