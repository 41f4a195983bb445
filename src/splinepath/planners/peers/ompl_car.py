"""OMPL's BIT* on its Reeds–Shepp (or Dubins) state space for a car's footprint, asking our checker.

The peer of :func:`~splinepath.planners.se2.car_search.car_search` (issue 26): OMPL
(``pip install "splinepath[compare]"``) plans poses ``(x, y, yaw)`` in ``ReedsSheppStateSpace(R)``
(``DubinsStateSpace(R)`` forward only), bounded by the domain, minimizing the path's length.

* **A state** is valid when the footprint posed there is, per
  :meth:`~splinepath.world.collision.CollisionChecker.polygons_valid` (exact, edges and obstacles
  inside, with the checker's clearance; one Python call a state).
* **A motion** is OMPL's Reeds–Shepp (Dubins) curve between the states, posed at states between
  which no footprint point moves more than ``step`` (default 1 cm: ``n = ceil(d (1 + rho / R) /
  step)`` for a curve of length ``d``, ``rho`` the footprint's radius), all valid (one batched call).

**Not certified**: between two checked states a corner may clip an obstacle by up to ``step / 2``.
OMPL's random seed is process-wide (see :mod:`.ompl_se2`).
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
from ..base import PlannerStatus
from .ompl import domain_bounds, import_ompl, se2_ends, seed_ompl, solve_bit_star

__all__ = ["OmplCar", "ompl_car_bit_star"]


@dataclass(frozen=True)
class OmplCar:
    """:func:`ompl_car_bit_star`'s answer: ``poses`` (K, 3) OMPL's states (consecutive ones joined by
    the space's curve), ``dense`` (M, 3) those curves posed ``step`` of footprint motion apart,
    ``length`` OMPL's path length (the sum of the curves'), ``time_s`` the whole call's."""

    status: PlannerStatus
    reason: str
    poses: FloatArray
    dense: FloatArray
    length: float
    time_s: float
    settings: dict[str, Any] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def found(self) -> bool:
        return self.status is PlannerStatus.FOUND


def ompl_car_bit_star(
    checker: CollisionChecker,
    footprint: Any,
    start: Any,
    goal: Any,
    *,
    min_turn_radius: float,
    reverse: bool = True,
    budget: float = 5.0,
    step: float = 0.01,
    rng: Any = None,
) -> OmplCar:
    """OMPL's BIT* from pose ``start`` to pose ``goal`` (each ``(x, y, yaw)``) for ``footprint``,
    turn radius ``min_turn_radius``, for ``budget`` seconds (it improves its path until then)."""
    ob, og, ou = import_ompl("ompl_car_bit_star")
    t0 = time.perf_counter()
    fp = Footprint.parse(footprint)
    ends = np.array([np.asarray(start, dtype=float).reshape(3), np.asarray(goal, dtype=float).reshape(3)])
    radius = float(min_turn_radius)
    for name, v in (("budget", budget), ("step", step), ("min_turn_radius", radius)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
            raise SettingsError(f"{name} of ompl_car_bit_star must be a finite number > 0, got {v!r}")
    if not np.isfinite(ends).all():
        raise SettingsError("ompl_car_bit_star needs finite start and goal poses (x, y, yaw)")
    seed = seed_ompl(ou, rng)
    settings: dict[str, Any] = {"planner": "BITstar", "space": "ReedsShepp" if reverse else "Dubins",
                                "time_cap_s": float(budget), "step_m": float(step), "seed": seed}

    def answer(status: PlannerStatus, reason: str, poses: FloatArray | None = None, dense: FloatArray | None = None,
               length: float = math.inf, info: dict[str, Any] | None = None) -> OmplCar:
        empty = np.zeros((0, 3))
        return OmplCar(status, reason, empty if poses is None else poses, empty if dense is None else dense, length,
                       time.perf_counter() - t0, settings, info or {})

    fits = checker.polygons_valid(fp.posed(ends[:, 0], ends[:, 1], ends[:, 2]))
    for k, (what, st) in enumerate((("start", PlannerStatus.INVALID_START), ("goal", PlannerStatus.INVALID_GOAL))):
        if not fits[k]:
            return answer(st, f"the footprint at the {what} pose {ends[k].tolist()} is not valid")
    space = ob.ReedsSheppStateSpace(radius) if reverse else ob.DubinsStateSpace(radius)
    space.setBounds(domain_bounds(ob, checker.domain))
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    counts = {"states": 0, "motions": 0, "motion_poses": 0}
    rho = fp.radius
    scratch = space.allocState()

    def posed_motion(s1: Any, s2: Any) -> FloatArray:
        n = max(1, math.ceil(space.distance(s1, s2) * (1.0 + rho / radius) / step))
        out = np.empty((n, 3))
        for i in range(1, n + 1):
            space.interpolate(s1, s2, i / n, scratch)
            out[i - 1] = scratch.getX(), scratch.getY(), scratch.getYaw()
        return out

    def valid(state: Any) -> bool:
        counts["states"] += 1
        return bool(checker.polygons_valid(fp.posed(state.getX(), state.getY(), state.getYaw()))[0])

    validator_base: Any = ob.MotionValidator

    class CarMotions(validator_base):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__(si)

        def checkMotion(self, s1: Any, s2: Any) -> bool:  # noqa: N802 - OMPL's name
            p = posed_motion(s1, s2)
            counts["motions"] += 1
            counts["motion_poses"] += len(p)
            return bool(checker.polygons_valid(fp.posed(p[:, 0], p[:, 1], p[:, 2])).all())

    ss.setStateValidityChecker(valid)
    ss.setStartAndGoalStates(*se2_ends(space, ends))
    found, info = solve_bit_star(ob, og, ss, si, CarMotions(), budget)
    if not found:
        info.update(counts)
        ss.clear()
        return answer(PlannerStatus.BUDGET_EXHAUSTED, f"OMPL BIT* found no path in {budget:g} s", info=info)
    sol = ss.getSolutionPath()
    states = [sol.getState(i) for i in range(sol.getStateCount())]
    poses = np.array([[s.getX(), s.getY(), s.getYaw()] for s in states])
    dense = np.vstack([poses[:1]] + [posed_motion(p, q) for p, q in zip(states, states[1:])])
    length = float(sum(space.distance(p, q) for p, q in zip(states, states[1:])))
    info.update(counts)
    ss.clear()
    return answer(PlannerStatus.FOUND, f"OMPL BIT* ran {budget:g} s ({settings['space']}); its motions checked at "
                                       f"states {step:g} m of footprint motion apart, not certified",
                  poses, dense, length, info)
