"""The world: a rectangular domain, obstacles of any kind (:mod:`splinepath.world.shapes`), a start and a goal.

A point is in collision when it lies in a closed obstacle or outside the
closed domain. Obstacles may touch or overlap one another and the domain's
border.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from types import MappingProxyType
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from ..errors import GoalInCollision, InputTypeError, MotionError, ScenarioError, StartInCollision
from ..motion.robot import RobotModel, check_robot_keys
from .shapes import Circle, Polygon, Rectangle, Shape, as_obstacle, obstacle_from_dict
from ..values.numbers import finite_numbers
from .validation import check_precision, check_scenario_fields
from .._types import FloatArray



@runtime_checkable
class Raster(Protocol):
    """An occupancy grid in the plane, as a map's scenario keeps it for its figures
    (:class:`~splinepath.world.maps.OccupancyMap` is one)."""

    @property
    def occupied(self) -> NDArray[np.bool_]:
        """Obstacle cells, shape (rows, cols), row 0 at the bottom."""

    @property
    def unknown(self) -> NDArray[np.bool_]:
        """Cells unknown in the map, same shape."""

    @property
    def resolution(self) -> float:
        """Side of a cell, metres."""

    @property
    def origin(self) -> tuple[float, float]:
        """Lower-left corner of cell (0, 0), metres."""

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """xmin, ymin, xmax, ymax of the grid, metres."""

    def covers(self, bounds: FloatArray) -> NDArray[np.bool_]:
        """Whether each box (M, 4) is exactly a block of obstacle cells, shape (M,)."""


#: How a clearance R is kept: "disc" (default) keeps a Euclidean distance R
#: from every obstacle and the border (a disc robot); "square" grows each
#: rectangle by R into a larger rectangle (the rule of a grid-inflation
#: checker) and keeps the Euclidean R from circles and polygons.
CLEARANCE_SHAPES = ("disc", "square")
DEFAULT_CLEARANCE_SHAPE = "disc"

#: Obstacle, for annotations: any shape
Obstacle = Shape

__all__ = ["CLEARANCE_SHAPES", "Circle", "DEFAULT_CLEARANCE_SHAPE", "Obstacle", "Polygon", "Rectangle",
           "Scenario", "bundled", "bundled_all", "bundled_names", "resolve_bundled"]


#: obstacle tuples checked by a Scenario already, with their bounding boxes (id -> (tuple, boxes)):
#: a scenario made from another's obstacles (``dataclasses.replace(sc, start=..., goal=...)``, the
#: prepared world's in :func:`splinepath.plan`) skips checking them again (14 ms per 10 000 shapes).
#: The tuple is held, so its id names it while it is kept; shapes are frozen.
_CHECKED: dict[int, tuple[tuple[Shape, ...], FloatArray]] = {}
_CHECKED_KEPT = 8


def _validated(obstacles: object) -> tuple[tuple[Shape, ...], FloatArray] | None:
    kept = _CHECKED.get(id(obstacles))
    return kept if kept is not None and kept[0] is obstacles else None


def remember_checked(obstacles: tuple[Shape, ...], bounds: FloatArray) -> None:
    """Note ``obstacles`` (shapes, each checked by :func:`~splinepath.world.shapes.as_obstacle`) and
    their bounding boxes as checked, so that a Scenario made of them skips the checks (a prepared
    world's update builds its new tuple from checked shapes)."""
    bounds = np.asarray(bounds, dtype=float).reshape(-1, 4)
    bounds.setflags(write=False)
    _remember(obstacles, bounds)


def _remember(obstacles: tuple[Shape, ...], bounds: FloatArray) -> None:
    if len(obstacles) < 64:  # cheap to check again; keep the table for big worlds
        return
    _CHECKED.pop(id(obstacles), None)
    _CHECKED[id(obstacles)] = (obstacles, bounds)
    while len(_CHECKED) > _CHECKED_KEPT:
        _CHECKED.pop(next(iter(_CHECKED)))


@dataclass(frozen=True)
class Scenario:
    """A planning problem: domain, obstacles, start and goal.

    Every field may be given as plain lists, tuples or numpy arrays, and
    obstacles as shape objects or their mappings (the JSON form)::

        Scenario([0, 0, 1, 1], [0.1, 0.1], [0.9, 0.9],
                 [{"type": "circle", "center": [0.5, 0.5], "radius": 0.2}])

    Parameters
    ----------
    domain : (xmin, ymin, xmax, ymax), metres
    start, goal : (x, y), metres
    obstacles : sequence of Rectangle, Circle, Polygon or their mappings
    name : str, optional
    description : str, optional
    robot : mapping, optional
        The file's ``robot:`` section: fields of
        :class:`~splinepath.motion.robot.RobotModel` (its shape, turn radius,
        end headings, limits and drive), checked here; :func:`splinepath.plan`
        takes them as its defaults, which its keywords override.
    occupancy : Raster (an OccupancyMap), optional
        The occupancy grid that the map's obstacles were merged from
        (:func:`splinepath.world.maps.scenario_from_map` sets it), so that figures
        draw the map's pixels without reading any file; None for a world of
        shapes. Not part of equality, nor of :meth:`to_dict`.

    Raises
    ------
    ScenarioError
        A field is malformed (the message names it, and for an obstacle its
        index and kind); StartInCollision / GoalInCollision when an end lies
        outside the domain or in an obstacle.
    """

    domain: tuple[float, float, float, float]
    start: tuple[float, float]
    goal: tuple[float, float]
    obstacles: tuple[Shape, ...] = ()
    name: str = field(default="scenario", kw_only=True)
    description: str = field(default="", kw_only=True)
    occupancy: Raster | None = field(default=None, kw_only=True, repr=False, compare=False)
    robot: Mapping[str, Any] | None = field(default=None, kw_only=True, hash=False)
    _bounds: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        check_scenario_fields(self.domain, self.start, self.goal, self.obstacles)
        # Plain floats and tuples, so that to_dict() serializes (YAML cannot dump numpy scalars).
        object.__setattr__(self, "domain", finite_numbers(self.domain, 4, "domain"))
        object.__setattr__(self, "start", finite_numbers(self.start, 2, "start"))
        object.__setattr__(self, "goal", finite_numbers(self.goal, 2, "goal"))
        obstacles = self.obstacles
        if isinstance(obstacles, (str, bytes, Mapping)) or not isinstance(obstacles, Iterable):
            raise ScenarioError(f"obstacles must be a list of shapes or mappings, got {obstacles!r}")
        kept = _validated(obstacles)
        if kept is None:
            obstacles = tuple(as_obstacle(o, i) for i, o in enumerate(obstacles))
        object.__setattr__(self, "obstacles", obstacles if kept is None else kept[0])
        object.__setattr__(self, "name", str(self.name))
        object.__setattr__(self, "description", str(self.description))
        if self.robot is not None:
            object.__setattr__(self, "robot", _robot_section(self.robot))
        if self.occupancy is not None and not isinstance(self.occupancy, Raster):
            raise InputTypeError(f"occupancy must be an OccupancyMap or None, got {type(self.occupancy).__name__}")
        xmin, ymin, xmax, ymax = self.domain
        if not (xmax > xmin and ymax > ymin):
            raise ScenarioError(
                f"domain {list(self.domain)} is empty or inverted: need xmin < xmax and ymin < ymax"
            )
        if kept is None:
            bounds = np.array([ob.bounds for ob in self.obstacles], dtype=float).reshape(-1, 4)
            bounds.setflags(write=False)
            _remember(self.obstacles, bounds)
        else:
            bounds = kept[1]
        object.__setattr__(self, "_bounds", bounds)
        for label, p, err in (
            ("start", self.start, StartInCollision),
            ("goal", self.goal, GoalInCollision),
        ):
            if not (xmin <= p[0] <= xmax and ymin <= p[1] <= ymax):
                raise err(f"{label} {list(p)} lies outside the domain {list(self.domain)}")
            i = self.obstacle_containing(p)
            if i is not None:
                ob = self.obstacles[i]
                raise err(f"{label} {list(p)} lies inside obstacle {i} ({ob.kind})")

    def check_precision(self, *, obstacles: bool = True) -> None:
        """Refuse (:class:`~splinepath.errors.PrecisionError`) coordinates too coarse for the domain's size:
        :func:`~splinepath.world.validation.check_precision` on the domain, the ends and (``obstacles``) the
        corners of every obstacle's bounding box, whatever its shape (one numpy call)."""
        ends = np.array([self.start, self.goal], dtype=float)
        boxes = self._bounds.reshape(-1, 2) if obstacles else np.zeros((0, 2))
        check_precision(self.domain, np.vstack([ends, boxes]))

    def obstacle_bounds(self) -> FloatArray:
        """The obstacles' bounding boxes, shape (M, 4): x0, y0, x1, y1 (read-only)."""
        return self._bounds

    def obstacle_containing(self, point: Sequence[float]) -> int | None:
        """Index of the first obstacle whose closed set contains ``point``, or None."""
        b = self._bounds
        x, y = float(point[0]), float(point[1])
        near = np.flatnonzero((b[:, 0] <= x) & (x <= b[:, 2]) & (b[:, 1] <= y) & (y <= b[:, 3]))
        for i in near:
            if self.obstacles[int(i)].contains((x, y)):
                return int(i)
        return None

    @property
    def rects(self) -> FloatArray:
        """Bounds of the rectangular obstacles, shape (M, 4): x0, y0, x1, y1 (for peers that take only boxes)."""
        return np.array([ob.bounds for ob in self.obstacles if ob.kind == "rectangle"], dtype=float).reshape(-1, 4)

    @property
    def bounds(self) -> FloatArray:
        """Bounding box of every obstacle, shape (M, 4), read-only."""
        return self._bounds

    @property
    def corners(self) -> FloatArray:
        """Every obstacle corner (rectangle corners, polygon vertices), shape (C, 2)."""
        parts = [ob.corners for ob in self.obstacles]
        return np.vstack(parts) if parts else np.zeros((0, 2))

    @property
    def diagonal(self) -> float:
        """Length of the domain's diagonal, metres: the scale of every default."""
        xmin, ymin, xmax, ymax = self.domain
        return math.hypot(xmax - xmin, ymax - ymin)

    @property
    def extent(self) -> tuple[float, float]:
        """Width and height of the domain, metres."""
        xmin, ymin, xmax, ymax = self.domain
        return (xmax - xmin, ymax - ymin)

    @classmethod
    def from_dict(cls, data: Any, *, default_name: str = "scenario") -> Scenario:
        """Build a scenario from the mapping of the JSON/YAML format.

        Keys: ``domain`` [xmin, ymin, xmax, ymax], ``start`` [x, y], ``goal``
        [x, y], ``obstacles`` (a list of ``{"type": ..., ...}``, optional),
        ``name`` and ``description`` (optional), ``robot`` (a mapping of robot
        fields, optional) and ``start_yaw`` / ``goal_yaw`` (radians, optional:
        the same as in ``robot``).
        """
        if not isinstance(data, Mapping):
            raise ScenarioError("a scenario must be a mapping with domain, start, goal, obstacles")
        for key in ("domain", "start", "goal"):
            if key not in data:
                raise ScenarioError(f"scenario has no {key!r}")
        obstacles = data.get("obstacles") or []
        if not isinstance(obstacles, Sequence) or isinstance(obstacles, (str, bytes)):
            raise ScenarioError("'obstacles' must be a list")
        return cls(
            data["domain"],
            data["start"],
            data["goal"],
            tuple(obstacle_from_dict(o, i) for i, o in enumerate(obstacles)),
            name=str(data.get("name", default_name)),
            description=str(data.get("description", "")),
            robot=robot_section_of(data),
        )

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "name": self.name,
            "description": self.description,
            "domain": list(self.domain),
            "start": list(self.start),
            "goal": list(self.goal),
            "obstacles": [ob.to_dict() for ob in self.obstacles],
        }
        if self.robot is not None:
            out["robot"] = dict(self.robot)
        return out

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (e.g. ``start=`` and ``goal=`` for another query)."""
        import dataclasses

        return dataclasses.replace(self, **changes)


def robot_section_of(data: Mapping[str, Any]) -> dict[str, Any] | None:
    """A scenario mapping's robot fields: its ``robot:`` section with the top-level ``start_yaw`` and
    ``goal_yaw`` (None when it has none of them)."""
    section = data.get("robot")
    yaws = {k: data[k] for k in ("start_yaw", "goal_yaw") if data.get(k) is not None}
    if section is None and not yaws:
        return None
    if section is not None and not isinstance(section, Mapping):
        raise ScenarioError(f"robot must be a mapping of robot fields, got {type(section).__name__}")
    out = dict(section or {})
    for key, value in yaws.items():
        if key in out and out[key] != value:
            raise ScenarioError(f"{key} is given twice, {value!r} at the top and {out[key]!r} in robot: keep one")
        out[key] = value
    return out


def _robot_section(robot: Mapping[str, Any]) -> Mapping[str, Any]:
    """The robot fields, checked (:class:`~splinepath.motion.robot.RobotModel`), read-only."""
    if not isinstance(robot, Mapping):
        raise InputTypeError(f"robot must be a mapping of robot fields, got {type(robot).__name__}")
    given = {str(k): v for k, v in robot.items() if v is not None}
    try:
        check_robot_keys(given)
        RobotModel(**given)
    except MotionError as exc:
        raise ScenarioError(str(exc)) from None
    return MappingProxyType(given)


def bundled_names() -> list[str]:
    """Names of the scenarios that ship with splinepath, in order."""
    files = resources.files("splinepath.world") / "scenarios"
    return sorted(p.name.removesuffix(".json") for p in files.iterdir() if p.name.endswith(".json"))


def resolve_bundled(key: str) -> str | None:
    """The bundled scenario named ``key`` (full name, short name or number), if any."""
    names = bundled_names()
    if key in names:
        return key
    for name in names:
        number, _, short = name.removeprefix("scenario-").partition("-")
        if key in (number, short, f"scenario-{number}"):
            return name
    return None


def bundled(key: str | int) -> Scenario:
    """Load a bundled scenario by name (``scenario-3-serpentine``) or number (``3``)."""
    import json

    name = resolve_bundled(str(key))
    if name is None:
        raise ScenarioError(
            f"unknown scenario {str(key)!r}: use a file path or one of {', '.join(bundled_names())}"
        )
    text = (resources.files("splinepath.world") / "scenarios" / f"{name}.json").read_text()
    return Scenario.from_dict(json.loads(text), default_name=name)  # package data: well-formed JSON


def bundled_all() -> list[Scenario]:
    """All bundled scenarios, in order."""
    return [bundled(n) for n in bundled_names()]



def check_scenario_precision(scenario: Scenario, *, obstacles: bool = True) -> None:
    """:meth:`Scenario.check_precision` (the name of earlier versions)."""
    scenario.check_precision(obstacles=obstacles)
