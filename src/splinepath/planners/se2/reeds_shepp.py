"""Shortest paths of a car with a turn radius: Reeds–Shepp (forward and reverse) and Dubins (forward).

A car's reference point (for a car, the rear axle's centre) moves on arcs of radius ``R`` and
straight lines, its heading the tangent of its motion, or the tangent + pi in reverse. Between
two poses the shortest such path is one of a few *words* of at most five segments:

* **Reeds–Shepp** (Reeds & Shepp 1990, "Optimal paths for a car that goes both forwards and
  backwards"): the families CSC, CCC, CC|C|C (``C|C`` a cusp), CCSC and CCSCC of the paper's
  section 8, each solved in closed form for its base word (formulas 8.1–8.11, 8.3 with the
  correction OMPL's ``ReedsSheppStateSpace`` notes), and the others obtained by the paper's three
  symmetries: *timeflip* (``(x, y, phi) -> (-x, y, -phi)``, every segment driven the other way),
  *reflect* (``(x, y, phi) -> (x, -y, -phi)``, left and right swapped) and *backwards* (the goal
  seen from the start's mirror, the segments in reverse order). 48 words, as in OMPL.
* **Dubins** (Dubins 1957; the closed forms of Shkel & Lazarus 2001): LSL, RSR, LSR, RSL, RLR, LRL.

A word is data (:class:`CarPath`): the segments' kinds (+1 left, 0 straight, -1 right) and their
signed lengths in metres (negative: driven in reverse). Its poses are exact closed forms (arcs and
lines from the start), so the motion sampled ends at the goal up to rounding. The lengths of many
pose pairs at once (the car search's heuristic) come from one compiled loop
(:func:`reeds_shepp_lengths`, :func:`dubins_lengths`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..._jit import jit
from ...errors import SettingsError
from ..._types import FloatArray, IntArray

__all__ = ["CarPath", "dubins", "dubins_lengths", "reeds_shepp", "reeds_shepp_lengths", "segment_poses"]

#: below this (in units of R) a base formula's sign condition still holds (rounding)
_TOL = 1e-10
#: a segment shorter than this (units of R) is dropped from a word
_TINY = 1e-10
_PI = math.pi
_TWO_PI = 2.0 * math.pi


@jit
def _wrap(a: float) -> float:
    """``a`` modulo 2 pi, in [-pi, pi]."""
    v: float = np.fmod(a, _TWO_PI)
    if v < -_PI:
        v += _TWO_PI
    elif v > _PI:
        v -= _TWO_PI
    return v


@jit
def _tau_omega(u: float, v: float, xi: float, eta: float, phi: float) -> tuple[float, float]:
    """The first and last arcs of a CCCC word from its middle ones (the paper's tau and omega)."""
    delta = _wrap(u - v)
    a = math.sin(u) - math.sin(delta)
    b = math.cos(u) - math.cos(delta) - 1.0
    t1 = math.atan2(eta * a - xi * b, xi * a + eta * b)
    t2 = 2.0 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3.0
    tau = _wrap(t1 + _PI) if t2 < 0.0 else _wrap(t1)
    return tau, _wrap(tau - u + v - phi)


@jit
def _base(fam: int, x: float, y: float, phi: float) -> tuple[bool, float, float, float]:
    """The base word of family ``fam`` to ``(x, y, phi)`` (units of R): whether it exists, its
    parameters ``t, u, v`` (see :data:`_FAMILIES` for how they make the segments)."""
    sp, cp = math.sin(phi), math.cos(phi)
    if fam == 0:  # L+ S+ L+   (8.1)
        xi, eta = x - sp, y - 1.0 + cp
        u, t = math.hypot(xi, eta), math.atan2(eta, xi)
        v = _wrap(phi - t)
        return t >= -_TOL and v >= -_TOL, t, u, v
    if fam == 1:  # L+ S+ R+   (8.2)
        xi, eta = x + sp, y - 1.0 - cp
        r2 = xi * xi + eta * eta
        if r2 < 4.0:
            return False, 0.0, 0.0, 0.0
        u = math.sqrt(r2 - 4.0)
        t = _wrap(math.atan2(eta, xi) + math.atan2(2.0, u))
        v = _wrap(t - phi)
        return t >= -_TOL and v >= -_TOL, t, u, v
    if fam == 2:  # L+ R- L    (8.3/8.4)
        xi, eta = x - sp, y - 1.0 + cp
        r = math.hypot(xi, eta)
        if r > 4.0:
            return False, 0.0, 0.0, 0.0
        u = -2.0 * math.asin(0.25 * r)
        t = _wrap(math.atan2(eta, xi) + 0.5 * u + _PI)
        v = _wrap(phi - t + u)
        return t >= -_TOL and u <= _TOL, t, u, v
    if fam == 3 or fam == 4:
        xi, eta = x + sp, y - 1.0 - cp
        if fam == 3:  # L+ R+ L- R-   (8.7)
            rho = 0.25 * (2.0 + math.hypot(xi, eta))
            if rho > 1.0:
                return False, 0.0, 0.0, 0.0
            u = math.acos(rho)
            t, v = _tau_omega(u, -u, xi, eta, phi)
            return t >= -_TOL and v <= _TOL, t, u, v
        rho = (20.0 - xi * xi - eta * eta) / 16.0  # L+ R- L- R+   (8.8)
        if not (0.0 <= rho <= 1.0):
            return False, 0.0, 0.0, 0.0
        u = -math.acos(rho)
        if u < -0.5 * _PI:
            return False, 0.0, 0.0, 0.0
        t, v = _tau_omega(u, u, xi, eta, phi)
        return t >= -_TOL and v >= -_TOL, t, u, v
    if fam == 5:  # L+ R-(pi/2) S- L-   (8.9)
        xi, eta = x - sp, y - 1.0 + cp
        r = math.hypot(xi, eta)
        if r < 2.0:
            return False, 0.0, 0.0, 0.0
        q = math.sqrt(r * r - 4.0)
        u = 2.0 - q
        t = _wrap(math.atan2(eta, xi) + math.atan2(q, -2.0))
        v = _wrap(phi - 0.5 * _PI - t)
        return t >= -_TOL and u <= _TOL and v <= _TOL, t, u, v
    if fam == 6:  # L+ R-(pi/2) S- R-   (8.10)
        xi, eta = x + sp, y - 1.0 - cp
        r = math.hypot(xi, eta)
        if r < 2.0:
            return False, 0.0, 0.0, 0.0
        t = math.atan2(xi, -eta)
        u = 2.0 - r
        v = _wrap(t + 0.5 * _PI - phi)
        return t >= -_TOL and u <= _TOL and v <= _TOL, t, u, v
    # fam 7: L+ R-(pi/2) S- L-(pi/2) R+   (8.11)
    xi, eta = x + sp, y - 1.0 - cp
    r = math.hypot(xi, eta)
    if r < 2.0:
        return False, 0.0, 0.0, 0.0
    u = 4.0 - math.sqrt(r * r - 4.0)
    if u > _TOL:
        return False, 0.0, 0.0, 0.0
    t = _wrap(math.atan2((4.0 - u) * xi - 2.0 * eta, -2.0 * xi + (u - 4.0) * eta))
    v = _wrap(t - phi)
    return t >= -_TOL and v >= -_TOL, t, u, v


#: per family: its kinds (+1 L, 0 S, -1 R), then for each segment which parameter gives its length
#: (0 t, 1 u, 2 v, 3 -u, 4 -pi/2, 5 none), and whether the *backwards* symmetry adds words
_FAM_KINDS = np.array([[1, 0, 1, 0, 0], [1, 0, -1, 0, 0], [1, -1, 1, 0, 0], [1, -1, 1, -1, 0], [1, -1, 1, -1, 0],
                       [1, -1, 0, 1, 0], [1, -1, 0, -1, 0], [1, -1, 0, 1, -1]], dtype=np.int64)
_FAM_LENS = np.array([[0, 1, 2, 5, 5], [0, 1, 2, 5, 5], [0, 1, 2, 5, 5], [0, 1, 3, 2, 5], [0, 1, 1, 2, 5],
                      [0, 4, 1, 2, 5], [0, 4, 1, 2, 5], [0, 4, 1, 4, 2]], dtype=np.int64)
_FAM_BACK = np.array([False, False, True, False, False, True, True, False])


@jit
def _rs_word(x: float, y: float, phi: float, fk: IntArray, fl: IntArray, fb: Any,
             kinds: IntArray, lens: FloatArray) -> int:
    """The shortest Reeds–Shepp word to ``(x, y, phi)`` (the start at the origin heading 0, units
    of R) into ``kinds``, ``lens`` (signed); returns its number of segments (0: none found)."""
    best = np.inf
    n_best = 0
    seg_k = np.zeros(5, dtype=np.int64)
    seg_l = np.zeros(5)
    par = np.zeros(6)
    cphi, sphi = math.cos(phi), math.sin(phi)
    for fam in range(fk.shape[0]):
        for var in range(8 if fb[fam] else 4):
            back, flip, refl = var >= 4, (var & 1) == 1, (var & 2) == 2
            xx, yy = (x * cphi + y * sphi, x * sphi - y * cphi) if back else (x, y)
            if flip:
                xx = -xx
            if refl:
                yy = -yy
            pp = -phi if flip != refl else phi
            ok, t, u, v = _base(fam, xx, yy, pp)
            if not ok:
                continue
            par[0], par[1], par[2], par[3], par[4], par[5] = t, u, v, -u, -0.5 * _PI, 0.0
            n = 0
            total = 0.0
            for k in range(5):
                if fl[fam, k] == 5:
                    break
                seg_k[k], seg_l[k] = fk[fam, k], par[fl[fam, k]]
                total += abs(seg_l[k])
                n += 1
            if not total < best:
                continue
            best, n_best = total, n
            for k in range(n):
                j = n - 1 - k if back else k
                kinds[k] = -seg_k[j] if refl else seg_k[j]
                lens[k] = -seg_l[j] if flip else seg_l[j]
    return n_best


@jit
def _mod(a: float) -> float:
    """``a`` modulo 2 pi, in [0, 2 pi)."""
    v: float = np.fmod(a, _TWO_PI)
    return v + _TWO_PI if v < 0.0 else v


@jit
def _dubins_word(x: float, y: float, phi: float, kinds: IntArray, lens: FloatArray) -> int:
    """The shortest Dubins word to ``(x, y, phi)`` (units of R; the start at the origin heading 0)."""
    d = math.hypot(x, y)
    th = _mod(math.atan2(y, x)) if d > 0.0 else 0.0
    a, b = _mod(-th), _mod(phi - th)
    sa, sb, ca, cb = math.sin(a), math.sin(b), math.cos(a), math.cos(b)
    cab = math.cos(a - b)
    best = np.inf
    n = 0
    for w in range(6):
        ok = True
        t = p = q = 0.0
        if w == 0:  # LSL
            p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)
            ok = p2 >= 0.0
            if ok:
                h = math.atan2(cb - ca, d + sa - sb)
                t, p, q = _mod(h - a), math.sqrt(p2), _mod(b - h)
            k0, k1, k2 = 1, 0, 1
        elif w == 1:  # RSR
            p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)
            ok = p2 >= 0.0
            if ok:
                h = math.atan2(ca - cb, d - sa + sb)
                t, p, q = _mod(a - h), math.sqrt(p2), _mod(h - b)
            k0, k1, k2 = -1, 0, -1
        elif w == 2:  # LSR
            p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)
            ok = p2 >= 0.0
            if ok:
                p = math.sqrt(p2)
                h = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
                t, q = _mod(h - a), _mod(h - b)
            k0, k1, k2 = 1, 0, -1
        elif w == 3:  # RSL
            p2 = d * d - 2.0 + 2.0 * cab - 2.0 * d * (sa + sb)
            ok = p2 >= 0.0
            if ok:
                p = math.sqrt(p2)
                h = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
                t, q = _mod(a - h), _mod(b - h)
            k0, k1, k2 = -1, 0, 1
        elif w == 4:  # RLR
            c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0
            ok = abs(c) <= 1.0
            if ok:
                p = _mod(_TWO_PI - math.acos(c))
                t = _mod(a - math.atan2(ca - cb, d - sa + sb) + 0.5 * p)
                q = _mod(a - b - t + p)
            k0, k1, k2 = -1, 1, -1
        else:  # LRL
            c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0
            ok = abs(c) <= 1.0
            if ok:
                p = _mod(_TWO_PI - math.acos(c))
                t = _mod(-a - math.atan2(ca - cb, d + sa - sb) + 0.5 * p)
                q = _mod(b - a - t + p)
            k0, k1, k2 = 1, -1, 1
        if ok and t + p + q < best:
            best = t + p + q
            kinds[0], kinds[1], kinds[2] = k0, k1, k2
            lens[0], lens[1], lens[2] = t, p, q
            n = 3
    return n


