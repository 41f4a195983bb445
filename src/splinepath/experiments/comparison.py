"""Issue 14's comparison on the engine: every registered planner, raw and as the seed of the certified fit.

One task is (world, planner, seed). :func:`compare_planner` (the grid's
planner kind :data:`KIND`) runs, on one :class:`~splinepath.world.collision.CollisionChecker`
of the world:

1. **raw**: the planner of :data:`splinepath.planners.PLANNERS` with its
   budget of :func:`comparison_budget` and the task's seed. Its polyline is judged
   again here, not taken on the planner's word: it reaches the goal when it
   starts and ends exactly at start and goal, and it is *certified* when
   moreover every segment passes ``checker.segments_valid`` (the exact
   segment test; a polyline is its own continuous curve). A planner that
   answers with a curve (``PlannerResult.certificate`` set, as GCS's) is
   certified when that certificate is. The exact smallest clearance of the
   polyline (``checker.clearance_of_segments``) is kept;
2. **smoothed**: :func:`splinepath.plan` with ``planner=NAME`` and the same
   budget and seed: the planner runs again inside ``plan`` (with the same
   seed its polyline is the raw one, except OMPL's, whose random stream is
   process-wide; ``smoothed_same_seed`` says which), is shortcut, pulled
   taut and fitted, and the curve is certified or not by
   :func:`~splinepath.verify.certificate.certify`. Run only when the raw polyline is
   certified (without one ``plan`` has nothing to fit: ``smoothed_status``
   ``no_seed``).

The store's columns of a comparison run (:mod:`.store`): ``status`` is the
raw planner's status (``found``, ``budget_exhausted``, ``local_minimum``,
``diverged``, ``no_path``, ``invalid_start``/``invalid_goal``; ``failed`` when
it raised); ``length``, ``ratio``, ``certified``, ``clearance`` and
``max_curvature`` are the smoothed curve's (NULL without one); the raw
polyline's are in ``details`` (``raw_*``), with ``smoothed_status``, the
reasons, and the peer versions (``version_*``) of :func:`peer_versions`.
Times: ``times["raw"]`` the planner alone, ``times["smoothed"]`` the whole
``plan`` call (its own planner run included), ``time_total`` both.

Budgets (:func:`comparison_budget`, read from the planners' records) are
equal where the unit is the same: 2000 iterations / samples for the sampling
family (RRT*, RRT, PRM*); one time cap for the time-capped ones (OMPL's
three). The others keep their own documented defaults, in units that do not
compare (potential-field steps, CHOMP iterations, TrajOpt QP solves, grid
expansions); :func:`budget_note` says so for each, from its record.
"""

from __future__ import annotations

import importlib.metadata
import math
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..errors import NoPathExists, NoPathFound, SettingsError
from ..world.scenario import DEFAULT_CLEARANCE_SHAPE, Scenario, bundled_all
from .grid import WARM_UP_WORLD, Grid, PlannerSpec, RunOutcome
from .store import StoredRun
from .._types import FloatArray


#: the grid's planner kind (an import path, so that local processes and Dask workers load it)
KIND = "splinepath.experiments.comparison:compare_planner"

#: sampling budget shared by RRT*, RRT and PRM* (iterations / samples)
SAMPLING_BUDGET = 2000
#: time cap of OMPL's planners, seconds
OMPL_CAP_S = 0.5

def __getattr__(name: str) -> Any:
    """``BUDGETS`` (planner -> its comparison budget and unit), as earlier versions listed it: derived
    from the planners' records now (:func:`comparison_budget`)."""
    if name == "BUDGETS":
        from ..planners.registry import PLANNERS

        return {p: (comparison_budget(p), info.budget_unit) for p, info in PLANNERS.items()}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def comparison_budget(planner: str) -> float | int | None:
    """The comparison's budget of registered ``planner``, from its record: :data:`SAMPLING_BUDGET` for the
    sampling family, :data:`OMPL_CAP_S` for a time-capped one, None (its own default) for the others."""
    from ..planners.registry import planner_info

    info = planner_info(planner)
    if info.family == "sampling":
        return SAMPLING_BUDGET
    if info.budget_is_time:
        return OMPL_CAP_S
    return None


