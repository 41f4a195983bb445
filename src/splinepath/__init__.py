"""splinepath: smooth, short, collision-free paths for mobile robots.

The paper's method (RRT*, dilution, cubic spline, VCT-PSO) with a continuous
collision certificate. Start with :func:`plan`.
"""

from .certificate import Certificate, CertificateStatus, certify
from .collision import CollisionChecker, PreparedWorld, prepare
from .errors import GoalInCollision, NoPathFound, ScenarioError, SplinepathError, StartInCollision
from .io import load_scenario, result_to_dict, write_result
from .optimum import OptimalPath, shortest_path
from .pipeline import METHODS, CertifiedSettings, PaperSettings, PlanResult, plan
from .results import OptimizeResult, PlanStatus, RRTStarResult
from .scenario import Scenario, bundled, bundled_names
from .shapes import Circle, Polygon, Rectangle
from .spline import PathSpline

__version__ = "0.1.0"

__all__ = [
    "METHODS",
    "Certificate",
    "Circle",
    "CertifiedSettings",
    "CertificateStatus",
    "CollisionChecker",
    "GoalInCollision",
    "NoPathFound",
    "OptimalPath",
    "OptimizeResult",
    "PaperSettings",
    "PathSpline",
    "PlanResult",
    "PlanStatus",
    "Polygon",
    "PreparedWorld",
    "RRTStarResult",
    "Rectangle",
    "Scenario",
    "ScenarioError",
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