@jit
def _relative(x0: float, y0: float, th0: float, x1: float, y1: float, th1: float,
              radius: float) -> tuple[float, float, float]:
    """The goal in the start's frame, units of R."""
    dx, dy, c, s = x1 - x0, y1 - y0, math.cos(th0), math.sin(th0)
    return (c * dx + s * dy) / radius, (-s * dx + c * dy) / radius, th1 - th0


@jit
def _lengths(starts: FloatArray, goals: FloatArray, radius: float, reverse: bool, fk: IntArray, fl: IntArray,
             fb: Any) -> FloatArray:
    n = starts.shape[0]
    out = np.empty(n)
    kinds = np.zeros(5, dtype=np.int64)
    lens = np.zeros(5)
    for i in range(n):
        x, y, phi = _relative(starts[i, 0], starts[i, 1], starts[i, 2], goals[i, 0], goals[i, 1], goals[i, 2], radius)
        m = _rs_word(x, y, phi, fk, fl, fb, kinds, lens) if reverse else _dubins_word(x, y, phi, kinds, lens)
        total = 0.0
        for k in range(m):
            total += abs(lens[k])
        out[i] = radius * total if m > 0 else np.inf
    return out


def _pairs(starts: Any, goals: Any) -> tuple[FloatArray, FloatArray]:
    s = np.asarray(starts, dtype=float)
    g = np.asarray(goals, dtype=float)
    s, g = np.broadcast_arrays(np.atleast_2d(s), np.atleast_2d(g))
    if s.shape[-1] != 3:
        raise SettingsError(f"poses must be (x, y, heading) rows, got shape {s.shape}")
    if not (np.isfinite(s).all() and np.isfinite(g).all()):
        raise SettingsError("poses must be finite")
    return np.ascontiguousarray(s.reshape(-1, 3)), np.ascontiguousarray(g.reshape(-1, 3))


