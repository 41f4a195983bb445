"""One run's record: what a plan of the paper's method (or the certified one) measured.

:class:`RunRecord` is one row of ``runs.csv``; :func:`record_run` builds it
from a :class:`~splinepath.pipeline.PlanResult` in the worker that planned,
:func:`failed_record` for a run that raised.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..planners.exact.optimum import OptimalPath
from ..results import PlanResult

#: best Cr above this means a penalty term (6) or (7) is active: the length
#: ratio alone stays near 1, and any sample inside an obstacle adds delta_O x depth
PENALTY_CR = 2.0

#: points per diluted-path segment at which its depth into obstacles is sampled
DEPTH_SAMPLES = 256

#: timing stages of :attr:`PlanResult.timings_s`, in order
STAGES = ("rrt", "dilution", "front_end", "shortening", "optimize", "verify", "total")


# -- per-run records -------------------------------------------------------------
class RunStatus(str, enum.Enum):
    """Outcome of one run: the plan's status, or FAILED when ``plan`` raised."""

    COLLISION_FREE = "collision_free"
    IN_COLLISION = "in_collision"
    UNCERTIFIED = "uncertified"
    FAILED = "failed"


@dataclass(frozen=True)
class RunRecord:
    """One row of ``runs.csv``: one (scenario, seed).

    Every measured field is None when the run failed (``status`` FAILED,
    ``error`` says why). Lengths in metres, times in seconds.

    Attributes
    ----------
    scenario : str
    seed : int
    method : str
    status : RunStatus
    error : str
        ``"ExceptionType: message"`` of a failed run, else "".
    K, U, J : int or None
        Points of p_RRT*, of the diluted path, and spline samples.
    length_rrt, length_diluted, length_spline, length_samples : float or None
        p_RRT*, the diluted path, the continuous spline, and the chord sum of
        its J samples (what eq. (8) measures).
    diluted_violates : bool or None
        Some segment of the diluted path leaves the free space (exact test).
    diluted_depth : float or None
        Deepest point of the diluted path inside an obstacle, metres
        (sampled at :data:`DEPTH_SAMPLES` points a segment); 0 if none.
    cr : float or None
        Objective (8) of the returned knots.
    cr_at_80pct : float or None
        Best Cr after 80 % of the iterations (iteration 80 of 100).
    cr_below_1_at : int or None
        First iteration (1-based) whose best Cr is below 1; None if never.
    penalty_iterations : int or None
        Iterations whose best Cr exceeds :data:`PENALTY_CR` (a penalty is active).
    n_iter : int or None
    certified : bool or None
        The continuous spline is proven collision-free.
    samples_free : bool or None
        Every one of the J samples s_j is valid: what the paper's penalties
        (6), (7) can see.
    min_clearance : float or None
        Smallest clearance of the spline, signed (negative: it enters an obstacle); for a spline
        that collides, its deepest point's, measured on the continuous curve.
    max_penetration : float or None
        Deepest point of the spline inside an obstacle (inside the clearance, with one): for a
        spline that collides, the clearance minus ``min_clearance``, the continuous curve's; else
        dense samples.
    optimum : float or None
        Exact shortest length of the scenario (None if it has no path).
    times : dict of str to float
        Seconds per stage (:data:`STAGES`); empty for a failed run.
    """

    scenario: str
    seed: int
    method: str
    status: RunStatus
    error: str = ""
    K: int | None = None
    U: int | None = None
    J: int | None = None
    length_rrt: float | None = None
    length_diluted: float | None = None
    length_spline: float | None = None
    length_samples: float | None = None
    diluted_violates: bool | None = None
    diluted_depth: float | None = None
    cr: float | None = None
    cr_at_80pct: float | None = None
    cr_below_1_at: int | None = None
    penalty_iterations: int | None = None
    n_iter: int | None = None
    certified: bool | None = None
    samples_free: bool | None = None
    min_clearance: float | None = None
    max_penetration: float | None = None
    optimum: float | None = None
    times: Mapping[str, float] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status is not RunStatus.FAILED

    def ratio(self, length: float | None) -> float | None:
        """``length`` over the exact optimum (None when either is missing)."""
        if length is None or self.optimum is None or self.optimum <= 0:
            return None
        return length / self.optimum

    @property
    def shortening_pct(self) -> float | None:
        """How much shorter the spline is than p_RRT*, per cent (see :func:`shortening_pct`)."""
        if self.length_rrt is None or self.length_spline is None:
            return None
        return shortening_pct(self.length_rrt, self.length_spline)

    @property
    def convergence_gain(self) -> float | None:
        """Relative improvement of the best Cr from 80 % of the iterations to the end."""
        if self.cr is None or self.cr_at_80pct is None or self.cr == 0:
            return None
        return (self.cr_at_80pct - self.cr) / abs(self.cr)


