"""What a plan is asked to do, in full: built once, checked once, used by every stage, recorded whole.

A :class:`PlanRequest` holds the method, the seed, the robot (its shape,
turning, end headings, limits and drive: a
:class:`~splinepath.motion.robot.RobotModel`) and the method's settings. It
is built by :func:`build_request` from layers, each over the one before:

1. the defaults;
2. the scenario file's ``robot:`` section (and its top-level ``start_yaw`` /
   ``goal_yaw``), kept by the :class:`~splinepath.world.scenario.Scenario`;
3. what the caller gives: the command line's flags, or :func:`splinepath.plan`'s
   keywords (the same names: ``--v-max`` is ``v_max``).

A field given by two layers takes the later one's value, and the request
keeps a note saying so (``notes``; the command line prints them); where no
value can win (an objective that needs a speed limit the robot lacks, a
heading the method cannot honour) it is an error saying why. A name no
layer may give is an error listing the valid ones by group, as
:func:`show_options` prints them. Numbers are checked here, with the name
as the caller spelled it: errors about a value are
:class:`~splinepath.errors.SettingsError` (a ``ValueError``), errors about a
type :class:`~splinepath.errors.InputTypeError` (a ``TypeError``).
"""

from __future__ import annotations

import dataclasses
import math
import secrets
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import InputTypeError, MotionError, SettingsError
from .motion.robot import ROBOT_FIELDS, RobotModel, check_field
from .world.scenario import Scenario
from .world.validation import as_seed, is_real, short_repr, type_name

if TYPE_CHECKING:
    from .world.masks import Zones

#: version of the request's record in a result's JSON (``request``)
REQUEST_VERSION = 1

#: names earlier versions took, for the robot fields they mean now
ROBOT_ALIASES: dict[str, str] = {
    "clearance": "radius",
    "turn_radius": "min_turn_radius",
    "drive_mass": "mass",
    "drive_rolling_resistance": "rolling_resistance",
    "drive_efficiency": "efficiency",
    "drive_regeneration": "regeneration",
}

#: each robot field's default (None: unlimited, or not asked for)
ROBOT_DEFAULTS: dict[str, Any] = {f.name: f.default for f in dataclasses.fields(RobotModel)}

#: the robot's groups, in the order the record lists them
ROBOT_GROUPS = ("robot", "drive")


@dataclass(frozen=True)
class PlanRequest:
    """One plan's request: what :func:`splinepath.plan` ran (see the module's docstring).

    Attributes
    ----------
    method : str
        A name of :data:`splinepath.methods.METHODS`.
    seed : int
        Seeds every random choice (drawn when none was given, and recorded).
    robot : RobotModel
    settings : object
        The method's settings dataclass (``CertifiedSettings``, ``PaperSettings``).
    sources : mapping of str to str
        Each field some layer gave -> the layer its value came from (``"file"``, ``"flag"``,
        ``"keyword"``, ...); the others are at their defaults.
    notes : tuple of str
        One sentence per field two layers gave: which value won (and the zones' notes).
    zones : Zones or None
        The costmap filter masks the plan honours (:mod:`splinepath.world.masks`): the keep-out
        masks its scenario's obstacles hold already, and a speed mask its trajectory keeps.
    """

    method: str
    seed: int
    robot: RobotModel
    settings: Any
    sources: Mapping[str, str] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    zones: Zones | None = None

    @property
    def clearance(self) -> float:
        """What the path keeps from obstacles and the border, metres (the robot's radius plus padding)."""
        return self.robot.clearance

    @property
    def clearance_shape(self) -> str:
        return self.robot.clearance_shape

    def groups(self) -> dict[str, dict[str, Any]]:
        """Every field by group: the robot's (``robot``, ``drive``), then the method's (``front_end``, ...)."""
        out: dict[str, dict[str, Any]] = {g: {} for g in ROBOT_GROUPS}
        robot = self.robot.to_dict()
        for name, spec in ROBOT_FIELDS.items():
            out[spec.group][name] = robot[name]
        out.update(grouped(self.settings))
        return out

    def to_dict(self) -> dict[str, Any]:
        """The JSON record of the request: ``{"version", "method", "seed", <groups>, "sources", "notes"}``,
        and ``"zones"`` (:meth:`~splinepath.world.masks.Zones.to_dict`) when the plan has some."""
        out = {"version": REQUEST_VERSION, "method": self.method, "seed": self.seed, **self.groups(),
               "sources": dict(self.sources), "notes": list(self.notes)}
        if self.zones is not None:
            out["zones"] = self.zones.to_dict()
        return out