def _radius(radius: float) -> float:
    r = float(radius)
    if not (r > 0.0 and math.isfinite(r)):
        raise SettingsError(f"the turn radius must be a finite number > 0, got {radius!r}")
    return r


def reeds_shepp_lengths(starts: Any, goals: Any, radius: float) -> FloatArray:
    """The Reeds–Shepp distances (metres) from poses ``starts`` (N, 3) to ``goals`` (N, 3) (or one
    pose against many: broadcast), turn radius ``radius``. OMPL's ``ReedsSheppStateSpace.distance``."""
    s, g = _pairs(starts, goals)
    return _lengths(s, g, _radius(radius), True, _FAM_KINDS, _FAM_LENS, _FAM_BACK)


def dubins_lengths(starts: Any, goals: Any, radius: float) -> FloatArray:
    """The Dubins (forward only) distances from ``starts`` to ``goals``, as :func:`reeds_shepp_lengths`."""
    s, g = _pairs(starts, goals)
    return _lengths(s, g, _radius(radius), False, _FAM_KINDS, _FAM_LENS, _FAM_BACK)


@jit
def segment_poses(x: float, y: float, th: float, kind: int, length: float, radius: float, n: int) -> FloatArray:
    """The poses at signed arc lengths ``length k / n`` (k = 1..n) along one segment from
    ``(x, y, th)`` (kind +1 left, 0 straight, -1 right; ``length`` < 0 in reverse), shape (n, 3).
    The heading is the car's: in reverse, the motion's tangent + pi."""
    kap = kind / radius
    out = np.empty((n, 3))
    for k in range(1, n + 1):
        s = length * (k / n)
        if kind == 0:
            out[k - 1, 0], out[k - 1, 1], out[k - 1, 2] = x + s * math.cos(th), y + s * math.sin(th), th
        else:
            out[k - 1, 0] = x + (math.sin(th + kap * s) - math.sin(th)) / kap
            out[k - 1, 1] = y + (math.cos(th) - math.cos(th + kap * s)) / kap
            out[k - 1, 2] = th + kap * s
    return out


