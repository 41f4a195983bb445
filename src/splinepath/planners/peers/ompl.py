"""OMPL's PRM*, Informed RRT* and BIT* behind the planners' one interface (the ``compare`` extra).

OMPL (``pip install ompl``, its Python bindings) asks our checker whether a
state is valid (one Python call a state). How it checks a motion is the
``motions`` setting:

* ``"exact"`` (default): a ``MotionValidator`` that asks our checker's exact
  segment test, ``checker.segments_valid`` (one Python call a motion), the
  same test every planner of this package uses for its edges;
* ``"discrete"``: OMPL's own check, at states ``resolution`` apart (a
  fraction of the space's extent, OMPL's default 0.01): a motion can clip an
  obstacle's corner or step over a thin wall between two of them.

Either way every returned path is checked again, exactly, by
``checker.segments_valid``: FOUND only when it passes, DIVERGED (with the
reason) otherwise. ``budget`` is a time cap in seconds (anytime planners run
until it; default 1 s). OMPL's random seed is process-wide and can be set
only before its first random number: the first call here sets it from
``rng``; later calls continue its stream.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
from ...errors import SettingsError
from ..base import PlannerResult, PlannerStatus, as_point, endpoint_failure, finish, found_or_diverged

_SEEDED = False


MOTIONS = ("exact", "discrete")


def _exact_motions(ob: Any, si: Any, checker: CollisionChecker) -> Any:
    """A ``MotionValidator`` of ``si`` that asks ``checker.segments_valid`` (exact)."""

    class ExactMotions(ob.MotionValidator):  # type: ignore[misc]
        def __init__(self) -> None:
            super().__init__(si)
            self.a = np.zeros((1, 2))
            self.b = np.zeros((1, 2))

        def checkMotion(self, s1: Any, s2: Any) -> bool:  # noqa: N802 - OMPL's name
            self.a[0, 0], self.a[0, 1] = s1[0], s1[1]
            self.b[0, 0], self.b[0, 1] = s2[0], s2[1]
            return bool(checker.segments_valid(self.a, self.b)[0])

    return ExactMotions()


def import_ompl(name: str) -> tuple[Any, Any, Any]:
    """OMPL's ``base``, ``geometric`` and ``util`` modules; without OMPL a one-line error naming the extra."""
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError:
        raise SettingsError(f"planner {name} needs OMPL: pip install 'splinepath[compare]' (or ompl)") from None
    ou.setLogLevel(ou.LOG_NONE)
    return ob, og, ou


def domain_bounds(ob: Any, domain: tuple[float, float, float, float]) -> Any:
    """OMPL's ``RealVectorBounds`` of the plane's ``(xmin, ymin, xmax, ymax)``."""
    xmin, ymin, xmax, ymax = domain
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, xmin)
    bounds.setLow(1, ymin)
    bounds.setHigh(0, xmax)
    bounds.setHigh(1, ymax)
    return bounds


def se2_ends(space: Any, ends: Any) -> tuple[Any, Any]:
    """Start and goal states ``(x, y, yaw)`` (``ends``, shape (2, 3)) of an SE(2)-like space (SE2,
    Reeds–Shepp, Dubins), their yaws brought into the space's range."""
    states = space.allocState(), space.allocState()
    for st, row in zip(states, ends):
        st.setXY(float(row[0]), float(row[1]))
        st.setYaw(float(row[2]))
        space.enforceBounds(st)  # SO(2)'s own range, [-pi, pi)
    return states


def solve_bit_star(ob: Any, og: Any, ss: Any, si: Any, validator: Any, budget: float) -> tuple[bool, dict[str, Any]]:
    """BIT* on ``ss`` (start and goal set) minimizing path length, motions checked by ``validator``,
    for ``budget`` seconds: (an exact solution found, the planner's record)."""
    si.setMotionValidator(validator)
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = og.BITstar(si)
    ss.setPlanner(planner)
    ss.solve(float(budget))
    info: dict[str, Any] = {"solve_s": float(ss.getLastPlanComputationTime()),
                            "iterations": int(planner.numIterations()), "batches": int(planner.numBatches())}
    return bool(ss.haveExactSolutionPath()), info


