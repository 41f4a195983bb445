"""Turns in place: a robot that rotates on the spot, from rest to rest, within its yaw limits.

A footprint robot turns in place at the start (from ``start_yaw`` to the curve's heading) and at
the goal (to ``goal_yaw``). The turn is time-optimal under the robot's yaw-rate limit (the least of
``omega_max`` and, for a differential drive, ``2 wheel_v_max / track_width``) and yaw acceleration
limit (the least of ``alpha_max`` and ``2 wheel_a_max / track_width``): a trapezoid of yaw rate, or
a triangle when the turn is too short to reach the rate; without an acceleration limit the rate
jumps to its limit. A robot with no yaw-rate limit turns in no time (the turn is still a run of
poses at one point in ``poses``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .robot import RobotModel
from .._types import FloatArray


def yaw_limits(robot: RobotModel) -> tuple[float | None, float | None]:
    """The robot's yaw rate and yaw acceleration limits turning in place (rad/s, rad/s^2; None: none)."""
    rates = [robot.omega_max] if robot.omega_max is not None else []
    accels = [robot.alpha_max] if robot.alpha_max is not None else []
    if robot.track_width is not None:
        if robot.wheel_v_max is not None:
            rates.append(2.0 * robot.wheel_v_max / robot.track_width)
        if robot.wheel_a_max is not None:
            accels.append(2.0 * robot.wheel_a_max / robot.track_width)
    return (min(rates) if rates else None), (min(accels) if accels else None)


@dataclass(frozen=True)
class TurnInPlace:
    """A rotation on the spot at ``xy``: from ``yaw`` by ``angle`` (signed, radians) in ``duration``
    seconds, the yaw rate rising at ``alpha`` (rad/s^2; inf: a jump) to ``peak`` (rad/s) and back to 0."""

    xy: tuple[float, float]
    yaw: float
    angle: float
    duration: float
    peak: float
    alpha: float

    def state(self, tau: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The yaw and yaw rate (rad, rad/s) at times ``tau`` into the turn (clipped to it)."""
        tau = np.clip(np.asarray(tau, dtype=float), 0.0, self.duration)
        sign = 1.0 if self.angle >= 0 else -1.0
        if self.duration == 0.0:
            return np.full(tau.shape, self.yaw + self.angle), np.zeros(tau.shape)
        ramp = 0.0 if math.isinf(self.alpha) else self.peak / self.alpha
        up = np.minimum(tau, ramp)
        down = np.clip(tau - (self.duration - ramp), 0.0, ramp)
        cruise = np.clip(tau - ramp, 0.0, self.duration - 2.0 * ramp)
        a = 0.0 if math.isinf(self.alpha) else self.alpha
        turned = 0.5 * a * up**2 + self.peak * cruise + (self.peak * down - 0.5 * a * down**2)
        rate = np.where(tau < ramp, a * tau, np.where(tau > self.duration - ramp, a * (self.duration - tau), self.peak))
        return self.yaw + sign * np.minimum(turned, abs(self.angle)), sign * rate


def turn_in_place(xy: tuple[float, float], yaw: float, angle: float, robot: RobotModel) -> TurnInPlace:
    """The time-optimal turn of ``robot`` by ``angle`` at ``xy`` from ``yaw`` (see the module's docstring)."""
    rate, accel = yaw_limits(robot)
    size = abs(float(angle))
    if size == 0.0 or rate is None:
        return TurnInPlace(xy, float(yaw), float(angle), 0.0, 0.0, math.inf)
    if accel is None:
        return TurnInPlace(xy, float(yaw), float(angle), size / rate, rate, math.inf)
    if size >= rate * rate / accel:  # a trapezoid: up to the rate, on, down
        return TurnInPlace(xy, float(yaw), float(angle), size / rate + rate / accel, rate, accel)
    peak = math.sqrt(size * accel)  # a triangle
    return TurnInPlace(xy, float(yaw), float(angle), 2.0 * peak / accel, peak, accel)
