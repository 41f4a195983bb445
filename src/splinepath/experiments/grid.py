"""The grid of an experiment: worlds x planners x seeds, and how one cell runs.

A :class:`PlannerSpec` names a planner of the registry :data:`PLANNERS`
(``kind``), with its settings and its budget; a :class:`Grid` crosses worlds,
planners and seeds into :class:`Task` s. A task is plain, picklable data, so
it runs the same in this process, in a local process pool or on a Dask
worker; :func:`execute` runs it there and returns a :class:`RunOutcome`
(plain data again) for the client to store.

A planner of the registry is a callable ``(scenario, *, seed, settings,
budget) -> RunOutcome``. The only one today is ``"splinepath"``
(:func:`splinepath_planner`, the ``method`` setting picks ``"paper"`` or
``"certified"``); a comparison planner (OMPL, ...) is one more entry, and the
store does not change. A kind may also name a callable by import path,
``"package.module:function"``: it is imported where the task runs, so a
planner outside this package reaches local processes and Dask workers alike.

Seeds: each task's ``plan_seed`` (the int the planner gets) is a function of
(world, planner name, seed) alone — with :data:`SEED_DERIVED` it is drawn from
``numpy.random.SeedSequence`` of those three, with :data:`SEED_AS_GIVEN` it
is the grid's seed itself (the reproduction keeps the paper's seeds 1..N so
that its tables stay comparable across versions). Either way, every column
but host, date and times is the same whichever way the grid ran.
"""

from __future__ import annotations

import hashlib
import json
import math
import platform
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import datetime, timezone
from typing import Any, Protocol

import numpy as np

from ..errors import SplinepathError
from ..methods import DEFAULT_METHOD
from ..request import parse_settings as parse_settings  # its home of earlier versions
from ..world.scenario import Scenario
from .._types import FloatArray


#: how a task's planner seed is made from the grid's seed
SEED_DERIVED = "derived"
SEED_AS_GIVEN = "as_given"
SEED_POLICIES = (SEED_DERIVED, SEED_AS_GIVEN)


def world_json(scenario: Scenario) -> str:
    """The canonical JSON text of a world (sorted keys, no spaces): what its hash is of."""
    return json.dumps(scenario.to_dict(), sort_keys=True, separators=(",", ":"))


def world_sha256(scenario: Scenario) -> str:
    """sha256 (hex) of :func:`world_json`: two worlds with the same hash are the same world."""
    return hashlib.sha256(world_json(scenario).encode("utf-8")).hexdigest()


def canonical(data: Mapping[str, Any]) -> str:
    """Settings or a budget as canonical JSON (sorted keys)."""
    return json.dumps(dict(data), sort_keys=True, separators=(",", ":"))


def world_family(name: str) -> str:
    """A world's family for the report: its name without a trailing ``-<number>``.

    ``forest-40-7`` -> ``forest-40``; the bundled ``scenario-3-serpentine`` is
    its own family.
    """
    head, sep, tail = name.rpartition("-")
    return head if sep and tail.isdigit() and head else name


