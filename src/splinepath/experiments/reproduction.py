"""The paper's Table 2 and Figs. 1-3 as distributions over seeds, run through the engine.

:func:`run_reproduction` builds a grid (scenarios x one splinepath method x
seeds 1..N, the seeds passed to :func:`splinepath.plan` as they are), runs it
into a store (:mod:`.runner`, resumable) and reads back a
:class:`Reproduction`: one :class:`~.records.RunRecord` per (scenario,
seed), Table 2 (:func:`~.summaries.summarize`), the claims
(:func:`~.claims.assess_claims`) and what the figures need, drawn from the
runs' stored arrays. :func:`reproduction_from_store` rebuilds the same from a
store alone (``splinepath report``).
"""

from __future__ import annotations

import json
import tempfile
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..io.plotting import PlanDrawing
from ..methods import METHODS
from ..world.scenario import Scenario, bundled_all
from .claims import Claim, assess_claims
from .grid import SEED_AS_GIVEN, Grid, PlannerSpec, world_sha256
from .records import RunRecord, RunStatus
from .runner import Callback, GridRun, default_jobs, run_grid
from .store import Store, StoredRun, StoreError
from .summaries import ScenarioSummary, summarize
from .._types import FloatArray


#: file name of the store in a reproduction's folder
STORE_NAME = "runs.sqlite"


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
    optima : dict of str to float or None
        Exact shortest length per scenario (None when there is none).
    optimum_paths : dict of str to ndarray, shape (M, 2)
    records : tuple of RunRecord
        One per (scenario, seed), in scenario then seed order.
    summaries : tuple of ScenarioSummary
    claims : tuple of Claim
    drawings : dict of str to PlanDrawing
        The representative run of each scenario (:meth:`representative`).
    history_by_scenario : dict of str to tuple of ndarray
        Best Cr per iteration of each successful run, seed order.
    jobs : int
        Workers used.
    wall_time_s : float, seconds
    where : str
        Where the runs ran (``"2 local processes"``, ...).
    resumed : int
        Runs found already in the store.
    store : Path or None
    """

    scenarios: tuple[Scenario, ...]
    seeds: tuple[int, ...]
    method: str
    clearance: float
    settings: Mapping[str, Any]
    optima: Mapping[str, float | None]
    records: tuple[RunRecord, ...]
    summaries: tuple[ScenarioSummary, ...]
    claims: tuple[Claim, ...]
    drawings: Mapping[str, PlanDrawing] = field(repr=False)
    history_by_scenario: Mapping[str, tuple[FloatArray, ...]] = field(repr=False)
    optimum_paths: Mapping[str, FloatArray] = field(repr=False, default_factory=dict)
    jobs: int = 1
    wall_time_s: float = 0.0
    where: str = "this process"
    resumed: int = 0
    store: Path | None = None

    @property
    def n_failed(self) -> int:
        return sum(not r.ok for r in self.records)

    def representative(self, scenario: str) -> PlanDrawing | None:
        """The run whose spline length is nearest the scenario's median (smaller seed on ties)."""
        return self.drawings.get(scenario)

    def histories(self, scenario: str) -> list[FloatArray]:
        """Best Cr per iteration of each successful run of ``scenario``, seed order."""
        return list(self.history_by_scenario.get(scenario, ()))


def _representative(records: Sequence[RunRecord]) -> RunRecord | None:
    runs = [r for r in records if r.ok and r.length_spline is not None]
    if not runs:
        return None
    median = float(np.median([r.length_spline for r in runs if r.length_spline is not None]))
    return min(runs, key=lambda r: (abs((r.length_spline or 0.0) - median), r.seed))


def record_of(run: StoredRun) -> RunRecord:
    """The :class:`RunRecord` of a stored splinepath run."""
    details = dict(run.details)
    return RunRecord(
        scenario=run.world,
        seed=run.seed,
        status=RunStatus(run.status),
        error=run.error,
        optimum=run.optimum,
        times=dict(run.times),
        **details,
    )


