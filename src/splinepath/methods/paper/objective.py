"""Penalties, eqs. (6) and (7), and the objective Cr, eq. (8), for a whole swarm."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...world.collision import CollisionChecker
from ...curves.cubic import sample_splines


from .settings import DELTA_DOMAIN, DELTA_OBSTACLE
from ..._types import FloatArray

__all__ = ["DELTA_DOMAIN", "DELTA_OBSTACLE", "CrObjective", "domain_penalty", "obstacle_penalty", "shift_bounds"]


def shift_bounds(
    n_knots: int, extent: tuple[float, float], *, fraction: float = 0.1
) -> FloatArray:
    """Bounds of the knot shifts, shape (2 * n_knots, 2), ordered dx0, dy0, dx1, ...

    The rule: a shift along x lies in ``+-fraction * width`` of the domain,
    along y in ``+-fraction * height``. On the paper's 1 m square with
    ``fraction = 0.1`` this is its [-0.1, 0.1].
    """
    half = fraction * np.asarray(extent, dtype=float)
    b = np.tile(np.stack([-half, half], axis=1), (n_knots, 1))
    return b


def domain_penalty(samples: FloatArray, checker: CollisionChecker) -> FloatArray:
    """H_D / delta_D of eq. (6) for each curve: summed distance of its samples outside D.

    The paper sums, over the samples outside the domain, their distance to
    the nearest border line; we use the Euclidean distance to the domain,
    which equals it near a side and keeps growing with the excess.

    Parameters
    ----------
    samples : ndarray, shape (S, J, 2)

    Returns
    -------
    ndarray, shape (S,)
    """
    s, j, _ = samples.shape
    out: FloatArray = checker.domain_excess(samples.reshape(-1, 2)).reshape(s, j).sum(axis=1)
    return out


def obstacle_penalty(samples: FloatArray, checker: CollisionChecker) -> FloatArray:
    """Sum over obstacles of H_i / delta_O of eq. (7) for each curve.

    For each sample inside an obstacle: its distance to the obstacle's nearest
    edge, summed over samples and obstacles.

    Returns
    -------
    ndarray, shape (S,)
    """
    s, j, _ = samples.shape
    if checker.n_obstacles == 0:
        return np.zeros(s)
    depth = checker.obstacle_penetration_sum(samples.reshape(-1, 2))
    out: FloatArray = depth.reshape(s, j).sum(axis=1)
    return out


@dataclass(frozen=True)
class CrObjective:
    """The objective Cr of eq. (8) over knot shifts, evaluated for a whole swarm.

    Parameters
    ----------
    base_knots : ndarray, shape (U, 2)
        The diluted path; start and goal stay fixed, the U - 2 others move.
    reference_length : float
        Length of p_RRT*, the denominator of eq. (8).
    checker : CollisionChecker
    n_samples : int
        J of eq. (5).
    delta_domain, delta_obstacle : float
        Weights of eqs. (6) and (7).
    """

    base_knots: FloatArray
    reference_length: float
    checker: CollisionChecker
    n_samples: int = 100
    delta_domain: float = DELTA_DOMAIN
    delta_obstacle: float = DELTA_OBSTACLE

    @property
    def n_free(self) -> int:
        """Number of movable knots."""
        return max(int(self.base_knots.shape[0]) - 2, 0)

    @property
    def dimension(self) -> int:
        return 2 * self.n_free

    def knots(self, shifts: FloatArray) -> FloatArray:
        """Knots for each row of ``shifts`` (S, 2 (U - 2)), shape (S, U, 2)."""
        shifts = np.asarray(shifts, dtype=float)
        # Rows counted explicitly: with no movable knot (U = 2) the size is 0 and -1 is ambiguous.
        rows = shifts.shape[0] if shifts.ndim == 2 else 1
        shifts = shifts.reshape(rows, self.n_free, 2)
        k = np.repeat(self.base_knots[None], shifts.shape[0], axis=0)
        k[:, 1:-1] += shifts
        return k

    def samples(self, shifts: FloatArray) -> FloatArray:
        """``s_j`` of eq. (5) for each row of ``shifts``, shape (S, J, 2)."""
        return sample_splines(self.knots(shifts), self.n_samples)

    def __call__(self, shifts: FloatArray) -> FloatArray:
        """Cr of eq. (8) for each row of ``shifts``, shape (S,)."""
        s = self.samples(shifts)
        seg = np.diff(s, axis=1)
        length = np.hypot(seg[..., 0], seg[..., 1]).sum(axis=1)
        h_d = self.delta_domain * domain_penalty(s, self.checker)
        h_o = self.delta_obstacle * obstacle_penalty(s, self.checker)
        out: FloatArray = (length + h_d + h_o) / self.reference_length
        return out