@dataclass(frozen=True)
class PlannerSpec:
    """One planner of a grid: a registry entry with its settings and budget.

    Attributes
    ----------
    name : str
        The label in the store and the report (unique in a grid); it also
        seeds the runs (see :func:`derive_seed`).
    kind : str
        Key of :data:`PLANNERS`.
    settings : mapping of str to JSON scalars
        For ``"splinepath"``: ``method``, ``clearance``, ``clearance_shape``
        and any field of the method's settings.
    budget : mapping of str to JSON scalars
        The planner's budget, kept apart from its settings in the store (for
        ``"splinepath"``: settings such as ``rrt_iterations`` or ``n_iter``,
        passed to :func:`splinepath.plan` as well).
    """

    name: str
    kind: str = "splinepath"
    settings: Mapping[str, Any] = field(default_factory=dict)
    budget: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def splinepath(
        cls, method: str, *, name: str | None = None, budget: Mapping[str, Any] | None = None, **settings: Any
    ) -> PlannerSpec:
        """A splinepath method as a planner: ``PlannerSpec.splinepath("paper", n_iter=50)``."""
        return cls(name or method, "splinepath", {"method": method, **settings}, dict(budget or {}))

    @property
    def clearance(self) -> float:
        """The clearance its settings name, metres (0 when they name none; see :meth:`clearance_in`)."""
        return float(self.settings.get("clearance", 0.0))

    def clearance_in(self, world: Scenario) -> tuple[float, str]:
        """The clearance (metres) and its shape the planner keeps in ``world``, with which its exact
        optimum is computed: a splinepath method's are its request's (the world's ``robot:`` section
        under these settings: radius plus padding), another kind's its settings' ``clearance``."""
        from ..world.scenario import DEFAULT_CLEARANCE_SHAPE

        if self.kind == "splinepath":
            from ..pipeline import make_request

            options = {**dict(self.settings), **dict(self.budget)}
            method = options.pop("method", DEFAULT_METHOD)
            try:
                request = make_request(world, method=method, seed=0, layers=[("keyword", options)])
                return request.clearance, request.clearance_shape
            except SplinepathError:
                pass  # the run says what is wrong; its optimum is its settings'
        return self.clearance, self.clearance_shape or DEFAULT_CLEARANCE_SHAPE

    @property
    def clearance_shape(self) -> str | None:
        shape = self.settings.get("clearance_shape")
        return None if shape is None else str(shape)

    def check(self) -> None:
        """Raise ValueError now, before any run, on an unknown kind or setting."""
        resolve_planner(self.kind)
        for label, data in (("settings", self.settings), ("budget", self.budget)):
            try:
                canonical(data)
            except (TypeError, ValueError):
                raise ValueError(f"the {label} of planner {self.name!r} must be JSON scalars") from None
        check = CHECKS.get(self.kind)
        if check is not None:
            check(self)


@dataclass(frozen=True)
class Task:
    """One cell of a grid: a world, a planner, a seed; plain data to ship to a worker.

    Attributes
    ----------
    key : str
        sha256 of everything that defines the run: the store's unique key.
    world : Scenario
    world_sha256 : str
    planner : PlannerSpec
    seed : int
        The grid's seed (what the tables show).
    plan_seed : int
        The seed the planner gets (see the module's doc).
    """

    key: str
    world: Scenario
    world_sha256: str
    planner: PlannerSpec
    seed: int
    plan_seed: int


def derive_seed(world_sha: str, planner: str, seed: int) -> int:
    """The planner's seed for (world, planner, seed): 32 bits of a ``numpy.random.SeedSequence``.

    The entropy is the grid seed and 128 bits of sha256(world hash, planner
    name); the same three give the same int on every machine and in every
    process.
    """
    digest = hashlib.sha256(f"{world_sha}\n{planner}".encode("utf-8")).digest()
    entropy = [int(seed), int.from_bytes(digest[:16], "big")]
    return int(np.random.SeedSequence(entropy).generate_state(1, dtype=np.uint32)[0])


def task_key(world_sha: str, planner: PlannerSpec, seed: int, seed_policy: str) -> str:
    """sha256 of (world, planner kind, name, settings, budget, seed, seed policy)."""
    text = "\n".join(
        [world_sha, planner.kind, planner.name, canonical(planner.settings), canonical(planner.budget),
         str(int(seed)), seed_policy]
    )
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class Grid:
    """Worlds x planners x seeds.

    Attributes
    ----------
    worlds : tuple of Scenario
        Names must be unique.
    planners : tuple of PlannerSpec
        Names must be unique.
    seeds : tuple of int
        Distinct, >= 0.
    seed_policy : {"derived", "as_given"}
    """

    worlds: tuple[Scenario, ...]
    planners: tuple[PlannerSpec, ...]
    seeds: tuple[int, ...]
    seed_policy: str = SEED_DERIVED

    def __post_init__(self) -> None:
        if not self.worlds:
            raise ValueError("the grid has no world")
        if not self.planners:
            raise ValueError("the grid has no planner")
        if not self.seeds:
            raise ValueError("need at least one seed")
        for what, names in (("scenario", [w.name for w in self.worlds]), ("planner", [p.name for p in self.planners])):
            dupes = sorted({n for n in names if names.count(n) > 1})
            if dupes:
                raise ValueError(f"{what} names must be unique, got {', '.join(dupes)} more than once")
        if len(set(self.seeds)) != len(self.seeds):
            raise ValueError("seeds must be distinct")
        bad = [s for s in self.seeds if isinstance(s, bool) or not isinstance(s, (int, np.integer)) or s < 0]
        if bad:
            raise ValueError(f"a seed must be a whole number >= 0, got {bad[0]!r}")
        if self.seed_policy not in SEED_POLICIES:
            raise ValueError(f"unknown seed policy {self.seed_policy!r}; choose one of {', '.join(SEED_POLICIES)}")
        for p in self.planners:
            p.check()

    def tasks(self) -> list[Task]:
        """Every cell, world then planner then seed order."""
        out = []
        for w in self.worlds:
            sha = world_sha256(w)
            for p in self.planners:
                for s in self.seeds:
                    ps = int(s) if self.seed_policy == SEED_AS_GIVEN else derive_seed(sha, p.name, int(s))
                    out.append(Task(task_key(sha, p, int(s), self.seed_policy), w, sha, p, int(s), ps))
        return out

    def __len__(self) -> int:
        return len(self.worlds) * len(self.planners) * len(self.seeds)


