"""The robot: its shape, how it turns, the headings it starts and ends with, its limits and its drive.

One table, :data:`ROBOT_FIELDS`, names every field a robot has. The same name
is the key of a scenario file's ``robot:`` section, the command line's flag
(``--v-max`` for ``v_max``), :func:`splinepath.plan`'s keyword, and the key in
the result's JSON (``request.robot``, ``trajectory.robot``); the request
(:mod:`splinepath.request`) merges them into one :class:`RobotModel`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import MotionError

if TYPE_CHECKING:
    from .footprint import Footprint


@dataclass(frozen=True)
class RobotField:
    """One field of :class:`RobotModel`: its unit, what values it takes, its group and meaning.

    Attributes
    ----------
    unit : str
        ``"m"``, ``"m/s"``, ... (``""`` for a choice or a switch).
    rule : {"> 0", ">= 0", "angle", "(0, 1]", "choice", "bool", "polygon"}
        What a value must be.
    group : {"robot", "drive"}
        ``robot``: what the path must respect (shape, turning, end headings);
        ``drive``: what times and prices the motion along it.
    help : str
        One line, for the command line's help and the docs.
    choices : tuple of str
        The values of a ``"choice"`` field.
    """

    unit: str
    rule: str
    group: str
    help: str
    choices: tuple[str, ...] = ()


#: every field of a robot, in the order of :class:`RobotModel` (see the module's docstring)
ROBOT_FIELDS: dict[str, RobotField] = {
    "v_max": RobotField("m/s", "> 0", "drive", "speed limit; with it the plan is timed (a trajectory)"),
    "a_max": RobotField("m/s^2", "> 0", "drive", "tangential acceleration (and deceleration) limit"),
    "a_lat_max": RobotField("m/s^2", "> 0", "drive", "centripetal acceleration limit, v^2 |kappa| <= a_lat_max"),
    "omega_max": RobotField("rad/s", "> 0", "drive", "yaw rate limit, v |kappa| <= omega_max"),
    "alpha_max": RobotField("rad/s^2", "> 0", "drive", "yaw acceleration limit (speed dependent: TOPP-RA)"),
    "radius": RobotField("m", ">= 0", "robot",
                         "the robot is a disc of this radius, kept from obstacles and the border (0: a point)"),
    "footprint": RobotField("m", "polygon", "robot",
                            "the robot's outline, a simple polygon [[x, y], ...] in its frame (x forward; Nav2's "
                            "footprint): its whole swept area is kept from obstacles and the border"),
    "min_turn_radius": RobotField("m", ">= 0", "robot",
                                  "tightest turn: curvature <= 1/R proven on the whole curve (0: none)"),
    "model": RobotField("", "choice", "robot",
                        "how it moves: 'differential' (default; forward, turning in place at the ends) or 'car' "
                        "(no turns in place; forward and reverse with cusps; needs min_turn_radius, a footprint and "
                        "both yaws)", ("differential", "car")),
    "reverse": RobotField("", "bool", "robot", "a car may reverse (default true: Reeds-Shepp; false: Dubins)"),
    "reverse_penalty": RobotField("", "> 0", "robot", "a car's cost factor on the length driven in reverse (default 1)"),
    "cusp_penalty": RobotField("m", ">= 0", "robot", "a car's cost of each change of direction, metres (default 0)"),
    "max_curvature_rate": RobotField("1/m^2", "> 0", "robot",
                                     "a car's steering rate limit, |dkappa/ds| <= it proven on every stretch"),
    "track_width": RobotField("m", "> 0", "drive", "distance between the wheels of a differential drive"),
    "wheel_v_max": RobotField("m/s", "> 0", "drive", "wheel speed limit (needs track_width)"),
    "wheel_a_max": RobotField("m/s^2", "> 0", "drive", "wheel acceleration limit (needs track_width; TOPP-RA)"),
    "start_speed": RobotField("m/s", ">= 0", "drive", "speed at the start"),
    "end_speed": RobotField("m/s", ">= 0", "drive", "speed at the goal"),
    "padding": RobotField("m", ">= 0", "robot", "safety margin added to the radius (as Nav2's footprint padding)"),
    "clearance_shape": RobotField("", "choice", "robot",
                                  "how the clearance is kept: 'disc', Euclidean (a disc robot), or 'square', "
                                  "rectangles grown into larger rectangles (a grid inflation)", ("disc", "square")),
    "start_yaw": RobotField("rad", "angle", "robot", "heading the curve leaves the start with"),
    "goal_yaw": RobotField("rad", "angle", "robot", "heading the curve reaches the goal with"),
    "mass": RobotField("kg", "> 0", "drive", "mass, for the drive energy (default 1)"),
    "rolling_resistance": RobotField("", ">= 0", "drive", "rolling-resistance coefficient (default 0.01)"),
    "efficiency": RobotField("", "(0, 1]", "drive", "drive efficiency (default 0.8)"),
    "regeneration": RobotField("", "bool", "drive", "braking returns energy to the battery (default no)"),
}

#: the fields of the robot's drive energy model (:class:`DriveModel`)
DRIVE_FIELDS = ("mass", "rolling_resistance", "efficiency", "regeneration")


def _numpy_scalar(value: object) -> bool:
    """A numpy scalar (told without importing numpy: the command line's help reads this module)."""
    return type(value).__module__ == "numpy" and hasattr(value, "item") and getattr(value, "shape", None) == ()


def _numpy_bool(value: object) -> bool:
    return _numpy_scalar(value) and type(value).__name__ in ("bool_", "bool")


def check_field(name: str, value: object) -> object:
    """``value`` as the field ``name`` of :data:`ROBOT_FIELDS` takes it (a Python float, str or bool), or a
    MotionError naming it."""
    spec = ROBOT_FIELDS[name]
    if spec.rule == "polygon":
        from ..errors import ScenarioError
        from .footprint import Footprint  # (numpy: only when a footprint is given)

        try:
            return Footprint.parse(value)
        except (ScenarioError, TypeError, ValueError) as exc:
            text = str(exc)
            raise MotionError(text if text.startswith(f"robot {name}") else f"robot {text}") from None
    if spec.rule == "bool":
        if not isinstance(value, bool) and not _numpy_bool(value):
            raise MotionError(f"robot {name} must be true or false, got {value!r}")
        return bool(value)
    if spec.rule == "choice":
        if value not in spec.choices:
            raise MotionError(f"robot {name} must be one of {', '.join(map(repr, spec.choices))}, got {value!r}")
        return value
    if _numpy_scalar(value) and not _numpy_bool(value):
        value = value.item()  # type: ignore[attr-defined]
    ok = isinstance(value, (int, float)) and not isinstance(value, bool)
    try:
        number = float(value) if ok and math.isfinite(float(value)) else None  # type: ignore[arg-type]
    except OverflowError:
        number = None  # an integer too large for a float
    unit = f" {spec.unit}" if spec.unit else ""
    if spec.rule == "angle":
        if number is None:
            raise MotionError(f"robot {name} must be a finite angle in radians, got {value!r}")
        return number
    bad = number is None or number < 0 or (spec.rule in ("> 0", "(0, 1]") and number == 0) or (
        spec.rule == "(0, 1]" and number > 1)
    if bad:
        raise MotionError(f"robot {name} must be a finite number {spec.rule}{unit}, got {value!r}")
    return number


@dataclass(frozen=True)
class DriveModel:
    """Parameters of the drive energy model (SI units; :mod:`splinepath.motion.energy`).

    Parameters
    ----------
    mass : float, kg
    rolling_resistance : float
        Rolling-resistance coefficient ``C_rr`` (about 0.01 for hard wheels on a hard floor).
    efficiency : float in (0, 1]
        Battery-to-wheel efficiency of the drives (and wheel-to-battery when regenerating).
    regeneration : bool
        Whether braking returns energy to the battery.
    """

    mass: float
    rolling_resistance: float = 0.01
    efficiency: float = 0.8
    regeneration: bool = False

    def __post_init__(self) -> None:
        for name, value, low in (("mass", self.mass, 0.0), ("rolling_resistance", self.rolling_resistance, -1.0),
                                 ("efficiency", self.efficiency, 0.0)):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > low):
                raise MotionError(f"drive {name} must be a finite number > {low:g}, got {value!r}")
        if self.rolling_resistance < 0 or self.efficiency > 1:
            raise MotionError("drive rolling_resistance must be >= 0 and efficiency at most 1")