@dataclass(frozen=True)
class CarPath:
    """A shortest path of a car (:func:`reeds_shepp` or :func:`dubins`).

    ``start``, ``goal``: poses ``(x, y, heading)``; ``radius`` the turn radius (m); ``kinds`` per
    segment +1 left, 0 straight, -1 right; ``lengths`` per segment its signed length in metres
    (negative: in reverse); segments shorter than 1e-10 R are left out. ``length`` their sum of
    absolute values: the distance. ``found`` False only when no word exists (never, between finite
    poses: kept for the type).
    """

    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    radius: float
    kinds: tuple[int, ...]
    lengths: tuple[float, ...]

    @property
    def length(self) -> float:
        return float(sum(abs(v) for v in self.lengths))

    @property
    def found(self) -> bool:
        return len(self.lengths) > 0 or self.start == self.goal

    @property
    def word(self) -> str:
        """E.g. ``"L+ S+ R-"``."""
        return " ".join("RSL"[k + 1] + ("+" if v > 0 else "-") for k, v in zip(self.kinds, self.lengths))

    @property
    def directions(self) -> tuple[int, ...]:
        """Per segment +1 forward, -1 reverse."""
        return tuple(1 if v > 0 else -1 for v in self.lengths)

    @property
    def cusps(self) -> int:
        """The changes of direction."""
        d = self.directions
        return sum(1 for a, b in zip(d, d[1:]) if a != b)

    def sample(self, step: float) -> tuple[FloatArray, IntArray]:
        """The motion's poses (K, 3), the start and every segment's end included, consecutive ones
        at most ``step`` of arc length apart, and per pose the direction (+1/-1) of the segment
        it ends (the start: the first segment's). A cusp pose ends one segment and starts the next:
        it is given once, with the direction of the segment it ends. The last pose is ``goal``, its
        heading continuous with the motion's (``goal``'s up to a multiple of 2 pi)."""
        if not (step > 0 and math.isfinite(step)):
            raise SettingsError(f"step must be a finite number > 0, got {step!r}")
        parts = [np.array([self.start], dtype=float)]
        dirs = [np.array([self.directions[0] if self.lengths else 1], dtype=np.int64)]
        x, y, th = self.start
        for kind, ln in zip(self.kinds, self.lengths):
            n = max(1, int(math.ceil(abs(ln) / step)))
            p = segment_poses(x, y, th, int(kind), float(ln), self.radius, n)
            parts.append(p)
            dirs.append(np.full(n, 1 if ln > 0 else -1, dtype=np.int64))
            x, y, th = (float(v) for v in p[-1])
        poses = np.vstack(parts)
        if self.lengths:  # the goal's position exactly, its heading continuous with the motion's
            poses[-1] = (self.goal[0], self.goal[1], th + math.remainder(self.goal[2] - th, 2.0 * math.pi))
        return poses, np.concatenate(dirs)


