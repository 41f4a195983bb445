"""The sampling planners' random points: uniform over the domain, or with a share of them the goal.

Without numba (PRM* imports it and needs no compiled kernel).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from ..._types import FloatArray


__all__ = ["check_goal_bias", "goal_biased_samples", "uniform_samples"]


def uniform_samples(gen: np.random.Generator, bounds: Sequence[float], n: int) -> FloatArray:
    """``n`` points drawn uniformly in ``bounds`` ``(xmin, ymin, xmax, ymax)``, shape (n, 2)."""
    xmin, ymin, xmax, ymax = bounds
    out: FloatArray = gen.random((n, 2)) * [xmax - xmin, ymax - ymin] + [xmin, ymin]
    return out


def check_goal_bias(goal_bias: float) -> None:
    """A ``ValueError`` unless ``0 <= goal_bias < 1``."""
    if not 0.0 <= goal_bias < 1.0:
        raise ValueError(f"goal_bias must be in [0, 1), got {goal_bias}")


def goal_biased_samples(
    gen: np.random.Generator, bounds: Sequence[float], n: int, goal: FloatArray, goal_bias: float
) -> FloatArray:
    """:func:`uniform_samples`, then each replaced by ``goal`` with probability ``goal_bias``
    (one more uniform draw per sample, after the points)."""
    samples = uniform_samples(gen, bounds, n)
    samples[gen.random(n) < goal_bias] = goal
    return samples