def drawing_of(run: StoredRun, world: Scenario, arrays: Mapping[str, FloatArray]) -> PlanDrawing:
    """The :class:`PlanDrawing` of a stored splinepath run."""
    d = run.details
    clearance, shape = PlannerSpec(run.planner, run.kind, run.settings, run.budget).clearance_in(world)
    method = str(d.get("method", run.planner))
    # the front-end that ran: the certified method's planner setting (its default unless set), RRT* otherwise
    known = METHODS.get(method)
    default = getattr(known.settings, "planner", "rrt_star") if known is not None else "rrt_star"
    return PlanDrawing(
        scenario=world,
        method=method,
        seed=run.seed,
        rrt_path=arrays["rrt"],
        seed_path=arrays["diluted"],
        dense_path=arrays["path"],
        knots=arrays["knots"],
        witness=arrays.get("witness"),
        collision_free=bool(run.certified),
        status=run.status,
        length=float(run.length or 0.0),
        cr=None if d.get("cr") is None else float(d["cr"]),
        clearance=clearance,
        clearance_shape=shape,
        max_penetration=float(d.get("max_penetration") or 0.0),
        front_end=str(run.settings.get("planner", default)),
        optimum=None if run.optimum is None else float(run.optimum),
    )


def reproduction_grid(
    scenarios: Sequence[Scenario], seeds: Sequence[int], method: str, clearance: float | None,
    settings: Mapping[str, Any],
) -> Grid:
    """The grid of a reproduction: one planner (the method), the seeds as given; ``clearance`` (None:
    each scenario's robot's) over the scenarios' ``robot:`` sections, as any setting is."""
    extra: dict[str, Any] = {} if clearance is None else {"clearance": float(clearance)}
    spec = PlannerSpec.splinepath(method, **{**extra, **dict(settings)})
    return Grid(tuple(scenarios), (spec,), tuple(int(s) for s in seeds), seed_policy=SEED_AS_GIVEN)


def read_reproduction(store: Store, grid: Grid, *, run: GridRun | None = None) -> Reproduction:
    """The :class:`Reproduction` of ``grid`` from the runs in ``store``."""
    tasks = grid.tasks()
    stored = store.runs([t.key for t in tasks])
    if len(stored) != len(tasks):
        missing = len(tasks) - len(stored)
        why = "" if run is None or not run.lost else f" (e.g. {run.lost[0][1]})"
        raise StoreError(
            f"{missing} of {len(tasks)} runs are not in {store.path}{why}; run the same command again to resume"
        )
    spec = grid.planners[0]
    settings = {k: v for k, v in spec.settings.items() if k not in ("method", "clearance")}
    records = tuple(record_of(r) for r in stored)
    by_world = {r.world: r for r in stored}  # any run of the world: its optimum is the same
    optima = {w.name: (by_world[w.name].optimum if w.name in by_world else None) for w in grid.worlds}
    summaries = summarize(records, [w.name for w in grid.worlds], optima)
    drawings: dict[str, PlanDrawing] = {}
    histories: dict[str, tuple[FloatArray, ...]] = {}
    optimum_paths: dict[str, FloatArray] = {}
    for w in grid.worlds:
        runs = [(r, s) for r, s in zip(records, stored) if r.scenario == w.name]
        hs = []
        for rec, s in runs:
            if rec.ok:
                hs.append(store.arrays(s.id, ["history"])["history"])
        histories[w.name] = tuple(hs)
        best = _representative([r for r, _ in runs])
        if best is not None:
            s = next(s for r, s in runs if r is best)
            drawings[w.name] = drawing_of(s, w, store.arrays(s.id))
        _, _, path = store.optimum(world_sha256(w), *spec.clearance_in(w))
        if path is not None:
            optimum_paths[w.name] = path
    return Reproduction(
        scenarios=grid.worlds,
        seeds=grid.seeds,
        method=str(spec.settings.get("method", "paper")),
        clearance=spec.clearance,
        settings=settings,
        optima=optima,
        records=records,
        summaries=summaries,
        claims=assess_claims(records, summaries),
        drawings=drawings,
        history_by_scenario=histories,
        optimum_paths=optimum_paths,
        jobs=run.workers if run is not None else 0,
        wall_time_s=run.wall_time_s if run is not None else 0.0,
        where=run.where if run is not None else "earlier runs (read back from the store)",
        resumed=run.skipped if run is not None else len(tasks),
        store=store.path,
    )


