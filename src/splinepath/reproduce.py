"""Reproduce the paper's Table 2 and Figs. 1-3 as distributions over seeds.

The paper reports one run per scenario; :func:`run_reproduction` runs every
scenario with many seeds on a local process pool and returns data only:

* one :class:`RunRecord` per (scenario, seed), a failed run included with its
  error (never dropped);
* one :class:`ScenarioSummary` per scenario: the paper's Table 2 columns
  (K, U, J, lengths of p_RRT*, of the diluted path and of the spline, whether
  the diluted path violates a constraint) as medians with min-max, plus what
  the paper leaves out (Cr, the exact optimum and each length's ratio to it,
  whether the continuous spline is certified collision-free, stage times);
* one :class:`Claim` per claim of the paper, with a verdict computed from
  the runs.

Writing is apart: :func:`table2_csv`, :func:`runs_csv`, :func:`table2_markdown`
and :func:`report_markdown` turn the data into text, and
:func:`write_reproduction` writes them and the figures into a folder.

Every value but the wall-clock times is a function of the seeds alone, so the
same command with the same seeds writes the same tables (times excepted:
they are measurements).
"""

from __future__ import annotations

import csv
import dataclasses
import enum
import importlib
import io
import math
import multiprocessing
import os
import platform
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml
from numpy.typing import NDArray

from .errors import SplinepathError
from .optimum import OptimalPath, shortest_path
from .pipeline import PlanResult, make_settings, plan
from .scenario import Scenario, bundled_all

FloatArray = NDArray[np.float64]

#: the paper's claim (a): the spline is this much shorter than p_RRT*, per cent.
#: Its Table 2 gives these ends when the difference is taken relative to s_j,
#: (p_RRT* - s_j) / s_j: 0.77 % (scenario 1) and 4.80 % (scenario 5); relative
#: to p_RRT* they would read 0.77 % and 4.58 %. :func:`shortening_pct` follows the paper.
PAPER_SHORTENING_PCT = (0.77, 4.80)

#: claim (c): iterations "enough" when the best Cr improves by less than this
#: fraction between 80 % of the iterations and the last one (0.1 %: ~2 mm on a 2 m path)
CONVERGENCE_TOLERANCE = 1e-3

#: claim (c): share of the runs that must meet the tolerance for "confirmed"
CONVERGENCE_QUORUM = 0.9

#: best Cr above this means a penalty term (6) or (7) is active: the length
#: ratio alone stays near 1, and any sample inside an obstacle adds delta_O x depth
PENALTY_CR = 2.0

#: points per diluted-path segment at which its depth into obstacles is sampled
DEPTH_SAMPLES = 256

#: timing stages of :attr:`PlanResult.timings_s`, in order
STAGES = ("rrt", "dilution", "optimize", "verify", "total")


# -- the paper's own numbers ---------------------------------------------------
@dataclass(frozen=True)
class PaperRow:
    """One row of the paper's Table 2 (lengths in metres)."""

    K: int
    U: int
    J: int
    length_rrt: float
    length_diluted: float
    length_spline: float
    diluted_violates: bool


#: the paper's Table 2, keyed by bundled scenario name
PAPER_TABLE2: Mapping[str, PaperRow] = {
    "scenario-1-bent": PaperRow(15, 10, 100, 2.348, 2.298, 2.330, False),
    "scenario-2-spiral": PaperRow(18, 8, 100, 2.669, 2.647, 2.647, False),
    "scenario-3-serpentine": PaperRow(25, 16, 100, 3.034, 3.016, 3.003, False),
    "scenario-4-slit": PaperRow(12, 5, 100, 1.584, 1.541, 1.558, True),
    "scenario-5-zigzag": PaperRow(17, 11, 100, 1.792, 1.755, 1.710, False),
    "scenario-6-gap": PaperRow(12, 9, 100, 1.414, 1.375, 1.375, False),
}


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
        Smallest clearance of the spline (negative or zero: it touches or enters).
    max_penetration : float or None
        Deepest point of the spline inside an obstacle (dense samples).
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
    d = result.diluted_path
    checker = result.checker
    return not bool(checker.segments_valid(d[:-1], d[1:]).all())


