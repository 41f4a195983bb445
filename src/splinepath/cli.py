"""The command line: parse, delegate, exit with a clear message."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, NoReturn, Optional

import typer

from .errors import SplinepathError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Smooth, short, collision-free paths for mobile robots (RRT* + cubic spline + VCT-PSO).",
)

#: exit code when a path was planned but is not certified collision-free
EXIT_NOT_CERTIFIED = 3


def _fail(message: str) -> NoReturn:
    typer.echo(f"splinepath: error: {message}", err=True)
    raise typer.Exit(1)


@app.command()
def plan(
    scenario: Annotated[str, typer.Argument(help="Scenario file (.json/.yaml) or bundled name or number (1-6).")],
    seed: Annotated[Optional[int], typer.Option(help="Seed of every random choice (drawn and recorded if omitted).")] = None,
    method: Annotated[str, typer.Option(help="'certified' (default: certified collision-free, near-shortest) or 'paper' (the paper's method, honestly checked).")] = "certified",
    clearance: Annotated[float, typer.Option(help="Clearance kept from obstacles and the border, metres.")] = 0.0,
    clearance_shape: Annotated[str, typer.Option(help="'square': obstacles grown by the clearance into larger rectangles (default; the independent checker's rule); 'disc': Euclidean distance (a disc robot).")] = "square",
    rrt_iterations: Annotated[Optional[int], typer.Option(help="RRT* iteration budget (the certified method otherwise doubles its first 1000 up to 32000 until a path is found).")] = None,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", help="Write the result as JSON here.")] = None,
    plot: Annotated[Optional[Path], typer.Option(help="Draw the result as PNG here.")] = None,
) -> None:
    """Plan one scenario and print a summary; exit 3 if the path is not certified collision-free."""
    from .io import load_scenario, write_result
    from .pipeline import plan as run_plan

    if seed is not None and seed < 0:
        _fail(f"--seed must be a whole number >= 0, got {seed}")
    try:
        sc = load_scenario(scenario)
        extra: dict[str, int] = {}
        if rrt_iterations is not None:
            extra["rrt_iterations"] = rrt_iterations
            if method == "certified":
                extra["rrt_max_iterations"] = rrt_iterations
        result = run_plan(
            sc, method=method, seed=seed, clearance=clearance, clearance_shape=clearance_shape, **extra
        )
    except (SplinepathError, ValueError) as exc:
        _fail(str(exc))
    try:
        if output is not None:
            write_result(result, output)
        if plot is not None:
            from .plotting import new_figure, plot_result, save_figure

            fig, (ax,) = new_figure(1, 1, panel_size=6.0)
            plot_result(result, ax)
            save_figure(fig, plot)
    except OSError as exc:
        _fail(f"cannot write {exc.filename or output}: {exc.strerror or exc}")
    lengths = result.lengths
    typer.echo(
        f"{sc.name} seed {result.seed} [{result.method}]: {result.status.value} | "
        f"K {len(result.rrt.path)} U {len(result.diluted_path)} J {len(result.path)} | "
        f"length rrt {lengths['rrt']:.4f} diluted {lengths['diluted']:.4f} spline {lengths['spline']:.4f} | "
        f"Cr {result.cr:.4f} | min clearance {result.metrics.min_clearance:.3g} | "
        f"{result.timings_s['total']:.2f} s"
    )
    if not result.collision_free:
        w = result.certificate.witness
        where = "" if w is None else f" (e.g. at ({w[1]:.4f}, {w[2]:.4f}))"
        typer.echo(
            f"splinepath: warning: the path is NOT collision-free: {result.status.value}{where}, "
            f"deepest {result.metrics.max_penetration:.4g} m",
            err=True,
        )
        raise typer.Exit(EXIT_NOT_CERTIFIED)


@app.command()
def reproduce(
    seeds: Annotated[int, typer.Option(help="Seeds per scenario (1 .. N).")] = 10,
    out: Annotated[Path, typer.Option(help="Folder for tables, figures, report.md and the store runs.sqlite.")] = Path("results"),
    jobs: Annotated[Optional[int], typer.Option(help="Worker processes (default: all cores).")] = None,
    method: Annotated[str, typer.Option(help="Planning method passed to plan(): 'paper' reproduces the paper.")] = "paper",
    scenario: Annotated[Optional[list[str]], typer.Option("--scenario", "-s", help="Scenario file or bundled name/number; repeat for several (default: the six bundled).")] = None,
    clearance: Annotated[float, typer.Option(help="Clearance kept from obstacles and the border, metres.")] = 0.0,
    setting: Annotated[Optional[list[str]], typer.Option("--set", help="Override a setting of the method, NAME=VALUE (e.g. rrt_iterations=600); repeatable.")] = None,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
    dask: Annotated[Optional[str], typer.Option(help="Run on Dask: 'local' (a LocalCluster of --jobs workers) or a scheduler address tcp://HOST:8786.")] = None,
    fresh: Annotated[bool, typer.Option(help="Start OUT/runs.sqlite anew instead of resuming it.")] = False,
) -> None:
    """Reproduce the paper's Table 2 and Figs. 1-3 over many seeds; write them into OUT (resumes OUT/runs.sqlite)."""
    from .io import load_scenario
    from .reproduce import parse_settings, reproduce_to_folder

    try:
        scs = None if not scenario else [load_scenario(s) for s in scenario]
        rep, written = reproduce_to_folder(
            out, scs, seeds=seeds, method=method, clearance=clearance, jobs=jobs, progress=progress,
            dask=dask, fresh=fresh, **parse_settings(setting or []),
        )
    except (SplinepathError, ValueError, OSError) as exc:
        _fail(str(exc))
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
    from .experiments.reproduction import report_from_store

    try:
        written = report_from_store(store, out)
    except (SplinepathError, ValueError, OSError) as exc:
        _fail(str(exc))
    main_report = written.get("report", written.get("store_report"))
    typer.echo(f"wrote {main_report} and {len(written) - 1} more files")


