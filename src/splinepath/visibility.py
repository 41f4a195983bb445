"""The exact shortest path keeping a clearance: A* on the tangent-visibility graph.

Grown by a Euclidean clearance ``R``, every convex obstacle corner becomes an
arc of radius ``R`` (radius 0 with no clearance, or for rectangles under the
``"square"`` model) and every disc a circle of its radius plus ``R``; the
shortest path of a disc robot is a chain of straight segments tangent to
these circles and arcs along them (the free space's boundary elsewhere is
straight or concave, where a shortest path never bends). The checker lists
the circles (:meth:`~splinepath.collision.CollisionChecker.tangent_circles`).

Search
------
A state is a point where the path arrives on a circle, with the winding it
keeps around it (counter-clockwise: the obstacle on the left). From a state
the candidates are the tangent segments to every other circle, in both
windings, and to the goal; a candidate's cost adds the arc from the arrival
point to the segment's departure point (it must stay inside the corner's
outward sector) and the segment's length. Candidates are ranked by cost plus
the straight-line distance to the goal (A*, admissible and consistent) and
checked only when they come first (lazily): the segment's exact clearance
from the checker, and the arc's clearance at samples. Each expansion's
candidates are sorted once and enter the heap through a cursor, so the heap
holds one entry per expansion. A state dominated by an earlier arrival on the
same circle (cheaper once the arc between them is added) is not expanded.

Complete, and proven
--------------------
The graph contains a shortest path whenever one exists, so a search that
runs out of states proves that none does. A search from the goal runs beside
the one from the start: a sealed goal (or start) is proven in the few
expansions its pocket holds, and the witness is the obstacles that stop rays
cast from it.

Resolution: the circles are grown by ``eps = 1e-9 x diagonal`` beyond the
clearance and a segment or arc is free when its clearance is at least
``R + eps / 2``. So touching obstacles, and passages whose free width after
growing is under about ``eps``, are closed (the coordinates cannot resolve
them), and the length is that of the true shortest path to within ``eps``
times the total turning angle (about 1e-8 relative).
"""

from __future__ import annotations

import enum
import heapq
import math
import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from .collision import CollisionChecker

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

TWO_PI = 2.0 * math.pi

#: validity tolerance, relative to the domain's diagonal
RELATIVE_TOLERANCE = 1e-9


class SearchStatus(str, enum.Enum):
    FOUND = "found"
    #: proven: start and goal lie in different free regions
    NO_PATH = "no_path"


@dataclass(frozen=True)
class Arc:
    """An arc of the path: about ``center`` at ``radius``, from angle ``start`` turning by ``sweep``
    (signed: > 0 counter-clockwise)."""

    center: tuple[float, float]
    radius: float
    start: float
    sweep: float

    @property
    def length(self) -> float:
        return abs(self.sweep) * self.radius

    def points(self, max_step: float = math.pi / 16) -> FloatArray:
        """Points on the arc, ends included, at most ``max_step`` radians apart, shape (n, 2)."""
        n = max(int(math.ceil(abs(self.sweep) / max_step - 1e-12)), 1)
        ang = self.start + np.linspace(0.0, self.sweep, n + 1)
        return np.column_stack([self.center[0] + self.radius * np.cos(ang), self.center[1] + self.radius * np.sin(ang)])


@dataclass(frozen=True)
class TangentPath:
    """The outcome of :func:`tangent_search`.

    Attributes
    ----------
    status : SearchStatus
    length : float, metres
        Exact length of the shortest path (inf when none exists).
    points : ndarray, shape (P, 2)
        Start, the tangent points (arcs between them sampled exactly on the
        circles, at most 11.25 degrees apart), goal.
    pieces : tuple
        The path as alternating :class:`Arc` (possibly of zero length) and
        segments ``((x0, y0), (x1, y1))``, start to goal.
    witness : tuple of int
        When ``status`` is NO_PATH: the obstacles (scenario indices; -1 the
        border) that seal the side proven closed.
    sealed : str
        ``"goal"`` or ``"start"``: which end lies in the closed pocket.
    expansions, checks : int
        States expanded, and candidate segments checked.
    n_circles : int
        Circles of the graph.
    time_s : float
    """

    status: SearchStatus
    length: float
    points: FloatArray
    pieces: tuple[Arc | tuple[tuple[float, float], tuple[float, float]], ...]
    witness: tuple[int, ...] = ()
    sealed: str = ""
    expansions: int = 0
    checks: int = 0
    n_circles: int = 0
    time_s: float = field(default=0.0, compare=False)

    @property
    def found(self) -> bool:
        return self.status is SearchStatus.FOUND


