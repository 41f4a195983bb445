"""Planning methods, looked up by name in :data:`METHODS`: the one place a method is chosen from.

* ``certified`` (the default, :mod:`.certified`): a front-end's path (the
  exact shortest path keeping the clearance, or any planner's), a C2 spline
  fitted along it, and a certificate on the continuous curve.
* ``paper`` (:mod:`.paper`): the paper's method, RRT*, dilution (eq. 4), a
  spline through shifted knots (eq. 5) and VCT-PSO over Cr (eq. 8), then the
  same certificate.

Each entry is a :class:`~.base.MethodInfo`: its settings class, its runner
(imported when it first runs) and the kernels a plan of it compiles.
"""

from __future__ import annotations

from ..errors import SettingsError
from ..request import grouped, setting, setting_groups
from .base import MethodInfo, MethodInput, MethodOutput
from .certified.settings import CertifiedSettings
from .paper.settings import PaperSettings

_GEOMETRY_KERNELS = (
    "geometry/box.py", "geometry/disc.py", "geometry/edge.py", "geometry/index.py", "geometry/queries.py",
)

#: every planning method, by name
METHODS: dict[str, MethodInfo] = {info.name: info for info in (
    MethodInfo("certified", CertifiedSettings, "certified.method:run",
               "a C2 spline fitted along a front-end's path (by default the exact shortest one), certified "
               "collision-free on the continuous curve",
               kernels=(*_GEOMETRY_KERNELS, "methods/certified/objectives.py", "planners/exact/candidate_kernels.py",
                        "planners/exact/lattice_bound.py", "planners/exact/lattice_dijkstra.py",
                        "planners/exact/free_cells.py")),
    MethodInfo("paper", PaperSettings, "paper.method:run",
               "the paper's: RRT*, dilution (eq. 4), a cubic spline through shifted knots, VCT-PSO over Cr (eq. 8), "
               "then the same certificate",
               kernels=(*_GEOMETRY_KERNELS, "curves/cubic.py", "planners/sampling/rrt_star.py")),
)}

#: the method :func:`splinepath.plan` runs unless told otherwise
DEFAULT_METHOD = "certified"


def method_info(name: object) -> MethodInfo:
    """The registry's record of method ``name``; a SettingsError naming the known ones otherwise."""
    if isinstance(name, str) and name in METHODS:
        return METHODS[name]
    raise SettingsError(f"unknown method {name!r}; choose one of {', '.join(METHODS)}")


__all__ = [
    "DEFAULT_METHOD", "METHODS", "CertifiedSettings", "MethodInfo", "MethodInput", "MethodOutput",
    "PaperSettings", "grouped", "method_info", "setting", "setting_groups",
]