def _grid_to_meta(grid: Grid) -> str:
    spec = grid.planners[0]
    return json.dumps({
        "worlds": [world_sha256(w) for w in grid.worlds],
        "planner": {"name": spec.name, "kind": spec.kind, "settings": dict(spec.settings), "budget": dict(spec.budget)},
        "seeds": list(grid.seeds),
        "seed_policy": grid.seed_policy,
    }, sort_keys=True)


def reproduction_from_store(store: Store) -> Reproduction | None:
    """The reproduction a store was written for (None when it holds another kind of grid)."""
    text = store.meta("reproduction")
    if text is None:
        return None
    data = json.loads(text)
    p = data["planner"]
    spec = PlannerSpec(p["name"], p["kind"], p["settings"], p["budget"])
    grid = Grid(tuple(store.world(sha) for sha in data["worlds"]), (spec,), tuple(data["seeds"]), data["seed_policy"])
    rep = read_reproduction(store, grid)
    last = json.loads(store.meta("reproduction_run") or "{}")  # how the last reproduce ran, for the header
    return Reproduction(**{
        **rep.__dict__,
        "where": str(last.get("where", rep.where)),
        "jobs": int(last.get("jobs", rep.jobs)),
        "wall_time_s": float(last.get("wall_time_s", 0.0)),
        "resumed": int(last.get("resumed", 0)),
    })


def seed_tuple(seeds: int | Sequence[int]) -> tuple[int, ...]:
    """``N`` -> seeds ``1 .. N``; a sequence as it is."""
    if isinstance(seeds, bool):
        raise ValueError(f"seeds must be a count or a list of seeds, got {seeds!r}")
    if isinstance(seeds, (int, np.integer)):
        return tuple(range(1, int(seeds) + 1))
    return tuple(int(s) for s in seeds)


def run_reproduction(
    scenarios: Sequence[Scenario] | None = None,
    *,
    seeds: int | Sequence[int] = 10,
    method: str = "paper",
    clearance: float | None = None,
    jobs: int | None = None,
    callback: Callback | None = None,
    store: str | Path | None = None,
    dask: str | None = None,
    **settings: Any,
) -> Reproduction:
    """Run every scenario with every seed (resuming from ``store``) and build Table 2 and the claims.

    Parameters
    ----------
    scenarios : sequence of Scenario, optional
        Default: the six bundled scenarios. Names must be unique.
    seeds : int or sequence of int
        ``N`` means the seeds ``1 .. N``; passed to :func:`splinepath.plan` as they are.
    method : str
        Passed to :func:`splinepath.plan`.
    clearance : float, metres
        Passed to :func:`splinepath.plan` and to the exact optimum.
    jobs : int, optional
        Worker processes (default: all cores); 1 runs in this process.
    callback : callable, optional
        ``callback(task, outcome)`` as each run is written: a progress bar's hook.
    store : str or Path, optional
        The SQLite store; runs already there are not run again. Default: a
        temporary file, removed afterwards.
    dask : str, optional
        ``"local"`` or a scheduler address (see :func:`~.runner.run_grid`).
    **settings
        Passed to :func:`splinepath.plan` (e.g. ``rrt_iterations=600``).

    Returns
    -------
    Reproduction
    """
    scs = tuple(bundled_all() if scenarios is None else scenarios)
    if not scs:
        raise ValueError("no scenario to reproduce")
    seed_list = seed_tuple(seeds)
    grid = reproduction_grid(scs, seed_list, method, clearance, settings)
    n_jobs = default_jobs() if jobs is None else int(jobs)
    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix="splinepath-") as tmp:
        path = Path(tmp) / STORE_NAME if store is None else Path(store)
        with Store(path) as db:
            db.set_meta("reproduction", _grid_to_meta(grid))
            run = run_grid(grid, db, jobs=n_jobs, dask=dask, callback=callback)
            rep = read_reproduction(db, grid, run=run)
            rep = Reproduction(**{**rep.__dict__, "wall_time_s": time.perf_counter() - t0})
            db.set_meta("reproduction_run", json.dumps(
                {"where": rep.where, "jobs": rep.jobs, "wall_time_s": rep.wall_time_s, "resumed": rep.resumed}
            ))
    keep = None if store is None else Path(store)
    return Reproduction(**{**rep.__dict__, "store": keep})
