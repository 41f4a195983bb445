"""Reproduce the paper's Table 2 and Figs. 1-3 as distributions over seeds, into a folder.

The runs are the engine's (:mod:`.reproduction` computes the record, with
no file written); the files are the report's (:mod:`.report` writes them
from that record). This module joins the two: :func:`reproduce_to_folder`
runs and writes, :func:`report_from_store` redraws from a store; and it
keeps the names that scripts and tests import from here.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..errors import SplinepathError
from ..world.scenario import Scenario, bundled_all

from .claims import CONVERGENCE_QUORUM, CONVERGENCE_TOLERANCE, Claim, Verdict, assess_claims
from ..request import parse_settings
from .progress import progress_bar
from .records import (
    DEPTH_SAMPLES,
    PENALTY_CR,
    STAGES,
    RunRecord,
    RunStatus,
    diluted_path_depth,
    diluted_path_violates,
    failed_record,
    record_run,
    shortening_pct,
)
from .report import report_markdown, runs_csv, store_report, table2_csv, table2_markdown, write_reproduction
from .reproduction import (
    STORE_NAME,
    Reproduction,
    reproduction_from_store,
    reproduction_grid,
    run_reproduction,
    seed_tuple,
)
from .store import Store, StoreError
from .runner import default_jobs
from .summaries import PAPER_SHORTENING_PCT, PAPER_TABLE2, PaperRow, ScenarioSummary, Spread, summarize

__all__ = [
    "CONVERGENCE_QUORUM",
    "CONVERGENCE_TOLERANCE",
    "DEPTH_SAMPLES",
    "PAPER_SHORTENING_PCT",
    "PAPER_TABLE2",
    "PENALTY_CR",
    "STAGES",
    "STORE_NAME",
    "Claim",
    "PaperRow",
    "Reproduction",
    "RunRecord",
    "RunStatus",
    "ScenarioSummary",
    "Spread",
    "Verdict",
    "assess_claims",
    "default_jobs",
    "diluted_path_depth",
    "diluted_path_violates",
    "failed_record",
    "parse_settings",
    "progress_bar",
    "record_run",
    "report_markdown",
    "reproduce_to_folder",
    "reproduction_from_store",
    "run_reproduction",
    "runs_csv",
    "shortening_pct",
    "summarize",
    "table2_csv",
    "table2_markdown",
    "write_reproduction",
    "BURGER_DRIVE",
    "criterion_table",
    "report_from_store",
    "write_durations",
]


def reproduce_to_folder(
    out: str | Path,
    scenarios: Sequence[Scenario] | None = None,
    *,
    seeds: int | Sequence[int] = 10,
    method: str = "paper",
    clearance: float | None = None,
    jobs: int | None = None,
    progress: bool = True,
    dask: str | None = None,
    fresh: bool = False,
    **settings: Any,
) -> tuple[Reproduction, dict[str, Path]]:
    """Run the reproduction into ``out/runs.sqlite`` with a progress bar, then write every file.

    The store is resumed (runs already in it are not run again), or started
    anew with ``fresh``.
    """
    scs = tuple(bundled_all() if scenarios is None else scenarios)
    folder = Path(out)
    store = folder / STORE_NAME
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"--out {folder} exists and is not a folder")
    grid = reproduction_grid(scs, seed_tuple(seeds), method, clearance, settings)
    todo = len(grid)
    if fresh:
        for stale in (store, store.with_name(store.name + "-wal"), store.with_name(store.name + "-shm")):
            stale.unlink(missing_ok=True)
    if store.is_file():
        with Store(store) as db:
            todo -= len(db.finished_keys() & {t.key for t in grid.tasks()})
    with progress_bar(todo, enabled=progress, label="reproducing") as tick:
        rep = run_reproduction(
            scs, seeds=seeds, method=method, clearance=clearance, jobs=jobs, callback=tick,
            store=store, dask=dask, **settings,
        )
    written = write_reproduction(rep, folder)
    with Store(store) as db:
        written.update(store_report(db, folder, name="store_report.md"))
    written.update(write_durations(scs, seed_tuple(seeds)[0], folder, report=written.get("report")))
    return rep, {"store": store, **written}


def write_durations(
    scenarios: Sequence[Scenario], seed: int, folder: Path, *, report: Path | None = None
) -> dict[str, Path]:
    """The paper's next step, timed: each scenario planned by the paper's method and the certified
    one (``seed``), driven at TurtleBot3 Burger limits (0.22 m/s, 2.84 rad/s, radius 0).

    Writes ``durations.md`` and ``durations.csv``, and appends the table to ``report``.
    """
    from ..motion.robot import TURTLEBOT3_BURGER
    from ..motion.tables import durations_table
    from ..pipeline import plan

    results = []
    for sc in scenarios:
        for method in ("paper", "certified"):
            try:
                results.append(plan(sc, method=method, seed=seed))
            except SplinepathError:
                continue  # a failed plan has no duration; the table shows "-"
    table = durations_table(results, TURTLEBOT3_BURGER)
    md, csv = folder / "durations.md", folder / "durations.csv"
    title = (f"Driving time at TurtleBot3 Burger limits (v <= 0.22 m/s, omega <= 2.84 rad/s, radius 0), "
             f"seed {seed}: the time-optimal velocity profile along each method's curve")
    criterion = criterion_table(scenarios, seed)
    md.write_text(f"{title}\n\n{table}\n\n{criterion}\n", encoding="utf-8")
    csv.write_text(durations_table(results, TURTLEBOT3_BURGER, fmt="csv"), encoding="utf-8")
    if report is not None and report.is_file():
        with report.open("a", encoding="utf-8") as fh:
            fh.write(f"\n## Driving time\n\n{title}.\n\n{table}\n\n{criterion}\n")
    return {"durations_md": md, "durations_csv": csv}


#: a TurtleBot3 Burger's drives for the energy column: 1 kg, hard wheels, 80 % efficient, no regeneration
BURGER_DRIVE = dict(mass=1.0, rolling_resistance=0.01, efficiency=0.8, regeneration=False)


def criterion_table(scenarios: Sequence[Scenario], seed: int) -> str:
    """The paper's criterion (duration and drive energy) of the length-optimal certified curve beside
    the time- and energy-objective ones, at TurtleBot3 Burger limits, as Markdown."""
    from ..motion import trajectory_of
    from ..motion.energy import DriveModel, drive_energy
    from ..motion.robot import TURTLEBOT3_BURGER as tb
    from ..pipeline import plan

    drive = DriveModel(**BURGER_DRIVE)  # type: ignore[arg-type]
    rows = ["| scenario | objective length: duration, s | energy, J | length, m | objective time: duration, s "
            "| energy, J | length, m | objective energy: duration, s | energy, J | length, m | certified |",
            "|---|---|---|---|---|---|---|---|---|---|---|"]
    limits: dict[str, Any] = {"v_max": tb.v_max, "omega_max": tb.omega_max}
    drive_settings = {f"drive_{k}": v for k, v in BURGER_DRIVE.items()}
    for sc in scenarios:
        cells = []
        ok = []
        for extra in ({}, {"objective": "time", **limits}, {"objective": "energy", **limits, **drive_settings}):
            try:
                res = plan(sc, seed=seed, **extra)
                traj = trajectory_of(res, tb, ds=0.001)  # the grid of the table above
                cells += [f"{traj.duration:.3f}", f"{drive_energy(traj.profile, drive).total:.4f}",
                          f"{res.metrics.length:.4f}"]
                ok.append("yes" if res.collision_free else "no")
            except SplinepathError:
                cells += ["-", "-", "-"]
                ok.append("-")
        rows.append(f"| {sc.name} | " + " | ".join(cells) + f" | {' / '.join(ok)} |")
    head = ("The paper's criterion, duration and drive energy (1 kg, rolling resistance 0.01, 80 % efficient, "
            "no regeneration), of the length-optimal certified curve beside the time and energy objectives':")
    return head + "\n\n" + "\n".join(rows)


def report_from_store(store_path: str | Path, out: str | Path | None = None) -> dict[str, Path]:
    """Redraw every report of a store without running anything.

    A reproduction's store gets its Table 2, figures and ``report.md`` back,
    and ``store_report.md``; any other store gets ``report.md``. ``out``
    defaults to the store's folder.
    """
    path = Path(store_path)
    if not path.is_file():
        raise StoreError(f"no store at {path}")
    folder = path.parent if out is None else Path(out)
    with Store(path) as db:
        rep = reproduction_from_store(db)
        if rep is None:
            return store_report(db, folder)
        written = write_reproduction(rep, folder)
        written.update(store_report(db, folder, name="store_report.md"))
    return written
