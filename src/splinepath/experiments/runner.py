"""Run a grid into a store: here, on local processes, or on a Dask cluster; resumable.

:func:`run_grid` skips the tasks already in the store, runs the others and
writes each finished run (in the client, one transaction a run) as it comes
back. Where the runs happen:

* ``jobs=1``: in this process;
* by default: a local process pool (``concurrent.futures``, "spawn"), one
  worker a core;
* ``dask="local"``: a ``distributed.LocalCluster`` of ``jobs`` workers;
* ``dask="tcp://HOST:8786"``: the workers of an existing Dask scheduler
  (every worker needs splinepath installed).

Each worker plans a tiny world first (:func:`~splinepath.experiments.grid.warm_up`),
so that no timing holds the numba compile or the first load of its cache,
and runs BLAS single-threaded. A run whose worker died (or that an interrupt
stopped) is not written: the next call runs it again.
"""

from __future__ import annotations

import importlib
import multiprocessing
import os
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

from ..errors import SplinepathError
from .grid import Grid, PlannerSpec, RunOutcome, Task, execute, warm_up
from .store import Store

#: called with each finished task and its outcome, as it is written
Callback = Callable[[Task, RunOutcome], None]


@dataclass(frozen=True)
class GridRun:
    """What one :func:`run_grid` call did.

    Attributes
    ----------
    tasks : tuple of Task
        The whole grid, world then planner then seed.
    ran : int
        Runs done and written by this call.
    skipped : int
        Runs already in the store.
    lost : tuple of (Task, str)
        Runs not finished (a worker died): not written, run again next time.
    where : str
        ``"this process"``, ``"N local processes"`` or the Dask address.
    workers : int
    wall_time_s : float, seconds
    """

    tasks: tuple[Task, ...]
    ran: int
    skipped: int
    lost: tuple[tuple[Task, str], ...]
    where: str
    workers: int
    wall_time_s: float


def default_jobs() -> int:
    """Cores this process may use."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except AttributeError:  # not on Linux
        return max(os.cpu_count() or 1, 1)


_WORKER_STATE: list[Any] = []


def limit_blas() -> None:
    """Run BLAS single-threaded in this process: the pool already uses the cores."""
    if _WORKER_STATE:
        return
    try:
        threadpoolctl = importlib.import_module("threadpoolctl")  # untyped: Any is fine here
    except ImportError:  # only a matter of speed
        return
    _WORKER_STATE.append(threadpoolctl.threadpool_limits(limits=1))


def prepare_worker(planners: Sequence[PlannerSpec]) -> float:
    """A worker's start: BLAS single-threaded, then :func:`warm_up`; seconds spent warming."""
    limit_blas()
    return warm_up(planners)


def ensure_optima(store: Store, grid: Grid) -> dict[tuple[str, float, str], float | None]:
    """The exact optimum of every (world, clearance) of the grid, from the store or computed once."""
    from ..planners.exact.optimum import shortest_path

    out: dict[tuple[str, float, str], float | None] = {}
    for task in grid.tasks():
        key = optimum_key(task)
        sha, clearance, shape = key
        if key in out:
            continue
        store.add_world(task.world, sha)
        known, length, _ = store.optimum(sha, clearance, shape)
        if not known:
            try:
                best = shortest_path(task.world, clearance=clearance, shape=shape)
                length, path = float(best.length), best.path
            except SplinepathError:  # no path, or start/goal within the clearance
                length, path = None, None
            store.add_optimum(sha, clearance, shape, length, path)
        out[key] = length
    return out


def optimum_key(task: Task) -> tuple[str, float, str]:
    """(world, clearance, shape) of the exact optimum a task's run is measured against."""
    return (task.world_sha256, *task.planner.clearance_in(task.world))


def _local_pool(tasks: Sequence[Task], planners: Sequence[PlannerSpec], jobs: int) -> Iterator[tuple[Task, RunOutcome | str]]:
    # "spawn": fresh workers, safe with the threads of a progress bar, same on every OS.
    ctx = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=prepare_worker, initargs=(tuple(planners),))
    try:
        futures: dict[Future[RunOutcome], Task] = {pool.submit(execute, t): t for t in tasks}
        for fut in as_completed(futures):
            try:
                yield futures[fut], fut.result()
            except Exception as exc:  # noqa: BLE001 - e.g. a worker died: not a result
                yield futures[fut], f"{type(exc).__name__}: {exc}"
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _in_process(tasks: Sequence[Task], planners: Sequence[PlannerSpec]) -> Iterator[tuple[Task, RunOutcome | str]]:
    limit_blas()
    warm_up(planners)
    for t in tasks:
        yield t, execute(t)


