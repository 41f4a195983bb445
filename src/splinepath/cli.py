"""The command line: parse, delegate, exit with a clear message.

Exit codes (every command): 0 success (``plan``: the path is certified
collision-free; ``check``: every check passed); 1 bad input or usage, with one
line ``splinepath: error: ...``; 3 a path, but a requested property not proven
(``plan``: not certified collision-free; ``check``: a violation or an
unproven stretch); 4 no path exists (proven); 5 no path found within the budget.

Heavy modules (numpy, numba, scipy, shapely, matplotlib) are imported inside
the commands, so that ``splinepath --help`` starts fast.
"""

from __future__ import annotations

import importlib
import inspect
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, NoReturn, Optional

import typer

from .errors import (
    EXIT_BAD_INPUT,
    EXIT_NOT_PROVEN,
    OutputPathError,
    SplinepathError,
    exit_code,
)

if TYPE_CHECKING:
    from .results import PlanResult

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    help="Smooth, short, collision-free paths for mobile robots: certified C2 splines near the exact shortest path (and the paper's RRT* + spline + VCT-PSO).",
)

#: exit code when a path was planned but is not certified collision-free
EXIT_NOT_CERTIFIED = EXIT_NOT_PROVEN

EXIT_TABLE = (
    "Exit codes: 0 certified collision-free; 1 bad input or usage; 3 a path, but not "
    "certified collision-free; 4 no path exists (proven); 5 no path found within the budget."
)

#: what the first run prints while numba compiles (the cache lives in __pycache__)
COMPILING_MESSAGE = "splinepath: compiling kernels on first use (10-30 s, once; 'splinepath warmup' does it ahead)"


# -- helpers ------------------------------------------------------------------------
def _fail(message: str, code: int = EXIT_BAD_INPUT) -> NoReturn:
    """Print one line ``splinepath: error: ...`` and exit with ``code``."""
    one_line = " ".join(str(message).split())
    typer.echo(f"splinepath: error: {one_line}", err=True)
    raise typer.Exit(code)


def _fail_with(exc: BaseException) -> NoReturn:
    """:func:`_fail` with the exit code of the exception (4, 5 for no path; else 1)."""
    _fail(str(exc) or type(exc).__name__, exit_code(exc))


