"""A trajectory: the path, the robot and the velocity profile, sampled in time."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ..errors import MotionError
from ..curves.spline import PathSpline
from ..curves.stretches import Stretches
from .caps import LimitField
from .profile import VelocityProfile, velocity_profile
from .robot import RobotModel
from .stream_limits import check_rate, stream_size
from .turns import TurnInPlace
from .._types import FloatArray



class _HasSpline(Protocol):
    @property
    def spline(self) -> PathSpline | Stretches: ...


@dataclass(frozen=True)
class TrajectorySamples:
    """The robot's state at given times.

    Attributes
    ----------
    t : ndarray, shape (N,), seconds
    s : ndarray, shape (N,), metres along the path
    xy : ndarray, shape (N, 2), metres
    yaw : ndarray, shape (N,), radians in (-pi, pi]
    v : ndarray, shape (N,), m/s (signed: negative where a car drives in reverse)
    omega : ndarray, shape (N,), rad/s (``|v| * curvature``)
    a : ndarray, shape (N,), m/s^2 (tangential; at a grid point, the next interval's; in reverse, signed as ``v``)
    curvature : ndarray, shape (N,), 1/metres
    v_limit : ndarray, shape (N,), m/s, or None
        The speed zones' limit at each sample (``inf`` where they set none; see
        :attr:`Trajectory.speed_limit`); None without speed zones.
    """

    t: FloatArray
    s: FloatArray
    xy: FloatArray
    yaw: FloatArray
    v: FloatArray
    omega: FloatArray
    a: FloatArray
    curvature: FloatArray
    v_limit: FloatArray | None = None

    def columns(self) -> dict[str, FloatArray]:
        """``t, x, y, yaw, v, omega, a`` (and ``v_limit`` with speed zones) as named columns, each shape (N,)."""
        out = {
            "t": self.t, "x": self.xy[:, 0], "y": self.xy[:, 1], "yaw": self.yaw,
            "v": self.v, "omega": self.omega, "a": self.a,
        }
        if self.v_limit is not None:
            out["v_limit"] = self.v_limit
        return out


@dataclass(frozen=True)
class Trajectory:
    """Positions as a function of time: ``spline`` driven at ``profile``'s speed by ``robot``.

    Attributes
    ----------
    spline : PathSpline
    robot : RobotModel
    profile : VelocityProfile
    speed_limit : LimitField, optional
        The speed zones' limit over the plane (m/s), which the profile keeps at every point of the
        curve; None without speed zones.
    start_turn, goal_turn : TurnInPlace, optional
        A footprint robot's turns in place before it drives off and after it arrives
        (:mod:`splinepath.motion.turns`): the robot at rest on the spot, rotating; its samples
        there have ``v = 0``, ``a = 0``, ``curvature = 0`` and the turn's yaw and yaw rate.
    mid_turns : tuple of (float, TurnInPlace)
        A motion of several drives (:class:`~splinepath.curves.stretches.Stretches`): the turns in
        place between them, each with the time into the profile it starts at. The profile then
        holds the drives in turn, each from rest to rest, and each turn as a pause (two grid
        points at one arc length, ``v = 0``) as long as the turn.
    """

    spline: PathSpline | Stretches
    robot: RobotModel
    profile: VelocityProfile
    speed_limit: LimitField | None = None
    start_turn: TurnInPlace | None = None
    goal_turn: TurnInPlace | None = None
    mid_turns: tuple[tuple[float, TurnInPlace], ...] = ()

    @property
    def turns(self) -> list[tuple[str, TurnInPlace]]:
        """Every turn in place, in order, with where it is: ``"start"``, ``"mid"``, ``"goal"``."""
        return ([("start", self.start_turn)] if self.start_turn is not None else []) + \
            [("mid", turn) for _, turn in self.mid_turns] + \
            ([("goal", self.goal_turn)] if self.goal_turn is not None else [])

    @property
    def turn_durations(self) -> tuple[float, float]:
        """Seconds of the turns in place at the start and at the goal (0 without one)."""
        return (0.0 if self.start_turn is None else self.start_turn.duration,
                0.0 if self.goal_turn is None else self.goal_turn.duration)

    @property
    def duration(self) -> float:
        """Seconds from start to goal (the turns in place included)."""
        first, last = self.turn_durations
        return first + self.profile.duration + last

    @property
    def length(self) -> float:
        """Metres from start to goal."""
        return self.profile.length

    def at(self, t: FloatArray | float) -> TrajectorySamples:
        """The state at times ``t`` (seconds in ``[0, duration]``; others raise MotionError), shape (N,).

        Between grid points of the profile the acceleration is constant, so
        ``s(t)`` is exact there, not interpolated.
        """
        p = self.profile
        times = np.atleast_1d(np.asarray(t, dtype=float)).ravel()
        tol = 1e-9 * max(self.duration, 1.0)
        if times.size and not (times.min() >= -tol and times.max() <= self.duration + tol):
            raise MotionError(f"times must lie in [0, {self.duration:.6g}] s")
        times = np.clip(times, 0.0, self.duration)
        first, _ = self.turn_durations
        drive = self._drive_at(np.clip(times - first, 0.0, p.duration), times)
        # the turns in place, each from when it begins: the robot at rest on the spot, rotating
        turns = [(0.0, self.start_turn, times < first), (first + p.duration, self.goal_turn, times > first + p.duration)]
        turns += [(first + at, turn, (times >= first + at) & (times <= first + at + turn.duration))
                  for at, turn in self.mid_turns]
        for begin, turn, rows in turns:
            if turn is None or not rows.any():
                continue
            yaw, rate = turn.state(times[rows] - begin)
            drive.xy[rows] = turn.xy
            drive.yaw[rows] = np.arctan2(np.sin(yaw), np.cos(yaw))
            drive.omega[rows] = rate
            drive.v[rows] = 0.0
            drive.a[rows] = 0.0
            drive.curvature[rows] = 0.0
        return drive

    def _drive_at(self, times: FloatArray, stamps: FloatArray) -> TrajectorySamples:
        """The states along the curve at ``times`` into the drive, stamped ``stamps``."""
        p = self.profile
        i = np.clip(np.searchsorted(p.t, times, side="right") - 1, 0, p.t.size - 2)
        tau = times - p.t[i]
        a = p.a[i]
        v = np.maximum(p.v[i] + a * tau, 0.0)
        s = np.clip(p.s[i] + p.v[i] * tau + 0.5 * a * tau**2, p.s[i], p.s[i + 1])
        geo = self.spline.at_length(s)
        limit = None if self.speed_limit is None else self.speed_limit.at(geo.xy)
        omega = v * geo.curvature  # the heading turns with the tangent, whichever way the robot drives
        a = np.array(a)
        if isinstance(self.spline, Stretches) and min(self.spline.directions) < 0:  # a car's reverse: v < 0
            # the drive of the profile's interval (its middle: never a join, where s rounds to the drive it ends)
            idx, _ = self.spline.locate(self.spline.param_at_length(0.5 * (p.s[i] + p.s[i + 1])))
            sign = np.asarray(self.spline.directions, dtype=float)[idx]
            v, a = v * sign, a * sign
        return TrajectorySamples(
            t=stamps, s=s, xy=np.array(geo.xy), yaw=np.array(geo.yaw), v=v, omega=omega, a=a,
            curvature=np.array(geo.curvature), v_limit=limit,
        )

    def stream(self, rate: float) -> TrajectorySamples:
        """States at a fixed rate (Hz) for a controller: times ``k / rate`` up to the duration, then the duration.

        Raises
        ------
        MotionError
            A rate that is not a finite frequency > 0 Hz, or a stream of more than
            :data:`~splinepath.motion.stream_limits.MAX_STREAM_SAMPLES` samples (1,000,000):
            refused before anything is allocated.
        """
        rate = check_rate(rate)
        stream_size(self.duration, rate)  # refuses a stream past the limit before allocating it
        n = math.floor(self.duration * rate + 1e-9)
        times = np.arange(n + 1) / rate
        if times[-1] < self.duration - 1e-9:
            times = np.append(times, self.duration)
        return self.at(np.minimum(times, self.duration))


def trajectory_of(result_or_spline: _HasSpline | PathSpline | Stretches, robot: RobotModel, *, ds: float = 0.005,
                  speed_limit: LimitField | None = None, turns: tuple[float, float] = (0.0, 0.0)) -> Trajectory:
    """The time-optimal trajectory of ``robot`` along a plan's curve (or any :class:`PathSpline`).

    Parameters
    ----------
    result_or_spline : PlanResult or PathSpline
        A :class:`~splinepath.pipeline.PlanResult` is driven along its ``spline``.
    robot : RobotModel
    ds : float, metres
        Arc-length grid step of the profile.
    speed_limit : LimitField, optional
        Speed zones' limit over the plane (m/s), kept at every point of the curve.
    turns : (float, float), radians
        Turns in place before the drive (to the curve's heading) and after it (to the goal's
        heading), signed; 0: none (:func:`~splinepath.motion.turns.turn_in_place` times them).

    Raises
    ------
    MotionError
        See :func:`~splinepath.motion.profile.velocity_profile`; and a turn in place at the start
        of a robot that does not start at rest.
    """
    from .turns import turn_in_place

    spline = result_or_spline if isinstance(result_or_spline, (PathSpline, Stretches)) else result_or_spline.spline
    first, last = (_turn(float(v)) for v in turns)
    if first != 0.0 and robot.start_speed > 0.0:
        raise MotionError(f"the robot turns in place at the start ({first:.3g} rad), so it starts at rest: "
                          f"start_speed {robot.start_speed:g} m/s cannot be")
    if last != 0.0 and robot.end_speed > 0.0:
        raise MotionError(f"the robot turns in place at the goal ({last:.3g} rad), so it arrives at rest: "
                          f"end_speed {robot.end_speed:g} m/s cannot be")
    ends = spline(np.array([0.0, spline.duration]))
    yaws = spline.yaw(np.array([0.0, spline.duration]))
    start = turn_in_place((float(ends[0, 0]), float(ends[0, 1])), float(yaws[0]) - first, first, robot) if first else None
    goal = turn_in_place((float(ends[1, 0]), float(ends[1, 1])), float(yaws[1]), last, robot) if last else None
    if isinstance(spline, Stretches):
        profile, mid = _drives_profile(spline, robot, ds, speed_limit)
        return Trajectory(spline, robot, profile, speed_limit, start, goal, mid)
    return Trajectory(spline, robot, velocity_profile(spline, robot, ds=ds, speed_limit=speed_limit), speed_limit,
                      start, goal)


#: a turn in place smaller than this (radians) is rounding, not a turn: none is made
TURN_TOL = 1e-9


def _turn(angle: float) -> float:
    """The signed turn ``angle`` wrapped into (-pi, pi], or 0 when it is rounding (:data:`TURN_TOL`)."""
    d = math.remainder(angle, 2.0 * math.pi)
    return 0.0 if abs(d) <= TURN_TOL else d


def _drives_profile(motion: Stretches, robot: RobotModel, ds: float,
                    speed_limit: LimitField | None) -> tuple[VelocityProfile, tuple[tuple[float, TurnInPlace], ...]]:
    """The profile of several drives (each from rest to rest, the first from the robot's start speed, the last
    to its end speed) and the turns in place between them (from :attr:`Stretches.joins`), timed."""
    from .turns import turn_in_place

    n = len(motion.curves)
    parts = []
    for i, curve in enumerate(motion.curves):
        leg = robot.replace(start_speed=robot.start_speed if i == 0 else 0.0,
                            end_speed=robot.end_speed if i == n - 1 else 0.0)
        parts.append(velocity_profile(curve, leg, ds=ds, speed_limit=speed_limit))
    turns = [turn_in_place((float(x), float(y)), float(a), _turn(float(b) - float(a)), robot)
             for x, y, a, b in motion.joins]
    cols: dict[str, list[FloatArray]] = {k: [] for k in ("s", "param", "v", "a", "t", "v_cap", "curvature")}
    mid: list[tuple[float, TurnInPlace]] = []
    t_at = 0.0
    s_starts = motion.length_offsets
    for i, p in enumerate(parts):
        if i:  # the turn before this drive (none at a cusp): a pause at the join
            turn = turns[i - 1]
            if turn.angle != 0.0:
                mid.append((t_at, turn))
            t_at += turn.duration
            for k, v in (("s", s_starts[i]), ("param", motion.offsets[i]), ("v", 0.0), ("t", t_at), ("v_cap", 0.0),
                         ("curvature", 0.0)):
                cols[k].append(np.array([v]))
            cols["a"].append(np.array([0.0]))
        cols["s"].append(p.s[int(i > 0):] + s_starts[i])
        cols["param"].append(p.param[int(i > 0):] + motion.offsets[i])
        for k in ("v", "v_cap", "curvature"):
            cols[k].append(getattr(p, k)[int(i > 0):])
        cols["t"].append(p.t[int(i > 0):] + t_at)
        cols["a"].append(p.a)
        t_at += p.duration
    bound = sum(p.duration_lower_bound for p in parts) + sum(t.duration for t in turns)
    joined = {k: np.concatenate(v) for k, v in cols.items()}
    profile = VelocityProfile(s=joined["s"], param=joined["param"], v=joined["v"], a=joined["a"], t=joined["t"],
                              v_cap=joined["v_cap"], curvature=joined["curvature"], method=parts[0].method,
                              duration_lower_bound=bound)
    return profile, tuple(mid)