#: generated families of the comparison and the parameters of their worlds
FAMILIES: Mapping[str, Mapping[str, Any]] = {
    "balls_and_walls": {},
    "narrow_tunnels": {},
    "branching_corridors": {},
    "forest": {"n": 120},
    "maze": {"n": 6},
    "office": {},
}

#: the label of the six bundled scenarios in the summary
PAPER_FAMILY = "paper's six"

#: an open unit square: how :func:`available_planners` probes a planner
PROBE_WORLD = Scenario.from_dict({"name": "probe", "domain": [0.0, 0.0, 1.0, 1.0],
                                  "start": [0.1, 0.5], "goal": [0.9, 0.5], "obstacles": []})


def budget_of(planner: str) -> float | int | None:
    """The comparison's budget of ``planner`` (None: its own default; :func:`comparison_budget`)."""
    return comparison_budget(planner)


def budget_note(planner: str) -> str:
    """``"2000 iterations"``, ``"0.5 seconds"``, ``"its default, 100 QP solves"``, ... (from the registry)."""
    from ..planners.registry import planner_info

    info = planner_info(planner)
    value = comparison_budget(planner)
    return info.describe_budget(value) if value is not None else f"its default, {info.describe_budget()}"


def _version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "absent"


#: distribution -> the ``details`` key of its version
PEERS: Mapping[str, str] = {
    "splinepath": "version_splinepath", "numpy": "version_numpy", "scipy": "version_scipy",
    "ompl": "version_ompl", "drake": "version_drake",
}


def peer_versions() -> dict[str, str]:
    """``{"version_splinepath": "0.1.0", "version_ompl": "2.0.1", "version_drake": "absent", ...}``."""
    return {key: _version(dist) for dist, key in PEERS.items()}


def available_planners(names: Iterable[str] | None = None) -> tuple[list[str], dict[str, str]]:
    """The registered planners that run here, and those that do not with the reason.

    Each is probed once on :data:`PROBE_WORLD` with a tiny budget: a planner
    whose optional extra is missing says so with a
    :class:`~splinepath.errors.SettingsError` (or an ImportError) and is left
    out with that sentence; any other outcome keeps it.
    """
    from ..world.collision import CollisionChecker
    from ..planners import PLANNERS, get_planner

    checker = CollisionChecker(PROBE_WORLD)
    keep: list[str] = []
    skipped: dict[str, str] = {}
    for name in (list(PLANNERS) if names is None else list(names)):
        fn = get_planner(name)
        small = _small_budget(name)
        try:
            fn(checker, PROBE_WORLD.start, PROBE_WORLD.goal, rng=0, budget=small)
        except (ImportError, SettingsError) as exc:
            skipped[name] = str(exc)
            continue
        except Exception:  # noqa: BLE001 - a planner that fails the probe otherwise still runs (and says so)
            pass
        keep.append(name)
    return keep, skipped


def _small_budget(name: str) -> float | int | None:
    b = budget_of(name)
    if b is None:
        return None
    return 0.05 if isinstance(b, float) else 50


def planner_spec(name: str, *, clearance: float = 0.0, budget: float | int | None = None) -> PlannerSpec:
    """The grid's :class:`PlannerSpec` of registered planner ``name`` (budget of :func:`comparison_budget` by default)."""
    b = comparison_budget(name) if budget is None else budget
    return PlannerSpec(name, KIND, {"planner": name, "clearance": float(clearance)},
                       {} if b is None else {"budget": b})


def generated_worlds(per_family: int, families: Mapping[str, Mapping[str, Any]] = FAMILIES) -> list[Scenario]:
    """``per_family`` worlds of each family (seeds 0 .. per_family - 1), named ``<family>-<seed>``."""
    from ..world.generate import generate

    return [replace(generate(kind, seed=s, **params), name=f"{kind}-{s}")
            for kind, params in families.items() for s in range(per_family)]


def comparison_worlds(per_family: int = 4, extra: Sequence[Scenario] = ()) -> list[Scenario]:
    """The six bundled scenarios, ``per_family`` worlds of each generated family, then ``extra``."""
    return [*bundled_all(), *generated_worlds(per_family), *extra]