def _check_output_path(path: Path | None, option: str) -> None:
    """Refuse, before any work, an output path that cannot be written."""
    if path is None:
        return
    if path.is_dir():
        raise OutputPathError(f"cannot write {option} {path}: it is a folder")
    if path.exists() and not os.access(path, os.W_OK):
        raise OutputPathError(f"cannot write {option} {path}: permission denied")
    folder = path.absolute().parent
    while not folder.exists():  # missing folders are created; the first existing one must take them
        folder = folder.parent
    if not folder.is_dir():
        raise OutputPathError(f"cannot write {option} {path}: {folder} is not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise OutputPathError(f"cannot write {option} {path}: folder {folder} is not writable")


def _check_data_path(path: Path | None, option: str, suffixes: tuple[str, ...] | None = None) -> None:
    """:func:`_check_output_path`, then the format by the suffix: JSON or YAML (``.json``, ``.yaml``,
    ``.yml``; :data:`splinepath.io.files.DATA_FORMATS`) unless ``suffixes`` names the only ones."""
    if path is None:
        return
    _check_output_path(path, option)
    if suffixes is None:
        from .io.files import data_format

        data_format(path, option)
    elif path.suffix.lower() not in suffixes:
        what = f"suffix {path.suffix!r}" if path.suffix else "no suffix"
        raise OutputPathError(f"cannot write {option} {path}: {what}; give a file ending in {', '.join(suffixes)}")


PLOT_FORMATS = ("png", "pdf", "svg", "svgz", "jpg", "jpeg", "eps", "ps", "tif", "tiff", "webp", "pgf", "raw", "rgba")


def _check_plot_path(path: Path | None) -> None:
    if path is None:
        return
    _check_output_path(path, "--plot")
    suffix = path.suffix.lower().lstrip(".")
    if suffix and suffix not in PLOT_FORMATS:
        raise OutputPathError(f"cannot write --plot {path}: unknown image format {suffix!r} ({', '.join(PLOT_FORMATS)})")


def __getattr__(name: str) -> Any:
    """``PLAN_KERNELS`` (method -> the kernel modules its default plan compiles): the methods' records
    hold them now (:attr:`~splinepath.methods.base.MethodInfo.kernels`)."""
    if name == "PLAN_KERNELS":
        from .methods import METHODS

        return {m: info.kernels for m, info in METHODS.items()}
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _jit_modules(method: str | None = None) -> list[Path]:
    """The source files of the kernels a plan of ``method`` compiles (its record's ``kernels`` in
    :data:`splinepath.methods.METHODS`; every method's when None or unknown) that define ``@jit`` kernels."""
    from .methods import METHODS

    root = Path(__file__).resolve().parent
    every = sorted({rel for info in METHODS.values() for rel in info.kernels})
    out = []
    for rel in (METHODS[method].kernels if method in METHODS else every):
        src = root / rel
        try:
            if "\n@jit" in src.read_text(encoding="utf-8"):
                out.append(src)
        except OSError:
            continue
    return out


def numba_cache_is_cold(method: str | None = None) -> bool:
    """True when the next plan of ``method`` (every method's when None) will compile: some of
    its kernel modules has no numba index (``*.nbi``) on disk, or only indexes older than its
    source (numba then recompiles)."""
    custom = os.environ.get("NUMBA_CACHE_DIR")
    user = Path.home() / ".cache" / "numba"
    for src in _jit_modules(method):
        pattern = f"{src.stem}.*.nbi"
        if custom:  # numba then caches there only
            places = [Path(custom)]
        else:  # beside the source, or per user when that is read-only
            places = [src.parent / "__pycache__", user]
        stamps = [f.stat().st_mtime for p in places if p.is_dir() for f in p.rglob(pattern)]
        if not stamps or max(stamps) < src.stat().st_mtime:
            return True
    return False


def _say_if_compiling(method: str | None = None) -> bool:
    """Say so now when the cache looks cold for ``method`` (for work done in other processes:
    ``reproduce``'s workers); in this process :func:`_announce_compiling` knows for sure."""
    cold = numba_cache_is_cold(method)
    if cold:
        typer.echo(COMPILING_MESSAGE, err=True)
    return cold


#: whether :func:`_announce_compiling` prints (the tests turn it off: what compiles in a test
#: depends on the tests before it)
ANNOUNCE_COMPILING = True


class _CompileNotice:
    """A listener of numba's ``"numba:compile"`` events (a cache miss, a kernel compiling now):
    prints :data:`COMPILING_MESSAGE` at the first, and records whether any came."""

    def __init__(self) -> None:
        self.compiled = False

    def __enter__(self) -> _CompileNotice:
        from numba.core import event

        notice = self

        class _Listener(event.Listener):
            def on_start(self, ev: Any) -> None:
                if not notice.compiled and ANNOUNCE_COMPILING:
                    typer.echo(COMPILING_MESSAGE, err=True)
                notice.compiled = True

            def on_end(self, ev: Any) -> None:
                pass

        self._listener = _Listener()
        event.register("numba:compile", self._listener)  # type: ignore[no-untyped-call]
        return self

    def __exit__(self, *exc: object) -> None:
        from numba.core import event

        event.unregister("numba:compile", self._listener)  # type: ignore[no-untyped-call]


def _announce_compiling() -> _CompileNotice:
    """``with _announce_compiling() as notice:`` the first kernel that compiles in the block says
    so on stderr (the first run after an install compiles for 10-30 s: not a hang)."""
    return _CompileNotice()


def _not_certified_warning(result: PlanResult) -> str:
    """What the certificate proves about a path it did not certify: for a collision, its measured
    deepest point and signed clearance (the JSON's ``certificate.min_clearance``, the figure
    ``splinepath check`` finds), said in the same figures."""
    cert, R = result.certificate, result.clearance
    head = f"splinepath: warning: the path is NOT collision-free: {result.status.value}"
    if cert.witness is None:
        return (
            f"{head}: the certificate could not decide within its resolution; the curve's clearance "
            f"lies in [{cert.min_clearance_lower:.4g}, {cert.min_clearance:.4g}] m (required {R:g})"
        )
    _, x, y = cert.witness
    low = cert.min_clearance
    where = f"at ({x:.6g}, {y:.6g}), its deepest point, the curve"
    figure = f"(required {R:g}, {result.clearance_shape} clearance; curve min clearance {low:.4g} m)"
    if low < 0:
        return f"{head}: {where} is {-low:.4g} m inside an obstacle or outside the domain {figure}"
    if low < R:
        return f"{head}: {where} comes within {low:.4g} m of an obstacle or the border {figure}"
    return f"{head}: {where} touches the clearance of an obstacle or the border {figure}"


def _version_callback(value: bool) -> None:
    if value:
        from ._version import __version__

        typer.echo(f"splinepath {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: Annotated[
        bool, typer.Option("--version", callback=_version_callback, is_eager=True, help="Print the version and exit.")
    ] = False,
) -> None:
    """Smooth, short, collision-free paths for mobile robots: certified C2 splines near the exact
    shortest path (and the paper's RRT* + spline + VCT-PSO)."""


