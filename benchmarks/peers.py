"""Adapters that run the comparison planners on a splinepath scenario.

Each adapter takes a :class:`splinepath.Scenario` and returns plain data
(times in seconds, polylines as arrays); none of them is imported by the
library. A peer that is not installed is reported by :func:`available`, so
the harness can say which it skipped.

* ``ompl`` (``pip install ompl``): OMPL's ``geometric::RRTstar`` with its
  default settings (k-nearest rewiring, range 0.2 x the space's extent,
  motions checked every 1 % of the extent) and a plain-Python validity
  checker. One run per seed records every improvement (a termination
  condition reads ``RRTstar.bestCost()`` before each iteration), so one run
  gives the whole time-to-length curve; it stops at a target length or a
  time cap.
* ``pathplanning`` (``pip install pathplanning``): its C-core RRT* on a
  ``Grid2DSamplingSpace`` with the scenario's rectangles (exact, analytic
  motion checks), run at increasing iteration budgets.

Both return polylines; :func:`exact_check` tells whether every edge is free
by splinepath's exact segment test.
"""

from __future__ import annotations

import importlib.util
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from splinepath import CollisionChecker, Scenario

PEERS = ("ompl", "pathplanning")


def available(name: str) -> bool:
    """Is the peer's package importable?"""
    return importlib.util.find_spec(name) is not None


def version(name: str) -> str:
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as _version

    try:
        return _version(name)
    except PackageNotFoundError:
        return "?"


def polyline_length(path: np.ndarray) -> float:
    seg = np.diff(path, axis=0)
    return float(np.hypot(seg[:, 0], seg[:, 1]).sum())


def exact_check(scenario: Scenario, path: np.ndarray) -> bool:
    """Is every edge of ``path`` collision-free (exact segment test)?"""
    if path.shape[0] < 2:
        return False
    checker = CollisionChecker(scenario)
    ok = bool(checker.segments_valid(path[:-1], path[1:]).all())
    ends = np.allclose(path[0], scenario.start) and np.allclose(path[-1], scenario.goal)
    return ok and ends


def deepest_cut(scenario: Scenario, path: np.ndarray, *, per_edge: int = 2000) -> float:
    """Deepest point of ``path`` inside an obstacle, metres (dense sampling of every edge; 0 if none)."""
    if path.shape[0] < 2:
        return math.nan
    t = np.linspace(0.0, 1.0, per_edge)[None, :, None]
    dense = (path[:-1, None, :] + t * (path[1:, None, :] - path[:-1, None, :])).reshape(-1, 2)
    return float(CollisionChecker(scenario).obstacle_penetration_max(dense).max(initial=0.0))


@dataclass
class AnytimeRun:
    """One anytime run: the best length after each improvement."""

    seed: int
    times: list[float] = field(default_factory=list)
    lengths: list[float] = field(default_factory=list)
    wall: float = math.nan
    path: np.ndarray = field(default_factory=lambda: np.empty((0, 2)))
    certified: bool = False
    deepest: float = math.nan

    def time_to(self, length: float) -> float:
        """First time the best length was <= ``length`` (inf if never)."""
        for t, c in zip(self.times, self.lengths):
            if c <= length:
                return t
        return math.inf

    @property
    def final_length(self) -> float:
        return self.lengths[-1] if self.lengths else math.inf


# -- OMPL -----------------------------------------------------------------
_OMPL_SEEDED = False