def comparison_grid(worlds: Sequence[Scenario], planners: Sequence[str], seeds: Sequence[int]) -> Grid:
    """worlds x planners (:func:`planner_spec`) x seeds."""
    return Grid(tuple(worlds), tuple(planner_spec(p) for p in planners), tuple(int(s) for s in seeds))


# -- one run -------------------------------------------------------------------------
_WARM: set[str] = set()


def _warm(name: str, budget: float | int | None) -> None:
    """Run ``name`` raw and through ``plan`` once on a tiny world, untimed (numba compiles, caches load)."""
    if name in _WARM:
        return
    _WARM.add(name)
    try:
        _raw_and_smoothed(WARM_UP_WORLD, name, 0, budget, 0.0, DEFAULT_CLEARANCE_SHAPE)
    except Exception:  # noqa: BLE001 - warming is best effort
        pass


def _plan_kwargs(name: str, budget: float | int | None) -> dict[str, Any]:
    """plan()'s settings that run ``name`` once at ``budget`` (no doubling), as the raw run had it."""
    from ..methods.certified.settings import CertifiedSettings

    return {"planner": name} if budget is None else CertifiedSettings.held_budget(name, budget)


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _raw_and_smoothed(
    world: Scenario, name: str, seed: int, budget: float | int | None, clearance: float, shape: str,
) -> RunOutcome:
    from ..world.collision import CollisionChecker
    from ..pipeline import plan
    from ..planners import PlannerStatus, get_planner

    details: dict[str, Any] = {"planner": name, "budget_note": budget_note(name), **peer_versions()}
    arrays: dict[str, FloatArray] = {}
    checker = CollisionChecker(world, clearance=clearance, clearance_shape=shape)
    start, goal = np.asarray(world.start, dtype=float), np.asarray(world.goal, dtype=float)
    t0 = time.perf_counter()
    try:
        res = get_planner(name)(checker, world.start, world.goal, rng=seed, budget=budget)
    except Exception as exc:  # noqa: BLE001 - a planner that raises is a row
        t_raw = time.perf_counter() - t0
        details.update(raw_certified=False, raw_reaches_goal=False, smoothed_status="no_seed")
        return RunOutcome(status="failed", error=f"{type(exc).__name__}: {exc}",
                          times={"raw": t_raw, "total": t_raw}, details=details)
    t_raw = time.perf_counter() - t0
    path = np.asarray(res.path, dtype=np.float64).reshape(-1, 2)
    reaches = bool(path.shape[0] >= 2 and np.array_equal(path[0], start) and np.array_equal(path[-1], goal))
    seg_valid = bool(path.shape[0] >= 2 and checker.segments_valid(path[:-1], path[1:]).all())
    raw_clear = float(checker.clearance_of_segments(path[:-1], path[1:]).min()) if path.shape[0] >= 2 else None
    cert = getattr(res, "certificate", None)
    if cert is not None:  # a planner whose answer is a curve (GCS): judged by the certificate
        raw_certified = reaches and bool(cert.collision_free)
        details["raw_curve_certified"] = bool(cert.collision_free)
    else:
        raw_certified = reaches and seg_valid
    details.update(
        raw_status=res.status.value, raw_reason=res.reason, raw_points=int(path.shape[0]),
        raw_length=_finite(res.length), raw_reaches_goal=reaches, raw_segments_valid=seg_valid,
        raw_certified=raw_certified, raw_clearance=raw_clear, raw_iterations=res.iterations,
        # a planner's FOUND must mean a certified polyline, and a certified one must be FOUND
        raw_status_honest=(res.status is PlannerStatus.FOUND) == raw_certified,
    )
    if path.shape[0]:
        arrays["raw"] = np.ascontiguousarray(path)
    times = {"raw": t_raw}
    if not raw_certified:
        details["smoothed_status"] = "no_seed"
        times["total"] = t_raw
        return RunOutcome(status=res.status.value, times=times, details=details, arrays=arrays)
    t1 = time.perf_counter()
    try:
        p = plan(world, method="certified", seed=seed, clearance=clearance, clearance_shape=shape,
                 **_plan_kwargs(name, budget))
    except (NoPathFound, NoPathExists) as exc:
        t_s = time.perf_counter() - t1
        details.update(smoothed_status="no_seed", smoothed_error=f"{type(exc).__name__}: {exc}")
        return RunOutcome(status=res.status.value, times={**times, "smoothed": t_s, "total": t_raw + t_s},
                          details=details, arrays=arrays)
    except Exception as exc:  # noqa: BLE001 - the fit failed: data, not a crash
        t_s = time.perf_counter() - t1
        details.update(smoothed_status="failed", smoothed_error=f"{type(exc).__name__}: {exc}")
        return RunOutcome(status=res.status.value, times={**times, "smoothed": t_s, "total": t_raw + t_s},
                          details=details, arrays=arrays)
    t_s = time.perf_counter() - t1
    seed_path = np.asarray(p.front_end.path, dtype=np.float64)
    details.update(
        smoothed_status=p.status.value,
        smoothed_same_seed=bool(seed_path.shape == path.shape and np.array_equal(seed_path, path)),
        smoothed_max_penetration=float(p.metrics.max_penetration),
    )
    arrays["knots"] = np.ascontiguousarray(p.knots, dtype=np.float64)
    return RunOutcome(
        status=res.status.value,
        times={**times, "smoothed": t_s, "total": t_raw + t_s},
        length=float(p.metrics.length),
        certified=bool(p.collision_free),
        clearance=float(p.metrics.min_clearance),
        max_curvature=_finite(float(p.metrics.max_curvature)),
        details=details,
        arrays=arrays,
    )


