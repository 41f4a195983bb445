"""splinepath: smooth, short, collision-free paths for mobile robots.

The paper's method (RRT*, dilution, cubic spline, VCT-PSO) with a continuous
collision certificate. Start with :func:`plan`.

Importing the package is cheap: the public names below are loaded on first
use (PEP 562), so ``import splinepath`` does not import numba, scipy or
shapely; the errors are imported at once.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._lazy import lazy_names

from .errors import (
    GoalInCollision,
    InputTypeError,
    NoPathExists,
    NoPathFound,
    PrecisionError,
    ScenarioError,
    SettingsError,
    SplinepathError,
    StartInCollision,
)

if TYPE_CHECKING:
    from .certificate import Certificate, CertificateStatus, certify
    from .collision import CollisionChecker, PreparedWorld, prepare
    from .io import load_scenario, result_to_dict, write_result
    from .optimum import OptimalPath, shortest_path
    from .pipeline import METHODS, CertifiedSettings, PaperSettings, PlanResult, plan
    from .results import OptimizeResult, PlanStatus, RRTStarResult
    from .scenario import Scenario, bundled, bundled_names
    from .shapes import Circle, Polygon, Rectangle
    from .spline import PathSpline

__version__ = "0.1.0"

#: public name -> the submodule that defines it (imported on first access)
_LAZY = {
    "Certificate": "certificate",
    "CertificateStatus": "certificate",
    "certify": "certificate",
    "CollisionChecker": "collision",
    "PreparedWorld": "collision",
    "prepare": "collision",
    "Circle": "shapes",
    "Polygon": "shapes",
    "load_scenario": "io",
    "result_to_dict": "io",
    "write_result": "io",
    "OptimalPath": "optimum",
    "shortest_path": "optimum",
    "METHODS": "pipeline",
    "CertifiedSettings": "pipeline",
    "PaperSettings": "pipeline",
    "PlanResult": "pipeline",
    "plan": "pipeline",
    "OptimizeResult": "results",
    "PlanStatus": "results",
    "RRTStarResult": "results",
    "Rectangle": "shapes",
    "Scenario": "scenario",
    "bundled": "scenario",
    "bundled_names": "scenario",
    "PathSpline": "spline",
}


__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)


__all__ = [
    "METHODS",
    "Certificate",
    "Circle",
    "CertifiedSettings",
    "CertificateStatus",
    "CollisionChecker",
    "GoalInCollision",
    "InputTypeError",
    "NoPathExists",
    "NoPathFound",
    "OptimalPath",
    "OptimizeResult",
    "PaperSettings",
    "PathSpline",
    "PlanResult",
    "PlanStatus",
    "Polygon",
    "PreparedWorld",
    "PrecisionError",
    "RRTStarResult",
    "Rectangle",
    "Scenario",
    "ScenarioError",
    "SettingsError",
    "SplinepathError",
    "StartInCollision",
    "bundled",
    "bundled_names",
    "certify",
    "load_scenario",
    "plan",
    "prepare",
    "result_to_dict",
    "shortest_path",
    "write_result",
]