@dataclass(frozen=True)
class RobotModel:
    """A robot: its shape, its turning, its end headings, the limits its motion keeps, its drive.

    Every field is optional; None means unlimited (a limit) or not asked for
    (a heading), and the drive's fields default to :class:`DriveModel`'s. A
    robot is timed (a trajectory is computed) when it has ``v_max``. Without
    ``a_max`` the speed may jump (from rest at the start, say): the profile
    makes the jump within a grid interval refined to a few hundred
    nanometres, at a constant, very large acceleration.

    Parameters
    ----------
    v_max : float, m/s, optional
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
    footprint : Footprint, optional
        The robot's outline (:class:`~splinepath.motion.footprint.Footprint`;
        given as ``[[x, y], ...]`` or Nav2's string form): a simple polygon in
        the robot's frame, x forward, the origin the point the path follows.
        The robot drives forward heading the curve's tangent, turning in
        place at the ends to ``start_yaw`` / ``goal_yaw``; every point of it,
        over the whole motion, keeps ``padding`` from obstacles and the border.
        Not with ``radius`` (one shape), nor with ``clearance_shape="square"``.
    min_turn_radius : float, m, optional
        Tightest turn the robot can make, ``|kappa| <= 1 / min_turn_radius``:
        proven on the plan's whole curve (0 or None: no bound).
    model : {"differential", "car"}, optional
        How the robot moves. ``"differential"`` (default): forward along the
        curve, turning in place at the ends (and mid-path with
        ``turn_in_place="anywhere"``). ``"car"``: it cannot turn in place; it
        drives forward and (with ``reverse``) in reverse, changing direction
        at cusps, each stretch a C2 curve of curvature at most
        ``1 / min_turn_radius``. A car needs ``min_turn_radius``, a
        ``footprint`` (its origin the point whose path keeps the radius: the
        rear axle's centre) and both ``start_yaw`` and ``goal_yaw``.
    reverse : bool, optional
        A car may reverse (default true: Reeds–Shepp motion; false: forward
        only, Dubins).
    reverse_penalty : float, optional
        A car's cost factor on the length it drives in reverse (default 1).
    cusp_penalty : float, m, optional
        A car's cost of each change of direction (default 0).
    max_curvature_rate : float, 1/m^2, optional
        A car's steering rate limit: ``|d kappa / ds|`` at most this on every
        stretch, proven (the curvature may jump at a cusp, where the car
        stands still).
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
    padding : float, m
        Safety margin added to ``radius``: the clearance kept is their sum
        (with a footprint: what every point of the footprint keeps).
    clearance_shape : {"disc", "square"}
        How the clearance is kept: ``"disc"`` (default) the Euclidean distance
        from everything; ``"square"`` rectangles grown into larger rectangles,
        as a grid inflation does (circles and polygons keep the Euclidean one).
    start_yaw, goal_yaw : float, radians, optional
        Headings the curve leaves the start and reaches the goal with.
    mass, rolling_resistance, efficiency, regeneration : optional
        The drive energy model (:class:`DriveModel`; defaults 1 kg, 0.01, 0.8, no).
    """

    v_max: float | None = None
    a_max: float | None = None
    a_lat_max: float | None = None
    omega_max: float | None = None
    alpha_max: float | None = None
    radius: float = 0.0
    footprint: Footprint | None = None
    min_turn_radius: float | None = None
    model: str | None = None
    reverse: bool | None = None
    reverse_penalty: float | None = None
    cusp_penalty: float | None = None
    max_curvature_rate: float | None = None
    track_width: float | None = None
    wheel_v_max: float | None = None
    wheel_a_max: float | None = None
    start_speed: float = 0.0
    end_speed: float = 0.0
    padding: float = 0.0
    clearance_shape: str = "disc"
    start_yaw: float | None = None
    goal_yaw: float | None = None
    mass: float | None = None
    rolling_resistance: float | None = None
    efficiency: float | None = None
    regeneration: bool | None = None

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if value is not None:
                object.__setattr__(self, f.name, check_field(f.name, value))
        if self.footprint is not None:
            if self.radius > 0:
                raise MotionError(
                    f"a robot is a disc (radius) or a polygon (footprint), not both: the footprint already gives its "
                    f"shape (its covering disc's radius is {self.footprint.radius:.4g} m); give padding for a margin")
            if self.clearance_shape != "disc":
                raise MotionError("a footprint keeps the Euclidean clearance (padding) from obstacles: "
                                  "clearance_shape 'square' is a disc robot's grid inflation")
        self._check_car()
        if (self.wheel_v_max is not None or self.wheel_a_max is not None) and self.track_width is None:
            raise MotionError("robot wheel limits need a track_width (distance between the wheels, m)")
        for name in ("start_speed", "end_speed"):
            speed = getattr(self, name)
            if self.v_max is not None and speed > self.v_max:
                raise MotionError(f"robot {name} {speed:g} m/s is above v_max {self.v_max:g} m/s: no motion can meet both")
            if self.wheel_v_max is not None and speed > self.wheel_v_max:
                raise MotionError(
                    f"robot {name} {speed:g} m/s is above wheel_v_max {self.wheel_v_max:g} m/s: no motion can meet both"
                )

    def _check_car(self) -> None:
        """A car has what its motion needs; a car's fields only on a car."""
        if not self.is_car:
            given = [n for n in ("reverse", "reverse_penalty", "cusp_penalty", "max_curvature_rate")
                     if getattr(self, n) is not None]
            if given:
                raise MotionError(f"robot {', '.join(given)}: a car's (model: car); this robot is a differential drive")
            return
        missing = [what for what, ok in (("min_turn_radius > 0", bool(self.min_turn_radius)),
                                         ("a footprint", self.footprint is not None),
                                         ("start_yaw", self.start_yaw is not None),
                                         ("goal_yaw", self.goal_yaw is not None)) if not ok]
        if missing:
            raise MotionError(f"a car (model: car) cannot turn in place, so its plan needs {', '.join(missing)} "
                              f"(its turn radius, its outline and the headings it starts and ends with)")
        if self.start_speed > 0 or self.end_speed > 0:
            raise MotionError("a car's plan starts and ends at rest (it may reverse at once): start_speed and "
                              "end_speed are 0")

    @property
    def is_car(self) -> bool:
        """The robot is a car (``model: car``): no turns in place; reverse stretches and cusps."""
        return self.model == "car"

    @property
    def clearance(self) -> float:
        """What the path keeps from obstacles and the border, metres: ``radius + padding``."""
        return self.radius + self.padding

    @property
    def timed(self) -> bool:
        """The robot has a speed limit, so its motion along the plan is computed."""
        return self.v_max is not None

    @property
    def speed_dependent(self) -> bool:
        """True when a limit depends on the speed (``alpha_max``, ``wheel_a_max``): TOPP-RA is needed."""
        return self.alpha_max is not None or self.wheel_a_max is not None

    @property
    def drive(self) -> DriveModel:
        """The drive energy model (its defaults for the fields not given)."""
        given = {name: getattr(self, name) for name in DRIVE_FIELDS if getattr(self, name) is not None}
        return DriveModel(**{"mass": 1.0, **given})

    @property
    def prices_energy(self) -> bool:
        """A drive field was given: the plan reports the drive energy of its motion."""
        return any(getattr(self, name) is not None for name in DRIVE_FIELDS)

    def to_dict(self) -> dict[str, Any]:
        """The ``robot:`` mapping of this model (None for an unlimited limit or a field not given; the
        footprint as ``[[x, y], ...]``, counter-clockwise)."""
        out = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        if self.footprint is not None:
            out["footprint"] = [list(v) for v in self.footprint.vertices]
        return out

    def replace(self, **changes: Any) -> RobotModel:
        """A copy with some fields changed (checked again)."""
        return dataclasses.replace(self, **changes)


#: TurtleBot3 Burger's published limits: 0.22 m/s and 2.84 rad/s, as a point robot
TURTLEBOT3_BURGER = RobotModel(v_max=0.22, omega_max=2.84)


def check_robot_keys(data: Mapping[str, Any], where: str = "robot") -> None:
    """A MotionError naming the unknown keys of a ``robot:`` mapping and listing the known ones."""
    unknown = sorted(set(map(str, data)) - set(ROBOT_FIELDS))
    if unknown:
        raise MotionError(f"{where} has unknown key(s) {', '.join(unknown)}; known: {', '.join(ROBOT_FIELDS)}")


def robot_from_dict(data: Any) -> RobotModel:
    """Parse a scenario's ``robot:`` mapping (keys of :data:`ROBOT_FIELDS`, metres and seconds).

    Raises
    ------
    MotionError
        For a mapping that is not one, an unknown key or a bad value.
    """
    if not isinstance(data, Mapping):
        raise MotionError(f"robot must be a mapping of limits, got {type(data).__name__}")
    check_robot_keys(data)
    return RobotModel(**data)