@app.command()
def benchmark(
    seeds: Annotated[int, typer.Option(help="Seeds 0 .. N-1 for every tool.")] = 5,
    scenarios: Annotated[str, typer.Option(help="Bundled scenarios, e.g. 1,3,6.")] = "1,2,3,4,5,6",
    methods: Annotated[Optional[str], typer.Option(help="splinepath methods, comma-separated (default: all).")] = None,
    peers: Annotated[str, typer.Option(help="Peers to run when installed ('' for none).")] = "ompl,pathplanning",
    ompl_cap: Annotated[float, typer.Option(help="OMPL time cap per run, s.")] = 5.0,
    out: Annotated[Path, typer.Option(help="Folder for the CSV files and the store compare.sqlite.")] = Path("benchmarks/results"),
    jobs: Annotated[int, typer.Option(help="Worker processes for splinepath's runs (1: serial, as the peers run).")] = 1,
    dask: Annotated[Optional[str], typer.Option(help="Run splinepath's runs on Dask: 'local' or tcp://HOST:8786.")] = None,
) -> None:
    """Time every method against OMPL's and pathplanning's RRT* (benchmarks/compare.py, through the engine)."""
    import importlib.util

    script = Path(__file__).resolve().parents[2] / "benchmarks" / "compare.py"
    spec = importlib.util.spec_from_file_location("splinepath_benchmarks_compare", script)
    if not script.is_file() or spec is None or spec.loader is None:
        _fail(f"the benchmark harness is not here ({script}): it ships with the source tree, run from a checkout")
    compare = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = compare
    spec.loader.exec_module(compare)
    argv = ["--seeds", str(seeds), "--scenarios", scenarios, "--peers", peers,
            "--ompl-cap", str(ompl_cap), "--out", str(out), "--jobs", str(jobs)]
    if methods is not None:
        argv += ["--methods", methods]
    if dask is not None:
        argv += ["--dask", dask]
    raise typer.Exit(compare.main(argv))


@app.command()
def scenarios() -> None:
    """List the bundled scenarios."""
    from .scenario import bundled, bundled_names

    for i, name in enumerate(bundled_names(), start=1):
        sc = bundled(name)
        typer.echo(f"{i}  {name:24s} {len(sc.obstacles)} obstacles  {sc.description}")


def main() -> None:
    # The work is many small matrix products: BLAS threads only add overhead
    # (and oversubscribe the cores when seeds run in parallel processes).
    from threadpoolctl import threadpool_limits

    try:
        with threadpool_limits(limits=1):
            app()
    except KeyboardInterrupt:
        sys.exit(130)
