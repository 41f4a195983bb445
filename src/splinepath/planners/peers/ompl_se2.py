"""OMPL's BIT* on its SE(2) space for a polygon footprint, asking our checker (the ``compare`` extra).

The peer of :func:`~splinepath.planners.se2.hybrid_astar.pose_search` (issue 25): OMPL
(``pip install "splinepath[compare]"``) plans poses ``(x, y, yaw)`` in
``SE2StateSpace``, bounded by the domain, and minimizes its path length there (OMPL's SE(2)
distance: the translation plus ``yaw_weight`` times the turn, OMPL's default 0.5 a radian).

* **A state** is valid when the footprint posed there is, per
  :meth:`~splinepath.world.collision.CollisionChecker.polygons_valid` (exact, edges and
  obstacles inside, with the checker's clearance; one Python call a state).
* **A motion** is OMPL's SE(2) interpolation (the point on the straight segment, the yaw the
  shorter way round at a constant rate), posed at states between which no footprint point moves
  more than ``step`` (default 1 cm: ``(|dxy| + rho |dyaw|) / n <= step``, ``rho`` the
  footprint's radius), every one of them valid (one batched call a motion).

**Not certified.** Between two checked states a footprint corner may clip an obstacle by up to
``step / 2``: the path is OMPL's, checked at samples. Its swept area can be checked
independently (:func:`splinepath.verify.check.check_footprint_poses`, shapely). And the motion is
**holonomic**: the robot slides sideways and turns while it drives, which a differential-drive
robot (what :func:`~splinepath.verify.footprint.certify_footprint` proves) cannot.

OMPL's random seed is process-wide and takes effect only before its first random number: the
first OMPL call of the process sets it from ``rng``, later ones continue its stream (and a
time-capped run is as reproducible as the machine's speed allows).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ...errors import SettingsError
from ...world.collision import CollisionChecker
from ...motion.footprint import Footprint
from ..._types import FloatArray
from ..base import PlannerStatus, as_point
from .ompl import domain_bounds, import_ompl, se2_ends, seed_ompl, solve_bit_star

__all__ = ["OmplPoses", "ompl_se2_bit_star"]


@dataclass(frozen=True)
class OmplPoses:
    """:func:`ompl_se2_bit_star`'s answer.

    ``poses`` (K, 3): OMPL's states ``(x, y, yaw)``, start and goal included (consecutive ones
    joined by SE(2) linear interpolation); empty (0, 3) when none. ``length`` (metres) the
    translation's, ``turn`` (radians) the yaw's total change, ``cost`` OMPL's SE(2) path length
    (``length + yaw_weight * turn``). ``FOUND`` means OMPL returned an exact solution whose motions
    passed its check at states ``step`` apart: not a certificate. ``info``: OMPL's iterations and
    batches, states and motions checked.
    """

    status: PlannerStatus
    reason: str
    poses: FloatArray
    length: float
    turn: float
    cost: float
    time_s: float
    settings: dict[str, Any] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def found(self) -> bool:
        return self.status is PlannerStatus.FOUND


def _turn(a: Any) -> Any:
    """The shorter signed turn(s) of angle difference(s) ``a``, in [-pi, pi] (IEEE remainder, as
    OMPL's SO(2) interpolation: a difference of +-pi keeps its sign)."""
    d = np.asarray(a, dtype=float)
    return d - 2.0 * math.pi * np.round(d / (2.0 * math.pi))


def _footprint_motions(ob: Any, si: Any, checker: CollisionChecker, fp: Footprint, step: float,
                       counts: dict[str, int]) -> Any:
    """A ``MotionValidator`` of ``si``: the footprint at poses ``step`` of motion apart, all valid."""
    rho = fp.radius

    class FootprintMotions(ob.MotionValidator):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__(si)

        def checkMotion(self, s1: Any, s2: Any) -> bool:  # noqa: N802 - OMPL's name
            x0, y0, t0 = s1.getX(), s1.getY(), s1.getYaw()
            dx, dy = s2.getX() - x0, s2.getY() - y0
            dt = math.remainder(s2.getYaw() - t0, 2.0 * math.pi)
            n = max(1, math.ceil((math.hypot(dx, dy) + rho * abs(dt)) / step))
            f = np.arange(1, n + 1) / n
            counts["motions"] += 1
            counts["motion_poses"] += n
            return bool(checker.polygons_valid(fp.posed(x0 + f * dx, y0 + f * dy, t0 + f * dt)).all())

    return FootprintMotions()


def ompl_se2_bit_star(
    checker: CollisionChecker,
    footprint: Any,
    start: Any,
    goal: Any,
    *,
    start_yaw: float,
    goal_yaw: float,
    budget: float = 5.0,
    step: float = 0.01,
    yaw_weight: float = 0.5,
    simplify: bool = False,
    rng: Any = None,
) -> OmplPoses:
    """OMPL's BIT* from pose ``(start, start_yaw)`` to ``(goal, goal_yaw)`` for ``footprint``.

    Parameters
    ----------
    checker : CollisionChecker
        Its clearance is what every footprint point keeps at the checked states.
    footprint : Footprint or its vertices (robot frame, metres)
    start, goal : (x, y), metres
    start_yaw, goal_yaw : float, radians
        The end poses' headings (SE(2) states have one).
    budget : float, seconds
        BIT*'s time cap (it runs until it, improving its path).
    step : float, metres
        The motion check's resolution: no footprint point moves more than this between checked states.
    yaw_weight : float
        The yaw's weight in OMPL's SE(2) distance (metres a radian, > 0; OMPL's default 0.5).
    simplify : bool
        Run OMPL's path simplifier (its default duration) after the search.
    rng : None, int or Generator
        Seeds OMPL once a process (see the module's notes).
    """
    ob, og, ou = import_ompl("ompl_se2_bit_star")
    t0 = time.perf_counter()
    fp = Footprint.parse(footprint)
    s, g = as_point(start, "start"), as_point(goal, "goal")
    for name, v in (("budget", budget), ("step", step), ("yaw_weight", yaw_weight)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
            raise SettingsError(f"{name} of ompl_se2_bit_star must be a finite number > 0, got {v!r}")
    for name, v in (("start_yaw", start_yaw), ("goal_yaw", goal_yaw)):
        if not (isinstance(v, (int, float)) and math.isfinite(v)):
            raise SettingsError(f"{name} of ompl_se2_bit_star must be a finite angle in radians, got {v!r}")
    seed = seed_ompl(ou, rng)
    settings: dict[str, Any] = {"planner": "BITstar", "time_cap_s": float(budget), "step_m": float(step),
                                "yaw_weight": float(yaw_weight), "simplify": bool(simplify), "seed": seed}
    ends = np.array([[s[0], s[1], _turn(start_yaw)], [g[0], g[1], _turn(goal_yaw)]])

    def answer(status: PlannerStatus, reason: str, poses: FloatArray | None = None, cost: float = math.inf,
               info: dict[str, Any] | None = None) -> OmplPoses:
        p = np.zeros((0, 3)) if poses is None else poses
        length = float(np.hypot(*np.diff(p[:, :2], axis=0).T).sum()) if len(p) > 1 else math.inf
        turn = float(np.abs(_turn(np.diff(p[:, 2]))).sum()) if len(p) > 1 else math.inf
        return OmplPoses(status, reason, p, length, turn, cost, time.perf_counter() - t0, settings, info or {})

    fits = checker.polygons_valid(fp.posed(ends[:, 0], ends[:, 1], ends[:, 2]))
    for k, (what, st) in enumerate((("start", PlannerStatus.INVALID_START), ("goal", PlannerStatus.INVALID_GOAL))):
        if not fits[k]:
            return answer(st, f"the footprint at the {what} pose {ends[k].tolist()} is not valid (outside the "
                              f"domain or within the clearance {checker.clearance} of an obstacle)")
    space = ob.SE2StateSpace()
    space.setBounds(domain_bounds(ob, checker.domain))
    space.setSubspaceWeight(1, float(yaw_weight))
    ss = og.SimpleSetup(space)
    counts = {"states": 0, "motions": 0, "motion_poses": 0}

    def valid(state: Any) -> bool:
        counts["states"] += 1
        return bool(checker.polygons_valid(fp.posed(state.getX(), state.getY(), state.getYaw()))[0])

    ss.setStateValidityChecker(valid)
    ss.setStartAndGoalStates(*se2_ends(space, ends))
    si = ss.getSpaceInformation()
    found, info = solve_bit_star(ob, og, ss, si, _footprint_motions(ob, si, checker, fp, float(step), counts), budget)
    if not found:
        info.update(counts)
        ss.clear()
        return answer(PlannerStatus.BUDGET_EXHAUSTED, f"OMPL BIT* found no path in {budget:g} s", info=info)
    if simplify:
        ss.simplifySolution()
        info["simplify_s"] = float(ss.getLastSimplificationTime())
    sol = ss.getSolutionPath()
    poses = np.array([[sol.getState(i).getX(), sol.getState(i).getY(), sol.getState(i).getYaw()]
                      for i in range(sol.getStateCount())])
    cost = float(sol.length())
    info.update(counts)
    ss.clear()
    return answer(PlannerStatus.FOUND, f"OMPL BIT* ran {budget:g} s (SE(2), holonomic); its motions checked at "
                                       f"states {step:g} m of footprint motion apart, not certified",
                  poses, cost, info)