# -- commands -----------------------------------------------------------------------
def _planner_help() -> str:
    """The ``--planner`` help, from the planners' registry (its records; no planner is imported)."""
    from .planners.registry import PLANNERS

    rows = []
    for info in PLANNERS.values():
        extra = f", the {info.extra} extra" if info.extra else ""
        rows.append(f"{info.name} ({info.describe_budget()}{extra})")
    return ("Front-end of the certified method, any planner of the registry: the default 'visibility' is the "
            "exact shortest path (or a proof that none exists); budget by default: " + "; ".join(rows) + ".")


#: the help's panel of the costmap and costmap-filter options
ZONES = "Costmaps and zones (Nav2 costmap filters)"

#: flags of robot fields by another name: flag parameter -> (the field, the request's name for it). (0.1's
#: ``--margin``, added to the radius, is ``--padding``: ``margin`` is the certified fit's setting.)
_FLAG_ALIASES = {"clearance": ("radius", "clearance")}


def _robot_parameters() -> list[inspect.Parameter]:
    """A ``--flag`` for every field of :data:`splinepath.motion.robot.ROBOT_FIELDS` (its name with
    dashes), in the help's "Robot" and "Drive" panels: the same names as the file's ``robot:`` keys."""
    from .motion.robot import ROBOT_FIELDS

    params = []
    aliases = {field: alias for alias, (field, _) in _FLAG_ALIASES.items()}
    fields = [(name, name, spec) for name, spec in ROBOT_FIELDS.items()]
    fields += [(alias, field, ROBOT_FIELDS[field]) for alias, (field, _) in _FLAG_ALIASES.items()]
    for name, field, spec in fields:
        flag = "--" + name.replace("_", "-")
        names = [flag]
        unit = f", {spec.unit}" if spec.unit else ""
        panel = "Robot" if spec.group == "robot" else "Drive"
        text = f"{spec.help[0].upper()}{spec.help[1:]}{unit} (robot: {name})."
        if name != field:
            text = f"The same as --{field.replace('_', '-')} (its earlier name)."
        elif field in aliases:
            text += f" Also --{aliases[field]}."
        kind: Any
        if spec.rule == "bool":
            names = [f"{flag}/--no-{name.replace('_', '-')}"]
            kind = Optional[bool]
        elif spec.rule in ("choice", "polygon"):
            kind = Optional[str]
        else:
            kind = Optional[float]
        option = typer.Option(*names, help=text, rich_help_panel=panel, show_default=False)
        params.append(inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=None,
                                        annotation=Annotated[kind, option]))
    return params


