"""From path to motion: a metric robot model, poses with headings, and the time-optimal velocity profile.

>>> import numpy as np
>>> from splinepath import PathSpline
>>> from splinepath.motion import RobotModel, trajectory_of
>>> traj = trajectory_of(PathSpline(np.array([[0.0, 0.0], [1.0, 0.0]])), RobotModel(v_max=0.5, a_max=1.0))
>>> round(traj.duration, 6)  # 0.25 s up to 0.5 m/s, 1.5 s cruising, 0.25 s down
2.5
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

if TYPE_CHECKING:
    from .export import motion_dict, nav_path_dict, poses_list, trajectory_csv, trajectory_dict
    from .profile import (
        ProfileMethod,
        VelocityProfile,
        forward_backward,
        toppra_profile,
        velocity_profile,
    )
    from .caps import speed_cap
    from .robot import ROBOT_FIELDS, TURTLEBOT3_BURGER, RobotModel, robot_from_dict
    from .tables import durations_table
    from .trajectory import Trajectory, TrajectorySamples, trajectory_of

#: public name -> the submodule that defines it, imported on first access (PEP 562): a plan
#: that asks for no motion reads only :mod:`.request` and :mod:`.robot` of this package
_LAZY = {
    "motion_dict": "export",
    "nav_path_dict": "export",
    "poses_list": "export",
    "trajectory_csv": "export",
    "trajectory_dict": "export",
    "ProfileMethod": "profile",
    "VelocityProfile": "profile",
    "forward_backward": "profile",
    "speed_cap": "caps",
    "toppra_profile": "profile",
    "velocity_profile": "profile",
    "ROBOT_FIELDS": "robot",
    "TURTLEBOT3_BURGER": "robot",
    "RobotModel": "robot",
    "robot_from_dict": "robot",
    "durations_table": "tables",
    "Trajectory": "trajectory",
    "TrajectorySamples": "trajectory",
    "trajectory_of": "trajectory",
}


__getattr__, __dir__ = lazy_names(__name__, globals(), _LAZY)


__all__ = [
    "ROBOT_FIELDS",
    "TURTLEBOT3_BURGER",
    "ProfileMethod",
    "RobotModel",
    "Trajectory",
    "TrajectorySamples",
    "VelocityProfile",
    "durations_table",
    "forward_backward",
    "motion_dict",
    "nav_path_dict",
    "poses_list",
    "robot_from_dict",
    "speed_cap",
    "toppra_profile",
    "trajectory_csv",
    "trajectory_dict",
    "trajectory_of",
    "velocity_profile",
]
