"""Named exceptions: every failure a caller must handle has its own class.

All derive from :class:`SplinepathError`, so ``except SplinepathError`` catches
everything the library raises on purpose; the CLI turns them into one-line
messages.
"""

from __future__ import annotations


class SplinepathError(Exception):
    """Base class of every error splinepath raises on purpose."""


class ScenarioError(SplinepathError, ValueError):
    """The scenario is malformed: missing fields, bad numbers, bad shapes."""


class StartInCollision(ScenarioError):
    """The start lies outside the domain or within the clearance of an obstacle."""


class GoalInCollision(ScenarioError):
    """The goal lies outside the domain or within the clearance of an obstacle."""


class NoPathFound(SplinepathError):
    """The planner found no collision-free path within its budget."""


class MotionError(SplinepathError, ValueError):
    """The robot model or a motion request is invalid, or no motion can meet its limits."""


class TurnTooTight(MotionError):
    """The path turns tighter than the robot's ``min_turn_radius``."""