def plan(
    scenario: Annotated[str, typer.Argument(help="Scenario file (.json/.yaml) or bundled name or number (1-6).")],
    seed: Annotated[Optional[int], typer.Option(help="Seed of every random choice (drawn and recorded if omitted).")] = None,
    method: Annotated[str, typer.Option(help="'certified' (default: certified collision-free, near-shortest) or 'paper' (the paper's method, honestly checked).")] = "certified",
    start: Annotated[Optional[tuple[float, float]], typer.Option(help="Start X Y, metres (overrides the file's; needed on a bare map).")] = None,
    goal: Annotated[Optional[tuple[float, float]], typer.Option(help="Goal X Y, metres (overrides the file's; needed on a bare map).")] = None,
    allow_unknown: Annotated[bool, typer.Option(help="On a map: unknown cells are free (default: obstacles).")] = False,
    costmap: Annotated[Optional[bool], typer.Option("--costmap/--no-costmap", help="The map's image holds Nav2 costmap values (mode: raw): 254 lethal, 255 unknown (default: the YAML's costmap key).", rich_help_panel=ZONES)] = None,
    cost_weight: Annotated[Optional[float], typer.Option(help="W >= 0: with --costmap, minimize length + W x the integral of cost / 252 along the curve, within --max-detour x the shortest length (R stays the certified bound).", rich_help_panel=ZONES)] = None,
    keepout: Annotated[Optional[list[Path]], typer.Option(help="A Nav2 KeepoutFilter mask (map_server YAML): its lethal cells are obstacles; repeatable.", rich_help_panel=ZONES)] = None,
    speed_mask: Annotated[Optional[Path], typer.Option(help="A Nav2 SpeedFilter mask (map_server YAML): the trajectory keeps its limit everywhere (needs --v-max).", rich_help_panel=ZONES)] = None,
    speed_type: Annotated[Optional[str], typer.Option(help="The speed mask's limit: 'percent' of --v-max (default) or 'absolute' (m/s).", rich_help_panel=ZONES)] = None,
    speed_base: Annotated[Optional[float], typer.Option(help="limit = base + multiplier x mask value (default 100 for percent, 0 for absolute).", rich_help_panel=ZONES)] = None,
    speed_multiplier: Annotated[Optional[float], typer.Option(help="The multiplier of that rule (default -1 for percent, 1 for absolute).", rich_help_panel=ZONES)] = None,
    planner: Annotated[Optional[str], typer.Option(help=_planner_help())] = None,
    objective: Annotated[Optional[str], typer.Option(help="What the certified fit minimizes: 'length' (default), 'time' (a surrogate of the driving time under --v-max, --a-lat-max, --omega-max: wider, faster turns), 'energy' (a surrogate of the drive energy under those limits and the drive), or 'weighted' (time + --energy-weight x energy).")] = None,
    energy_weight: Annotated[Optional[float], typer.Option(help="lambda of --objective weighted: seconds per joule, >= 0 (0 is the time objective).")] = None,
    prefer_clearance: Annotated[Optional[float], typer.Option(help="A preferred clearance P >= the robot's clearance R, metres: keep P from obstacles wherever that costs at most --max-detour x the shortest length, and as far as that allows elsewhere (R stays the certified bound).")] = None,
    max_detour: Annotated[Optional[float], typer.Option(help="F >= 1, the budget of --prefer-clearance or --cost-weight: the curve is at most F x the shortest length keeping R (default 1.05).")] = None,
    rrt_iterations: Annotated[Optional[int], typer.Option(help="RRT*'s iterations (the paper's method; the certified method's --planner rrt_star, held: without it 1000 are doubled up to 32000 until a path is found).")] = None,
    setting: Annotated[Optional[list[str]], typer.Option("--set", help="Any other setting of the method, NAME=VALUE (e.g. knot_spacing=0.1, fit_turn_radius=0); repeatable. 'python -c \"import splinepath; print(splinepath.show_options())\"' lists them.")] = None,
    output: Annotated[Optional[Path], typer.Option("--output", "-o", help="Write the result here: JSON (.json) or YAML (.yaml, .yml), by the suffix.")] = None,
    plot: Annotated[Optional[Path], typer.Option(help="Draw the result as PNG here.")] = None,
    rate: Annotated[float, typer.Option(help="Rate of the trajectory stream, Hz: a finite frequency > 0, giving at most 1,000,000 samples (MAX_STREAM_SAMPLES) over the drive.", rich_help_panel="Output of a timed robot")] = 50.0,
    trajectory_csv: Annotated[Optional[Path], typer.Option(help="Write the trajectory stream (t,x,y,yaw,v,omega,a) as CSV here (.csv).", rich_help_panel="Output of a timed robot")] = None,
    nav_path: Annotated[Optional[Path], typer.Option(help="Write the trajectory as a nav_msgs/Path-shaped mapping here: JSON (.json) or YAML (.yaml, .yml).", rich_help_panel="Output of a timed robot")] = None,
    animate: Annotated[Optional[Path], typer.Option(help="Write a GIF of the robot driving the trajectory here (.gif).", rich_help_panel="Output of a timed robot")] = None,
    **robot_flags: Any,
) -> None:
    """Plan one scenario and print a summary; exit 3 if the path is not certified collision-free.

    The robot is the scenario's robot: section with these flags over it (the same names); a flag that overrides the file says so on stderr.
    """
    if seed is not None and seed < 0:
        _fail(f"--seed must be a whole number >= 0, got {seed}")
    try:
        _check_data_path(output, "--output")
        _check_data_path(nav_path, "--nav-path")
        _check_data_path(trajectory_csv, "--trajectory-csv", (".csv",))
        _check_data_path(animate, "--animate", (".gif",))
        _check_plot_path(plot)
        from .io.files import load_scenario
        from .pipeline import make_request
        from .request import parse_settings

        from .world.masks import apply_zones

        sc = load_scenario(scenario, start=start, goal=goal, allow_unknown=allow_unknown or None, costmap=costmap)
        sc, zones = apply_zones(sc, keepout=keepout or None, speed_mask=speed_mask, speed_type=speed_type,
                                speed_base=speed_base, speed_multiplier=speed_multiplier)
        robot: dict[str, Any] = {}
        for flag, value in robot_flags.items():
            name = _FLAG_ALIASES[flag][1] if flag in _FLAG_ALIASES else flag
            if value is not None and name in robot:
                _fail(f"--{flag.replace('_', '-')} and the flag of {name} are one field: give one of them")
            if value is not None:
                robot[name] = value
        given = {"planner": planner, "objective": objective, "energy_weight": energy_weight,
                 "rrt_iterations": rrt_iterations, "prefer_clearance": prefer_clearance, "max_detour": max_detour,
                 "cost_weight": cost_weight}
        named = {**robot, **{k: v for k, v in given.items() if v is not None}}
        sets = parse_settings(setting or [])
        from .request import ROBOT_ALIASES

        twice = sorted({ROBOT_ALIASES.get(k, k) for k in sets} & {ROBOT_ALIASES.get(k, k) for k in named})
        if twice:
            _fail(f"{twice[0]} is given by --set and by its own flag: give it once")
        flags = {**sets, **named}
        request = make_request(sc, method=method, seed=seed, layers=[("flag", flags)], zones=zones)
        for note in request.notes:
            typer.echo(f"splinepath: note: {note}", err=True)
        if not request.robot.timed and (trajectory_csv or nav_path or animate):
            _fail("--trajectory-csv, --nav-path and --animate need a robot: --v-max or a robot: section")
        from .request import check_stream

        rate = check_stream(request, sc, rate, streams=bool(output or trajectory_csv or nav_path))
        from .pipeline import plan as run_plan

        with _announce_compiling():
            result = run_plan(sc, request=request)
    except (SplinepathError, ValueError, TypeError) as exc:
        from .errors import NoPathExists

        if isinstance(exc, NoPathExists) and plot is not None:  # the proof, drawn: the sealing obstacles
            from .io.plotting import plot_no_path, result_figure, save_figure

            fig = result_figure(sc)
            plot_no_path(sc, exc.witness, exc.sealed, fig.axes[0])
            save_figure(fig, plot)
        _fail_with(exc)
    _write_plan(result, output=output, plot=plot, rate=rate, trajectory_csv=trajectory_csv, nav_path=nav_path,
                animate=animate)
    from .io.summary import plan_summary

    typer.echo(plan_summary(result))
    if result.motion_warning is not None:
        typer.echo(f"splinepath: warning: no trajectory: {result.motion_warning}", err=True)
    if not result.collision_free:
        typer.echo(_not_certified_warning(result), err=True)
        raise typer.Exit(EXIT_NOT_CERTIFIED)
    if result.curvature is not None and not result.curvature.met:
        cc = result.curvature
        typer.echo(
            f"splinepath: warning: curvature bound not achieved ({cc.status.value}): the curve turns at "
            f"curvature {cc.max_curvature:.4g} 1/m (radius {1 / cc.max_curvature:.4g} m) against the "
            f"--min-turn-radius {cc.min_turn_radius:g} m; it is certified collision-free",
            err=True,
        )
        raise typer.Exit(EXIT_NOT_CERTIFIED)
    if result.motion_warning is not None:
        raise typer.Exit(EXIT_NOT_CERTIFIED)


