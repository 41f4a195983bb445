"""Figures of a robot footprint's motion: the body at intervals along the path and the outline of
the area it sweeps (computing stays in :mod:`splinepath.verify.footprint`; this only draws)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..world.scenario import Scenario
from ..motion.footprint import Footprint
from .._types import FloatArray
from .plotting import draw_geometry, plot_scenario

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..results import PlanResult

SWEPT_COLOR = "#9ecae1"
BODY_COLOR = "tab:blue"
PATH_COLOR = "tab:red"
REVERSE_COLOR = "tab:purple"


def swept_area(footprint: Any, poses: FloatArray) -> Any:
    """The union of the footprint posed at ``poses`` (K, 3): the swept area, to draw (dense poses
    give its outline; the proof is :func:`~splinepath.verify.footprint.certify_footprint`'s)."""
    import shapely

    fp = Footprint.parse(footprint)
    p = np.asarray(poses, dtype=float).reshape(-1, 3)
    return shapely.union_all(shapely.polygons(fp.posed(p[:, 0], p[:, 1], p[:, 2])))


def plot_footprint_motion(scenario: Scenario, footprint: Any, poses: FloatArray, ax: Axes | None = None, *,
                          every: float = 0.5, title: str | None = None, label: str = "path") -> Axes:
    """Draw ``scenario``, the path of ``poses`` (K, 3: x, y, yaw; dense, ends included), the area the
    footprint sweeps (light blue) and the footprint itself every ``every`` metres of path (and at
    both ends, and through each turn in place)."""
    fp = Footprint.parse(footprint)
    ax = plot_scenario(scenario, ax, title=title)
    p = np.asarray(poses, dtype=float).reshape(-1, 3)
    draw_geometry(ax, swept_area(fp, p), fc=SWEPT_COLOR, ec="none", alpha=0.6, zorder=2, label="swept area")
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p[:, :2], axis=0).T))])
    marks = np.searchsorted(s, np.arange(0.0, s[-1] + 1e-12, every))
    turning = np.concatenate([[False], (np.hypot(*np.diff(p[:, :2], axis=0).T) == 0.0)
                              & (np.abs(np.diff(p[:, 2])) > 1e-12)])  # in place, the heading changing (not a cusp)
    turns = np.flatnonzero(turning)
    picks = np.unique(np.concatenate([marks, turns[:: max(1, len(turns) // 6 or 1)], [0, len(p) - 1]]))
    for k, pose in enumerate(p[picks]):
        outline = fp.posed(pose[0], pose[1], pose[2])[0]
        ring = np.vstack([outline, outline[:1]])
        ax.plot(ring[:, 0], ring[:, 1], color=BODY_COLOR, lw=0.8, zorder=3, label="footprint" if k == 0 else None)
        nose = pose[:2] + 0.6 * fp.radius * np.array([np.cos(pose[2]), np.sin(pose[2])])
        ax.plot([pose[0], nose[0]], [pose[1], nose[1]], color=BODY_COLOR, lw=0.6, zorder=3)
    ax.plot(p[:, 0], p[:, 1], color=PATH_COLOR, lw=1.2, zorder=4, label=label)
    mid = turns[(np.hypot(*(p[turns, :2] - p[0, :2]).T) > 0) & (np.hypot(*(p[turns, :2] - p[-1, :2]).T) > 0)]
    if mid.size:  # where the robot stops mid-path to turn on the spot
        spots = np.unique(p[mid, :2], axis=0)
        ax.plot(spots[:, 0], spots[:, 1], "D", color=PATH_COLOR, ms=6, mfc="white", mew=1.5, zorder=5,
                label="turn in place")
    return ax


def figure_footprint_plan(result: PlanResult, *, height: float = 6.0, legend_width: float = 2.4) -> Figure:
    """A footprint plan (``result.footprint``): the world, the area the footprint sweeps along the
    motion (turns in place included), the footprint every so often, the curve, and the witness
    where the certificate found one; titled as every plan (:func:`~splinepath.io.plotting.plan_title`)."""
    from ..curves.stretches import Stretches
    from ..verify.footprint import footprint_params, motion_poses, stretches_poses
    from .plotting import plan_title, result_figure

    foot = result.footprint
    if foot is None:
        raise ValueError("the plan has no footprint: draw it with splinepath.io.plotting.plot_result")
    fig = result_figure(result.scenario, height=height, legend_width=legend_width)
    ax = fig.axes[0]
    step = 0.01 * foot.footprint.radius
    curve = result.spline
    turn_step = step / max(foot.footprint.radius, 1e-12)
    if isinstance(curve, Stretches):
        poses = stretches_poses(curve, start_yaw=foot.start_yaw, goal_yaw=foot.goal_yaw, step=step, turn_step=turn_step)
    else:
        poses = motion_poses(curve, start_yaw=foot.start_yaw, goal_yaw=foot.goal_yaw,
                             params=footprint_params(curve, foot.footprint, max_move=step), turn_step=turn_step)
    length = float(result.metrics.length)
    every = max(length / 12.0, min(2.0 * foot.footprint.radius, length / 4.0))
    plot_footprint_motion(result.scenario, foot.footprint, poses, ax, every=every, label="curve")
    if isinstance(curve, Stretches) and min(curve.directions) < 0:  # a car: its reverse stretches, its cusps
        first = True
        for c, d in zip(curve.curves, curve.directions):
            if d < 0:
                xy = c.sample_by_length(0.02 * max(length, 1e-9)).xy
                ax.plot(xy[:, 0], xy[:, 1], color=REVERSE_COLOR, lw=1.6, ls="--", zorder=5,
                        label="reverse" if first else None)
                first = False
        cusps = np.array([c.knots[-1] for c, d, e in zip(curve.curves, curve.directions, curve.directions[1:])
                          if d != e]).reshape(-1, 2)
        if cusps.size:
            ax.plot(cusps[:, 0], cusps[:, 1], "o", color=REVERSE_COLOR, ms=6, mfc="white", mew=1.5, zorder=6,
                    label="cusp")
    w = foot.certificate.witness
    if w is not None:
        outline = foot.footprint.posed(w.x, w.y, w.yaw)[0]
        ring = np.vstack([outline, outline[:1]])
        ax.plot(ring[:, 0], ring[:, 1], color="crimson", lw=1.4, zorder=6)
        ax.plot(w.point[0], w.point[1], "x", color="crimson", ms=9, mew=2, zorder=7, label="collision")
    n = len(curve.curves) if isinstance(curve, Stretches) else 1
    drives = f", {n} drive{'s' if n > 1 else ''}" if isinstance(curve, Stretches) else ""
    bound, of = foot.lower_bound
    ax.set_title(plan_title(result) + f"\n{length / bound:.4f} x {of} (a lower bound); route: "
                 f"{foot.route.replace('_', ' ')}{drives}; swept area "
                 f"{foot.certificate.status.value} (>= {foot.certificate.min_clearance_lower:.3g} m)", fontsize=9)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    return fig
