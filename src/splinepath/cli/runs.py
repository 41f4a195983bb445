"""The commands that run many plans or none: warmup, reproduce, report, benchmark, benchmark-scen, generate, scenarios."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Optional

import typer

from ..errors import EXIT_NOT_PROVEN, OutputPathError, SplinepathError
from .common import (
    _check_output_path,
    _say_if_compiling,
    _announce_compiling,
    _check_data_path,
    _fail,
    _fail_with,
    app,
)


@app.command()
def warmup() -> None:
    """Compile and cache every numba kernel now (plans a tiny scenario with each method)."""
    import time

    from ..pipeline import METHODS, plan as run_plan
    from ..world.scenario import Scenario

    tiny = Scenario.from_dict({
        "name": "warmup", "domain": [0.0, 0.0, 1.0, 1.0], "start": [0.1, 0.1], "goal": [0.9, 0.9],
        "obstacles": [{"type": "rectangle", "bounds": [0.4, 0.4, 0.6, 0.6]},
                      {"type": "circle", "center": [0.7, 0.3], "radius": 0.05},
                      {"type": "polygon", "vertices": [[0.2, 0.6], [0.35, 0.6], [0.3, 0.75]]}],
    })
    from ..world.scenario import bundled

    t0 = time.perf_counter()
    with _announce_compiling() as notice:
        for method in METHODS:
            for clearance, shape in ((0.0, "square"), (0.02, "square"), (0.02, "disc")):
                run_plan(tiny, method=method, seed=0, clearance=clearance, clearance_shape=shape, rrt_iterations=200)
        # the fit's time and energy terms (the weighted objective uses both)
        run_plan(tiny, seed=0, objective="weighted", energy_weight=1.0, v_max=1.0, omega_max=2.0)
        # a bundled world: the visibility front-end meets cases the tiny one does not (its _shell
        # kernel for another signature compiled ~3 s into the first 'plan 3' after a warmup)
        run_plan(bundled(3), seed=0)
        # the front-end's lattice (maps and mazes of many circles use it)
        from ..world.collision import CollisionChecker
        from ..planners.exact.visibility import tangent_search

        tangent_search(CollisionChecker(tiny, clearance=0.02), tiny.start, tiny.goal, use_lattice=True)
        # what only large worlds reach: the free cells' labels, the fans' distance transforms
        import numpy as np

        from ..planners.exact.free_cells import _label4, _merged
        from ..planners.exact.lattice_bound import chamfer

        cells = np.eye(3, dtype=bool)
        chamfer(cells)
        _merged(_label4(cells)[1], np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64))
    took = time.perf_counter() - t0
    done = "compiled and cached" if notice.compiled else "were cached already; loaded"
    typer.echo(f"splinepath: kernels {done} for {', '.join(METHODS)} in {took:.1f} s")


@app.command()
def reproduce(
    seeds: Annotated[int, typer.Option(help="Seeds per scenario (1 .. N).")] = 10,
    out: Annotated[Path, typer.Option(help="Folder for tables, figures, report.md and the store runs.sqlite.")] = Path("results"),
    jobs: Annotated[Optional[int], typer.Option(help="Worker processes (default: all cores).")] = None,
    method: Annotated[str, typer.Option(help="Planning method passed to plan(): 'paper' reproduces the paper.")] = "paper",
    scenario: Annotated[Optional[list[str]], typer.Option("--scenario", "-s", help="Scenario file or bundled name/number; repeat for several (default: the six bundled).")] = None,
    clearance: Annotated[Optional[float], typer.Option(help="Clearance kept from obstacles and the border, metres (default: each scenario's robot's radius, else 0).")] = None,
    setting: Annotated[Optional[list[str]], typer.Option("--set", help="Override a setting of the method, NAME=VALUE (e.g. rrt_iterations=600); repeatable.")] = None,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
    dask: Annotated[Optional[str], typer.Option(help="Run on Dask: 'local' (a LocalCluster of --jobs workers) or a scheduler address tcp://HOST:8786.")] = None,
    fresh: Annotated[bool, typer.Option(help="Start OUT/runs.sqlite anew instead of resuming it.")] = False,
) -> None:
    """Reproduce the paper's Table 2 and Figs. 1-3 over many seeds; write them into OUT (resumes OUT/runs.sqlite)."""
    from ..io.files import load_scenario
    from ..experiments.reproduce import parse_settings, reproduce_to_folder

    _say_if_compiling()
    try:
        scs = None if not scenario else [load_scenario(s) for s in scenario]
        rep, written = reproduce_to_folder(
            out, scs, seeds=seeds, method=method, clearance=clearance, jobs=jobs, progress=progress,
            dask=dask, fresh=fresh, **parse_settings(setting or []),
        )
    except (SplinepathError, ValueError, OSError) as exc:
        _fail_with(exc)
    resumed = f", {rep.resumed} resumed from {written['store']}" if rep.resumed else ""
    typer.echo(
        f"{len(rep.records)} runs ({len(rep.scenarios)} scenarios x {len(rep.seeds)} seeds, "
        f"{rep.where}{resumed}) in {rep.wall_time_s:.1f} s; wrote {written['report']} and {len(written) - 1} more files"
    )
    if rep.n_failed:
        typer.echo(f"splinepath: warning: {rep.n_failed} run(s) failed; see {written['runs_csv']}", err=True)


