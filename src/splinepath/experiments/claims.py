"""The paper's claims, each judged from the runs with a sentence that says why."""

from __future__ import annotations

import enum
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .records import RunRecord
from .summaries import PAPER_SHORTENING_PCT, ScenarioSummary, short_name as _short

#: claim (c): iterations "enough" when the best Cr improves by less than this
#: fraction between 80 % of the iterations and the last one (0.1 %: ~2 mm on a 2 m path)
CONVERGENCE_TOLERANCE = 1e-3

#: claim (c): share of the runs that must meet the tolerance for "confirmed"
CONVERGENCE_QUORUM = 0.9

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
    # Worded as the README words it: the runs that were NOT settled, counted directly.
    unsettled = len(gains) - settled
    enough = "are" if verdict is Verdict.CONFIRMED else "are not always"
    sentence = (
        f"{verdict.value.capitalize()}: {n_iter} iterations {enough} enough — the best Cr still "
        f"improves by more than {_pct(100 * CONVERGENCE_TOLERANCE)} between iterations {at80} and "
        f"{n_iter} in {unsettled} of {len(gains)} runs (median gain {_pct(100 * float(np.median(values)))}, "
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