def compare_planner(
    scenario: Scenario, *, seed: int, settings: Mapping[str, Any], budget: Mapping[str, Any]
) -> RunOutcome:
    """The grid's planner :data:`KIND`: one (world, planner, seed), raw and smoothed (see the module's doc).

    ``settings``: ``planner`` (a key of :data:`splinepath.planners.PLANNERS`),
    ``clearance`` and ``clearance_shape``; ``budget``: ``{"budget": B}`` or
    empty (the planner's default). The first run of a planner in a process
    is preceded by an untimed one on a tiny world.
    """
    name = str(settings["planner"])
    b = budget.get("budget")
    clearance = float(settings.get("clearance", 0.0))
    shape = str(settings.get("clearance_shape") or DEFAULT_CLEARANCE_SHAPE)
    _warm(name, b)
    return _raw_and_smoothed(scenario, name, int(seed), b, clearance, shape)


# -- the summary ---------------------------------------------------------------------
def family_of(world: str) -> str:
    """The summary's family: :data:`PAPER_FAMILY` for the bundled six, else the name without ``-<seed>``."""
    if world.startswith("scenario-"):
        return PAPER_FAMILY
    head, sep, tail = world.rpartition("-")
    return head if sep and tail.isdigit() and head else world


@dataclass(frozen=True)
class CompareRow:
    """One (family, planner) of the table.

    Attributes
    ----------
    family, planner : str
    runs : int
    found : int
        Raw polylines certified (start to goal, every segment valid by the exact test).
    claimed_found : int
        Raw runs whose planner said ``found`` (equal to ``found`` when every status is honest).
    smoothed : int
        Runs whose smoothed curve is certified.
    raw_ratio, smoothed_ratio : float or None
        Median length over the exact optimum: of the certified raw polylines, of the certified curves.
    raw_time, smoothed_time : float or None, seconds
        Median time of the planner alone (all runs), of ``plan`` (runs with a smoothed attempt).
    smoothed_curvature : float or None, 1/m
        Median largest curvature of the certified curves.
    statuses : dict of str to int
    """

    family: str
    planner: str
    runs: int
    found: int
    claimed_found: int
    smoothed: int
    raw_ratio: float | None
    smoothed_ratio: float | None
    raw_time: float | None
    smoothed_time: float | None
    smoothed_curvature: float | None
    statuses: Mapping[str, int]


def _median(values: Iterable[float | None]) -> float | None:
    v = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    return float(np.median(v)) if v else None