@app.command()
def report(
    store: Annotated[Path, typer.Argument(help="A store written by reproduce, benchmark or benchmarks/engine.py (.sqlite).")],
    out: Annotated[Optional[Path], typer.Option(help="Folder for the report (default: the store's folder).")] = None,
) -> None:
    """Redraw the report (tables, box plots, figures) from a store, without running anything."""
    from ..experiments.reproduce import report_from_store

    try:
        written = report_from_store(store, out)
    except (SplinepathError, ValueError, OSError) as exc:
        _fail(str(exc))
    main_report = written.get("report", written.get("store_report"))
    typer.echo(f"wrote {main_report} and {len(written) - 1} more files")


#: where ``splinepath benchmark`` writes by default: a folder of its own in the working folder
BENCHMARK_OUT = Path("splinepath-benchmark")

#: what ``splinepath benchmark`` writes into its folder, and nothing else
BENCHMARK_FILES = ("compare_runs.csv", "compare_summary.csv", "compare.sqlite")


@app.command()
def benchmark(
    seeds: Annotated[int, typer.Option(help="Seeds 0 .. N-1 for every tool.")] = 5,
    scenarios: Annotated[str, typer.Option(help="Bundled scenarios, e.g. 1,3,6.")] = "1,2,3,4,5,6",
    methods: Annotated[Optional[str], typer.Option(help="splinepath methods, comma-separated (default: all).")] = None,
    peers: Annotated[str, typer.Option(help="Peers to run when installed ('' for none).")] = "ompl,pathplanning",
    ompl_cap: Annotated[float, typer.Option(help="OMPL time cap per run, s.")] = 5.0,
    out: Annotated[Path, typer.Option(help="Folder it writes into, and nowhere else: compare_runs.csv, compare_summary.csv and the store of splinepath's runs compare.sqlite (resumed when it is there).")] = BENCHMARK_OUT,
    jobs: Annotated[int, typer.Option(help="Worker processes for splinepath's runs (1: serial, as the peers run).")] = 1,
    dask: Annotated[Optional[str], typer.Option(help="Run splinepath's runs on Dask: 'local' or tcp://HOST:8786.")] = None,
) -> None:
    """Time every method against OMPL's and pathplanning's RRT* (benchmarks/compare.py, through the engine);
    write the tables and the store into OUT (default ./splinepath-benchmark)."""
    import importlib.util
    import math

    from ..world.scenario import resolve_bundled

    if seeds < 1:
        _fail(f"--seeds must be a whole number >= 1, got {seeds}")
    if not (math.isfinite(ompl_cap) and ompl_cap > 0):
        _fail(f"--ompl-cap must be a finite time > 0 s, got {ompl_cap!r}")
    if jobs < 1:
        _fail(f"--jobs must be a whole number >= 1, got {jobs}")
    unknown = [k for k in scenarios.split(",") if k and resolve_bundled(k) is None]
    if unknown or not any(scenarios.split(",")):
        _fail(f"--scenarios takes bundled names or numbers 1-6, comma-separated; got {scenarios!r}")
    try:
        if out.exists() and not out.is_dir():
            raise OutputPathError(f"cannot write --out {out}: it is a file, not a folder")
        for name in BENCHMARK_FILES:
            _check_output_path(out / name, "--out")
    except SplinepathError as exc:
        _fail_with(exc)
    script = Path(__file__).resolve().parents[3] / "benchmarks" / "compare.py"
    spec = importlib.util.spec_from_file_location("splinepath_benchmarks_compare", script)
    if not script.is_file() or spec is None or spec.loader is None:
        _fail(f"the benchmark harness is not here ({script}): it ships with the source tree, run from a checkout")
    compare = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = compare
    spec.loader.exec_module(compare)
    runs, summary, store = (out / name for name in BENCHMARK_FILES)
    argv = ["--seeds", str(seeds), "--scenarios", scenarios, "--peers", peers,
            "--ompl-cap", str(ompl_cap), "--out", str(out), "--store", str(store), "--jobs", str(jobs)]
    if methods is not None:
        argv += ["--methods", methods]
    if dask is not None:
        argv += ["--dask", dask]
    try:
        code = compare.main(argv)
    except (SplinepathError, ValueError, OSError) as exc:
        _fail_with(exc)
    raise typer.Exit(code)