# -- what a run gives back -------------------------------------------------------------
@dataclass(frozen=True)
class RunOutcome:
    """What a planner returns for one task: the store's generic columns, its details, its arrays.

    Attributes
    ----------
    status : str
        ``collision_free``, ``in_collision``, ``uncertified`` or ``failed``.
    error : str
        ``"ExceptionType: message"`` when failed, else "".
    times : mapping of str to float, seconds
        Per stage; ``"total"`` included.
    length : float or None, metres
        Length of the returned path.
    certified : bool or None
        The returned path is proven collision-free on the continuous curve.
    clearance : float or None, metres
        Smallest clearance of the returned path (<= 0: it touches or enters).
    max_curvature : float or None, 1/m
    details : mapping of str to JSON scalars
        The planner's own per-run fields (for splinepath: a
        :class:`~splinepath.experiments.records.RunRecord`'s).
    arrays : mapping of str to ndarray
        Float64 arrays kept with the run (``"path"``: the returned path,
        shape (N, 2)); figures are redrawn from them.
    host, version, date : str
        Where, with which splinepath, and when (UTC, ISO 8601) it ran.
    """

    status: str
    error: str = ""
    times: Mapping[str, float] = field(default_factory=dict)
    length: float | None = None
    certified: bool | None = None
    clearance: float | None = None
    max_curvature: float | None = None
    details: Mapping[str, Any] = field(default_factory=dict)
    arrays: Mapping[str, FloatArray] = field(default_factory=dict)
    host: str = ""
    version: str = ""
    date: str = ""


class Planner(Protocol):
    def __call__(
        self, scenario: Scenario, *, seed: int, settings: Mapping[str, Any], budget: Mapping[str, Any]
    ) -> RunOutcome: ...


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def splinepath_planner(
    scenario: Scenario, *, seed: int, settings: Mapping[str, Any], budget: Mapping[str, Any]
) -> RunOutcome:
    """The ``"splinepath"`` planner: :func:`splinepath.plan` with ``settings`` and ``budget``.

    A failure raised by ``plan`` (no path within the budget, ...) is an
    outcome with status ``failed``, never an exception.
    """
    from ..pipeline import plan
    from .records import failed_record, record_run

    kwargs = {**dict(settings), **dict(budget)}
    method = str(kwargs.pop("method", DEFAULT_METHOD))
    try:
        result = plan(scenario, method=method, seed=seed, **kwargs)
        rec = record_run(result, None)
    except Exception as exc:  # noqa: BLE001 - a failed run is data, not a crash
        rec = failed_record(scenario.name, seed, method, f"{type(exc).__name__}: {exc}", None)
        return RunOutcome(status=rec.status.value, error=rec.error, details=record_details(rec))
    w = result.certificate.witness
    arrays: dict[str, FloatArray] = {
        "path": np.ascontiguousarray(result.dense_path, dtype=np.float64),
        "rrt": np.ascontiguousarray(result.rrt.path if result.rrt is not None else result.front_end.path,
                                    dtype=np.float64),
        "diluted": np.ascontiguousarray(result.seed_path, dtype=np.float64),  # the store's role of the seed path
        "knots": np.ascontiguousarray(result.knots, dtype=np.float64),
        "history": np.ascontiguousarray(result.optimization.history, dtype=np.float64),
    }
    if w is not None:
        arrays["witness"] = np.asarray([w[1], w[2]], dtype=np.float64)
    return RunOutcome(
        status=rec.status.value,
        times=dict(rec.times),
        length=float(result.metrics.length),
        certified=bool(result.collision_free),
        clearance=float(result.metrics.min_clearance),
        max_curvature=_finite(float(result.metrics.max_curvature)),
        details=record_details(rec),
        arrays=arrays,
    )