@dataclass
class _State:
    circle: int  # -1: the root point
    wind: float
    angle: float  # arrival angle on the circle
    point: tuple[float, float]
    g: float
    parent: int
    arc: Arc | None  # arc on the parent's circle before the segment
    segment: tuple[tuple[float, float], tuple[float, float]] | None


class _Side:
    """One A* search: from ``root`` toward ``target`` (the other side only proves pockets)."""

    def __init__(self, root: FloatArray, target: FloatArray, *, heuristic: bool) -> None:
        self.root = root
        self.target = target
        self.heuristic = heuristic
        self.states: list[_State] = [_State(-1, 1.0, 0.0, (float(root[0]), float(root[1])), 0.0, -1, None, None)]
        self.heap: list[tuple[float, int, int]] = []  # (f, batch, cursor)
        # per expansion: parent state, candidate payload, f values, target ids, validity (-1 unknown)
        self.batches: list[tuple[int, FloatArray, FloatArray, list[int], NDArray[np.int8]]] = []
        self.settled: dict[tuple[int, float], list[tuple[float, float]]] = {}
        self.expansions = 0
        self.exhausted = False


def _bitangents(
    c1: FloatArray, r1: float, s1: float, c2: FloatArray, r2: FloatArray, s2: FloatArray
) -> tuple[NDArray[np.bool_], FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Segments leaving circle 1 (winding s1) tangent to each circle 2 (winding s2).

    Returns ok, L (segment lengths), departure angle on circle 1, arrival
    angle on circle 2, departure points and arrival points (K, 2).
    """
    d = c2 - c1[None, :]
    dist2 = d[:, 0] ** 2 + d[:, 1] ** 2
    delta = s1 * r1 - s2 * r2
    l2 = dist2 - delta * delta
    ok = l2 > 1e-24 * np.maximum(dist2, 1e-300)
    length = np.sqrt(np.maximum(l2, 0.0))
    phi = np.arctan2(d[:, 1], d[:, 0]) + np.arctan2(delta, length)
    dep = phi - s1 * (math.pi / 2)
    arr = phi - s2 * (math.pi / 2)
    p1 = c1[None, :] + r1 * np.column_stack([np.cos(dep), np.sin(dep)])
    p2 = c2 + r2[:, None] * np.column_stack([np.cos(arr), np.sin(arr)])
    return ok, length, dep, arr, p1, p2


def _in_sector(angle: FloatArray, a0: FloatArray, sweep: FloatArray, tol: float) -> NDArray[np.bool_]:
    u = np.mod(angle - a0, TWO_PI)
    full = sweep >= TWO_PI - 1e-12
    return full | (u <= sweep + tol) | (u >= TWO_PI - tol)


def _arc_delta(theta_in: float, alpha: FloatArray, wind: float, a0: float, sweep: float, tol: float) -> FloatArray:
    """Arc angle from arrival ``theta_in`` to departures ``alpha`` in the winding; NaN where it leaves the sector."""
    if sweep >= TWO_PI - 1e-12:
        return np.mod(wind * (alpha - theta_in), TWO_PI)
    u_in = float(np.mod(theta_in - a0, TWO_PI))
    if u_in > TWO_PI - tol:
        u_in -= TWO_PI
    u_out = np.mod(alpha - a0, TWO_PI)
    u_out = np.where(u_out > TWO_PI - tol, u_out - TWO_PI, u_out)
    delta = wind * (u_out - u_in)
    bad = (u_out > sweep + tol) | (delta < -tol)
    return np.where(bad, np.nan, np.maximum(delta, 0.0))


def tangent_search(
    checker: CollisionChecker,
    start: tuple[float, float] | FloatArray,
    goal: tuple[float, float] | FloatArray,
    *,
    max_expansions: int = 1_000_000,
) -> TangentPath:
    """The exact shortest path from ``start`` to ``goal`` keeping ``checker.clearance``, or a proof
    that none exists (see the module's notes).

    Parameters
    ----------
    checker : CollisionChecker
    start, goal : (x, y), metres
        Both must be valid points of the checker.
    max_expansions : int
        A safety cap on expanded states; past it a RuntimeError is raised (no
        answer is guessed).

    Returns
    -------
    TangentPath
    """
    t0 = time.perf_counter()
    circ = checker.tangent_circles()
    eps = RELATIVE_TOLERANCE * checker.diagonal
    # Circles one resolution step wider than the clearance; free means clearance >= R + eps / 2:
    # touching obstacles and gaps under eps of free width are closed, tangents clear their own circles.
    centers, a0s, sweeps = circ.center, circ.a0, circ.sweep
    radii = circ.radius + eps
    n_c = centers.shape[0]
    req = checker.clearance + 0.5 * eps
    ang_tol = 1e-9
    s_arr = np.asarray(start, dtype=float)
    g_arr = np.asarray(goal, dtype=float)
    # Candidates: every circle in both windings (index k: circle k % n_c, winding + for k < n_c).
    cand_c = np.vstack([centers, centers])
    cand_r = np.concatenate([radii, radii])
    cand_s = np.concatenate([np.ones(n_c), -np.ones(n_c)])
    cand_circle = np.concatenate([np.arange(n_c), np.arange(n_c)])
    sides = [
        _Side(s_arr, g_arr, heuristic=True),
        _Side(g_arr, s_arr, heuristic=False),
    ]
    checks = 0
    best: tuple[float, int] | None = None  # (length, state) reaching the goal from the start side

    # Validity at the threshold: the same world kept at the clearance req (exact tests, early exits).
    strict = checker.with_clearance(req)

    def seg_ok(a: FloatArray, b: FloatArray) -> NDArray[np.bool_]:
        nonlocal checks
        checks += a.shape[0]
        ok: NDArray[np.bool_] = strict.segments_valid(a, b)
        return ok

    def expand(side: _Side, k: int) -> None:
        st = side.states[k]
        side.expansions += 1
        c1 = np.asarray(st.point) if st.circle < 0 else centers[st.circle]
        r1 = 0.0 if st.circle < 0 else float(radii[st.circle])
        targets_c = np.vstack([cand_c, side.target[None]])
        targets_r = np.append(cand_r, 0.0)
        targets_s = np.append(cand_s, 1.0)
        ok, length, dep, arr, p1, p2 = _bitangents(c1, r1, st.wind, targets_c, targets_r, targets_s)
        n_t = targets_c.shape[0]
        tgt_circle = np.append(cand_circle, -2)
        ok[:-1] &= _in_sector(arr[:-1], np.tile(a0s, 2), np.tile(sweeps, 2), ang_tol)
        if st.circle >= 0:
            ok &= tgt_circle != st.circle
            delta = _arc_delta(st.angle, dep, st.wind, float(a0s[st.circle]), float(sweeps[st.circle]), ang_tol)
            ok &= np.isfinite(delta)
            arc_len = r1 * np.nan_to_num(delta)
        else:
            delta = np.zeros(n_t)
            arc_len = np.zeros(n_t)
            # From the root point every direction is open: one winding suffices for a zero radius.
        g = st.g + arc_len + length
        h = np.hypot(side.target[0] - p2[:, 0], side.target[1] - p2[:, 1]) if side.heuristic else np.zeros(n_t)
        f = g + h
        if side is sides[0] and best is not None:
            ok &= f < best[0] - eps
        idx = np.flatnonzero(ok)
        if not idx.size:
            return
        order = idx[np.argsort(f[idx], kind="stable")]
        payload = np.column_stack([g, dep, arr, p1, p2, delta])[order]
        b = len(side.batches)
        side.batches.append((k, payload, f[order], [int(x) for x in order], np.full(order.size, -1, dtype=np.int8)))
        heapq.heappush(side.heap, (float(f[order[0]]), b, 0))

    def dominated(side: _Side, circle: int, wind: float, angle: float, g: float) -> bool:
        key = (circle, wind)
        r = float(radii[circle])
        for ang_i, g_i in side.settled.get(key, []):
            d = _arc_delta(ang_i, np.array([angle]), wind, float(a0s[circle]), float(sweeps[circle]), ang_tol)[0]
            if np.isfinite(d) and g_i + r * d <= g + eps:
                # Only when the arc between the two arrivals is free: another obstacle
                # overlapping the circle may block it (then both arrivals are needed).
                if arc_ok(Arc((float(centers[circle, 0]), float(centers[circle, 1])), r, ang_i, wind * float(d))):
                    return True
        return False

    def arc_ok(arc: Arc) -> bool:
        """Does the arc keep the clearance (at samples every 2 degrees)?"""
        if arc.radius == 0.0 or arc.sweep == 0.0:
            return True
        return bool(strict.points_valid(arc.points(max_step=math.pi / 90)).all())

    block = 64  # candidates of one expansion checked together (one checker call each kind)

    def validate(side: _Side, b: int, cur: int) -> None:
        """Check the segments and arcs of candidates ``cur .. cur + block`` of batch ``b`` at once.

        They are still taken in order of cost; checking a few ahead only saves calls."""
        k, payload, _, _, valid = side.batches[b]
        parent = side.states[k]
        idx = np.arange(cur, min(cur + block, valid.size))
        idx = idx[valid[idx] < 0]
        rows = payload[idx]
        ok = seg_ok(rows[:, 3:5], rows[:, 5:7])
        if parent.circle >= 0 and radii[parent.circle] > 0.0:
            sweep = parent.wind * rows[:, 7]
            n = np.maximum(np.ceil(np.abs(sweep) / (math.pi / 90)), 1).astype(int) + 1
            arc_id = np.repeat(np.arange(idx.size), n)
            frac = (np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)) / np.repeat(n - 1, n)
            ang = parent.angle + frac * np.repeat(sweep, n)
            c, r = centers[parent.circle], radii[parent.circle]
            pts = np.column_stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)])
            clear = strict.points_valid(pts)
            arc_free = np.ones(idx.size, dtype=bool)
            np.logical_and.at(arc_free, arc_id, clear)
            ok &= arc_free
        valid[idx] = ok.astype(np.int8)

    def step(side: _Side) -> int | None:
        """Pop one candidate; return the state index reaching the target, if this one does."""
        nonlocal best
        while side.heap:
            f, b, cur = heapq.heappop(side.heap)
            k, payload, fs, order, valid = side.batches[b]
            if cur + 1 < len(order):
                heapq.heappush(side.heap, (float(fs[cur + 1]), b, cur + 1))
            if side is sides[0] and best is not None and f >= best[0] - eps:
                side.heap.clear()
                return None
            g, dep, arr, p1x, p1y, p2x, p2y, delta = payload[cur]
            t = order[cur]
            parent = side.states[k]
            to_target = t == len(cand_circle)
            circle = -2 if to_target else int(cand_circle[t])
            wind = 1.0 if to_target else float(cand_s[t])
            if not to_target and dominated(side, circle, wind, float(arr), float(g)):
                continue
            if valid[cur] < 0:
                validate(side, b, cur)
            if not valid[cur]:
                continue
            arc = None
            if parent.circle >= 0:
                arc = Arc(
                    (float(centers[parent.circle, 0]), float(centers[parent.circle, 1])),
                    float(radii[parent.circle]), float(parent.angle), float(parent.wind * delta),
                )
            side.states.append(
                _State(circle, wind, float(arr), (float(p2x), float(p2y)), float(g), k, arc,
                       ((float(p1x), float(p1y)), (float(p2x), float(p2y))))
            )
            j = len(side.states) - 1
            if to_target:
                return j
            side.settled.setdefault((circle, wind), []).append((float(arr), float(g)))
            expand(side, j)
            return None
        side.exhausted = True
        return None

    if not seg_ok(s_arr[None], g_arr[None])[0]:
        for side in sides:
            expand(side, 0)
        turn = 0
        connected = False  # the goal side reached the start: no pocket to prove
        while True:
            main = sides[0]
            if main.exhausted:
                return _no_path(checker, "start", s_arr, main, checks, n_c, t0)
            back = sides[1]
            if back.exhausted and not connected:
                return _no_path(checker, "goal", g_arr, back, checks, n_c, t0)
            if main.expansions + back.expansions > max_expansions:
                raise RuntimeError(f"tangent search exceeded {max_expansions} expansions")
            if best is not None and not main.heap:
                break
            if turn % 2 == 0 or back.exhausted or connected:
                hit = step(main)
                if hit is not None:
                    best = (main.states[hit].g, hit)
                    break
            else:
                connected = step(back) is not None
            turn += 1
        assert best is not None
        chain = []
        k = best[1]
        while k > 0:
            chain.append(main.states[k])
            k = main.states[k].parent
        chain.reverse()
        pieces: list[Arc | tuple[tuple[float, float], tuple[float, float]]] = []
        for st in chain:
            if st.arc is not None:
                pieces.append(st.arc)
            assert st.segment is not None
            pieces.append(st.segment)
        length = best[0]
    else:
        pieces = [((float(s_arr[0]), float(s_arr[1])), (float(g_arr[0]), float(g_arr[1])))]
        length = float(np.hypot(*(g_arr - s_arr)))
        sides[0].expansions = 0
    pts = [s_arr]
    for piece in pieces:
        if isinstance(piece, Arc):
            if piece.length > 0.0:
                pts.append(piece.points(max_step=math.pi / 16)[1:])
        else:
            pts.append(np.asarray(piece[1])[None])
    points = np.vstack(pts)
    # Arcs about sharp corners have the resolution's radius: one point each.
    keep = np.r_[True, np.hypot(*np.diff(points, axis=0).T) > 16 * eps]
    keep[-1] = True
    points = points[keep]
    if points.shape[0] >= 3 and np.hypot(*(points[-1] - points[-2])) <= 16 * eps:
        points = np.delete(points, -2, axis=0)
    points[-1] = g_arr
    return TangentPath(
        SearchStatus.FOUND, float(length), points, tuple(pieces),
        expansions=sides[0].expansions + sides[1].expansions, checks=checks, n_circles=n_c,
        time_s=time.perf_counter() - t0,
    )


def _no_path(
    checker: CollisionChecker, sealed: str, point: FloatArray, side: _Side, checks: int, n_c: int, t0: float
) -> TangentPath:
    """The proof's witness: the obstacles that stop rays cast from the sealed end."""
    rays = 64
    ang = np.arange(rays) * (TWO_PI / rays)
    far = checker.diagonal * 2.0
    direction = np.column_stack([np.cos(ang), np.sin(ang)])
    lo = np.zeros(rays)
    hi = np.full(rays, far)
    for _ in range(40):  # bisection on the free length of each ray
        mid = 0.5 * (lo + hi)
        ok = checker.segments_valid(np.broadcast_to(point, (rays, 2)), point + mid[:, None] * direction)
        lo = np.where(ok, mid, lo)
        hi = np.where(ok, hi, mid)
    stops = point + hi[:, None] * direction
    witness: list[int] = []
    prox = checker.proximity(stops, checker.clearance + 1e-6 * checker.diagonal)
    for o in prox.obstacle[np.argsort(prox.distance, kind="stable")]:
        if int(o) not in witness:
            witness.append(int(o))
    return TangentPath(
        SearchStatus.NO_PATH, math.inf, np.zeros((0, 2)), (), witness=tuple(sorted(witness)), sealed=sealed,
        expansions=side.expansions, checks=checks, n_circles=n_c, time_s=time.perf_counter() - t0,
    )
