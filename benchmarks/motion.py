"""Our time-optimal velocity profile against TOPP-RA (toppra) on the same path and limits.

    python benchmarks/motion.py [--scenario 3] [--length 20] [--grid 100 300 1000] [--repeats 20]

The path: the certified plan of a bundled scenario (seed 1), scaled so that
it is ``--length`` metres long (a 20 m office-like route by default). The
limits (``ROBOT`` below): ``v_max``, ``a_max``, ``a_lat_max``, ``omega_max``
and a differential drive's wheel speeds. toppra gets them as exact
constraints on the spline's own parameter
(``splinepath.motion.profile.toppra_constraints``: the speed caps as an
``xbound``, the tangential acceleration as a canonical linear constraint),
not its per-axis joint boxes, so both solve the same problem.

Two tables, for each ``--grid`` N (uniform steps of length / (N - 1)):

1. *Same grid, same caps*: our grid after refinement
   (``velocity_profile(ds=length / (N - 1))``; the refinement splits the
   intervals where the robot is slow) and its speed caps go to both our
   forward-backward pass and toppra's TOPPRA (seidel); durations must agree.
   "ours, pass" times the pass alone (the solver against the solver);
   "ours, from the spline" all of ``velocity_profile`` (arc-length table,
   grid, curvature bounds, refinement, pass), against toppra given that grid
   and those caps for free.
2. *End to end*: ``velocity_profile`` from the spline (arc-length table,
   grid, curvature bounds, refinement, pass) against toppra as one would use
   it: N uniform gridpoints, caps at its gridpoints only. Both durations are
   compared with the converged one (ours at 20 001 + grid points): toppra's
   is too short because it does not see the curvature between gridpoints.

Times are medians over ``--repeats`` interleaved runs (so a change of load
hits both alike); "ours" rebuilds the spline's arc-length table every run,
toppra includes evaluating its constraints.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable

import numpy as np

from splinepath import PathSpline, bundled, plan
from splinepath.motion import RobotModel, velocity_profile
from splinepath.motion.profile import _times, forward_backward, toppra_constraints

ROBOT = RobotModel(v_max=1.0, a_max=0.5, a_lat_max=0.5, omega_max=1.5, track_width=0.3, wheel_v_max=1.1)


def _timed(fn: Callable[[], object]) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def _race(a: Callable[[], object], b: Callable[[], object], repeats: int) -> tuple[float, float]:
    ta, tb = [], []
    for _ in range(repeats):
        ta.append(_timed(a))
        tb.append(_timed(b))
    return statistics.median(ta), statistics.median(tb)


def _toppra_duration(algo: object, param: np.ndarray) -> float:
    sd = algo.problem_data.sd_vec  # type: ignore[attr-defined]
    return float(np.sum(2.0 * np.diff(param) / (sd[1:] + sd[:-1])))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="3")
    ap.add_argument("--length", type=float, default=20.0)
    ap.add_argument("--grid", type=int, nargs="+", default=[100, 300, 1000])
    ap.add_argument("--repeats", type=int, default=20)
    args = ap.parse_args()
    import toppra

    result = plan(bundled(args.scenario), seed=1)
    scale = args.length / result.spline.length()
    spline = PathSpline(result.spline.knots * scale, result.spline.breakpoints * scale)
    length = spline.length()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"# {platform.node()} {platform.machine()}, {os.cpu_count()} cores, load {load:.1f}; "
          f"path: {result.scenario.name} (seed 1, certified) scaled to {length:.3f} m; {ROBOT}")
    reference = velocity_profile(spline, ROBOT, ds=length / 20000)
    print(f"# converged duration: {reference.duration:.4f} s ({reference.s.size} grid points)")

    print("\n1. Same grid, same caps (the solvers alone)\n")
    print("| N | grid points | ours, pass (ms) | ours, from the spline (ms) | toppra (ms) | toppra / ours pass "
          "| toppra / ours from the spline | ours (s) | toppra (s) | difference |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n in args.grid:
        prof = velocity_profile(spline, ROBOT, ds=length / (n - 1))
        s, param, x_cap = prof.s, prof.param.copy(), prof.v_cap**2
        param[0], param[-1] = 0.0, spline.duration
        cap = prof.v_cap

        def ours() -> None:
            x = forward_backward(s, x_cap, a_max=ROBOT.a_max, x_start=0.0, x_end=0.0)
            _times(s, np.sqrt(x))

        def theirs() -> object:
            algo = toppra.algorithm.TOPPRA(
                toppra_constraints(spline, ROBOT, speed_cap_of_param=cap), spline, gridpoints=param,
                solver_wrapper="seidel",
            )
            algo.compute_parameterization(0.0, 0.0)
            return algo

        def ours_full() -> object:
            spline.__dict__.pop("_arc_table", None)  # rebuild the arc-length table every run
            return velocity_profile(spline, ROBOT, ds=length / (n - 1))

        t_ours, t_theirs = _race(ours, theirs, args.repeats)
        t_full, t_theirs2 = _race(ours_full, theirs, args.repeats)
        t_theirs = statistics.median([t_theirs, t_theirs2])
        d_theirs = _toppra_duration(theirs(), param)
        print(f"| {n} | {s.size} | {1e3 * t_ours:.3f} | {1e3 * t_full:.2f} | {1e3 * t_theirs:.2f} | "
              f"{t_theirs / t_ours:.0f}x | {t_theirs / t_full:.1f}x | "
              f"{prof.duration:.4f} | {d_theirs:.4f} | {100 * (d_theirs / prof.duration - 1):+.3f} % |")

    print("\n2. End to end: ours from the spline; toppra on N uniform gridpoints, caps at them only\n")
    print("| N | ours (ms) | toppra (ms) | toppra / ours | ours (s) | vs converged | toppra (s) | vs converged |")
    print("|---|---|---|---|---|---|---|---|")
    for n in args.grid:
        grid = np.linspace(0.0, spline.duration, n)

        def ours_full() -> object:
            spline.__dict__.pop("_arc_table", None)  # rebuild the arc-length table every run
            return velocity_profile(spline, ROBOT, ds=length / (n - 1))

        def theirs_own() -> object:
            algo = toppra.algorithm.TOPPRA(toppra_constraints(spline, ROBOT), spline, gridpoints=grid, solver_wrapper="seidel")
            algo.compute_parameterization(0.0, 0.0)
            return algo

        t_ours, t_theirs = _race(ours_full, theirs_own, args.repeats)
        d_ours = velocity_profile(spline, ROBOT, ds=length / (n - 1)).duration
        d_theirs = _toppra_duration(theirs_own(), grid)
        ref = reference.duration
        print(f"| {n} | {1e3 * t_ours:.2f} | {1e3 * t_theirs:.2f} | {t_theirs / t_ours:.1f}x | {d_ours:.4f} | "
              f"{100 * (d_ours / ref - 1):+.2f} % | {d_theirs:.4f} | {100 * (d_theirs / ref - 1):+.2f} % |")


if __name__ == "__main__":
    main()