def _write_plan(result: PlanResult, *, output: Path | None, plot: Path | None, rate: float,
                trajectory_csv: Path | None, nav_path: Path | None, animate: Path | None) -> None:
    """Write what ``plan`` was asked to: the JSON, the trajectory's stream and GIF, the figure."""
    try:
        traj = result.trajectory
        if traj is not None and (output or trajectory_csv or nav_path):
            from .motion.stream_limits import stream_size

            stream_size(traj.duration, rate)  # refused before any file is written
        if output is not None:
            from .io.files import write_result

            write_result(result, output, rate=rate)
        if traj is not None:
            from .io.files import write_data
            from .motion import nav_path_dict
            from .motion import trajectory_csv as csv_text

            if trajectory_csv is not None or nav_path is not None:
                stream = traj.stream(rate)
                if trajectory_csv is not None:
                    trajectory_csv.parent.mkdir(parents=True, exist_ok=True)
                    trajectory_csv.write_text(csv_text(stream), encoding="utf-8")
                if nav_path is not None:
                    write_data(nav_path_dict(stream), nav_path)
            if animate is not None:
                from .io.motion_plots import animate as write_gif

                write_gif(traj, animate, scenario=result.scenario)
        if plot is not None:  # the path, and its clearance profile under it
            from .io.clearance_plots import figure_plan
            from .io.plotting import save_figure

            save_figure(figure_plan(result), plot)
    except OSError as exc:
        _fail(f"cannot write {exc.filename or output}: {exc.strerror or exc}")
    except SplinepathError as exc:
        _fail_with(exc)


