"""The clearance profile drawn: the distance to the nearest obstacle along a curve, under its path.

Each function draws or returns a matplotlib figure and writes nothing (save it
with :func:`splinepath.io.plotting.save_figure`); matplotlib is imported inside.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from .plotting import plot_result, view_box

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..results import PlanResult
    from ..verify.clearance import ClearanceProfile

REQUIRED_COLOR = "crimson"
PREFER_COLOR = "tab:green"
BELOW_COLOR = "#f6d5a8"


def plot_clearance_profile(
    profile: ClearanceProfile, ax: Axes | None = None, *, label: str = "proven lower bound", color: str = "tab:blue",
    levels: bool = True, top: float | None = None,
) -> Axes:
    """Draw ``profile``: its proven lower bound on each interval (steps) and the clearance at the
    intervals' ends (a thin line), against arc length; with ``levels``, the required clearance R
    (a red line) and the preferred one P (green, dashed), and the intervals whose bound is below P
    shaded. ``top`` caps the clearance axis (default three times the larger of R and P, or the
    largest clearance when neither is above 0, and at least 1.3 times the least bound)."""
    if ax is None:
        from matplotlib.figure import Figure

        ax = Figure(figsize=(8.0, 2.6), layout="constrained").subplots(1, 1)
    s, lower = profile.s, profile.lower
    ax.stairs(lower, s, color=color, lw=1.4, label=label, zorder=3, baseline=None)
    ax.plot(s, profile.distance, "-", color=color, lw=0.6, alpha=0.45, zorder=2)
    if levels:
        R, P = profile.required, profile.prefer
        if P is not None:
            x = np.repeat(s, 2)[1:-1]
            y = np.repeat(lower, 2)
            ax.fill_between(x, y, P, where=y < P, color=BELOW_COLOR, lw=0, zorder=1,
                            label=f"closer than P: at most {profile.below(P):.3g} m")
            ax.axhline(P, color=PREFER_COLOR, ls="--", lw=1.1, zorder=2.5, label=f"preferred P = {P:g} m")
        if R > 0:
            ax.axhline(R, color=REQUIRED_COLOR, lw=1.1, zorder=2.5, label=f"required R = {R:g} m")
    level = max(profile.required, profile.prefer or 0.0)
    cap = top if top is not None else (3.0 * level if level > 0 else float(profile.distance.max()))
    if top is None:  # the tightest place always in view (a curve far from every obstacle, say)
        cap = max(cap, 1.3 * float(np.min(lower)))
    ax.set_xlim(0.0, float(s[-1]))
    ax.set_ylim(0.0, max(cap, 1e-9))
    ax.set_xlabel("arc length (m)")
    ax.set_ylabel("clearance (m)")
    return ax


def profile_title(profile: ClearanceProfile) -> str:
    """One line: the proven minimum and, with a preferred clearance, the length closer than it."""
    if profile.min_lower > 0.0:
        text = f"clearance along the curve: at least {profile.min_lower:.4g} m everywhere (proven)"
    else:  # 0 inside an obstacle: the bound says no more than that
        text = "clearance along the curve: it touches or enters an obstacle (0 there)"
    if profile.prefer is not None:
        text += f"; closer than {profile.prefer:g} m over at most {profile.below(profile.prefer):.3g} m"
    return text


def figure_plan(result: PlanResult, *, height: float = 5.0, profile_height: float = 2.3,
                legend_width: float = 2.6) -> Figure:
    """The plan's path (:func:`~splinepath.io.plotting.plot_result`) and, under it, its clearance
    profile (:attr:`~splinepath.results.PlanResult.clearance_profile`), the arc length across; a
    footprint plan's figure is its swept area (:func:`~splinepath.io.footprint_plots.figure_footprint_plan`)."""
    from matplotlib.figure import Figure

    if result.footprint is not None:
        from .footprint_plots import figure_footprint_plan

        return figure_footprint_plan(result, height=height + profile_height)

    xmin, ymin, xmax, ymax = view_box(result.scenario)
    aspect = float(np.clip((xmax - xmin) / (ymax - ymin), 0.25, 4.0))
    map_w = height * aspect if aspect <= 1.6 else 9.6
    map_h = height if aspect <= 1.6 else map_w / aspect + 0.8
    fig = Figure(figsize=(map_w + legend_width, map_h + profile_height + 0.8), layout="constrained")
    top, bottom = fig.subplots(2, 1, height_ratios=[map_h, profile_height])
    plot_result(result, top)
    profile = result.clearance_profile
    plot_clearance_profile(profile, bottom)
    bottom.set_title(profile_title(profile), fontsize=8)
    bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    return fig