def setting(default: Any, group: str, unit: str = "") -> Any:
    """A settings field with its group (and unit) recorded in its metadata (see the module's docstring)."""
    return field(default=default, metadata={"group": group, "unit": unit})


def setting_groups(cls: type) -> dict[str, str]:
    """Field name -> group, for a settings dataclass declared with :func:`setting`."""
    return {f.name: str(f.metadata.get("group", "settings")) for f in dataclasses.fields(cls)}


def grouped(settings: Any) -> dict[str, dict[str, Any]]:
    """A settings object's fields by group: ``{"fit": {"margin": 1e-4, ...}, ...}``."""
    out: dict[str, dict[str, Any]] = {}
    for name, group in setting_groups(type(settings)).items():
        out.setdefault(group, {})[name] = getattr(settings, name)
    return out


def _canonical(name: str) -> str:
    return ROBOT_ALIASES.get(name, name)


def _plain(value: Any) -> Any:
    """numpy scalars as Python numbers (bools stay bools)."""
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.generic):
        return value.item()
    return value


def _shown(value: Any) -> str:
    """A value as a note shows it (a footprint as its ``[[x, y], ...]``)."""
    vertices = getattr(value, "vertices", None)
    return repr([list(v) for v in vertices]) if vertices is not None else repr(value)


def _robot_value(name: str, given: str, value: Any) -> Any:
    """A robot field's value as the model takes it, or an error naming the field as the caller spelled it."""
    spec = ROBOT_FIELDS[name]
    value = _plain(value)
    if value is None:
        if ROBOT_DEFAULTS[name] is not None:
            raise InputTypeError(f"{given} must be {'a number' if spec.unit else 'given'}"
                                 f"{f' of {spec.unit}' if spec.unit else ''}, got None")
        return None
    if spec.rule == "choice":
        if not isinstance(value, str):
            raise InputTypeError(f"{given} must be one of {', '.join(map(repr, spec.choices))}, "
                                 f"got {short_repr(value)} of type {type_name(value)}")
        if value not in spec.choices:
            raise SettingsError(f"unknown {given.replace('_', ' ')} {value!r}; choose one of {', '.join(spec.choices)}")
        return value
    if spec.rule == "bool":
        if not isinstance(value, bool):
            raise SettingsError(f"{given} must be true or false, got {short_repr(value)}")
        return value
    if spec.rule == "polygon":
        try:
            return check_field(name, value)
        except MotionError as exc:
            raise SettingsError(str(exc).replace(f"robot {name}", given, 1)) from None
    unit = f" of {spec.unit}" if spec.unit else ""
    if not is_real(value):
        raise InputTypeError(f"{given} must be a number{unit}, got {short_repr(value)} of type {type_name(value)}")
    try:
        return check_field(name, value)
    except MotionError as exc:
        raise SettingsError(str(exc).replace(f"robot {name}", given, 1)) from None
    except OverflowError:
        raise SettingsError(f"{given} is too large for a float") from None


def option_groups(settings_cls: type) -> dict[str, str]:
    """Every name a request of a method with ``settings_cls`` takes -> its group."""
    return {**{name: spec.group for name, spec in ROBOT_FIELDS.items()}, **setting_groups(settings_cls)}


