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
    # --- motion (issue 11): a robot's limits time the path; a scenario's robot: section gives defaults ---
    v_max: Annotated[Optional[float], typer.Option(help="Robot speed limit, m/s (asks for a trajectory).", rich_help_panel="Motion")] = None,
    a_max: Annotated[Optional[float], typer.Option(help="Tangential acceleration limit, m/s^2.", rich_help_panel="Motion")] = None,
    a_lat_max: Annotated[Optional[float], typer.Option(help="Centripetal acceleration limit, m/s^2.", rich_help_panel="Motion")] = None,
    omega_max: Annotated[Optional[float], typer.Option(help="Yaw rate limit, rad/s.", rich_help_panel="Motion")] = None,
    start_yaw: Annotated[Optional[float], typer.Option(help="Heading at the start, radians.", rich_help_panel="Motion")] = None,
    goal_yaw: Annotated[Optional[float], typer.Option(help="Heading at the goal, radians.", rich_help_panel="Motion")] = None,
    rate: Annotated[float, typer.Option(help="Rate of the trajectory stream, Hz.", rich_help_panel="Motion")] = 50.0,
    trajectory_csv: Annotated[Optional[Path], typer.Option(help="Write the trajectory stream (t,x,y,yaw,v,omega,a) as CSV here.", rich_help_panel="Motion")] = None,
    nav_path: Annotated[Optional[Path], typer.Option(help="Write the trajectory as nav_msgs/Path-shaped JSON here.", rich_help_panel="Motion")] = None,
    animate: Annotated[Optional[Path], typer.Option(help="Write a GIF of the robot driving the trajectory here.", rich_help_panel="Motion")] = None,
) -> None:
    """Plan one scenario and print a summary; exit 3 if the path is not certified collision-free."""
    from .io import load_scenario, result_to_dict, write_json
    from .motion.request import motion_request, plan_arguments
    from .pipeline import plan as run_plan

    if seed is not None and seed < 0:
        _fail(f"--seed must be a whole number >= 0, got {seed}")
    try:
        sc = load_scenario(scenario)
        request = motion_request(scenario, v_max=v_max, a_max=a_max, a_lat_max=a_lat_max, omega_max=omega_max,
                                 start_yaw=start_yaw, goal_yaw=goal_yaw)
        if request.robot is None and (trajectory_csv or nav_path or animate):
            _fail("--trajectory-csv, --nav-path and --animate need a robot: --v-max or a robot: section")
        extra: dict[str, object] = plan_arguments(
            request, sc, method=method, clearance=clearance, clearance_shape=clearance_shape
        )
        if rrt_iterations is not None:
            extra["rrt_iterations"] = rrt_iterations
            if method == "certified":
                extra["rrt_max_iterations"] = rrt_iterations
        result = run_plan(sc, method=method, seed=seed, **extra)  # type: ignore[arg-type]
    except (SplinepathError, ValueError) as exc:
        _fail(str(exc))
    traj, motion_warning = None, None
    if request.robot is not None:
        from .errors import TurnTooTight
        from .motion import trajectory_of

        try:
            traj = trajectory_of(result, request.robot)
        except TurnTooTight as exc:
            motion_warning = str(exc)
        except SplinepathError as exc:
            _fail(str(exc))
    try:
        if output is not None:
            data = result_to_dict(result)
            if traj is not None:
                from .motion import motion_dict

                data.update(motion_dict(traj, rate=rate))
            write_json(data, output)
        if traj is not None:
            from .motion import nav_path_dict
            from .motion import trajectory_csv as csv_text

            stream = traj.stream(rate)
            if trajectory_csv is not None:
                trajectory_csv.parent.mkdir(parents=True, exist_ok=True)
                trajectory_csv.write_text(csv_text(stream), encoding="utf-8")
            if nav_path is not None:
                write_json(nav_path_dict(stream), nav_path)
            if animate is not None:
                from .motion.plots import animate as write_gif

                write_gif(traj, animate, scenario=sc)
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
        + ("" if traj is None else f" | drive {traj.duration:.3f} s at <= {traj.robot.v_max:g} m/s")
    )
    if motion_warning is not None:
        typer.echo(f"splinepath: warning: no trajectory: {motion_warning}", err=True)
    if not result.collision_free:
        w = result.certificate.witness
        where = "" if w is None else f" (e.g. at ({w[1]:.4f}, {w[2]:.4f}))"
        typer.echo(
            f"splinepath: warning: the path is NOT collision-free: {result.status.value}{where}, "
            f"deepest {result.metrics.max_penetration:.4g} m",
            err=True,
        )
        raise typer.Exit(EXIT_NOT_CERTIFIED)
    if motion_warning is not None:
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
