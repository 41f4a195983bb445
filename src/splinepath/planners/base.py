"""The one interface every comparison planner has: a checker, start, goal, rng and budget in; a
:class:`PlannerResult` out.

Every planner is a function ::

    fn(checker, start, goal, *, rng=None, budget=None, **settings) -> PlannerResult

``budget`` is the planner's own iteration or sample budget (each documents
its default), ``rng`` is None, an int or a Generator (normalized once with
``np.random.default_rng``). A result is ``FOUND`` only when its polyline
starts exactly at ``start``, ends exactly at ``goal`` and every segment is
valid per ``checker.segments_valid`` (exact, with the clearance); every other
outcome is a status with a sentence saying why. A found polyline is valid
segment by segment; only the certified fit (:func:`splinepath.plan`) proves a
smooth curve collision-free.
"""

from __future__ import annotations

import enum
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..curves.arcs import ArcPath
from ..curves.arcs import polyline_length
from ..verify.certificate import Certificate, CubicCurve
from ..world.collision import CollisionChecker
from ..errors import ScenarioError
from .._types import FloatArray


__all__ = [
    "Planner",
    "PlannerResult",
    "PlannerStatus",
    "as_point",
    "check_count",
    "endpoint_failure",
    "finish",
    "found_or_diverged",
    "is_count",
    "polyline_length",
    "polyline_valid",
    "positive_budget",
    "resample_polyline",
    "straight_or_endpoint_failure",
]


class PlannerStatus(str, enum.Enum):
    """The one outcome vocabulary of every planner and front-end (as OMPL's ``PlannerStatus``).

    Each value is a fact about the run, never a guess: ``NO_PATH`` is a proof,
    and a planner that cannot prove it says what it could not do instead.
    """

    #: a path from start to goal whose every segment is valid per the checker
    FOUND = "found"
    #: proven that no path exists (e.g. the goal's free component is sealed); only a planner
    #: whose record says ``proves_no_path`` can say it: the sampling planners and optimizers never do
    NO_PATH = "no_path"
    #: a resolution-complete planner's grid, at its resolution, joins no path (a finer one may)
    NO_PATH_AT_RESOLUTION = "no_path_at_resolution"
    #: the budget (iterations, samples, expansions or time) ran out before a path was found
    BUDGET_EXHAUSTED = "budget_exhausted"
    #: a potential field's descent stopped away from the goal
    LOCAL_MINIMUM = "local_minimum"
    INVALID_START = "invalid_start"
    INVALID_GOAL = "invalid_goal"
    #: an optimizer ended with a trajectory that is not valid per the checker
    DIVERGED = "diverged"


@dataclass(frozen=True)
class PlannerResult:
    """What one planner run returned.

    Attributes
    ----------
    planner : str
        Registry name of the planner.
    status : PlannerStatus
    reason : str
        One sentence: why this status.
    path : ndarray, shape (K, 2), metres
        Start to goal exactly when ``FOUND`` (every segment valid per the
        checker). Otherwise, for inspection only: the last iterate of an
        optimizer that ``DIVERGED``, a potential field's descent up to where
        it stopped (``LOCAL_MINIMUM``, ``BUDGET_EXHAUSTED``); empty ``(0, 2)``
        for the sampling planners and invalid ends.
    length : float, metres
        Length of ``path`` (``inf`` when it is empty).
    iterations : int
        Iterations, samples or steps spent (the unit of the planner's budget).
    time_s : float, seconds
        Wall time of the run.
    settings : dict
        Every setting the run used, budget included.
    cost_history : ndarray, shape (iterations,)
        Optimizers: the objective after each iteration; empty for others.
    curve : CubicCurve or None
        A planner whose answer is a continuous curve (Drake's GCS: cubic
        pieces), that curve; ``path`` is then dense points on it. None for the others.
    certificate : Certificate or None
        ``certify(curve, checker)`` when there is a curve: a curve planner is
        ``FOUND`` only when it is CERTIFIED.
    info : dict
        What the planner reports beside its path (e.g. GCS: its regions, their
        coverage, the solver that ran), as JSON scalars.
    arcs : ArcPath or None
        An exact planner's path as tangent segments and arcs (``path`` is then
        a polyline circumscribed about it); None for the others.
    record : object or None
        The planner's own full result, where it keeps one (RRT*: its
        :class:`~splinepath.planners.sampling.rrt_star.RRTStarResult`).
    """

    planner: str
    status: PlannerStatus
    reason: str
    path: FloatArray
    length: float
    iterations: int
    time_s: float
    settings: dict[str, Any] = field(default_factory=dict)
    cost_history: FloatArray = field(default_factory=lambda: np.zeros(0), repr=False)
    curve: CubicCurve | None = field(default=None, repr=False, compare=False)
    certificate: Certificate | None = field(default=None, repr=False, compare=False)
    info: dict[str, Any] = field(default_factory=dict)
    arcs: ArcPath | None = field(default=None, repr=False, compare=False)
    record: Any = field(default=None, repr=False, compare=False)

    @property
    def found(self) -> bool:
        """True only for a polyline whose every segment the checker accepted."""
        return self.status is PlannerStatus.FOUND


#: every registered planner: ``fn(checker, start, goal, *, rng=None, budget=None, **settings)``
#: returning a :class:`PlannerResult` (its settings are its own keyword-only parameters)
Planner = Callable[..., PlannerResult]


