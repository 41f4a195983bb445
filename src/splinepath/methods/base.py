"""What every planning method is: a settings class, a runner of its stages, and the records between them.

A method is looked up by name in :data:`splinepath.methods.METHODS`, whose
entries are :class:`MethodInfo` records (its settings class, where its
runner lives, the kernels a plan of it compiles). The runner takes a
:class:`MethodInput` and returns a :class:`MethodOutput`; each stage in it
returns its result and its time, and :func:`splinepath.plan` assembles the
:class:`~splinepath.results.PlanResult` from that record.

Settings are frozen dataclasses whose fields are declared with
:func:`~splinepath.request.setting`: each names its group (``front_end``,
``fit``, ...), and that is how the request (:mod:`splinepath.request`), the
command line and the JSON group them.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

from ..errors import SettingsError
from ..request import setting_groups

if TYPE_CHECKING:
    import numpy as np

    from ..curves.spline import PathSpline
    from ..curves.stretches import Stretches
    from ..motion.robot import RobotModel
    from ..planners.sampling.rrt_star import RRTStarResult
    from ..results import CostmapCost, FootprintMotion, FrontEnd, OptimizeResult, PreferredClearance
    from ..verify.certificate import Certificate
    from ..verify.curvature import CurvatureCertificate
    from ..world.collision import CollisionChecker
    from ..world.scenario import Scenario
    from numpy.typing import NDArray

_T = TypeVar("_T")


@dataclass(frozen=True)
class MethodInput:
    """What a method's runner is given: the world through its checker, the robot, the method's
    settings, and the one random generator of the plan.

    Attributes
    ----------
    scenario : Scenario
        Its start, goal and domain (the obstacles are the checker's).
    checker : CollisionChecker
        The world at the robot's clearance: the only door to it.
    robot : RobotModel
        The request's robot (turn radius, end headings, limits, drive).
    settings : object
        The method's settings (its class is the method's record's).
    rng : numpy.random.Generator
    """

    scenario: Scenario
    checker: CollisionChecker
    robot: RobotModel
    settings: Any
    rng: np.random.Generator


@dataclass(frozen=True)
class MethodOutput:
    """What a method's stages made, for :func:`splinepath.plan` to assemble.

    Attributes
    ----------
    front_end : FrontEnd
        The path found first (the exact shortest path, p_RRT*, another planner's).
    rrt : RRTStarResult or None
        RRT*'s record, when RRT* found the front-end's path.
    seed_path : ndarray, shape (U, 2)
        The polyline the knots were seeded from: the paper's diluted path (eq. 4), or the
        certified front-end's seed a margin off the corners.
    knots : ndarray, shape (U, 2)
    spline : PathSpline or Stretches
        The curve; a motion of several drives (a footprint robot that turns in place mid-path).
    certificate : Certificate
    optimization : OptimizeResult
    curvature : CurvatureCertificate or None
        When a turn radius was asked for.
    cr : float or None
        The paper's objective (8) of the result; None for methods that do not minimize it.
    timings : mapping of str to float, seconds
        Each stage's own time.
    preference : PreferredClearance or None
        What a preferred clearance asked for and got (the certified method's, when asked).
    cost : CostmapCost or None
        What a costmap's soft cost asked for and got (the certified method's, when asked).
    footprint : FootprintMotion or None
        A polygon robot's motion and its swept-area certificate (the certified method's).
    """

    front_end: FrontEnd
    rrt: RRTStarResult | None
    seed_path: NDArray[np.float64]
    knots: NDArray[np.float64]
    spline: PathSpline | Stretches
    certificate: Certificate
    optimization: OptimizeResult
    curvature: CurvatureCertificate | None
    cr: float | None
    timings: Mapping[str, float]
    preference: PreferredClearance | None = None
    cost: CostmapCost | None = None
    footprint: FootprintMotion | None = None


#: a method's runner: its stages, from the input to the record
Runner = Callable[[MethodInput], MethodOutput]


@dataclass(frozen=True)
class MethodInfo:
    """A registered method, as data.

    Attributes
    ----------
    name : str
    settings : type
        Its settings dataclass (fields declared with :func:`setting`).
    target : str
        ``"module:function"`` of its runner, the module relative to :mod:`splinepath.methods`
        (imported when it first runs).
    summary : str
    kernels : tuple of str
        The package's kernel modules (paths under ``src/splinepath``) a plan of it compiles on
        first use: the command line says it is compiling when their cache is cold.
    """

    name: str
    settings: type
    target: str
    summary: str
    kernels: tuple[str, ...] = ()

    @property
    def quick(self) -> dict[str, Any]:
        """Its settings' smallest budgets that still run every stage (``QUICK``): for warming kernels."""
        return dict(getattr(self.settings, "QUICK", {}))

    def load(self) -> Runner:
        """The runner (its module imported now)."""
        module, _, function = self.target.partition(":")
        runner: Runner = getattr(importlib.import_module(f".{module}", __package__), function)
        return runner

    def make_settings(self, values: Mapping[str, Any]) -> Any:
        """Its settings with ``values`` (canonical names) applied; an unknown name is a SettingsError."""
        names = set(setting_groups(self.settings))
        unknown = sorted(set(values) - names)
        if unknown:
            raise SettingsError(f"unknown setting(s) {', '.join(unknown)} for method {self.name!r}; "
                                f"known: {', '.join(sorted(names))}")
        return self.settings(**values)


def timed(fn: Callable[..., _T], *args: Any, **kwargs: Any) -> tuple[_T, float]:
    """``fn(*args, **kwargs)`` and the seconds it took: how a stage reports its time."""
    t0 = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - t0