def seed_ompl(ou: Any, rng: Any) -> int | None:
    """Seed OMPL's process-wide generator from ``rng`` the first time (the seed returned); None
    once it is seeded (its stream continues)."""
    global _SEEDED
    if _SEEDED:
        return None
    seed = int(np.random.default_rng(rng).integers(1, 2**31 - 1))
    ou.RNG.setSeed(seed)
    _SEEDED = True
    return seed


def _ompl_plan(
    name: str, make: str, checker: CollisionChecker, start: Any, goal: Any, rng: Any, budget: float | None,
    resolution: float | None, motions: str,
) -> PlannerResult:
    ob, og, ou = import_ompl(name)
    t0 = time.perf_counter()
    s, g = as_point(start, "start"), as_point(goal, "goal")
    cap = 1.0 if budget is None else float(budget)
    settings = {"time_cap_s": cap, "motions": motions, "resolution": resolution}
    if motions not in MOTIONS:
        raise SettingsError(f"motions of {name} must be one of {', '.join(MOTIONS)}, got {motions!r}")
    if motions == "exact" and resolution is not None:
        raise SettingsError(f"{name}: resolution is OMPL's discrete motion check's; it needs motions='discrete'")
    bad = endpoint_failure(name, checker, s, g, t0, settings)
    if bad is not None:
        return bad
    if not cap > 0:
        raise SettingsError(f"budget of {name} is a time cap > 0 s, got {budget!r}")
    seed_ompl(ou, rng)
    space = ob.RealVectorStateSpace(2)
    space.setBounds(domain_bounds(ob, checker.domain))
    ss = og.SimpleSetup(space)
    probe = np.zeros((1, 2))

    def valid(state: Any) -> bool:
        probe[0, 0] = state[0]
        probe[0, 1] = state[1]
        return bool(checker.points_valid(probe)[0])

    ss.setStateValidityChecker(valid)
    a = space.allocState()
    a[0], a[1] = float(s[0]), float(s[1])
    b = space.allocState()
    b[0], b[1] = float(g[0]), float(g[1])
    ss.setStartAndGoalStates(a, b)
    si = ss.getSpaceInformation()
    validator = None
    if motions == "exact":
        validator = _exact_motions(ob, si, checker)
        si.setMotionValidator(validator)
    elif resolution is not None:
        si.setStateValidityCheckingResolution(float(resolution))
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    ss.setPlanner(getattr(og, make)(si))
    ss.solve(cap)
    if not ss.haveExactSolutionPath():
        ss.clear()
        return finish(name, PlannerStatus.BUDGET_EXHAUSTED,
                      f"OMPL {make} found no path in {cap:g} s ({motions} motion checks)", None, 0, t0, settings)
    sol = ss.getSolutionPath()
    path = np.array([[sol.getState(i)[0], sol.getState(i)[1]] for i in range(sol.getStateCount())])
    ss.clear()
    path[0], path[-1] = s, g
    how = "exact motion checks" if validator is not None else "OMPL's discrete motion checks"
    return found_or_diverged(name, checker, path, 0, t0, settings, np.zeros(0),
                             f"OMPL {make} ran {cap:g} s with {how}")


def ompl_prm_star(checker: CollisionChecker, start: Any, goal: Any, *, rng: Any = None,
                  budget: float | None = None, resolution: float | None = None,
                  motions: str = "exact") -> PlannerResult:
    """OMPL's PRM* (``budget``: seconds)."""
    return _ompl_plan("ompl_prm_star", "PRMstar", checker, start, goal, rng, budget, resolution, motions)


def ompl_informed_rrt_star(checker: CollisionChecker, start: Any, goal: Any, *, rng: Any = None,
                           budget: float | None = None, resolution: float | None = None,
                           motions: str = "exact") -> PlannerResult:
    """OMPL's Informed RRT* (``budget``: seconds)."""
    return _ompl_plan("ompl_informed_rrt_star", "InformedRRTstar", checker, start, goal, rng, budget,
                      resolution, motions)


def ompl_bit_star(checker: CollisionChecker, start: Any, goal: Any, *, rng: Any = None,
                  budget: float | None = None, resolution: float | None = None,
                  motions: str = "exact") -> PlannerResult:
    """OMPL's BIT* (``budget``: seconds)."""
    return _ompl_plan("ompl_bit_star", "BITstar", checker, start, goal, rng, budget, resolution, motions)