def as_point(p: Any, label: str) -> FloatArray:
    """``p`` as a finite float array of shape (2,), or a :class:`ScenarioError` naming ``label``."""
    try:
        a = np.asarray(p, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ScenarioError(f"{label} must be a point (x, y), got {p!r}") from None
    if a.shape != (2,) or not np.isfinite(a).all():
        raise ScenarioError(f"{label} must be a finite point (x, y), got {p!r}")
    return a


def is_count(value: Any) -> bool:
    """Is ``value`` a whole number >= 1 (an int or a numpy integer, not a bool)?"""
    return not isinstance(value, bool) and isinstance(value, (int, np.integer)) and bool(value >= 1)


def check_count(value: Any, label: str) -> None:
    """A ``ValueError`` naming the setting ``label`` unless ``value`` is a whole number >= 1."""
    if not is_count(value):
        raise ValueError(f"{label} must be an integer >= 1, got {value!r}")


def begin_run(
    budget: int | None, default: int | float | None, what: str, start: Any, goal: Any
) -> tuple[float, int, FloatArray, FloatArray]:
    """How every planner's run begins: its clock (``time.perf_counter()``), its budget as an int >= 1
    (:func:`positive_budget`), and the ends as points (:func:`as_point`)."""
    t0 = time.perf_counter()
    return t0, positive_budget(budget, default, what), as_point(start, "start"), as_point(goal, "goal")


def positive_budget(budget: int | None, default: int | float | None, what: str) -> int:
    """The budget as an int >= 1 (``default`` when None: the planner's
    ``PLANNERS[name].default_budget``, a whole count), or a sentence saying what is wrong."""
    if budget is None:
        if not isinstance(default, int):
            raise TypeError(f"the default budget ({what}) must be a whole count, got {default!r}")
        return default
    if not is_count(budget):
        raise ScenarioError(f"budget ({what}) must be an integer >= 1, got {budget!r}")
    return int(budget)


def polyline_valid(checker: CollisionChecker, path: FloatArray) -> bool:
    """Is every segment of ``path`` (K, 2) valid per the checker (every point, for one point)?"""
    if path.shape[0] == 0:
        return False
    if path.shape[0] == 1:
        return bool(checker.points_valid(path)[0])
    return bool(checker.segments_valid(path[:-1], path[1:]).all())


def finish(
    planner: str,
    status: PlannerStatus,
    reason: str,
    path: FloatArray | None,
    iterations: int,
    t0: float,
    settings: Mapping[str, Any],
    cost_history: FloatArray | None = None,
) -> PlannerResult:
    """The result of a run that started at ``time.perf_counter() == t0``."""
    p = np.zeros((0, 2)) if path is None else np.ascontiguousarray(path, dtype=np.float64).reshape(-1, 2)
    return PlannerResult(
        planner=planner,
        status=status,
        reason=reason,
        path=p,
        length=polyline_length(p),
        iterations=int(iterations),
        time_s=time.perf_counter() - t0,
        settings=dict(settings),
        cost_history=np.zeros(0) if cost_history is None else np.asarray(cost_history, dtype=np.float64),
    )


def endpoint_failure(
    planner: str,
    checker: CollisionChecker,
    start: FloatArray,
    goal: FloatArray,
    t0: float,
    settings: Mapping[str, Any],
) -> PlannerResult | None:
    """``INVALID_START`` / ``INVALID_GOAL`` when an end is not valid for the checker, else None."""
    ok = checker.points_valid(np.vstack([start, goal]))
    if not ok[0]:
        return finish(
            planner, PlannerStatus.INVALID_START,
            f"the start {start.tolist()} is not valid (outside the domain or within the clearance "
            f"{checker.clearance} of an obstacle)", None, 0, t0, settings,
        )
    if not ok[1]:
        return finish(
            planner, PlannerStatus.INVALID_GOAL,
            f"the goal {goal.tolist()} is not valid (outside the domain or within the clearance "
            f"{checker.clearance} of an obstacle)", None, 0, t0, settings,
        )
    return None


def straight_or_endpoint_failure(
    planner: str,
    checker: CollisionChecker,
    start: FloatArray,
    goal: FloatArray,
    t0: float,
    settings: Mapping[str, Any],
) -> PlannerResult | None:
    """The answer before any search: :func:`endpoint_failure`'s, else ``FOUND`` along the straight
    segment from ``start`` to ``goal`` when it is valid; None when the planner must search."""
    bad = endpoint_failure(planner, checker, start, goal, t0, settings)
    if bad is not None:
        return bad
    if checker.segments_valid(start[None], goal[None])[0]:
        return finish(planner, PlannerStatus.FOUND, "the straight segment from start to goal is valid",
                      np.vstack([start, goal]), 0, t0, settings)
    return None


def found_or_diverged(
    planner: str,
    checker: CollisionChecker,
    path: FloatArray,
    iterations: int,
    t0: float,
    settings: Mapping[str, Any],
    cost_history: FloatArray,
    what: str,
) -> PlannerResult:
    """An optimizer's end: ``FOUND`` if every segment of ``path`` is valid, else ``DIVERGED``."""
    valid = checker.segments_valid(path[:-1], path[1:])
    if valid.all():
        return finish(planner, PlannerStatus.FOUND, f"{what}; every segment is valid per the checker",
                      path, iterations, t0, settings, cost_history)
    bad = int((~valid).sum())
    return finish(
        planner, PlannerStatus.DIVERGED,
        f"{what}, but {bad} of its {valid.size} segments are not valid per the checker",
        path, iterations, t0, settings, cost_history,
    )


def resample_polyline(path: FloatArray, n: int) -> FloatArray:
    """``n`` points evenly spaced by arc length along ``path`` (K, 2), ends kept exactly."""
    seg = np.hypot(*np.diff(path, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] == 0.0:
        return np.repeat(path[:1], n, axis=0)
    t = np.linspace(0.0, s[-1], n)
    out = np.column_stack([np.interp(t, s, path[:, 0]), np.interp(t, s, path[:, 1])])
    out[0], out[-1] = path[0], path[-1]
    return out
