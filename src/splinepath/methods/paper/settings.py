"""The paper's method's settings: the paper's values (Table 1, sec. 3), by group."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from ...errors import SettingsError
from ...world.validation import require_settings
from ...request import setting

#: eq. (6) weight, the paper's value
DELTA_DOMAIN = 1e15
#: eq. (7) weight, the paper's value
DELTA_OBSTACLE = 1e10


@dataclass(frozen=True)
class PaperSettings:
    """Tuning of the paper's method; defaults are the paper's values (Table 1, sec. 3).

    Attributes
    ----------
    rrt_iterations : int  (front_end)
        RRT* samples (scaled defaults of :func:`~splinepath.planners.sampling.rrt_star` otherwise).
    rrt_time_limit : float or None, seconds  (front_end)
    dilution_order : int  (dilution)
        n of eq. (4).
    corner_delta : float or None, metres  (dilution)
        Delta of eq. (4); default 0.05 x the domain's width (0.05 m on the paper's square).
    n_samples : int  (spline)
        J of eq. (5).
    shift_fraction : float  (spline)
        Shifts lie in +-fraction x the domain's width (x) and height (y): 0.1
        gives the paper's [-0.1, 0.1] on its 1 m square.
    n_particles, n_iter, w, c1, c2, rc :  (optimizer)
        VCT-PSO, Table 1.
    delta_domain, delta_obstacle : float  (objective)
        Weights of eqs. (6) and (7).
    """

    #: the smallest budgets that still run every stage: what a worker warms its kernels with
    QUICK: ClassVar[dict[str, Any]] = {"rrt_iterations": 300, "n_iter": 3, "n_particles": 8}

    rrt_iterations: int = setting(2000, "front_end", "iterations")
    rrt_time_limit: float | None = setting(None, "front_end", "s")
    dilution_order: int = setting(3, "dilution")
    corner_delta: float | None = setting(None, "dilution", "m")
    n_samples: int = setting(100, "spline")
    shift_fraction: float = setting(0.1, "spline", "x domain")
    n_particles: int = setting(50, "optimizer")
    n_iter: int = setting(100, "optimizer")
    w: float = setting(0.72, "optimizer")
    c1: float = setting(1.19, "optimizer")
    c2: float = setting(1.19, "optimizer")
    rc: int = setting(5, "optimizer")
    delta_domain: float = setting(DELTA_DOMAIN, "objective")
    delta_obstacle: float = setting(DELTA_OBSTACLE, "objective")

    def __post_init__(self) -> None:
        require_settings(self, positive=("rrt_iterations", "dilution_order", "n_particles"),
                         at_least_two=("n_samples",), non_negative=("n_iter", "rc", "shift_fraction",
                         "w", "c1", "c2", "delta_domain", "delta_obstacle"))
        if self.corner_delta is not None:
            require_settings(self, non_negative=("corner_delta",))

    #: the paper's objective knows no drive energy
    prices_energy: ClassVar[bool] = False

    def check_robot(self, robot: Any) -> None:
        """Refuse a robot this method cannot plan for (a SettingsError saying why)."""
        if getattr(robot, "footprint", None) is not None:
            raise SettingsError("a footprint is planned by the 'certified' method (a search over poses, the swept "
                                "area certified); the 'paper' method plans for a point or a disc")
        for name in ("start_yaw", "goal_yaw"):
            if getattr(robot, name) is not None:
                raise SettingsError(f"{name} is not honoured by the 'paper' method's fit; the certified method's is")