def ompl_rrt_star(
    scenario: Scenario, *, seed: int, target_length: float, time_cap: float,
    resolution: float | None = None,
) -> AnytimeRun:
    """OMPL RRT* until its path is no longer than ``target_length`` or ``time_cap`` s pass.

    ``resolution`` is OMPL's state validity checking resolution, a fraction of
    the space's extent (its default, 0.01, when None): motions are checked at
    states that far apart, so an edge can clip an obstacle's corner between
    two of them, and a path can even come out shorter than the optimum.

    OMPL's random seed is process-wide and can be set only before its first
    random number: the first call sets it to ``seed``; later runs draw fresh
    seeds from it (reproducible for the same sequence of calls).
    """
    global _OMPL_SEEDED
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    if not _OMPL_SEEDED:
        ou.RNG.setSeed(int(seed) + 1)  # OMPL rejects seed 0
        _OMPL_SEEDED = True
    xmin, ymin, xmax, ymax = scenario.domain
    rects = [tuple(map(float, r)) for r in scenario.rects]

    def valid(state: Any) -> bool:
        x = state[0]
        y = state[1]
        if not (xmin <= x <= xmax and ymin <= y <= ymax):
            return False
        for x0, y0, x1, y1 in rects:
            if x0 <= x <= x1 and y0 <= y <= y1:
                return False
        return True

    run = AnytimeRun(seed=seed)
    t0 = time.perf_counter()
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, xmin)
    bounds.setLow(1, ymin)
    bounds.setHigh(0, xmax)
    bounds.setHigh(1, ymax)
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(valid)
    start = space.allocState()
    start[0], start[1] = scenario.start
    goal = space.allocState()
    goal[0], goal[1] = scenario.goal
    ss.setStartAndGoalStates(start, goal)
    si = ss.getSpaceInformation()
    if resolution is not None:
        si.setStateValidityCheckingResolution(float(resolution))
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = og.RRTstar(si)
    ss.setPlanner(planner)
    deadline = t0 + float(time_cap)
    target = float(target_length)

    def stop() -> bool:
        # Called by RRT* before every iteration: records each improvement.
        now = time.perf_counter()
        best = float(planner.bestCost().value())
        if not run.lengths or best < run.lengths[-1]:
            if math.isfinite(best):
                run.times.append(now - t0)
                run.lengths.append(best)
        return now >= deadline or best <= target

    ss.solve(ob.PlannerTerminationCondition(stop))
    run.wall = time.perf_counter() - t0
    if ss.haveExactSolutionPath():
        path = ss.getSolutionPath()
        run.path = np.array(
            [[path.getState(i)[0], path.getState(i)[1]] for i in range(path.getStateCount())]
        )
        run.certified = exact_check(scenario, run.path)
        run.deepest = deepest_cut(scenario, run.path)
        final = polyline_length(run.path)
        if not run.lengths or final < run.lengths[-1]:
            run.times.append(run.wall)
            run.lengths.append(final)
    ss.clear()
    return run


# -- pathplanning -----------------------------------------------------------
@dataclass
class BudgetRun:
    """One fixed-budget run."""

    seed: int
    budget: int
    wall: float
    length: float
    certified: bool
    path: np.ndarray
    deepest: float = math.nan


def pathplanning_rrt_star(scenario: Scenario, *, seed: int, iterations: int) -> BudgetRun:
    """pathplanning's native RRT* with ``iterations`` samples.

    Step 0.1 x the domain's diagonal (as splinepath's RRT*), goal bias 0.05,
    its own near-radius defaults.
    """
    from pathplanning.core.contracts import ContinuousProblem, GoalState
    from pathplanning.core.params import RrtParams
    from pathplanning.planners.sampling.rrt_star import plan_rrt_star
    from pathplanning.spaces.grid2d import Grid2DSamplingSpace

    xmin, ymin, xmax, ymax = scenario.domain
    t0 = time.perf_counter()
    space = Grid2DSamplingSpace(
        (xmin, xmax),
        (ymin, ymax),
        obs_rectangle=[(r[0], r[1], r[2] - r[0], r[3] - r[1]) for r in scenario.rects],
        delta=0.0,
    )
    problem = ContinuousProblem(
        space=space, start=np.array(scenario.start), goal=GoalState(np.array(scenario.goal))
    )
    params = RrtParams(
        max_iters=int(iterations), step_size=0.1 * scenario.diagonal, goal_sample_rate=0.05
    )
    result = plan_rrt_star(problem, params=params, rng=np.random.default_rng(seed))
    wall = time.perf_counter() - t0
    if not result.success or result.path is None:
        return BudgetRun(seed, iterations, wall, math.inf, False, np.empty((0, 2)))
    path = np.asarray(result.path, dtype=float)
    return BudgetRun(seed, iterations, wall, polyline_length(path), exact_check(scenario, path), path,
                     deepest_cut(scenario, path))