@app.command("benchmark-scen")
def benchmark_scen(
    mesh: Annotated[Path, typer.Argument(help="Navigation mesh (.mesh, version 2 or 3): its traversable faces are the free space.")],
    scen: Annotated[Path, typer.Argument(help="MovingAI query file (.scen: 'version 1', then bucket map width height sx sy gx gy length).")],
    limit: Annotated[Optional[int], typer.Option(help="Plan only the first N queries.")] = None,
    out: Annotated[Optional[Path], typer.Option(help="Write one CSV row per query here (.csv).")] = None,
    front_end_only: Annotated[bool, typer.Option(help="Run only the exact front-end (the shortest path), not the certified fit.")] = False,
    seed: Annotated[int, typer.Option(help="Seed of the certified method's plans.")] = 0,
    rtol: Annotated[float, typer.Option(help="Relative slack of 'no longer than the scen's length', beyond its printed "
                                              "rounding (the exact front-end rounds corners at 1e-9 of the diagonal: "
                                              "its lengths are exact to about 1e-8)")] = 1e-7,  # experiments.scen.DEFAULT_RTOL
    cell_centres: Annotated[bool, typer.Option(help="Add 0.5 to every query coordinate: a grid benchmark's cells planned from their centres (Polyanya reads their corners, often on a wall).")] = False,
) -> None:
    """Plan every query of a .scen file on a navigation mesh (certified method, or --front-end-only) and print a
    summary; exit 3 when a query failed (no path, or a front-end longer than the file's length)."""
    if limit is not None and limit < 1:
        _fail(f"--limit must be a whole number >= 1, got {limit}")
    if seed < 0:
        _fail(f"--seed must be a whole number >= 0, got {seed}")
    if not (rtol >= 0 and rtol < 1):
        _fail(f"--rtol must be a number in [0, 1), got {rtol!r}")
    try:
        _check_data_path(out, "--out", (".csv",))
        from ..experiments.scen import load_scen, rows_csv, run_scen, summarize, summary_text
        from ..world.navmesh import load_mesh

        nav = load_mesh(mesh)
        queries = load_scen(scen)[:limit]
        with _announce_compiling():
            batch = run_scen(nav, queries, front_end_only=front_end_only, seed=seed, rtol=rtol,
                             offset=0.5 if cell_centres else 0.0)
    except SplinepathError as exc:
        _fail_with(exc)
    if out is not None:
        try:
            out.parent.mkdir(parents=True, exist_ok=True)
            out.write_text(rows_csv(batch.rows), encoding="utf-8")
        except OSError as exc:
            _fail(f"cannot write --out {out}: {exc.strerror or exc}")
    summary = summarize(batch.rows)
    typer.echo(summary_text(summary, front_end_only=front_end_only))
    typer.echo(f"world: {nav.vertices.shape[0]} vertices, {nav.n_faces} faces; prepared in {batch.prepare_s:.3g} s")
    if summary["failures"]:
        raise typer.Exit(EXIT_NOT_PROVEN)


@app.command()
def generate(
    kind: Annotated[str, typer.Argument(help="World family: balls_and_walls, narrow_tunnels, branching_corridors, forest, maze or office.")],
    seed: Annotated[int, typer.Option(help="Seed of every random choice: the same seed writes the same world.")],
    output: Annotated[Path, typer.Option("--output", "-o", help="Write the scenario here (.json, or .yaml/.yml).")],
    size: Annotated[Optional[float], typer.Option(help="Side of the square domain, metres (default 1 for the paper's families, 10 for forest, maze, office).")] = None,
    n: Annotated[Optional[int], typer.Option("--n", help="The family's count: obstacles (balls_and_walls, forest), walls (narrow_tunnels), corridor segments, cells a side (maze) or rooms (office).")] = None,
    clearance: Annotated[float, typer.Option(help="Robot radius the start, goal and their connection are checked for, metres.")] = 0.0,
) -> None:
    """Generate a seeded random world of one family and write it as a scenario file."""
    from ..world.generate import generate as make_world
    from ..io.files import write_data

    if seed < 0:
        _fail(f"--seed must be a whole number >= 0, got {seed}")
    try:
        _check_data_path(output, "--output")
        sc = make_world(kind, seed=seed, size=size, n=n, clearance=clearance)
    except SplinepathError as exc:
        _fail(str(exc))
    try:
        write_data(sc.to_dict(), output)
    except OSError as exc:
        _fail(f"cannot write {exc.filename or output}: {exc.strerror or exc}")
    typer.echo(f"{sc.name}: {sc.description} -> {output}")


@app.command()
def scenarios() -> None:
    """List the bundled scenarios."""
    from ..world.scenario import bundled, bundled_names

    for i, name in enumerate(bundled_names(), start=1):
        sc = bundled(name)
        typer.echo(f"{i}  {name:24s} {len(sc.obstacles)} obstacles  {sc.description}")