def _with_robot_flags(fn: Any) -> Any:
    """``fn`` with its ``**robot_flags`` replaced by one parameter per robot field (typer reads the
    signature and the annotations)."""
    sig = inspect.signature(fn)
    extra = _robot_parameters()
    fn.__signature__ = sig.replace(
        parameters=[p for p in sig.parameters.values() if p.kind is not inspect.Parameter.VAR_KEYWORD] + extra)
    fn.__annotations__ = {**fn.__annotations__, **{p.name: p.annotation for p in extra}}
    fn.__annotations__.pop("robot_flags", None)
    return fn


app.command(epilog=EXIT_TABLE)(_with_robot_flags(plan))


@app.command()
def check(
    scenario: Annotated[str, typer.Argument(help="Scenario file (.json/.yaml) or bundled name or number.")],
    result: Annotated[Path, typer.Argument(help="Result JSON written by 'splinepath plan --output'.")],
    clearance: Annotated[Optional[float], typer.Option(help="Clearance to check, metres (default: the result's).")] = None,
    disc: Annotated[Optional[bool], typer.Option("--disc/--square", help="Euclidean clearance from every obstacle (--disc), or rectangles grown into larger rectangles (--square); default: the result's clearance_shape.")] = None,
    start: Annotated[Optional[tuple[float, float]], typer.Option(help="Start X Y, metres (a map's YAML as the scenario needs it).")] = None,
    goal: Annotated[Optional[tuple[float, float]], typer.Option(help="Goal X Y, metres.")] = None,
    allow_unknown: Annotated[Optional[bool], typer.Option("--allow-unknown/--unknown-is-obstacle", help="A map's unknown cells free, as the plan had them (default: the scenario's allow_unknown, else obstacles).")] = None,
    costmap: Annotated[Optional[bool], typer.Option("--costmap/--no-costmap", help="The map's image holds Nav2 costmap values, as the plan read it (default: the YAML's costmap key).")] = None,
    keepout: Annotated[Optional[list[Path]], typer.Option(help="A Nav2 keep-out mask (map_server YAML) whose zones the path must keep out of, as of obstacles; repeatable.")] = None,
    footprint: Annotated[Optional[str], typer.Option(help="A robot footprint \"[[x, y], ...]\" (metres, robot frame, Nav2's form): its area swept along the curve, heading the tangent, is checked too.")] = None,
    start_yaw: Annotated[Optional[float], typer.Option(help="With --footprint: the heading before the robot drives off (radians): the turn in place is checked.")] = None,
    goal_yaw: Annotated[Optional[float], typer.Option(help="With --footprint: the heading to turn to in place at the goal (radians).")] = None,
) -> None:
    """Check a planned path against its scenario, independently of the planner (shapely + scipy).

    Rebuilds the continuous curve from the result's knots and knot_params and
    proves it keeps the clearance (chord sag bounds), then checks the
    dense_path chords. Prints one line; exits 0 when every check passes, 3 on a
    violation or a stretch it cannot prove, 1 on unreadable input.
    """
    from .verify.check import check_files

    try:
        report = check_files(
            scenario, result, clearance=clearance, shape=None if disc is None else ("disc" if disc else "square"),
            start=start, goal=goal, allow_unknown=allow_unknown, costmap=costmap, keepout=keepout or (),
            footprint=footprint, start_yaw=start_yaw, goal_yaw=goal_yaw,
        )
    except (SplinepathError, ValueError, TypeError) as exc:
        _fail_with(exc)
    typer.echo(report.summary())
    if not report.ok:
        raise typer.Exit(EXIT_NOT_PROVEN)


