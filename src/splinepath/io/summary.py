"""The one-line summary ``splinepath plan`` prints, from a result alone."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..results import PlanResult


def plan_summary(result: PlanResult) -> str:
    """Length, its ratio to the shortest path where known, clearance and time; the paper's
    K / U / J counts and Cr where its objective was minimized (every count as in the JSON); the
    drive's duration (and energy) for a timed robot."""
    lengths = result.lengths
    head = f"{result.scenario.name} seed {result.seed} [{result.method}]: {result.status.value}"
    clearance = (
        f"clearance {result.metrics.min_clearance:.3g} m"
        + (f" (required {result.clearance:g}, {result.clearance_shape})" if result.clearance > 0 else "")
    )
    time = f"{result.timings_s['total']:.3f} s"
    if result.cr is not None and result.rrt is not None:  # the paper's method: its counts and objective
        line = (
            f"{head} | K {len(result.rrt.path)} U {len(result.knots)} J {len(result.path)} | "
            f"length rrt {lengths['rrt']:.4f} diluted {lengths['seed']:.4f} spline {lengths['spline']:.4f} m | "
            f"Cr {result.cr:.4f} | {clearance} | {time}"
        )
    else:
        fe = result.front_end
        foot = result.footprint
        if foot is not None:  # a footprint: the inscribed disc's shortest length bounds any path of the body
            route = {"covering_disc": "the covering disc's route", "car_search": "the car's search"}.get(
                foot.route, "the search over poses")
            drives = len(getattr(result.spline, "curves", ())) or 1
            directions = getattr(result.spline, "directions", (1,))
            cusps = sum(a != b for a, b in zip(directions, directions[1:]))
            if foot.route == "car_search":
                route += (f", {drives} stretch{'es' if drives > 1 else ''} ({sum(d < 0 for d in directions)} in "
                          f"reverse), {cusps} cusp{'s' if cusps != 1 else ''}")
            elif drives > 1:
                route += f", {drives} drives turning in place between them"
            bound, of = foot.lower_bound
            ratio = (f" = {lengths['spline'] / bound:.5f} x {of} path "
                     f"({bound:.4f} m, a lower bound), by {route}; the swept area "
                     f"{foot.certificate.status.value}")
            if foot.certificate.witness is not None:
                w = foot.certificate.witness
                ratio += (f" (the footprint at ({w.x:.4g}, {w.y:.4g}, yaw {w.yaw:.3g} rad) meets "
                          f"{'the border' if w.obstacle < 0 else f'obstacle {w.obstacle}'} at ({w.point[0]:.4g}, "
                          f"{w.point[1]:.4g}))")
        elif fe.tangent is not None:  # an exact front-end: its length is the shortest path's
            ratio = f" = {lengths['spline'] / fe.length:.5f} x the shortest path ({fe.length:.4f} m)"
            allow = float(fe.info.get("allowance", 0.0))
            # the allowance bounds curves that turn no tighter than its radius: said only for those
            turn = float(fe.info.get("turn_radius", 0.0))
            keeps = result.curvature.met if result.curvature is not None else (
                turn > 0.0 and result.metrics.max_curvature * turn <= 1.0 + 1e-6)
            if allow > 0.0 and keeps:
                ratio += f", {lengths['spline'] / (fe.length + allow):.5f} x it plus the curvature allowance"
        else:
            ratio = f" ({fe.planner} path {fe.length:.4f} m)"
        line = f"{head} | length {lengths['spline']:.4f} m{ratio} | {clearance} | {time}"
    pref = result.preference
    if pref is not None:
        below = "" if pref.below_prefer is None else f", closer than it over <= {pref.below_prefer:.3g} m"
        line += (f" | prefer {pref.prefer:g} m within {pref.max_detour:g} x: {pref.route}{below}"
                 f" ({'a path keeps it within the budget' if pref.prefer_exists else 'no path keeps it within the budget'})")
    cost = result.cost
    if cost is not None:
        line += (f" | cost x {cost.weight:g} within {cost.max_detour:g} x: {cost.route}, integral"
                 f" {cost.cost.value:.4g} m (plain plan {cost.plain_cost.value:.4g} m)")
    traj = result.trajectory
    if traj is not None:
        line += f" | drive {traj.duration:.3f} s at <= {traj.robot.v_max:g} m/s"
        if traj.speed_limit is not None:
            line += " and the speed zones' limits"
        if result.energy is not None:
            line += f", {result.energy.total:.4g} J"
    return line
