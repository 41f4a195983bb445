"""The one-line summary ``splinepath plan`` prints, from a result alone."""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ..pipeline import PlanResult


def plan_summary(result: PlanResult) -> str:
    """Length, its ratio to the shortest path where known, clearance and time; the paper's
    K / U / J counts and Cr only for the paper's method (every count as in the JSON)."""
    lengths = result.lengths
    head = f"{result.scenario.name} seed {result.seed} [{result.method}]: {result.status.value}"
    clearance = (
        f"clearance {result.metrics.min_clearance:.3g} m"
        + (f" (required {result.clearance:g}, {result.clearance_shape})" if result.clearance > 0 else "")
    )
    time = f"{result.timings_s['total']:.3f} s"
    if result.method == "paper":
        assert result.rrt is not None
        return (
            f"{head} | K {len(result.rrt.path)} U {len(result.knots)} J {len(result.path)} | "
            f"length rrt {lengths['rrt']:.4f} diluted {lengths['diluted']:.4f} spline {lengths['spline']:.4f} m | "
            f"Cr {result.cr:.4f} | {clearance} | {time}"
        )
    fe = result.front_end
    if fe.planner == "visibility":
        ratio = f" = {lengths['spline'] / fe.length:.5f} x the shortest path ({fe.length:.4f} m)"
        allow = float(fe.info.get("allowance", 0.0))
        if allow > 0.0:
            ratio += f", {lengths['spline'] / (fe.length + allow):.5f} x it plus the curvature allowance"
    else:
        ratio = f" ({fe.planner} path {fe.length:.4f} m)"
    return f"{head} | length {lengths['spline']:.4f} m{ratio} | {clearance} | {time}"