def record_details(rec: Any) -> dict[str, Any]:
    """A RunRecord's per-run fields as JSON scalars (the store's ``details``)."""
    import dataclasses

    skip = {"scenario", "seed", "status", "error", "optimum", "times"}
    return {f.name: getattr(rec, f.name) for f in dataclasses.fields(rec) if f.name not in skip}


def _check_splinepath(spec: PlannerSpec) -> None:
    from ..pipeline import check_options

    kwargs = {**dict(spec.settings), **dict(spec.budget)}
    method = str(kwargs.pop("method", DEFAULT_METHOD))
    check_options(method, **kwargs)  # an unknown method or setting, a bad value: an error now, not per run


#: planner kinds: name -> callable returning a :class:`RunOutcome`
PLANNERS: dict[str, Planner] = {"splinepath": splinepath_planner}

#: input checks per kind, run by :meth:`PlannerSpec.check` before any run
CHECKS: dict[str, Callable[[PlannerSpec], None]] = {"splinepath": _check_splinepath}


def resolve_planner(kind: str) -> Planner:
    """The planner callable of ``kind``: a key of :data:`PLANNERS` or ``"module:function"``."""
    if kind in PLANNERS:
        return PLANNERS[kind]
    module, sep, name = kind.partition(":")
    if sep and module and name:
        import importlib

        try:
            found = getattr(importlib.import_module(module), name)
        except (ImportError, AttributeError) as exc:
            raise ValueError(f"cannot load planner {kind!r}: {exc}") from None
        if callable(found):
            return found  # type: ignore[no-any-return]
    raise ValueError(
        f"unknown planner kind {kind!r}; known: {', '.join(sorted(PLANNERS))}, or 'package.module:function'"
    )


def host_name() -> str:
    return platform.node() or "?"


def execute(task: Task) -> RunOutcome:
    """Run one task (in whatever process it lands) and stamp host, version and date."""
    from .._version import __version__

    t0 = time.perf_counter()
    try:
        planner = resolve_planner(task.planner.kind)
        out = planner(task.world, seed=task.plan_seed, settings=task.planner.settings, budget=task.planner.budget)
    except Exception as exc:  # noqa: BLE001 - a planner that raises anyway is still a row
        out = RunOutcome(status="failed", error=f"{type(exc).__name__}: {exc}",
                         times={"total": time.perf_counter() - t0})
    stamp = datetime.now(timezone.utc).isoformat(timespec="seconds")
    return RunOutcome(**{**out.__dict__, "host": host_name(), "version": __version__, "date": stamp})


#: a tiny world planned by every worker before its first timed run (numba loads its kernels)
WARM_UP_WORLD = Scenario.from_dict({
    "name": "warm-up", "domain": [0.0, 0.0, 1.0, 1.0], "start": [0.1, 0.1], "goal": [0.9, 0.9],
    "obstacles": [{"type": "rectangle", "bounds": [0.4, 0.3, 0.6, 0.7]},
                  {"type": "circle", "center": [0.75, 0.5], "radius": 0.05},
                  {"type": "polygon", "vertices": [[0.2, 0.6], [0.3, 0.6], [0.25, 0.7]]}],
})


def warm_up(planners: Sequence[PlannerSpec]) -> float:
    """Plan :data:`WARM_UP_WORLD` once per planner kind and method; seconds spent.

    Runs in each worker before any timed task, so that no figure holds the
    numba compile or the first load of its cache.
    """
    t0 = time.perf_counter()
    seen = set()
    for p in planners:
        if p.kind != "splinepath":
            continue
        method = str(p.settings.get("method", DEFAULT_METHOD))
        shape = p.clearance_shape
        if (method, shape) in seen:
            continue
        seen.add((method, shape))
        from ..methods import method_info

        try:
            small = method_info(method).quick
        except SplinepathError:
            continue  # an unknown method: its runs say so
        extra = {} if shape is None else {"clearance_shape": shape}
        for clearance in (0.0, 0.01):
            try:
                splinepath_planner(WARM_UP_WORLD, seed=0,
                                   settings={"method": method, "clearance": clearance, **extra}, budget=small)
            except Exception:  # noqa: BLE001 - warming is best effort
                pass
    return time.perf_counter() - t0
