"""The robot model: a disc robot's size and its kinematic and dynamic limits, metres and seconds."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

from ..errors import MotionError

#: the limits a ``robot:`` mapping may give, with their units
ROBOT_FIELDS: dict[str, str] = {
    "radius": "m",
    "min_turn_radius": "m",
    "v_max": "m/s",
    "a_max": "m/s^2",
    "a_lat_max": "m/s^2",
    "omega_max": "rad/s",
    "alpha_max": "rad/s^2",
    "track_width": "m",
    "wheel_v_max": "m/s",
    "wheel_a_max": "m/s^2",
    "start_speed": "m/s",
    "end_speed": "m/s",
}


def _positive(name: str, value: object, *, allow_zero: bool = False) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or float(value) < 0 or (not allow_zero and float(value) == 0):  # type: ignore[arg-type]
        what = ">= 0" if allow_zero else "> 0"
        raise MotionError(f"robot {name} must be a finite number {what} {ROBOT_FIELDS[name]}, got {value!r}")
    return float(value)  # type: ignore[arg-type]


@dataclass(frozen=True)
class RobotModel:
    """A disc robot and the limits its motion must keep.

    Every limit but ``v_max`` is optional: None means unlimited. Without
    ``a_max`` the speed may jump: on the profile's grid it changes within one
    grid step (at a constant, large acceleration), e.g. from rest at the start.

    Parameters
    ----------
    v_max : float, m/s
        Speed limit.
    a_max : float, m/s^2, optional
        Tangential acceleration (and deceleration) limit.
    a_lat_max : float, m/s^2, optional
        Centripetal acceleration limit, ``v^2 |kappa| <= a_lat_max``.
    omega_max : float, rad/s, optional
        Yaw rate limit, ``v |kappa| <= omega_max``.
    alpha_max : float, rad/s^2, optional
        Yaw acceleration limit, ``|d omega / dt| <= alpha_max``; it depends
        on the speed, so the profile is computed by TOPP-RA (toppra) when it
        is set.
    radius : float, m
        The robot is a disc of this radius: the Euclidean clearance kept from
        obstacles and the border. 0 (default) is a point robot.
    min_turn_radius : float, m, optional
        Tightest turn the robot can make, ``|kappa| <= 1 / min_turn_radius``:
        a property of the path, checked, not enforced by the speed.
    track_width : float, m, optional
        Distance between the wheels of a differential drive; the wheel speeds
        are ``v -+ omega * track_width / 2``.
    wheel_v_max : float, m/s, optional
        Wheel speed limit (needs ``track_width``).
    wheel_a_max : float, m/s^2, optional
        Wheel acceleration limit (needs ``track_width``); speed dependent,
        so computed by TOPP-RA (toppra) when set.
    start_speed, end_speed : float, m/s
        Speed at the start and at the goal, default 0.
    """

    v_max: float
    a_max: float | None = None
    a_lat_max: float | None = None
    omega_max: float | None = None
    alpha_max: float | None = None
    radius: float = 0.0
    min_turn_radius: float | None = None
    track_width: float | None = None
    wheel_v_max: float | None = None
    wheel_a_max: float | None = None
    start_speed: float = 0.0
    end_speed: float = 0.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if value is None:
                continue
            zero_ok = f.name in ("radius", "start_speed", "end_speed", "min_turn_radius")
            object.__setattr__(self, f.name, _positive(f.name, value, allow_zero=zero_ok))
        if (self.wheel_v_max is not None or self.wheel_a_max is not None) and self.track_width is None:
            raise MotionError("robot wheel limits need a track_width (distance between the wheels, m)")
        for name in ("start_speed", "end_speed"):
            speed = getattr(self, name)
            if speed > self.v_max:
                raise MotionError(f"robot {name} {speed:g} m/s is above v_max {self.v_max:g} m/s: no motion can meet both")
            if self.wheel_v_max is not None and speed > self.wheel_v_max:
                raise MotionError(
                    f"robot {name} {speed:g} m/s is above wheel_v_max {self.wheel_v_max:g} m/s: no motion can meet both"
                )

    @property
    def speed_dependent(self) -> bool:
        """True when a limit depends on the speed (``alpha_max``, ``wheel_a_max``): TOPP-RA is needed."""
        return self.alpha_max is not None or self.wheel_a_max is not None

    def to_dict(self) -> dict[str, float | None]:
        """The ``robot:`` mapping of this model (None for an unlimited limit)."""
        return dataclasses.asdict(self)


#: TurtleBot3 Burger's published limits: 0.22 m/s and 2.84 rad/s, as a point robot
TURTLEBOT3_BURGER = RobotModel(v_max=0.22, omega_max=2.84)


def robot_from_dict(data: Any) -> RobotModel:
    """Parse a scenario's ``robot:`` mapping (keys of :data:`ROBOT_FIELDS`, metres and seconds).

    Raises
    ------
    MotionError
        For a mapping that is not one, an unknown key, a missing ``v_max`` or
        a bad number.
    """
    if not isinstance(data, dict):
        raise MotionError(f"robot must be a mapping of limits, got {type(data).__name__}")
    unknown = sorted(set(data) - set(ROBOT_FIELDS))
    if unknown:
        raise MotionError(f"robot has unknown key(s) {', '.join(map(str, unknown))}; known: {', '.join(ROBOT_FIELDS)}")
    if "v_max" not in data:
        raise MotionError("robot needs v_max (m/s)")
    return RobotModel(**data)
