"""Figures drawn from scenarios and results; matplotlib is imported inside each function."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from .scenario import Scenario

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .pipeline import PlanResult

START_COLOR = "tab:orange"
GOAL_COLOR = "black"


def plot_scenario(scenario: Scenario, ax: Axes | None = None, *, title: str | None = None) -> Axes:
    """Draw the domain, obstacles (grey), start (orange) and goal (black)."""
    from matplotlib.patches import Rectangle as Patch

    if ax is None:
        ax = new_figure(1, 1, panel_size=5.0)[1][0]
    xmin, ymin, xmax, ymax = scenario.domain
    ax.add_patch(Patch((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=1.2, ec="black"))
    for ob in scenario.obstacles:
        draw_geometry(ax, ob.to_shapely(), fc="0.55", ec="0.35", lw=0.6)
    ax.plot(*scenario.start, "o", color=START_COLOR, ms=8, zorder=5, label="start")
    ax.plot(*scenario.goal, "o", color=GOAL_COLOR, ms=8, zorder=5, label="goal")
    pad = 0.02 * scenario.diagonal
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x, m")
    ax.set_ylabel("y, m")
    ax.set_title(scenario.name if title is None else title, fontsize=10)
    return ax


def plot_result(result: PlanResult, ax: Axes | None = None, *, legend: bool = True) -> Axes:
    """Draw a plan as in the paper's Fig. 3: p_RRT* green, diluted red, spline blue, knots blue
    (the certified method: its front-end's path green, the seed polyline red)."""
    ax = plot_scenario(result.scenario, ax)
    dil = result.diluted_path
    if result.rrt is not None:
        rrt = result.rrt.path
        ax.plot(rrt[:, 0], rrt[:, 1], "-o", color="tab:green", ms=3, lw=1.0, label=f"p_RRT* (K={len(rrt)})")
    else:
        fe = result.front_end.path
        ax.plot(fe[:, 0], fe[:, 1], "-", color="tab:green", lw=2.4, alpha=0.6,
                label=f"shortest path ({result.front_end.length:.4f} m)")
    second = "diluted" if result.method == "paper" else "seed polyline"
    ax.plot(dil[:, 0], dil[:, 1], "-o", color="tab:red", ms=3, lw=1.0, label=f"{second} ({len(dil)} pts)")
    d = result.dense_path
    ax.plot(d[:, 0], d[:, 1], "-", color="tab:blue", lw=1.8, label="spline s(p)")
    k = result.knots
    ax.plot(k[:, 0], k[:, 1], "o", color="tab:blue", ms=4, zorder=6, label=f"knots (U={len(k)})")
    w = result.certificate.witness
    if w is not None:
        ax.plot(w[1], w[2], "x", color="crimson", ms=9, mew=2, zorder=7, label="collision")
    verdict = "certified collision-free" if result.collision_free else result.status.value.replace("_", " ")
    ax.set_title(
        f"{result.scenario.name} (seed {result.seed})\n"
        f"L = {result.metrics.length:.4f} m, Cr = {result.cr:.4f}, {verdict}",
        fontsize=9,
    )
    if legend:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    return ax


def draw_geometry(ax: Axes, geom: object, **style: object) -> None:
    """Draw a shapely (multi)polygon, holes included, as one patch per part."""
    import numpy as np
    import shapely
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    for part in shapely.get_parts(geom):
        if part.is_empty or part.geom_type != "Polygon":
            continue
        rings = [np.asarray(part.exterior.coords), *(np.asarray(r.coords) for r in part.interiors)]
        verts = np.vstack(rings)
        codes = np.concatenate(
            [[MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 2) + [MplPath.CLOSEPOLY] for r in rings]
        )
        ax.add_patch(PathPatch(MplPath(verts, codes), **style))


def new_figure(rows: int, cols: int, *, panel_size: float = 4.0) -> tuple[Figure, list[Axes]]:
    """A figure of ``rows x cols`` panels, not tied to any GUI backend."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(panel_size * cols, panel_size * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, list(axes.ravel())


def save_figure(fig: Figure, path: str | Path) -> None:
    """Save a figure as PNG, creating folders."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
