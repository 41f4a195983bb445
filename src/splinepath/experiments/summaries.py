"""Table 2: the runs of each scenario aggregated (median, min, max), beside the paper's own row."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..planners.exact.optimum import OptimalPath
from .records import STAGES, RunRecord


#: the paper's claim (a): the spline is this much shorter than p_RRT*, per cent.
#: Its Table 2 gives these ends when the difference is taken relative to s_j,
#: (p_RRT* - s_j) / s_j: 0.77 % (scenario 1) and 4.80 % (scenario 5); relative
#: to p_RRT* they would read 0.77 % and 4.58 %. :func:`shortening_pct` follows the paper.
PAPER_SHORTENING_PCT = (0.77, 4.80)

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
    records: Sequence[RunRecord],
    scenario_names: Sequence[str],
    optima: Mapping[str, OptimalPath | float | None],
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
                optimum=None if best is None else (best if isinstance(best, float) else float(best.length)),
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


def short_name(name: str) -> str:
    """``scenario-3-serpentine`` -> ``3 serpentine``."""
    if name.startswith("scenario-"):
        return name.removeprefix("scenario-").replace("-", " ", 1)
    return name