def _unknown(names: Iterable[str], method: str, settings_cls: type, others: Mapping[str, type]) -> SettingsError:
    names = sorted(names)
    for name in names:
        for other, cls in others.items():
            if other != method and name in option_groups(cls):
                return SettingsError(f"{name} is a setting of the {other!r} method, not of {method!r} "
                                     f"(see splinepath.show_options({method!r}))")
    by_group: dict[str, list[str]] = {group: [] for group in ROBOT_GROUPS}
    for name, group in option_groups(settings_cls).items():
        by_group.setdefault(group, []).append(name)
    known = "; ".join(f"{group}: {', '.join(sorted(members))}" for group, members in by_group.items())
    return SettingsError(f"unknown setting(s) {', '.join(names)} for method {method!r}; known: {known}")


def build_request(
    method: str,
    settings_cls: type,
    *,
    seed: object = None,
    scenario: Scenario | None = None,
    layers: Sequence[tuple[str, Mapping[str, Any]]] = (),
    others: Mapping[str, type] | None = None,
    zones: Zones | None = None,
) -> PlanRequest:
    """The request of ``method`` (whose settings dataclass is ``settings_cls``): the defaults, then
    ``scenario.robot`` (the file's section, as the layer ``"file"``), then each ``(label, values)``
    of ``layers``. None is a value: a limit unlimited, a heading free, a setting at its own
    default, where the field takes None (a layer that leaves a field alone does not name it;
    the command line names only the flags given). See the module's docstring.

    Parameters
    ----------
    method : str
    settings_cls : type
        The method's settings; its ``check_robot(robot)`` refuses a robot it cannot plan for, its
        ``check_scenario(scenario)`` (when it has one) a scenario.
    seed : int, optional
        Drawn (and recorded) when None.
    others : mapping of str to type, optional
        The other methods' settings classes, to say whose setting an unknown name is.
    zones : Zones, optional
        The plan's costmap filter masks (:func:`splinepath.world.masks.apply_zones`); a speed mask
        needs a robot with ``v_max``.

    Raises
    ------
    SettingsError, InputTypeError
        An unknown name, a value out of its range or of the wrong type, or fields that cannot go
        together.
    """
    groups = option_groups(settings_cls)
    robot: dict[str, Any] = {}
    settings: dict[str, Any] = {}
    sources: dict[str, str] = {}
    notes: list[str] = []
    chain: list[tuple[str, Mapping[str, Any]]] = []
    if scenario is not None and scenario.robot is not None:
        chain.append(("file", scenario.robot))
    chain.extend(layers)
    for label, values in chain:
        given_names: dict[str, str] = {}
        unknown = []
        for given, value in values.items():
            name = _canonical(given)
            if name not in groups:
                unknown.append(given)
                continue
            if name in given_names and given_names[name] != given:
                raise SettingsError(f"{given_names[name]} and {given} are one field ({name}): give one of them")
            given_names[name] = given
            value = _robot_value(name, given, value) if name in ROBOT_FIELDS else _plain(value)
            target = robot if name in ROBOT_FIELDS else settings
            if name in target and sources.get(name) not in (None, label) and target[name] != value:
                notes.append(f"{name}: the {label}'s {_shown(value)} over the {sources[name]}'s {_shown(target[name])}")
            target[name] = value
            sources[name] = label
        if unknown:
            raise _unknown(unknown, method, settings_cls, others or {})
    try:
        model = RobotModel(**robot)
    except MotionError as exc:
        raise SettingsError(str(exc)) from None
    if model.v_max is None:
        timing = [name for name in robot if ROBOT_FIELDS[name].group == "drive" and robot[name] is not None]
        if timing:
            raise SettingsError(f"{timing[0]} is a drive field: the drive fields need a robot with a speed limit, "
                                "so it needs --v-max (v_max=, or robot: v_max)")
    if zones is not None and zones.speed is not None and model.v_max is None:
        raise SettingsError("a speed mask limits the robot's speed: it needs the robot's own, --v-max "
                            "(v_max=, or robot: v_max)")
    cfg = settings_cls(**settings)
    check = getattr(cfg, "check_robot", None)
    if check is not None:
        check(model)
    check_world = getattr(cfg, "check_scenario", None)
    if check_world is not None and scenario is not None:
        check_world(scenario)
    checked = as_seed(seed)
    notes.extend(() if zones is None else zones.notes)
    return PlanRequest(method=method, seed=secrets.randbits(32) if checked is None else checked, robot=model,
                       settings=cfg, sources=sources, notes=tuple(notes), zones=zones)


