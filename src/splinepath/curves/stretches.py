"""A motion of several drives: C2 curves joined where the robot stops.

A differential-drive robot that turns in place mid-path, or a car that reverses, does not follow
one smooth curve. It drives a stretch, stops, turns on the spot (a differential drive) or changes
direction at a cusp (a car), and drives the next. :class:`Stretches` holds such a motion: each
stretch is its own :class:`~splinepath.curves.spline.PathSpline`, driven forward (``+1``) or in
reverse (``-1``); on a stretch the robot heads its tangent (in reverse, the tangent turned by pi).

Its parameter runs through the stretches in turn: stretch ``i``'s own parameter plus the
durations of those before it (:attr:`Stretches.offsets`). A parameter where two stretches meet
is the end of the first. The methods a caller reads off a :class:`PathSpline` (positions,
headings, curvature, arc length, dense samples) read the same here, through every stretch;
what belongs to one cubic spline (its coefficients, its certificates) is asked of each stretch
(:attr:`Stretches.curves`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._types import FloatArray, IntArray
from .spline import LengthSamples, PathSpline

__all__ = ["Stretches"]

#: where two stretches meet, their ends agree to this fraction of the motion's extent
JOIN_RTOL = 1e-9


@dataclass(frozen=True)
class Stretches:
    """Drives joined at rest: ``curves[i]`` driven in direction ``directions[i]`` (+1 forward,
    -1 reverse; default all forward), each starting where the one before it ends.

    Raises ValueError for no curve, directions that are not one +1 or -1 per curve, or a curve
    that does not start where the one before it ends.
    """

    curves: tuple[PathSpline, ...]
    directions: tuple[int, ...] = ()
    _offsets: FloatArray = field(init=False, repr=False, compare=False)
    _lengths: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        curves = tuple(self.curves)
        if not curves or not all(isinstance(c, PathSpline) for c in curves):
            raise ValueError("stretches need at least one curve, each a PathSpline")
        dirs = tuple(int(d) for d in self.directions) if self.directions else (1,) * len(curves)
        if len(dirs) != len(curves) or any(d not in (1, -1) for d in dirs):
            raise ValueError(f"directions must be one +1 or -1 per curve ({len(curves)}), got {self.directions!r}")
        ends = np.vstack([c.knots[[0, -1]] for c in curves])
        scale = max(1.0, float(np.abs(ends).max()))
        for i in range(len(curves) - 1):
            gap = float(np.hypot(*(curves[i].knots[-1] - curves[i + 1].knots[0])))
            if gap > JOIN_RTOL * scale:
                raise ValueError(f"stretch {i + 1} starts {gap:.3g} m from where stretch {i} ends")
        offsets = np.concatenate([[0.0], np.cumsum([c.duration for c in curves])])
        lengths = np.array([c.length() for c in curves])
        for name, value in (("curves", curves), ("directions", dirs), ("_offsets", offsets), ("_lengths", lengths)):
            if isinstance(value, np.ndarray):
                value.setflags(write=False)
            object.__setattr__(self, name, value)

    # -- the stretches ------------------------------------------------------------------------------
    @property
    def offsets(self) -> FloatArray:
        """The parameter where each stretch starts, and the duration at the end: shape (n + 1,)."""
        return self._offsets

    @property
    def stretch_lengths(self) -> FloatArray:
        """Each stretch's arc length, metres, shape (n,)."""
        return self._lengths

    @property
    def length_offsets(self) -> FloatArray:
        """The arc length where each stretch starts, and the length at the end: shape (n + 1,)."""
        out: FloatArray = np.concatenate([[0.0], np.cumsum(self._lengths)])
        return out

    @property
    def joins(self) -> FloatArray:
        """Where the robot stops between stretches: one row ``(x, y, yaw_in, yaw_out)`` per join,
        the headings it arrives with and leaves with (radians), shape (n - 1, 4)."""
        rows = []
        for i, a in enumerate(self.curves[:-1]):
            rows.append([*a.knots[-1], self._heading(i, a.duration), self._heading(i + 1, 0.0)])
        return np.array(rows, dtype=float).reshape(-1, 4)

    def _heading(self, i: int, u: float) -> float:
        yaw = float(self.curves[i].yaw(u))
        return yaw if self.directions[i] > 0 else float(math.remainder(yaw + math.pi, 2.0 * math.pi))

    def locate(self, u: FloatArray | float) -> tuple[IntArray, FloatArray]:
        """The stretch of each parameter ``u`` and its own parameter there (a join belongs to the
        stretch it ends), each of shape ``u.shape``; ``u`` is clamped onto ``[0, duration]``."""
        arr = np.asarray(u, dtype=float)
        flat = np.clip(arr.ravel(), 0.0, self.duration)
        idx = np.clip(np.searchsorted(self._offsets, flat, side="left") - 1, 0, len(self.curves) - 1)
        local = np.clip(flat - self._offsets[idx], 0.0, np.diff(self._offsets)[idx])
        return idx.reshape(arr.shape), local.reshape(arr.shape)

    # -- what a PathSpline offers, through the stretches ---------------------------------------------
    @property
    def duration(self) -> float:
        """The parameter at the goal: the stretches' durations summed."""
        return float(self._offsets[-1])

    @property
    def knots(self) -> FloatArray:
        """Every stretch's knots in turn, each join once, shape (U, 2)."""
        out: FloatArray = np.vstack([self.curves[0].knots] + [c.knots[1:] for c in self.curves[1:]])
        return out

    def length(self) -> float:
        """Arc length of the whole motion (the stretches' lengths summed; turns in place add none), metres."""
        return float(self._lengths.sum())

    def __call__(self, u: FloatArray | float, order: int = 0) -> FloatArray:
        """Positions (``order=0``) or derivatives (1, 2, 3, of the stretch's own curve) at
        parameters ``u``, shape ``u.shape + (2,)``."""
        arr = np.asarray(u, dtype=float)
        idx, local = self.locate(arr)
        flat_i, flat_u = idx.ravel(), local.ravel()
        out = np.empty((flat_u.size, 2))
        for i, curve in enumerate(self.curves):
            rows = flat_i == i
            if rows.any():
                out[rows] = curve(flat_u[rows], order)
        res: FloatArray = out.reshape(arr.shape + (2,))
        return res

    def yaw(self, u: FloatArray | float) -> FloatArray:
        """The robot's heading at parameters ``u`` (the tangent's; in reverse turned by pi), radians in (-pi, pi]."""
        arr = np.asarray(u, dtype=float)
        d = self(arr, 1)
        yaw = np.arctan2(d[..., 1], d[..., 0])
        idx, _ = self.locate(arr)
        rev = np.asarray(self.directions)[idx] < 0
        out: FloatArray = np.where(rev, np.arctan2(-d[..., 1], -d[..., 0]), yaw)
        return out

    def curvature(self, u: FloatArray) -> FloatArray:
        """Signed curvature of the curve at parameters ``u``, 1/metres (the path's, whichever way it is driven)."""
        d1, d2 = self(u, 1), self(u, 2)
        cross = d1[..., 0] * d2[..., 1] - d1[..., 1] * d2[..., 0]
        out: FloatArray = cross / np.maximum(np.hypot(d1[..., 0], d1[..., 1]) ** 3, 1e-300)
        return out

    def sample(self, n: int) -> FloatArray:
        """``n`` points at equal parameter steps, ends included, shape (n, 2)."""
        return self(np.linspace(0.0, self.duration, n))

    def dense(self, *, max_gap: float, max_sag: float, min_points: int = 2000) -> FloatArray:
        """Each stretch's :meth:`PathSpline.dense` in turn (each join once), shape (N, 2)."""
        per = max(2, -(-min_points // len(self.curves)))
        parts = [c.dense(max_gap=max_gap, max_sag=max_sag, min_points=per) for c in self.curves]
        out: FloatArray = np.vstack([parts[0]] + [p[1:] for p in parts[1:]])
        return out

    def length_at_param(self, u: FloatArray | float) -> FloatArray:
        """Arc length (metres) from the start to parameters ``u``, shape ``u.shape``."""
        arr = np.asarray(u, dtype=float)
        idx, local = self.locate(arr)
        out = np.empty(local.size)
        fi, fu = idx.ravel(), local.ravel()
        starts = self.length_offsets
        for i, curve in enumerate(self.curves):
            rows = fi == i
            if rows.any():
                out[rows] = starts[i] + curve.length_at_param(fu[rows])
        res: FloatArray = out.reshape(arr.shape)
        return res

    def param_at_length(self, s: FloatArray | float) -> FloatArray:
        """Parameters at arc lengths ``s`` (metres; a join's length gives the end of the stretch it ends)."""
        arr = np.asarray(s, dtype=float)
        flat = np.clip(arr.ravel(), 0.0, self.length())
        starts = self.length_offsets
        idx = np.clip(np.searchsorted(starts, flat, side="left") - 1, 0, len(self.curves) - 1)
        out = np.empty(flat.size)
        for i, curve in enumerate(self.curves):
            rows = idx == i
            if rows.any():
                local = np.clip(flat[rows] - starts[i], 0.0, self._lengths[i])
                out[rows] = self._offsets[i] + curve.param_at_length(local)
        res: FloatArray = out.reshape(arr.shape)
        return res

    def at_length(self, s: FloatArray | float) -> LengthSamples:
        """Positions, the robot's headings and curvature at arc lengths ``s``, shape (N,)."""
        flat = np.atleast_1d(np.asarray(s, dtype=float)).ravel()
        param = self.param_at_length(flat)
        return LengthSamples(s=np.clip(flat, 0.0, self.length()), param=param, xy=self(param), yaw=self.yaw(param),
                             curvature=self.curvature(param))

    def sample_by_length(self, ds: float) -> LengthSamples:
        """Each stretch sampled at equal arc-length steps of at most ``ds`` metres, its ends included: a
        join appears twice, with the heading the robot arrives with and the one it leaves with."""
        if not (math.isfinite(ds) and ds > 0):
            raise ValueError(f"ds must be a finite length > 0 m, got {ds!r}")
        parts = []
        starts = self.length_offsets
        for i, curve in enumerate(self.curves):
            smp = curve.sample_by_length(ds)
            yaw = smp.yaw if self.directions[i] > 0 else np.arctan2(-np.sin(smp.yaw), -np.cos(smp.yaw))
            parts.append(LengthSamples(s=smp.s + starts[i], param=smp.param + self._offsets[i], xy=smp.xy, yaw=yaw,
                                       curvature=smp.curvature))
        return LengthSamples(*(np.concatenate([getattr(p, f) for p in parts])
                               for f in ("s", "param", "xy", "yaw", "curvature")))