@app.command()
def warmup() -> None:
    """Compile and cache every numba kernel now (plans a tiny scenario with each method)."""
    import time

    from .pipeline import METHODS, plan as run_plan
    from .world.scenario import Scenario

    tiny = Scenario.from_dict({
        "name": "warmup", "domain": [0.0, 0.0, 1.0, 1.0], "start": [0.1, 0.1], "goal": [0.9, 0.9],
        "obstacles": [{"type": "rectangle", "bounds": [0.4, 0.4, 0.6, 0.6]},
                      {"type": "circle", "center": [0.7, 0.3], "radius": 0.05},
                      {"type": "polygon", "vertices": [[0.2, 0.6], [0.35, 0.6], [0.3, 0.75]]}],
    })
    from .world.scenario import bundled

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
        from .world.collision import CollisionChecker
        from .planners.exact.visibility import tangent_search

        tangent_search(CollisionChecker(tiny, clearance=0.02), tiny.start, tiny.goal, use_lattice=True)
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
    from .io.files import load_scenario
    from .experiments.reproduce import parse_settings, reproduce_to_folder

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
    from .experiments.reproduce import report_from_store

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

    from .world.scenario import resolve_bundled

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
    script = Path(__file__).resolve().parents[2] / "benchmarks" / "compare.py"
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
        from .experiments.scen import load_scen, rows_csv, run_scen, summarize, summary_text
        from .world.navmesh import load_mesh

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
    from .world.generate import generate as make_world
    from .io.files import write_data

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
    from .world.scenario import bundled, bundled_names

    for i, name in enumerate(bundled_names(), start=1):
        sc = bundled(name)
        typer.echo(f"{i}  {name:24s} {len(sc.obstacles)} obstacles  {sc.description}")


def _click_exceptions() -> Any:
    """click's exception classes (typer vendors click as ``typer._click`` from 0.17 on)."""
    for name in ("typer._click.exceptions", "click.exceptions"):
        try:
            return importlib.import_module(name)
        except ImportError:
            continue
    raise ImportError("neither typer._click nor click is installed")  # pragma: no cover


def run(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default: ``sys.argv[1:]``); return the exit code.

    Usage errors (an unknown option, ``--seed 1e99``) print one line
    ``splinepath: error: ...`` and return 1, not click's usage box and 2.
    """
    errors = _click_exceptions()
    try:
        code = app(args=argv, prog_name="splinepath", standalone_mode=False)
    except errors.NoArgsIsHelpError:  # the help is printed already
        return EXIT_BAD_INPUT
    except errors.UsageError as exc:
        where = f" (see '{exc.ctx.command_path} --help')" if exc.ctx is not None else ""
        message = " ".join(exc.format_message().split())
        typer.echo(f"splinepath: error: {message}{where}", err=True)
        return EXIT_BAD_INPUT
    except errors.ClickException as exc:
        typer.echo(f"splinepath: error: {' '.join(exc.format_message().split())}", err=True)
        return EXIT_BAD_INPUT
    except (KeyboardInterrupt, typer.Abort):
        return 130
    return code if isinstance(code, int) else 0


def main() -> None:
    # The work is many small matrix products: BLAS threads only add overhead
    # (and oversubscribe the cores when seeds run in parallel processes).
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("MKL_NUM_THREADS", "1")
    sys.exit(run())