def summarize_comparison(
    runs: Sequence[StoredRun], by_family: bool = True, *, families: Sequence[str] = (), planners: Sequence[str] = (),
) -> list[CompareRow]:
    """One :class:`CompareRow` per (family, planner) (per planner, family ``"all"``, when not ``by_family``).

    Ordered by ``families`` then ``planners`` (the names not listed after, by name).
    """
    groups: dict[tuple[str, str], list[StoredRun]] = {}

    def order(names: Sequence[str], name: str) -> tuple[int, str]:
        return (list(names).index(name), "") if name in names else (len(names), name)

    for r in sorted(runs, key=lambda r: (order(families, family_of(r.world)), order(planners, r.planner), r.id)):
        fam = family_of(r.world) if by_family else "all"
        groups.setdefault((fam, r.planner), []).append(r)
    out = []
    for (fam, planner), rs in groups.items():
        found = [r for r in rs if r.details.get("raw_certified")]
        cert = [r for r in rs if r.certified]
        statuses: dict[str, int] = {}
        for r in rs:
            statuses[r.status] = statuses.get(r.status, 0) + 1
        out.append(CompareRow(
            family=fam, planner=planner, runs=len(rs), found=len(found),
            claimed_found=sum(r.status == "found" for r in rs), smoothed=len(cert),
            raw_ratio=_median(r.details["raw_length"] / r.optimum for r in found
                              if r.optimum and r.details.get("raw_length") is not None),
            smoothed_ratio=_median(r.ratio for r in cert),
            raw_time=_median(r.times.get("raw") for r in rs),
            smoothed_time=_median(r.times.get("smoothed") for r in rs),
            smoothed_curvature=_median(r.max_curvature for r in cert),
            statuses=dict(sorted(statuses.items())),
        ))
    return out


def _f(x: float | None, fmt: str) -> str:
    return "—" if x is None else format(x, fmt)


def comparison_markdown(rows: Sequence[CompareRow], *, family_column: bool = True) -> str:
    """The table: success, length / optimum raw and smoothed, share certified raw and smoothed, median times."""
    head = ["family"] if family_column else []
    head += ["planner", "runs", "success (raw)", "length / opt. raw", "length / opt. smoothed",
             "certified raw", "certified smoothed", "time raw s", "time plan() s"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        cells = [r.family] if family_column else []
        cells += [
            r.planner, str(r.runs), f"{100 * r.found / r.runs:.0f} %",
            _f(r.raw_ratio, ".3f"), _f(r.smoothed_ratio, ".4f"),
            f"{r.found}/{r.runs}", f"{r.smoothed}/{r.runs}",
            _f(r.raw_time, ".3f"), _f(r.smoothed_time, ".3f"),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def status_markdown(rows: Sequence[CompareRow]) -> str:
    """Per row: the raw planners' statuses (counts) and runs whose smoothed curve is certified."""
    lines = ["| planner | runs | raw statuses | claimed found | certified raw | certified smoothed |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        st = ", ".join(f"{k} {v}" for k, v in r.statuses.items())
        lines.append(f"| {r.planner} | {r.runs} | {st} | {r.claimed_found} | {r.found} | {r.smoothed} |")
    return "\n".join(lines)


def versions_line(runs: Sequence[StoredRun]) -> str:
    """The peer versions found in the rows, e.g. ``splinepath 0.1.0, numpy 2.4.6, ompl 2.0.1, drake absent``."""
    seen: dict[str, set[str]] = {}
    for r in runs:
        for dist, key in PEERS.items():
            seen.setdefault(dist, set()).add(str(r.details.get(key, "?")))
    return ", ".join(f"{dist} {'/'.join(sorted(v))}" for dist, v in seen.items())


__all__ = [
    "comparison_budget",
    "FAMILIES",
    "KIND",
    "CompareRow",
    "available_planners",
    "budget_note",
    "budget_of",
    "compare_planner",
    "comparison_grid",
    "comparison_markdown",
    "comparison_worlds",
    "family_of",
    "generated_worlds",
    "peer_versions",
    "planner_spec",
    "status_markdown",
    "summarize_comparison",
    "versions_line",
]

