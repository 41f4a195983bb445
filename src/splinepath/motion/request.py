"""What a plan request asks of motion: the robot and the end headings, from a scenario file and flags.

A scenario file may carry a ``robot:`` mapping (the keys of
:data:`~splinepath.motion.robot.ROBOT_FIELDS`) and top-level ``start_yaw`` /
``goal_yaw`` (radians); :class:`~splinepath.scenario.Scenario` ignores them,
so they are read here from the file's mapping. Flags override the file.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from ..errors import MotionError
from ..world.scenario import Scenario
from .robot import RobotModel, robot_from_dict


@dataclass(frozen=True)
class MotionRequest:
    """The robot to time the path for (None: no motion asked) and the end headings (radians or None)."""

    robot: RobotModel | None = None
    start_yaw: float | None = None
    goal_yaw: float | None = None


def _file_mapping(source: str | Path) -> dict[str, Any]:
    """The raw mapping of a scenario file; empty for a bundled scenario (no robot, no headings)."""
    path = Path(source)
    if not path.is_file():
        return {}
    text = path.read_text(encoding="utf-8")
    try:
        data = yaml.safe_load(text) if path.suffix.lower() in (".yaml", ".yml") else json.loads(text)
    except (json.JSONDecodeError, yaml.YAMLError):
        return {}  # the scenario loader reports malformed files
    return data if isinstance(data, dict) else {}


def _yaw(name: str, value: object) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise MotionError(f"{name} must be a finite angle in radians, got {value!r}")
    return float(value)


def motion_request(source: str | Path, **flags: float | None) -> MotionRequest:
    """Merge a scenario file's ``robot:`` section and headings with flags (flags win; None: not given).

    Parameters
    ----------
    source : str or Path
        The scenario argument (a file, or a bundled name).
    **flags
        Any of :class:`RobotModel`'s fields and ``start_yaw`` / ``goal_yaw``.

    Raises
    ------
    MotionError
        For a bad ``robot:`` section, a limit flag without ``v_max``, or a bad angle.
    """
    data = _file_mapping(source)
    yaws = {}
    for name in ("start_yaw", "goal_yaw"):
        flag = flags.pop(name, None)
        yaws[name] = _yaw(name, data.get(name) if flag is None else flag)
    given = {k: v for k, v in flags.items() if v is not None}
    robot: RobotModel | None = None
    if "robot" in data:
        robot = robot_from_dict(data["robot"])
        if given:
            robot = dataclasses.replace(robot, **given)
    elif given:
        if "v_max" not in given:
            raise MotionError(f"--{next(iter(given)).replace('_', '-')} needs --v-max (or a robot: section with v_max)")
        robot = RobotModel(**given)
    return MotionRequest(robot=robot, start_yaw=yaws["start_yaw"], goal_yaw=yaws["goal_yaw"])


def plan_arguments(
    request: MotionRequest, scenario: Scenario, *, method: str, clearance: float, clearance_shape: str
) -> dict[str, Any]:
    """Keyword arguments for :func:`splinepath.plan` that honour ``request``.

    * ``robot.radius`` becomes a Euclidean (``"disc"``) clearance unless a
      clearance > 0 was given explicitly, which wins;
    * ``robot.min_turn_radius`` (metres) becomes the certified method's
      ``turn_radius``: a curvature bound proven on the whole curve;
    * ``start_yaw`` / ``goal_yaw`` are passed as settings of the same names,
      refused with a sentence while the method's settings do not have them.
    """
    from ..pipeline import CertifiedSettings, PaperSettings

    out: dict[str, Any] = {"clearance": clearance, "clearance_shape": clearance_shape}
    robot = request.robot
    if robot is not None and robot.radius > 0 and not clearance > 0:
        out["clearance"] = robot.radius
        out["clearance_shape"] = "disc"
    known = {f.name for f in dataclasses.fields(CertifiedSettings if method == "certified" else PaperSettings)}
    if robot is not None and robot.min_turn_radius and "turn_radius" in known:
        out["turn_radius"] = robot.min_turn_radius
    for name in ("start_yaw", "goal_yaw"):
        value = getattr(request, name)
        if value is None:
            continue
        if name not in known:
            raise MotionError(f"{name} is not honoured by the {method!r} method's fit yet")
        out[name] = value
    return out
