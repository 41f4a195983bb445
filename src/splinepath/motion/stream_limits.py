"""The trajectory stream's rate and size, checked before planning and again by :meth:`Trajectory.stream`.

A stream (:meth:`~splinepath.motion.trajectory.Trajectory.stream`: the CSV
of ``--trajectory-csv``, the poses of ``--nav-path``, the ``trajectory`` of
a result's JSON) holds ``floor(duration x rate) + 2`` samples at most. It is
refused past :data:`MAX_STREAM_SAMPLES`, with one sentence saying what would
fit, rather than allocating gigabytes. Before planning the duration is not
known, but :func:`min_duration` bounds it from below (the straight line from
start to goal at the robot's top speed and acceleration): a rate that is
too high even for that bound is refused before any work
(:func:`check_stream_request`); the others are checked on the plan's own
duration (:func:`stream_size`).

Light on purpose (``math`` only): the request and the command line read it
before planning.
"""

from __future__ import annotations

import math
import numbers

from ..errors import MotionError
from .robot import RobotModel

#: most samples one trajectory stream may hold: 50 Hz for 5.5 hours, 1 kHz for 16 minutes
#: (a result's JSON then holds about 7 million numbers, ~150 MB of text)
MAX_STREAM_SAMPLES = 1_000_000


def check_rate(rate: object) -> float:
    """``rate`` as a float, or a MotionError: a stream's rate is a finite frequency > 0 Hz."""
    ok = isinstance(rate, numbers.Real) and not isinstance(rate, bool)
    try:
        value = float(rate) if ok else math.nan  # type: ignore[arg-type]
    except OverflowError:
        value = math.inf
    if not (math.isfinite(value) and value > 0):
        raise MotionError(f"the rate of the trajectory stream must be a finite frequency > 0 Hz, got {rate!r}")
    return value


def stream_size(duration: float, rate: float) -> int:
    """Samples of a stream at ``rate`` Hz over ``duration`` seconds (as :meth:`Trajectory.stream`
    takes them: times ``k / rate`` up to the duration, then the duration when it falls between two);
    a MotionError past :data:`MAX_STREAM_SAMPLES` (``rate`` is checked by :func:`check_rate` first)."""
    rate = check_rate(rate)
    product = duration * rate
    if not (math.isfinite(product) and product < MAX_STREAM_SAMPLES):
        raise _refusal(product, rate, duration, False)
    n = math.floor(product + 1e-9)
    size = n + 1 + (1 if n / rate < duration - 1e-9 else 0)
    if size > MAX_STREAM_SAMPLES:
        raise _refusal(size, rate, duration, False)
    return size


def _refusal(samples: float, rate: float, duration: float, least: bool) -> MotionError:
    """The one sentence refusing a stream of ``samples`` (at least that many when ``least``)."""
    fits = (MAX_STREAM_SAMPLES - 2) / duration if duration > 0 else math.inf
    over = (f"the drive, at least {duration:.4g} s long (start to goal in a straight line at the robot's limits),"
            if least else f"the drive's {duration:.4g} s")
    return MotionError(
        f"a trajectory stream at {rate:g} Hz over {over} would hold {'at least ' if least else ''}{samples:.4g} "
        f"samples, more than the {MAX_STREAM_SAMPLES:,} a stream may hold (MAX_STREAM_SAMPLES): give a lower "
        f"--rate (at most {fits:.4g} Hz{' for that duration' if least else ''})")


def _reach_time(distance: float, v0: float, v_cap: float, a_cap: float) -> float:
    """Least time to cover ``distance`` from speed ``v0``, speeds <= ``v_cap``, acceleration <= ``a_cap``."""
    if math.isinf(a_cap):
        return distance / v_cap
    ramp = (v_cap * v_cap - v0 * v0) / (2.0 * a_cap)  # distance to reach the top speed
    if distance <= ramp:
        return (math.sqrt(v0 * v0 + 2.0 * a_cap * distance) - v0) / a_cap
    return (v_cap - v0) / a_cap + (distance - ramp) / v_cap


def min_duration(robot: RobotModel, distance: float) -> float:
    """A lower bound of the time ``robot`` needs to drive any path between two points ``distance``
    metres apart, seconds (0 for a robot without a speed limit).

    Every path is at least that long; the robot's speed is at most ``v_max`` (and
    ``wheel_v_max``), its tangential acceleration at most ``a_max`` (and ``wheel_a_max``), and it
    starts at ``start_speed`` and ends at ``end_speed``: the time to cover the distance from
    either end at full acceleration bounds the duration.
    """
    if robot.v_max is None or not distance > 0:
        return 0.0
    v_cap = min(v for v in (robot.v_max, robot.wheel_v_max) if v is not None)
    a_cap = min((a for a in (robot.a_max, robot.wheel_a_max) if a is not None), default=math.inf)
    return max(_reach_time(distance, min(robot.start_speed, v_cap), v_cap, a_cap),
               _reach_time(distance, min(robot.end_speed, v_cap), v_cap, a_cap))


def check_stream_request(robot: RobotModel, distance: float, rate: object, *, streams: bool) -> float:
    """Before planning: ``rate`` checked (:func:`check_rate`), and, when a stream will be written
    (``streams``) for a timed robot, refused if even :func:`min_duration` over ``distance`` (start to
    goal, metres) would give more than :data:`MAX_STREAM_SAMPLES`. Returns the rate as a float."""
    value = check_rate(rate)
    if streams and robot.timed:
        least = min_duration(robot, distance)
        product = least * value
        if not (math.isfinite(product) and product < MAX_STREAM_SAMPLES):  # the stream holds more
            raise _refusal(product, value, least, True)
    return value