def diluted_path_depth(result: PlanResult) -> float:
    """Deepest point of the diluted path inside an obstacle grown by the clearance, metres.

    Sampled at :data:`DEPTH_SAMPLES` points a segment, so a lower bound of the
    true depth (exact to about segment length / DEPTH_SAMPLES).
    """
    d = result.diluted_path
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
    cr80 = float(history[max(math.ceil(0.8 * n), 1) - 1]) if n else None
    below = np.flatnonzero(history < 1.0)
    lengths = result.lengths
    return RunRecord(
        scenario=result.scenario.name,
        seed=result.seed,
        method=result.method,
        status=RunStatus(result.status.value),
        K=len(result.rrt.path),
        U=len(result.diluted_path),
        J=len(result.path),
        length_rrt=float(lengths["rrt"]),
        length_diluted=float(lengths["diluted"]),
        length_spline=float(lengths["spline"]),
        length_samples=float(lengths["samples"]),
        diluted_violates=diluted_path_violates(result),
        diluted_depth=diluted_path_depth(result),
        cr=float(result.cr),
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


# -- the aggregate (Table 2) ---------------------------------------------------------
@dataclass(frozen=True)
class Spread:
    """Median with min and max over the successful runs (None when there are none)."""

    median: float | None
    low: float | None
    high: float | None

    @classmethod
    def of(cls, values: Sequence[float | None]) -> Spread:
        v = np.array([x for x in values if x is not None], dtype=float)
        if v.size == 0:
            return cls(None, None, None)
        return cls(float(np.median(v)), float(v.min()), float(v.max()))

    def format(self, fmt: str = ".3f") -> str:
        """``median [min–max]``, or ``—`` when there is no value."""
        if self.median is None or self.low is None or self.high is None:
            return "—"
        if self.low == self.high:
            return format(self.median, fmt)
        return f"{self.median:{fmt}} [{self.low:{fmt}}–{self.high:{fmt}}]"


@dataclass(frozen=True)
class ScenarioSummary:
    """One row of Table 2: a scenario over all its seeds.

    Attributes
    ----------
    scenario : str
    runs : int
        Runs attempted (failed ones included).
    failed : int
    K, U, J : Spread
    length_rrt, length_diluted, length_spline : Spread, metres
    diluted_violations : int
        Runs whose diluted path violates a constraint.
    diluted_depth : Spread, metres
        Deepest point of the diluted path in an obstacle.
    cr : Spread
    optimum : float or None, metres
    ratio_rrt, ratio_diluted, ratio_spline : Spread
        Lengths over the exact optimum.
    certified : int
        Runs whose continuous spline is certified collision-free.
    samples_free : int
        Runs whose J spline samples are all valid.
    min_clearance : Spread, metres
    max_penetration : Spread, metres
        Deepest point of the spline inside an obstacle.
    shortening_pct : Spread
        How much shorter the spline is than p_RRT*, per cent.
    times : dict of str to Spread, seconds
    paper : PaperRow or None
    """

    scenario: str
    runs: int
    failed: int
    K: Spread
    U: Spread
    J: Spread
    length_rrt: Spread
    length_diluted: Spread
    length_spline: Spread
    diluted_violations: int
    diluted_depth: Spread
    cr: Spread
    optimum: float | None
    ratio_rrt: Spread
    ratio_diluted: Spread
    ratio_spline: Spread
    certified: int
    samples_free: int
    min_clearance: Spread
    max_penetration: Spread
    shortening_pct: Spread
    times: Mapping[str, Spread]
    paper: PaperRow | None

    @property
    def succeeded(self) -> int:
        return self.runs - self.failed


def summarize(
    records: Sequence[RunRecord], scenario_names: Sequence[str], optima: Mapping[str, OptimalPath | None]
) -> tuple[ScenarioSummary, ...]:
    """Build Table 2: one :class:`ScenarioSummary` per scenario, in the given order."""
    out = []
    for name in scenario_names:
        rows = [r for r in records if r.scenario == name]
        ok = [r for r in rows if r.ok]
        best = optima.get(name)
        out.append(
            ScenarioSummary(
                scenario=name,
                runs=len(rows),
                failed=len(rows) - len(ok),
                K=Spread.of([r.K for r in ok]),
                U=Spread.of([r.U for r in ok]),
                J=Spread.of([r.J for r in ok]),
                length_rrt=Spread.of([r.length_rrt for r in ok]),
                length_diluted=Spread.of([r.length_diluted for r in ok]),
                length_spline=Spread.of([r.length_spline for r in ok]),
                diluted_violations=sum(bool(r.diluted_violates) for r in ok),
                diluted_depth=Spread.of([r.diluted_depth for r in ok]),
                cr=Spread.of([r.cr for r in ok]),
                optimum=None if best is None else best.length,
                ratio_rrt=Spread.of([r.ratio(r.length_rrt) for r in ok]),
                ratio_diluted=Spread.of([r.ratio(r.length_diluted) for r in ok]),
                ratio_spline=Spread.of([r.ratio(r.length_spline) for r in ok]),
                certified=sum(bool(r.certified) for r in ok),
                samples_free=sum(bool(r.samples_free) for r in ok),
                min_clearance=Spread.of([r.min_clearance for r in ok]),
                max_penetration=Spread.of([r.max_penetration for r in ok]),
                shortening_pct=Spread.of([r.shortening_pct for r in ok]),
                times={k: Spread.of([r.times.get(k) for r in ok]) for k in STAGES},
                paper=PAPER_TABLE2.get(name),
            )
        )
    return tuple(out)


# -- the paper's claims ----------------------------------------------------------
class Verdict(str, enum.Enum):
    CONFIRMED = "confirmed"
    PARTLY_CONFIRMED = "partly confirmed"
    NOT_CONFIRMED = "not confirmed"
    NO_DATA = "no data"


@dataclass(frozen=True)
class Claim:
    """One claim of the paper and what our runs say about it."""

    key: str
    paper: str
    verdict: Verdict
    sentence: str


def _pct(x: float) -> str:
    return f"{x:.2f} %"


def _claim_shortening(ok: Sequence[RunRecord], summaries: Sequence[ScenarioSummary]) -> Claim:
    lo, hi = PAPER_SHORTENING_PCT
    paper = f"The spline s_j is {lo:.2f}–{hi:.2f} % shorter than p_RRT* (sec. 4.3, conclusions)."
    red = [r.shortening_pct for r in ok if r.shortening_pct is not None]
    if not red:
        return Claim("shortening", paper, Verdict.NO_DATA, "No successful run to judge this claim.")
    shorter = [r for r in ok if (r.shortening_pct or 0.0) > 0]
    within = sum(lo <= x <= hi for x in red)
    medians = [(s.scenario, s.shortening_pct.median) for s in summaries if s.shortening_pct.median is not None]
    in_range = all(lo <= m <= hi for _, m in medians)
    if len(shorter) == len(red) and in_range:
        verdict = Verdict.CONFIRMED
    elif 2 * len(shorter) > len(red):
        verdict = Verdict.PARTLY_CONFIRMED
    else:
        verdict = Verdict.NOT_CONFIRMED
    certified_shorter = sum(bool(r.certified) for r in shorter)
    per = ", ".join(f"{_short(name).split(' ')[0]}: {m:.2f} %" for name, m in medians)
    if not shorter:
        safe = ""
    elif certified_shorter == 0:
        blind = sum(bool(r.samples_free) for r in shorter)
        safe = f" None of the {len(shorter)} shorter splines is certified collision-free on the continuous curve"
        safe += (
            f", though all J samples of {blind} of them are free: the curve cuts obstacle corners "
            "between samples, where the penalties (6), (7) cannot see."
            if blind
            else "."
        )
    else:
        safe = (
            f" {certified_shorter} of the {len(shorter)} shorter splines are certified "
            "collision-free on the continuous curve."
        )
    sentence = (
        f"{verdict.value.capitalize()}: the spline is shorter than p_RRT* in {len(shorter)} of "
        f"{len(red)} runs, by a median {_pct(float(np.median(red)))} "
        f"(from {_pct(min(red))} to {_pct(max(red))}, relative to the spline as in the paper); "
        f"{within} of {len(red)} runs fall within the paper's {lo:.2f}–{hi:.2f} % "
        f"(median per scenario, {per}).{safe}"
    )
    return Claim("shortening", paper, verdict, sentence)


def _claim_violation(ok: Sequence[RunRecord], summaries: Sequence[ScenarioSummary]) -> Claim:
    paper = "The diluted path may violate the constraints (scenario 4 in Table 2)."
    flags = [r for r in ok if r.diluted_violates is not None]
    if not flags:
        return Claim("violation", paper, Verdict.NO_DATA, "No successful run to judge this claim.")
    bad = [r for r in flags if r.diluted_violates]
    where = [f"{_short(s.scenario)} {s.diluted_violations}/{s.succeeded}" for s in summaries if s.diluted_violations]
    paper_yes = [_short(s.scenario) for s in summaries if s.paper is not None and s.paper.diluted_violates]
    verdict = Verdict.CONFIRMED if bad else Verdict.NOT_CONFIRMED
    depths = [r.diluted_depth for r in bad if r.diluted_depth is not None]
    depth = f", up to {1000 * max(depths):.1f} mm deep" if depths else ""
    sentence = (
        f"{verdict.value.capitalize()}: the diluted path crosses an obstacle in {len(bad)} of "
        f"{len(flags)} runs{depth}"
        + (f" (scenario {', '.join(where)})" if where else "")
        + (f"; the paper reports it for scenario {', '.join(paper_yes)} only." if paper_yes else ".")
    )
    return Claim("violation", paper, verdict, sentence)


def _claim_convergence(ok: Sequence[RunRecord]) -> Claim:
    paper = "A hundred iterations of VCT-PSO are enough to reach the minimum (sec. 4.2)."
    others = sorted({r.method for r in ok if r.method != "paper"})
    if others:
        return Claim(
            "convergence", paper, Verdict.NO_DATA,
            f"Not judged: method {', '.join(others)} does not run VCT-PSO.",
        )
    gains = [(r, r.convergence_gain) for r in ok if r.convergence_gain is not None]
    if not gains:
        return Claim("convergence", paper, Verdict.NO_DATA, "No successful run to judge this claim.")
    values = np.array([g for _, g in gains])
    settled = int((values < CONVERGENCE_TOLERANCE).sum())
    share = settled / len(gains)
    if share >= CONVERGENCE_QUORUM:
        verdict = Verdict.CONFIRMED
    elif share >= 0.5:
        verdict = Verdict.PARTLY_CONFIRMED
    else:
        verdict = Verdict.NOT_CONFIRMED
    n_iter = int(np.median([r.n_iter for r, _ in gains if r.n_iter is not None]))
    at80 = max(math.ceil(0.8 * n_iter), 1)
    crossed = [r.cr_below_1_at for r, _ in gains if r.cr_below_1_at is not None]
    cross_text = (
        f"best Cr fell below 1 in {len(crossed)} of {len(gains)} runs"
        + (f" (median at iteration {int(np.median(crossed))})" if crossed else "")
    )
    penalty = [r.penalty_iterations for r, _ in gains if r.penalty_iterations is not None]
    if penalty:
        cross_text += (
            f", and a penalty was active in the best Cr for a median {int(np.median(penalty))} "
            f"iteration(s) (max {max(penalty)})"
        )
    ratios = [r.ratio(r.length_spline) for r, _ in gains]
    ratio_v = [x for x in ratios if x is not None]
    if ratio_v:
        gap = 100 * (float(np.median(ratio_v)) - 1)
        side = "above" if gap >= 0 else "below"
        ratio_text = f"; for scale, the final spline is a median {_pct(abs(gap))} {side} the exact optimum"
    else:
        ratio_text = ""
    sentence = (
        f"{verdict.value.capitalize()}: the best Cr improved by less than "
        f"{_pct(100 * CONVERGENCE_TOLERANCE)} between iteration {at80} and {n_iter} in {settled} of "
        f"{len(gains)} runs (median {_pct(100 * float(np.median(values)))}, "
        f"max {_pct(100 * float(values.max()))}); {cross_text}{ratio_text}."
    )
    return Claim("convergence", paper, verdict, sentence)


def assess_claims(
    records: Sequence[RunRecord], summaries: Sequence[ScenarioSummary]
) -> tuple[Claim, ...]:
    """One :class:`Claim` per claim of the paper, judged from the successful runs."""
    ok = [r for r in records if r.ok]
    return (
        _claim_shortening(ok, summaries),
        _claim_violation(ok, summaries),
        _claim_convergence(ok),
    )


# -- running -----------------------------------------------------------------------
@dataclass(frozen=True)
class _Task:
    scenario: Scenario
    seed: int
    method: str
    clearance: float
    settings: Mapping[str, Any]


@dataclass(frozen=True)
class _Failure:
    error: str


_WORKER_LIMITS: list[Any] = []


def _init_worker() -> None:
    """Run BLAS single-threaded in each worker: the pool already uses the cores."""
    try:
        threadpoolctl = importlib.import_module("threadpoolctl")  # untyped: Any is fine here
    except ImportError:  # only a matter of speed
        return
    _WORKER_LIMITS.append(threadpoolctl.threadpool_limits(limits=1))


def _run_one(task: _Task) -> PlanResult | _Failure:
    """One plan in a worker process; any exception becomes a :class:`_Failure`."""
    try:
        return plan(
            task.scenario, method=task.method, seed=task.seed, clearance=task.clearance, **task.settings
        )
    except Exception as exc:  # noqa: BLE001 - a failed run is data, not a crash
        return _Failure(f"{type(exc).__name__}: {exc}")


@dataclass(frozen=True)
class Reproduction:
    """Everything one reproduction computed.

    Attributes
    ----------
    scenarios : tuple of Scenario
    seeds : tuple of int
    method : str
    clearance : float, metres
    settings : dict
        Overrides passed to :func:`splinepath.plan`.
    optima : dict of str to OptimalPath or None
        Exact shortest path per scenario (None when there is none).
    records : tuple of RunRecord
        One per (scenario, seed), in scenario then seed order.
    summaries : tuple of ScenarioSummary
    claims : tuple of Claim
    results : dict of (str, int) to PlanResult
        The successful plans, for the figures.
    jobs : int
        Worker processes used.
    wall_time_s : float, seconds
    """

    scenarios: tuple[Scenario, ...]
    seeds: tuple[int, ...]
    method: str
    clearance: float
    settings: Mapping[str, Any]
    optima: Mapping[str, OptimalPath | None]
    records: tuple[RunRecord, ...]
    summaries: tuple[ScenarioSummary, ...]
    claims: tuple[Claim, ...]
    results: Mapping[tuple[str, int], PlanResult] = field(repr=False)
    jobs: int = 1
    wall_time_s: float = 0.0

    @property
    def n_failed(self) -> int:
        return sum(not r.ok for r in self.records)

    def representative(self, scenario: str) -> PlanResult | None:
        """The run whose spline length is nearest the scenario's median (smaller seed on ties)."""
        runs = [r for r in self.records if r.scenario == scenario and r.ok and (scenario, r.seed) in self.results]
        if not runs:
            return None
        median = float(np.median([r.length_spline for r in runs if r.length_spline is not None]))
        best = min(runs, key=lambda r: (abs((r.length_spline or 0.0) - median), r.seed))
        return self.results[(scenario, best.seed)]

    def histories(self, scenario: str) -> list[FloatArray]:
        """Best Cr per iteration of each successful run of ``scenario``, seed order."""
        return [
            np.asarray(self.results[(scenario, s)].optimization.history, dtype=float)
            for s in self.seeds
            if (scenario, s) in self.results
        ]


def default_jobs() -> int:
    """Cores this process may use."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:  # not on Linux
        return max(os.cpu_count() or 1, 1)


def _check_inputs(
    scenarios: Sequence[Scenario], seeds: Sequence[int], method: str, settings: Mapping[str, Any], jobs: int
) -> None:
    if not scenarios:
        raise ValueError("no scenario to reproduce")
    names = [s.name for s in scenarios]
    dupes = sorted({n for n in names if names.count(n) > 1})
    if dupes:
        raise ValueError(f"scenario names must be unique, got {', '.join(dupes)} more than once")
    if not seeds:
        raise ValueError("need at least one seed")
    if len(set(seeds)) != len(seeds):
        raise ValueError("seeds must be distinct")
    if jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {jobs}")
    make_settings(method, dict(settings))  # unknown method or setting: ValueError now, not per run


def run_reproduction(
    scenarios: Sequence[Scenario] | None = None,
    *,
    seeds: int | Sequence[int] = 10,
    method: str = "paper",
    clearance: float = 0.0,
    jobs: int | None = None,
    callback: Callable[[RunRecord], None] | None = None,
    **settings: Any,
) -> Reproduction:
    """Run every scenario with every seed and build Table 2 and the claims.

    Parameters
    ----------
    scenarios : sequence of Scenario, optional
        Default: the six bundled scenarios. Names must be unique.
    seeds : int or sequence of int
        ``N`` means the seeds ``1 .. N``.
    method : str
        Passed to :func:`splinepath.plan`.
    clearance : float, metres
        Passed to :func:`splinepath.plan` and to the exact optimum.
    jobs : int, optional
        Worker processes (default: all cores); 1 runs in this process.
    callback : callable, optional
        Called with each :class:`RunRecord` as its run finishes (in
        completion order): a progress bar's hook.
    **settings
        Passed to :func:`splinepath.plan` (e.g. ``rrt_iterations=600``).

    Returns
    -------
    Reproduction
    """
    scs = tuple(bundled_all() if scenarios is None else scenarios)
    seed_list = tuple(range(1, seeds + 1)) if isinstance(seeds, int) else tuple(int(s) for s in seeds)
    n_jobs = default_jobs() if jobs is None else int(jobs)
    _check_inputs(scs, seed_list, method, settings, n_jobs)
    t0 = time.perf_counter()

    optima: dict[str, OptimalPath | None] = {}
    for sc in scs:
        try:
            optima[sc.name] = shortest_path(sc, clearance=clearance)
        except SplinepathError:  # no path (NoPathFound), or start/goal within the clearance
            optima[sc.name] = None

    tasks = [_Task(sc, s, method, float(clearance), dict(settings)) for sc in scs for s in seed_list]
    records: dict[tuple[str, int], RunRecord] = {}
    results: dict[tuple[str, int], PlanResult] = {}

    def finish(task: _Task, outcome: PlanResult | _Failure) -> None:
        key = (task.scenario.name, task.seed)
        best = optima[task.scenario.name]
        if isinstance(outcome, _Failure):
            rec = failed_record(task.scenario.name, task.seed, method, outcome.error, best)
        else:
            try:
                rec = record_run(outcome, best)
                results[key] = outcome
            except Exception as exc:  # noqa: BLE001 - report, do not drop
                rec = failed_record(task.scenario.name, task.seed, method, f"{type(exc).__name__}: {exc}", best)
        records[key] = rec
        if callback is not None:
            callback(rec)

    n_jobs = min(n_jobs, len(tasks))
    if n_jobs == 1:
        for task in tasks:
            finish(task, _run_one(task))
    else:
        # "spawn": fresh workers, safe with the threads of a progress bar, same on every OS.
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=n_jobs, mp_context=ctx, initializer=_init_worker) as pool:
            futures: dict[Future[PlanResult | _Failure], _Task] = {
                pool.submit(_run_one, task): task for task in tasks
            }
            for fut in as_completed(futures):
                task = futures[fut]
                try:
                    outcome = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. a worker died
                    outcome = _Failure(f"{type(exc).__name__}: {exc}")
                finish(task, outcome)

    ordered = tuple(records[(sc.name, s)] for sc in scs for s in seed_list)
    summaries = summarize(ordered, [sc.name for sc in scs], optima)
    return Reproduction(
        scenarios=scs,
        seeds=seed_list,
        method=method,
        clearance=float(clearance),
        settings=dict(settings),
        optima=optima,
        records=ordered,
        summaries=summaries,
        claims=assess_claims(ordered, summaries),
        results=results,
        jobs=n_jobs,
        wall_time_s=time.perf_counter() - t0,
    )


# -- text out ------------------------------------------------------------------------
def _num(x: float | int | bool | None, fmt: str) -> str:
    if x is None:
        return ""
    if isinstance(x, bool):
        return "yes" if x else "no"
    return format(x, fmt)


def _csv_text(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


_RUN_COLUMNS: tuple[tuple[str, str], ...] = (
    ("K", "d"),
    ("U", "d"),
    ("J", "d"),
    ("length_rrt", ".6f"),
    ("length_diluted", ".6f"),
    ("length_spline", ".6f"),
    ("length_samples", ".6f"),
    ("diluted_violates", ""),
    ("diluted_depth", ".6f"),
    ("cr", ".6g"),
    ("cr_at_80pct", ".6g"),
    ("cr_below_1_at", "d"),
    ("penalty_iterations", "d"),
    ("n_iter", "d"),
    ("certified", ""),
    ("samples_free", ""),
    ("min_clearance", ".6g"),
    ("max_penetration", ".6g"),
    ("optimum", ".6f"),
)


def runs_csv(records: Sequence[RunRecord]) -> str:
    """The per-seed rows as CSV text (times in the last columns)."""
    header = ["scenario", "seed", "method", "status", *(n for n, _ in _RUN_COLUMNS)]
    header += ["ratio_rrt", "ratio_diluted", "ratio_spline", "shortening_pct"]
    header += [f"time_{k}_s" for k in STAGES] + ["error"]
    rows = []
    for r in records:
        row = [r.scenario, str(r.seed), r.method, r.status.value]
        row += [_num(getattr(r, n), f) for n, f in _RUN_COLUMNS]
        row += [_num(r.ratio(x), ".6f") for x in (r.length_rrt, r.length_diluted, r.length_spline)]
        row += [_num(r.shortening_pct, ".4f")]
        row += [_num(r.times.get(k), ".4f") for k in STAGES] + [r.error]
        rows.append(row)
    return _csv_text(header, rows)


def _spread_cells(s: Spread, fmt: str) -> list[str]:
    return [_num(s.median, fmt), _num(s.low, fmt), _num(s.high, fmt)]


def table2_csv(summaries: Sequence[ScenarioSummary]) -> str:
    """Table 2 (medians, min, max per scenario) with the paper's values, as CSV text."""
    spreads: tuple[tuple[str, str], ...] = (
        ("K", "g"),
        ("U", "g"),
        ("J", "g"),
        ("length_rrt", ".6f"),
        ("length_diluted", ".6f"),
        ("length_spline", ".6f"),
        ("cr", ".6g"),
        ("ratio_rrt", ".6f"),
        ("ratio_diluted", ".6f"),
        ("ratio_spline", ".6f"),
        ("min_clearance", ".6g"),
        ("max_penetration", ".6f"),
        ("diluted_depth", ".6f"),
        ("shortening_pct", ".4f"),
    )
    header = ["scenario", "runs", "failed"]
    for name, _ in spreads:
        header += [f"{name}_median", f"{name}_min", f"{name}_max"]
    header += ["diluted_violations", "certified", "samples_free", "optimum"]
    header += [f"paper_{f.name}" for f in dataclasses.fields(PaperRow)]
    for k in STAGES:
        header += [f"time_{k}_median_s", f"time_{k}_min_s", f"time_{k}_max_s"]
    rows = []
    for s in summaries:
        row = [s.scenario, str(s.runs), str(s.failed)]
        for name, fmt in spreads:
            row += _spread_cells(getattr(s, name), fmt)
        row += [str(s.diluted_violations), str(s.certified), str(s.samples_free), _num(s.optimum, ".6f")]
        p = s.paper
        row += ["" for _ in dataclasses.fields(PaperRow)] if p is None else [
            _num(getattr(p, f.name), "g") for f in dataclasses.fields(PaperRow)
        ]
        for k in STAGES:
            row += _spread_cells(s.times[k], ".4f")
        rows.append(row)
    return _csv_text(header, rows)


def _mm(s: Spread) -> str:
    """A spread of metres shown in millimetres."""
    if s.median is None or s.low is None or s.high is None:
        return "—"
    return Spread(1000 * s.median, 1000 * s.low, 1000 * s.high).format(".2f")


def _md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _short(name: str) -> str:
    """``scenario-3-serpentine`` -> ``3 serpentine``."""
    if name.startswith("scenario-"):
        return name.removeprefix("scenario-").replace("-", " ", 1)
    return name


def table2_markdown(summaries: Sequence[ScenarioSummary], claims: Sequence[Claim] = ()) -> str:
    """Table 2 as Markdown: ours beside the paper's, what the paper leaves out, times, claims."""
    out = [
        "## Table 2, ours beside the paper's\n",
        "Ours: median [min–max] over the seeds; *paper*: its single run. Lengths in metres; "
        "s_j is the length of the continuous spline.\n",
    ]
    rows = []
    for s in summaries:
        runs = f"{s.succeeded}/{s.runs}" + (f" ({s.failed} failed)" if s.failed else "")
        rows.append(
            [
                _short(s.scenario),
                "ours",
                runs,
                s.K.format("g"),
                s.U.format("g"),
                s.J.format("g"),
                s.length_rrt.format(),
                s.length_diluted.format(),
                s.length_spline.format(),
                f"{s.diluted_violations}/{s.succeeded} runs",
            ]
        )
        p = s.paper
        if p is not None:
            rows.append(
                [
                    "",
                    "*paper*",
                    "*1*",
                    f"*{p.K}*",
                    f"*{p.U}*",
                    f"*{p.J}*",
                    f"*{p.length_rrt:.3f}*",
                    f"*{p.length_diluted:.3f}*",
                    f"*{p.length_spline:.3f}*",
                    f"*{'Yes' if p.diluted_violates else 'No'}*",
                ]
            )
    out.append(
        _md_table(
            ["scenario", "", "runs", "K", "U", "J", "p_RRT*", "diluted", "s_j", "diluted violates"],
            rows,
        )
    )
    out.append("\n## What the paper leaves out\n")
    out.append(
        "Exact optimum: the shortest collision-free length for a point robot (visibility graph); "
        "ratios are each length over it (below 1: the path cuts through an obstacle). "
        "Certified: runs whose continuous spline is proven collision-free; J samples all free: "
        "runs whose J samples s_j, all the paper checks, are outside the obstacles; depth: the "
        "spline's deepest point inside an obstacle (0: none), and the same for the diluted path.\n"
    )
    rows = []
    for s in summaries:
        rows.append(
            [
                _short(s.scenario),
                s.cr.format(".4f"),
                _num(s.optimum, ".4f") or "—",
                s.ratio_rrt.format(".4f"),
                s.ratio_diluted.format(".4f"),
                s.ratio_spline.format(".4f"),
                s.shortening_pct.format(".2f"),
                f"{s.certified}/{s.succeeded}",
                f"{s.samples_free}/{s.succeeded}",
                _mm(s.max_penetration),
                _mm(s.diluted_depth),
            ]
        )
    out.append(
        _md_table(
            [
                "scenario",
                "Cr",
                "optimum",
                "p_RRT*/opt",
                "diluted/opt",
                "s_j/opt",
                "s_j shorter than p_RRT*, %",
                "spline certified",
                "J samples all free",
                "spline depth, mm",
                "diluted depth, mm",
            ],
            rows,
        )
    )
    out.append("\n## Time per stage, s (wall-clock, varies between runs)\n")
    rows = [[_short(s.scenario), *(s.times[k].format(".2f") for k in STAGES)] for s in summaries]
    out.append(_md_table(["scenario", *STAGES], rows))
    if claims:
        out.append("\n## The paper's claims\n")
        for c in claims:
            out.append(f"- **{c.paper}** {c.sentence}\n")
    return "\n".join(out)


def report_markdown(rep: Reproduction, figures: Mapping[str, str] | None = None) -> str:
    """``report.md``: settings, Table 2, the claims, failures and the figures inline.

    ``figures`` maps a caption to a path relative to the report.
    """
    figs = dict(figures or {})
    settings = ", ".join(f"{k}={v!r}" for k, v in sorted(rep.settings.items())) or "the paper's defaults"
    seeds = rep.seeds
    seed_text = f"{seeds[0]}–{seeds[-1]}" if seeds == tuple(range(seeds[0], seeds[0] + len(seeds))) else ", ".join(map(str, seeds))
    lines = [
        "# Reproduction of the paper's Table 2 and Figs. 1–3\n",
        f"Method `{rep.method}`, clearance {rep.clearance:g} m, settings: {settings}; "
        f"{len(rep.scenarios)} scenarios × {len(seeds)} seeds ({seed_text}) = {len(rep.records)} runs, "
        f"{rep.n_failed} failed; {rep.jobs} worker processes, {rep.wall_time_s:.1f} s wall time "
        f"({os.cpu_count()} cores, Python {platform.python_version()}).\n",
        "Per-seed rows: `runs.csv`; the aggregate: `table2.csv`. Every value but the times "
        "repeats exactly for the same seeds.\n",
    ]
    if "fig1" in figs:
        lines.append(f"![Fig. 1: the six scenarios]({figs.pop('fig1')})\n")
    lines.append(table2_markdown(rep.summaries, rep.claims))
    lo, hi = PAPER_SHORTENING_PCT
    own = [(p.length_rrt, p.length_spline) for p in (s.paper for s in rep.summaries) if p is not None]
    if own:
        by_spline = [shortening_pct(a, b) for a, b in own]
        by_rrt = [100 * (a - b) / a for a, b in own]
        lines.append(
            f"*On claim (a):* the paper's own Table 2 rows give {min(by_spline):.2f}–{max(by_spline):.2f} % "
            f"when the difference is taken relative to s_j and {min(by_rrt):.2f}–{max(by_rrt):.2f} % "
            f"relative to p_RRT*; its stated {lo:.2f}–{hi:.2f} % matches the first, so our "
            "shortening is measured the same way.\n"
        )
    failed = [r for r in rep.records if not r.ok]
    if failed:
        lines.append("\n## Failed runs\n")
        lines += [f"- {r.scenario} seed {r.seed}: {r.error}" for r in failed]
        lines.append("")
    if "fig2" in figs:
        lines.append("\n## Convergence (Fig. 2)\n")
        lines.append(f"![Fig. 2: best Cr per iteration]({figs.pop('fig2')})\n")
    if "fig3" in figs:
        lines.append("\n## Paths (Fig. 3)\n")
        lines.append(
            "One representative seed per scenario (spline length nearest the median); "
            "p_RRT* green, diluted path red, spline blue with its knots.\n"
        )
        lines.append(f"![Fig. 3: paths]({figs.pop('fig3')})\n")
    if figs:
        lines.append("\n## Each scenario, closer\n")
        lines += [f"![{caption}]({path})\n" for caption, path in figs.items()]
    return "\n".join(lines)


def write_reproduction(rep: Reproduction, out: str | Path, *, figures: bool = True) -> dict[str, Path]:
    """Write ``table2.csv``, ``runs.csv``, ``table2.md``, the figures and ``report.md`` into ``out``.

    Returns
    -------
    dict of str to Path
        What was written, by role.
    """
    from . import figures as figs
    from .plotting import save_figure

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    written: dict[str, Path] = {}

    def text(role: str, name: str, content: str) -> None:
        path = folder / name
        path.write_text(content, encoding="utf-8")
        written[role] = path

    text("table2_csv", "table2.csv", table2_csv(rep.summaries))
    text("runs_csv", "runs.csv", runs_csv(rep.records))
    text("table2_md", "table2.md", table2_markdown(rep.summaries, rep.claims))
    inline: dict[str, str] = {}
    if figures:
        made = {
            "fig1": ("fig1_scenarios.png", figs.figure_scenarios(rep.scenarios)),
            "fig2": ("fig2_convergence.png", figs.figure_convergence(_convergence_inputs(rep))),
        }
        reps = [r for r in (rep.representative(sc.name) for sc in rep.scenarios) if r is not None]
        if reps:
            made["fig3"] = ("fig3_paths.png", figs.figure_paths(reps))
        for sc in rep.scenarios:
            result = rep.representative(sc.name)
            if result is not None:
                made[f"{sc.name}"] = (
                    f"paths/{_path_file(sc.name)}",
                    figs.figure_path(result, optimum=rep.optima.get(sc.name)),
                )
        for role, (name, fig) in made.items():
            save_figure(fig, folder / name)
            written[role] = folder / name
            inline[role] = name
    text("report", "report.md", report_markdown(rep, inline))
    return written


def _path_file(name: str) -> str:
    """``scenario-3-serpentine`` -> ``scenario-3.png``; other names keep their own."""
    parts = name.split("-")
    if len(parts) >= 2 and parts[0] == "scenario" and parts[1].isdigit():
        return f"scenario-{parts[1]}.png"
    return f"{name}.png"


def _convergence_inputs(rep: Reproduction) -> dict[str, list[FloatArray]]:
    """Histories of scenarios 1 and 6 (as in the paper), else of the first and last scenario."""
    names = [sc.name for sc in rep.scenarios]
    wanted = [n for n in names if n in ("scenario-1-bent", "scenario-6-gap")]
    if len(wanted) < 2:
        wanted = list(dict.fromkeys([names[0], names[-1]]))
    return {n: rep.histories(n) for n in wanted}


# -- the command line's helpers ----------------------------------------------------------
def parse_settings(items: Sequence[str]) -> dict[str, Any]:
    """``["rrt_iterations=600", "n_iter=20"]`` -> ``{"rrt_iterations": 600, "n_iter": 20}``.

    Values are read as YAML scalars (numbers, ``null``, ``true``).
    """
    out: dict[str, Any] = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise ValueError(f"a setting must read NAME=VALUE, got {item!r}")
        try:
            out[name.strip()] = yaml.safe_load(value)
        except yaml.YAMLError:
            raise ValueError(f"cannot read the value of setting {item!r}") from None
    return out


@contextmanager
def progress_bar(total: int, *, enabled: bool = True) -> Iterator[Callable[[RunRecord], None]]:
    """A rich progress bar on stderr; yields the ``callback`` for :func:`run_reproduction`."""
    if not enabled:
        yield lambda record: None
        return
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    with Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
    ) as bar:
        task = bar.add_task("reproducing", total=total)
        failed = 0

        def tick(record: RunRecord) -> None:
            nonlocal failed
            failed += not record.ok
            note = f", {failed} failed" if failed else ""
            bar.update(task, advance=1, description=f"{record.scenario} seed {record.seed}{note}")

        yield tick


def reproduce_to_folder(
    out: str | Path,
    scenarios: Sequence[Scenario] | None = None,
    *,
    seeds: int | Sequence[int] = 10,
    method: str = "paper",
    clearance: float = 0.0,
    jobs: int | None = None,
    progress: bool = True,
    **settings: Any,
) -> tuple[Reproduction, dict[str, Path]]:
    """Run :func:`run_reproduction` with a progress bar, then :func:`write_reproduction`."""
    scs = tuple(bundled_all() if scenarios is None else scenarios)
    n_seeds = seeds if isinstance(seeds, int) else len(seeds)
    with progress_bar(len(scs) * max(n_seeds, 0), enabled=progress) as tick:
        rep = run_reproduction(
            scs, seeds=seeds, method=method, clearance=clearance, jobs=jobs, callback=tick, **settings
        )
    return rep, write_reproduction(rep, out)
