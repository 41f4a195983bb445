"""The command line: parse, delegate, exit with a clear message."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated, Any, NoReturn, Optional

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
    clearance: Annotated[float, typer.Option("--clearance", "--radius", help="Robot radius: the Euclidean distance kept from obstacles and the border, metres.")] = 0.0,
    clearance_shape: Annotated[str, typer.Option(help="'disc' (default): a Euclidean distance (a disc robot); 'square': rectangles grown by it into larger rectangles, as a grid inflation does.")] = "disc",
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
        extra: dict[str, Any] = {}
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
    out: Annotated[Path, typer.Option(help="Folder for tables, figures and report.md.")] = Path("results"),
    jobs: Annotated[Optional[int], typer.Option(help="Worker processes (default: all cores).")] = None,
    method: Annotated[str, typer.Option(help="Planning method passed to plan(): 'paper' reproduces the paper.")] = "paper",
    scenario: Annotated[Optional[list[str]], typer.Option("--scenario", "-s", help="Scenario file or bundled name/number; repeat for several (default: the six bundled).")] = None,
    clearance: Annotated[float, typer.Option(help="Clearance kept from obstacles and the border, metres.")] = 0.0,
    setting: Annotated[Optional[list[str]], typer.Option("--set", help="Override a setting of the method, NAME=VALUE (e.g. rrt_iterations=600); repeatable.")] = None,
    progress: Annotated[bool, typer.Option(help="Show a progress bar.")] = True,
) -> None:
    """Reproduce the paper's Table 2 and Figs. 1-3 over many seeds; write them into OUT."""
    from .io import load_scenario
    from .reproduce import parse_settings, reproduce_to_folder

    try:
        scs = None if not scenario else [load_scenario(s) for s in scenario]
        rep, written = reproduce_to_folder(
            out, scs, seeds=seeds, method=method, clearance=clearance, jobs=jobs, progress=progress,
            **parse_settings(setting or []),
        )
    except (SplinepathError, ValueError, OSError) as exc:
        _fail(str(exc))
    typer.echo(
        f"{len(rep.records)} runs ({len(rep.scenarios)} scenarios x {len(rep.seeds)} seeds, "
        f"{rep.jobs} jobs) in {rep.wall_time_s:.1f} s; wrote {written['report']} and {len(written) - 1} more files"
    )
    if rep.n_failed:
        typer.echo(f"splinepath: warning: {rep.n_failed} run(s) failed; see {written['runs_csv']}", err=True)


@app.command()
def benchmark(
    seeds: Annotated[int, typer.Option(help="Seeds 0 .. N-1 for every tool.")] = 5,
    scenarios: Annotated[str, typer.Option(help="Bundled scenarios, e.g. 1,3,6.")] = "1,2,3,4,5,6",
    methods: Annotated[Optional[str], typer.Option(help="splinepath methods, comma-separated (default: all).")] = None,
    peers: Annotated[str, typer.Option(help="Peers to run when installed ('' for none).")] = "ompl,pathplanning",
    ompl_cap: Annotated[float, typer.Option(help="OMPL time cap per run, s.")] = 5.0,
    out: Annotated[Path, typer.Option(help="Folder for the CSV files.")] = Path("benchmarks/results"),
) -> None:
    """Time every method against OMPL's and pathplanning's RRT* (benchmarks/compare.py)."""
    import importlib.util

    script = Path(__file__).resolve().parents[2] / "benchmarks" / "compare.py"
    spec = importlib.util.spec_from_file_location("splinepath_benchmarks_compare", script)
    if not script.is_file() or spec is None or spec.loader is None:
        _fail(f"the benchmark harness is not here ({script}): it ships with the source tree, run from a checkout")
    compare = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = compare
    spec.loader.exec_module(compare)
    argv = ["--seeds", str(seeds), "--scenarios", scenarios, "--peers", peers,
            "--ompl-cap", str(ompl_cap), "--out", str(out)]
    if methods is not None:
        argv += ["--methods", methods]
    raise typer.Exit(compare.main(argv))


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
    from .generate import generate as make_world
    from .io import write_json

    if seed < 0:
        _fail(f"--seed must be a whole number >= 0, got {seed}")
    try:
        sc = make_world(kind, seed=seed, size=size, n=n, clearance=clearance)
    except SplinepathError as exc:
        _fail(str(exc))
    try:
        if output.suffix.lower() in (".yaml", ".yml"):
            import yaml

            output.parent.mkdir(parents=True, exist_ok=True)
            dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml's is ~3x faster when present
            output.write_text(yaml.dump(sc.to_dict(), Dumper=dumper, sort_keys=False), encoding="utf-8")
        else:
            write_json(sc.to_dict(), output)
    except OSError as exc:
        _fail(f"cannot write {exc.filename or output}: {exc.strerror or exc}")
    typer.echo(f"{sc.name}: {sc.description} -> {output}")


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
