"""RRT* (:func:`splinepath.planners.rrt_star`) behind the common planner interface."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from ...world.collision import CollisionChecker
from ...errors import NoPathFound
from ..base import PlannerResult, PlannerStatus, as_point, endpoint_failure, finish, positive_budget
from .rrt_star import Problem, rrt_star

NAME = "rrt_star"
DEFAULT_BUDGET = 2000


def rrt_star_planner(
    checker: CollisionChecker,
    start: Any,
    goal: Any,
    *,
    rng: np.random.Generator | int | None = None,
    budget: int | None = None,
    **settings: Any,
) -> PlannerResult:
    """Run :func:`~splinepath.planners.rrt_star` once with ``max_iter = budget`` (default 2000).

    ``settings`` are :func:`~splinepath.planners.rrt_star`'s keywords (``step``,
    ``goal_bias``, ``gamma``, ``radius_cap``, ``time_limit``). The tree keeps
    improving after its first solution until the budget is spent.
    ``BUDGET_EXHAUSTED`` when no node reached the goal.
    """
    t0 = time.perf_counter()
    n_iter = positive_budget(budget, DEFAULT_BUDGET, "RRT* iterations")
    a = as_point(start, "start")
    b = as_point(goal, "goal")
    used = {"budget": n_iter, **settings}
    bad = endpoint_failure(NAME, checker, a, b, t0, used)
    if bad is not None:
        return bad
    problem = Problem((float(a[0]), float(a[1])), (float(b[0]), float(b[1])), checker.domain)
    try:
        res = rrt_star(problem, checker, max_iter=n_iter, rng=rng, **settings)
    except NoPathFound as exc:
        return finish(NAME, PlannerStatus.BUDGET_EXHAUSTED, str(exc), None, n_iter, t0, used)
    return finish(
        NAME, PlannerStatus.FOUND,
        f"RRT* ({res.status.value}) first reached the goal at iteration {res.first_solution_iter}, "
        f"best after {res.n_iter} iterations ({res.n_nodes} nodes)",
        res.path, res.n_iter, t0, used, res.cost_history,
    )