@contextmanager
def dask_client(address: str, jobs: int) -> Iterator[Any]:
    """A ``distributed.Client``: of a new ``LocalCluster`` (``"local"``) or of the scheduler at ``address``."""
    try:
        distributed = importlib.import_module("distributed")
    except ImportError:
        raise SplinepathError(
            "--dask needs the 'distributed' package: pip install 'splinepath[dask]'"
        ) from None
    if address == "local":
        cluster = distributed.LocalCluster(
            n_workers=jobs, threads_per_worker=1, processes=True, dashboard_address=None
        )
        client = distributed.Client(cluster)
        try:
            yield client
        finally:
            client.close()
            cluster.close()
    else:
        try:
            client = distributed.Client(address, timeout="10s")
        except (OSError, TimeoutError) as exc:
            raise SplinepathError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        try:
            yield client
        finally:
            client.close()


def _warm_up_plugin(distributed: Any, planners: Sequence[PlannerSpec]) -> Any:
    """A ``distributed.WorkerPlugin`` that runs :func:`prepare_worker` as each worker starts."""

    class WarmUp(distributed.WorkerPlugin):  # type: ignore[misc]
        def __init__(self, planners: tuple[PlannerSpec, ...]) -> None:
            self.planners = planners

        def setup(self, worker: Any) -> None:
            prepare_worker(self.planners)

    return WarmUp(tuple(planners))


def _on_dask(client: Any, tasks: Sequence[Task], planners: Sequence[PlannerSpec]) -> Iterator[tuple[Task, RunOutcome | str]]:
    distributed = importlib.import_module("distributed")
    # Every worker warms before its first timed task, also one that joins later.
    client.register_plugin(_warm_up_plugin(distributed, planners), name="splinepath-warm-up")
    futures = {client.submit(execute, t, key=f"splinepath-run-{t.key}", pure=False): t for t in tasks}
    try:
        for fut in distributed.as_completed(list(futures)):
            try:
                yield futures[fut], fut.result()
            except Exception as exc:  # noqa: BLE001 - KilledWorker and the like: not a result
                yield futures[fut], f"{type(exc).__name__}: {exc}"
    finally:
        client.cancel([f for f in futures if not f.done()])


def run_grid(
    grid: Grid,
    store: Store,
    *,
    jobs: int | None = None,
    dask: str | None = None,
    callback: Callback | None = None,
) -> GridRun:
    """Run every task of ``grid`` not yet in ``store``, writing each as it finishes.

    Parameters
    ----------
    grid : Grid
    store : Store
    jobs : int, optional
        Local worker processes (default: all cores; 1: this process), or the
        workers of ``dask="local"``.
    dask : str, optional
        ``"local"`` or a scheduler address ``"tcp://HOST:8786"``.
    callback : callable, optional
        ``callback(task, outcome)`` after each run is written (a progress bar).

    Returns
    -------
    GridRun
    """
    t0 = time.perf_counter()
    n_jobs = default_jobs() if jobs is None else int(jobs)
    if n_jobs < 1:
        raise ValueError(f"jobs must be >= 1, got {n_jobs}")
    tasks = grid.tasks()
    optima = ensure_optima(store, grid)
    done = store.finished_keys()
    pending = [t for t in tasks if t.key not in done]
    workers = min(n_jobs, max(len(pending), 1))
    lost: list[tuple[Task, str]] = []
    ran = 0

    def consume(stream: Iterable[tuple[Task, RunOutcome | str]]) -> None:
        nonlocal ran
        for task, outcome in stream:
            if isinstance(outcome, str):
                lost.append((task, outcome))
                continue
            store.add_run(task, outcome, optima[optimum_key(task)])
            ran += 1
            if callback is not None:
                callback(task, outcome)

    if not pending:
        where = "nothing to run"
    elif dask is not None:
        with dask_client(dask, n_jobs) as client:
            workers = len(client.scheduler_info().get("workers", {})) or workers
            where = "a Dask LocalCluster" if dask == "local" else f"Dask at {dask}"
            consume(_on_dask(client, pending, grid.planners))
    elif workers == 1:
        where = "this process"
        consume(_in_process(pending, grid.planners))
    else:
        where = f"{workers} local processes"
        consume(_local_pool(pending, grid.planners, workers))
    return GridRun(
        tasks=tuple(tasks),
        ran=ran,
        skipped=len(tasks) - len(pending),
        lost=tuple(lost),
        where=where,
        workers=workers,
        wall_time_s=time.perf_counter() - t0,
    )