def shortening_pct(length_rrt: float, length_spline: float) -> float:
    """``100 (length_rrt - length_spline) / length_spline``: the paper's measure of claim (a).

    Relative to the spline, as the paper's 0.77-4.80 % come out of its Table 2
    (see :data:`PAPER_SHORTENING_PCT`); negative when the spline is longer.
    """
    return 100.0 * (length_rrt - length_spline) / length_spline


def diluted_path_violates(result: PlanResult) -> bool:
    """Does some segment of the diluted path leave the free space (checked exactly)?"""
    d = result.seed_path
    checker = result.checker
    return not bool(checker.segments_valid(d[:-1], d[1:]).all())


def diluted_path_depth(result: PlanResult) -> float:
    """Deepest point of the diluted path inside an obstacle grown by the clearance, metres.

    Sampled at :data:`DEPTH_SAMPLES` points a segment, so a lower bound of the
    true depth (exact to about segment length / DEPTH_SAMPLES).
    """
    d = result.seed_path
    t = np.linspace(0.0, 1.0, DEPTH_SAMPLES)[None, :, None]
    pts = (d[:-1, None, :] + t * (d[1:, None, :] - d[:-1, None, :])).reshape(-1, 2)
    checker = result.checker
    if checker.n_obstacles == 0:
        return 0.0
    return float(checker.obstacle_penetration_max(pts).max()) if checker.n_obstacles else 0.0


def record_run(result: PlanResult, optimum: OptimalPath | None) -> RunRecord:
    """The :class:`RunRecord` of a finished plan."""
    history = np.asarray(result.optimization.history, dtype=float)
    n = int(history.size)
    # the convergence of Cr, where the method minimized it (the paper's)
    cr80 = float(history[max(math.ceil(0.8 * n), 1) - 1]) if n and result.cr is not None else None
    below = np.flatnonzero(history < 1.0) if result.cr is not None else np.zeros(0, dtype=int)
    lengths = result.lengths
    return RunRecord(
        scenario=result.scenario.name,
        seed=result.seed,
        method=result.method,
        status=RunStatus(result.status.value),
        K=len(result.rrt.path if result.rrt is not None else result.front_end.path),
        U=len(result.seed_path),
        J=len(result.path),
        length_rrt=float(lengths.get("rrt", lengths["front_end"])),  # the front-end's path when RRT* did not run
        length_diluted=float(lengths["diluted"]),
        length_spline=float(lengths["spline"]),
        length_samples=float(lengths["samples"]),
        diluted_violates=diluted_path_violates(result),
        diluted_depth=diluted_path_depth(result),
        cr=None if result.cr is None else float(result.cr),
        cr_at_80pct=cr80,
        cr_below_1_at=int(below[0]) + 1 if below.size else None,
        penalty_iterations=int((history > PENALTY_CR).sum()),
        n_iter=n,
        certified=result.collision_free,
        samples_free=bool(
            result.checker.points_valid(result.path).all()
        ),
        min_clearance=float(result.certificate.min_clearance),
        max_penetration=float(result.metrics.max_penetration),
        optimum=None if optimum is None else optimum.length,
        times={k: float(result.timings_s[k]) for k in STAGES if k in result.timings_s},
    )


def failed_record(
    scenario: str, seed: int, method: str, error: str, optimum: OptimalPath | None
) -> RunRecord:
    """The :class:`RunRecord` of a run that raised."""
    return RunRecord(
        scenario=scenario,
        seed=seed,
        method=method,
        status=RunStatus.FAILED,
        error=error,
        optimum=None if optimum is None else optimum.length,
    )
