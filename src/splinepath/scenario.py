"""The world: a rectangular domain, rectangular obstacles, a start and a goal.

A point is in collision when it lies in a closed obstacle or outside the
closed domain (``../shared/scenarios/README.md``). Obstacles may touch or
overlap one another and the domain's border.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import GoalInCollision, ScenarioError, StartInCollision
from .validation import check_scenario_fields

FloatArray = NDArray[np.float64]

#: How a clearance R is kept: "square" grows each rectangle by R into a larger
#: rectangle (the independent checker's rule; conservative for a disc robot),
#: "disc" keeps a Euclidean distance R (a disc robot; rounder, shorter turns).
CLEARANCE_SHAPES = ("square", "disc")
DEFAULT_CLEARANCE_SHAPE = "square"


def _finite_numbers(value: Any, count: int, what: str) -> tuple[float, ...]:
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise ScenarioError(f"{what} must be a list of {count} numbers, got {value!r}")
    if len(value) != count:
        raise ScenarioError(f"{what} must have {count} numbers, got {len(value)}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ScenarioError(f"{what} must hold numbers, got {v!r}")
        try:
            f = float(v)
        except OverflowError:  # an integer beyond the float range
            raise ScenarioError(f"{what} holds a number too large for a float") from None
        if not math.isfinite(f):
            raise ScenarioError(f"{what} holds a non-finite number ({v!r})")
        out.append(f)
    return tuple(out)


def _as_floats(values: Iterable[Any], what: str) -> Any:
    """``values`` as a tuple of Python floats."""
    try:
        return tuple(float(v) for v in values)
    except (TypeError, ValueError, OverflowError):
        raise ScenarioError(f"{what} must hold numbers, got {values!r}") from None


@dataclass(frozen=True)
class Rectangle:
    """Axis-aligned closed rectangle ``[x0, x1] x [y0, y1]`` (metres)."""

    x0: float
    y0: float
    x1: float
    y1: float

    def __post_init__(self) -> None:
        # Plain floats, so that to_dict() serializes (YAML cannot dump numpy scalars).
        for name, v in zip(("x0", "y0", "x1", "y1"), _as_floats((self.x0, self.y0, self.x1, self.y1), "rectangle")):
            object.__setattr__(self, name, v)
        for v in (self.x0, self.y0, self.x1, self.y1):
            if not math.isfinite(v):
                raise ScenarioError(f"rectangle {self.bounds} holds a non-finite number")
        if not (self.x1 > self.x0 and self.y1 > self.y0):
            raise ScenarioError(
                f"rectangle {list(self.bounds)} is empty or inverted: need x0 < x1 and y0 < y1"
            )

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        return (self.x0, self.y0, self.x1, self.y1)

    @property
    def corners(self) -> FloatArray:
        """The four corners, shape (4, 2)."""
        return np.array(
            [[self.x0, self.y0], [self.x1, self.y0], [self.x1, self.y1], [self.x0, self.y1]]
        )

    def to_dict(self) -> dict[str, Any]:
        return {"type": "rectangle", "bounds": list(self.bounds)}


Obstacle = Rectangle


def obstacle_from_dict(data: Any, index: int) -> Obstacle:
    """Build one obstacle from its JSON/YAML mapping."""
    what = f"obstacle {index}"
    if not isinstance(data, Mapping):
        raise ScenarioError(f"{what} must be a mapping with 'type' and 'bounds', got {data!r}")
    kind = data.get("type", "rectangle")
    if kind != "rectangle":
        raise ScenarioError(f"{what} has unsupported type {kind!r} (supported: 'rectangle')")
    if "bounds" not in data:
        raise ScenarioError(f"{what} has no 'bounds' [x0, y0, x1, y1]")
    x0, y0, x1, y1 = _finite_numbers(data["bounds"], 4, f"{what} bounds")
    try:
        return Rectangle(x0, y0, x1, y1)
    except ScenarioError as exc:
        raise ScenarioError(f"{what}: {exc}") from None


@dataclass(frozen=True)
class Scenario:
    """A planning problem: domain, obstacles, start and goal.

    Parameters
    ----------
    name : str
    domain : tuple (xmin, ymin, xmax, ymax), metres
    start, goal : tuple (x, y), metres
    obstacles : tuple of Rectangle
    description : str
    """

    name: str
    domain: tuple[float, float, float, float]
    start: tuple[float, float]
    goal: tuple[float, float]
    obstacles: tuple[Obstacle, ...] = ()
    description: str = ""
    _rects: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        check_scenario_fields(self.domain, self.start, self.goal, self.obstacles)
        # Plain floats and tuples, so that to_dict() serializes (YAML cannot dump numpy scalars).
        object.__setattr__(self, "domain", _as_floats(self.domain, "domain"))
        object.__setattr__(self, "start", _as_floats(self.start, "start"))
        object.__setattr__(self, "goal", _as_floats(self.goal, "goal"))
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        xmin, ymin, xmax, ymax = self.domain
        if not all(math.isfinite(v) for v in self.domain):
            raise ScenarioError(f"domain {list(self.domain)} holds a non-finite number")
        if not (xmax > xmin and ymax > ymin):
            raise ScenarioError(
                f"domain {list(self.domain)} is empty or inverted: need xmin < xmax and ymin < ymax"
            )
        for label, p, err in (
            ("start", self.start, StartInCollision),
            ("goal", self.goal, GoalInCollision),
        ):
            if not all(math.isfinite(v) for v in p):
                raise ScenarioError(f"{label} {list(p)} holds a non-finite number")
            if not (xmin <= p[0] <= xmax and ymin <= p[1] <= ymax):
                raise err(f"{label} {list(p)} lies outside the domain {list(self.domain)}")
            for i, ob in enumerate(self.obstacles):
                if ob.x0 <= p[0] <= ob.x1 and ob.y0 <= p[1] <= ob.y1:
                    raise err(f"{label} {list(p)} lies inside obstacle {i} {list(ob.bounds)}")
        rects = np.array([ob.bounds for ob in self.obstacles], dtype=float).reshape(-1, 4)
        rects.setflags(write=False)
        object.__setattr__(self, "_rects", rects)

    @property
    def rects(self) -> FloatArray:
        """Obstacle bounds, shape (M, 4): x0, y0, x1, y1 (read-only)."""
        return self._rects

    @property
    def corners(self) -> FloatArray:
        """All obstacle corners, shape (4 M, 2)."""
        r = self._rects
        return np.stack(
            [r[:, [0, 1]], r[:, [2, 1]], r[:, [2, 3]], r[:, [0, 3]]], axis=1
        ).reshape(-1, 2)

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

    def inflated(self, margin: float) -> Scenario:
        """This scenario with every obstacle grown by ``margin`` on each side and the domain shrunk by it.

        Growing a rectangle by ``margin`` into a larger rectangle is its
        Minkowski sum with a square of half-side ``margin``: a point keeps the
        ``"square"`` clearance ``margin`` exactly when it is valid in the
        inflated scenario (and then it is at least ``margin`` away from every
        obstacle in the Euclidean sense too).

        Raises
        ------
        ScenarioError
            The domain vanishes, or the start or goal lies within ``margin``
            of an obstacle or of the border (StartInCollision / GoalInCollision).
        """
        m = float(margin)
        if not math.isfinite(m) or m < 0:
            raise ValueError(f"clearance must be a finite number >= 0, got {margin!r}")
        xmin, ymin, xmax, ymax = self.domain
        if not (xmax - xmin > 2 * m and ymax - ymin > 2 * m):
            raise ScenarioError(f"clearance {m} leaves no room in the domain {list(self.domain)}")
        for label, p, err in (
            ("start", self.start, StartInCollision),
            ("goal", self.goal, GoalInCollision),
        ):
            if not (xmin + m <= p[0] <= xmax - m and ymin + m <= p[1] <= ymax - m):
                raise err(f"{label} {list(p)} is within the clearance {m} of the domain's border")
            for i, ob in enumerate(self.obstacles):
                if ob.x0 - m <= p[0] <= ob.x1 + m and ob.y0 - m <= p[1] <= ob.y1 + m:
                    raise err(
                        f"{label} {list(p)} is within the clearance {m} of obstacle {i} {list(ob.bounds)}"
                    )
        return Scenario(
            name=self.name,
            domain=(xmin + m, ymin + m, xmax - m, ymax - m),
            start=self.start,
            goal=self.goal,
            obstacles=tuple(Rectangle(o.x0 - m, o.y0 - m, o.x1 + m, o.y1 + m) for o in self.obstacles),
            description=self.description,
        )

    @classmethod
    def from_dict(cls, data: Any, *, default_name: str = "scenario") -> Scenario:
        """Build a scenario from the mapping of the JSON/YAML format."""
        if not isinstance(data, Mapping):
            raise ScenarioError("a scenario must be a mapping with domain, start, goal, obstacles")
        for key in ("domain", "start", "goal"):
            if key not in data:
                raise ScenarioError(f"scenario has no {key!r}")
        obstacles = data.get("obstacles", [])
        if not isinstance(obstacles, Sequence) or isinstance(obstacles, (str, bytes)):
            raise ScenarioError("'obstacles' must be a list")
        xmin, ymin, xmax, ymax = _finite_numbers(data["domain"], 4, "domain")
        sx, sy = _finite_numbers(data["start"], 2, "start")
        gx, gy = _finite_numbers(data["goal"], 2, "goal")
        name = data.get("name", default_name)
        return cls(
            name=str(name),
            domain=(xmin, ymin, xmax, ymax),
            start=(sx, sy),
            goal=(gx, gy),
            obstacles=tuple(obstacle_from_dict(o, i) for i, o in enumerate(obstacles)),
            description=str(data.get("description", "")),
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "description": self.description,
            "domain": list(self.domain),
            "start": list(self.start),
            "goal": list(self.goal),
            "obstacles": [ob.to_dict() for ob in self.obstacles],
        }


def bundled_names() -> list[str]:
    """Names of the scenarios that ship with splinepath, in order."""
    files = resources.files("splinepath") / "scenarios"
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
    from .io import load_scenario_text

    name = resolve_bundled(str(key))
    if name is None:
        raise ScenarioError(
            f"unknown scenario {str(key)!r}: use a file path or one of {', '.join(bundled_names())}"
        )
    text = (resources.files("splinepath") / "scenarios" / f"{name}.json").read_text()
    return load_scenario_text(text, fmt="json", default_name=name)


def bundled_all() -> list[Scenario]:
    """All bundled scenarios, in order."""
    return [bundled(n) for n in bundled_names()]

