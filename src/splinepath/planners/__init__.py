"""Planners that find a collision-free polyline; each sees only a checker."""

from .rrt_star import Problem, rrt_star

__all__ = ["Problem", "rrt_star"]