def _word(start: Any, goal: Any, radius: float, reverse: bool) -> CarPath:
    s, g = _pairs(start, goal)
    if s.shape[0] != 1:
        raise SettingsError("one start and one goal pose, each (x, y, heading)")
    r = _radius(radius)
    x, y, phi = _relative(s[0, 0], s[0, 1], s[0, 2], g[0, 0], g[0, 1], g[0, 2], r)
    kinds = np.zeros(5, dtype=np.int64)
    lens = np.zeros(5)
    n = _rs_word(x, y, phi, _FAM_KINDS, _FAM_LENS, _FAM_BACK, kinds, lens) if reverse else \
        _dubins_word(x, y, phi, kinds, lens)
    keep = [k for k in range(n) if abs(lens[k]) > _TINY]
    return CarPath(tuple(float(v) for v in s[0]), tuple(float(v) for v in g[0]), r,  # type: ignore[arg-type]
                   tuple(int(kinds[k]) for k in keep), tuple(float(lens[k] * r) for k in keep))


def reeds_shepp(start: Any, goal: Any, radius: float) -> CarPath:
    """The shortest path forward and in reverse from pose ``start`` to pose ``goal`` (each
    ``(x, y, heading)``) with turn radius ``radius`` (Reeds & Shepp's 48 words)."""
    return _word(start, goal, radius, True)


def dubins(start: Any, goal: Any, radius: float) -> CarPath:
    """The shortest forward path from pose ``start`` to pose ``goal`` with turn radius ``radius``."""
    return _word(start, goal, radius, False)