def check_stream(request: PlanRequest, scenario: Scenario, rate: object, *, streams: bool = True) -> float:
    """Check, before planning, the rate of the trajectory stream a plan of ``request`` on ``scenario``
    will be written at (``--rate``; :mod:`splinepath.motion.stream_limits`): a finite frequency > 0 Hz,
    and, when a stream will be written (``streams``) for a timed robot, one that gives at most
    :data:`~splinepath.motion.stream_limits.MAX_STREAM_SAMPLES` samples even over the least duration
    the robot needs from start to goal. Returns the rate as a float; the plan's own duration is checked
    again when the stream is taken (:meth:`~splinepath.motion.trajectory.Trajectory.stream`).

    Raises
    ------
    MotionError
    """
    from .motion.stream_limits import check_stream_request

    distance = math.dist(scenario.start, scenario.goal)
    return check_stream_request(request.robot, distance, rate, streams=streams)


def require_scenario(scenario: object) -> None:
    """An InputTypeError with a hint unless ``scenario`` is a :class:`Scenario`."""
    if not isinstance(scenario, Scenario):
        hint = (
            "build one with Scenario.from_dict(mapping)" if isinstance(scenario, Mapping)
            else "load one with load_scenario(path or bundled name) or Scenario.from_dict(mapping)"
        )
        raise InputTypeError(f"plan() needs a Scenario, got {type_name(scenario)} {short_repr(scenario)}: {hint}")


def show_options(settings_cls: type, method: str) -> str:
    """Every option of ``method`` as text: group, name, default and unit, and the robot's meaning
    (as scipy's ``show_options``)."""
    robot_defaults = ROBOT_DEFAULTS
    lines = [f"Options of the {method!r} method (plan(..., NAME=VALUE); on the command line --name-with-dashes "
             "for the robot's, --set NAME=VALUE for the method's):"]
    for group in ROBOT_GROUPS:
        lines.append(f"  {group}:")
        for name, spec in ROBOT_FIELDS.items():
            if spec.group == group:
                default = robot_defaults[name]
                unit = f" [{spec.unit}]" if spec.unit else ""
                lines.append(f"    {name} = {default!r}{unit}: {spec.help}")
    defaults = settings_cls()
    units = {f.name: str(f.metadata.get("unit", "")) for f in dataclasses.fields(settings_cls)}
    by_group: dict[str, list[str]] = {}
    for name, group in setting_groups(settings_cls).items():
        unit = units[name]
        by_group.setdefault(group, []).append(f"    {name} = {getattr(defaults, name)!r}" + (f" [{unit}]" if unit else ""))
    for group, rows in by_group.items():
        lines.append(f"  {group}:")
        lines.extend(rows)
    lines.append("  earlier names: " + ", ".join(f"{a} = {b}" for a, b in sorted(ROBOT_ALIASES.items())))
    if "fit_turn_radius" in units:
        lines.append("  renamed in 0.2: the certified fit's min_turn_radius (x diagonal) is fit_turn_radius; "
                     "min_turn_radius is the robot's, in metres, proven on the curve")
    return "\n".join(lines)


def parse_settings(items: Sequence[str]) -> dict[str, Any]:
    """``["rrt_iterations=600", "n_iter=20"]`` -> ``{"rrt_iterations": 600, "n_iter": 20}``.

    Values are read as YAML scalars (numbers, ``null``, ``true``).
    """
    out: dict[str, Any] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ValueError(f"a setting must read NAME=VALUE, got {item!r}")
        import yaml

        try:
            parsed = yaml.safe_load(value)
        except yaml.YAMLError:
            raise ValueError(f"cannot read the value of setting {item!r}") from None
        if isinstance(parsed, str):  # YAML 1.1 reads 1e-3 as text: a number is a number
            try:
                parsed = float(parsed)
            except ValueError:
                pass
        out[name.strip()] = parsed
    return out
