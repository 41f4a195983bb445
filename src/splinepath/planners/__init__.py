"""Planners that find a collision-free polyline; each sees only a checker."""

from .grid_astar import grid_astar
from .grid_search import GridPlanResult, GridPlanStatus
from .rrt_star import Problem, rrt_star
from .theta_star import theta_star

__all__ = ["GridPlanResult", "GridPlanStatus", "Problem", "grid_astar", "rrt_star", "theta_star"]
