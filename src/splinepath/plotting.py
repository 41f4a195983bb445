"""Figures drawn from scenarios and results; matplotlib is imported inside each function."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from .scenario import DEFAULT_CLEARANCE_SHAPE, Scenario

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .pipeline import PlanResult

FloatArray = NDArray[np.float64]

START_COLOR = "tab:orange"
GOAL_COLOR = "black"
BAND_COLOR = "#f2c6c6"

#: resolution of saved figures, dots per inch
DPI = 160


@dataclass(frozen=True)
class PlanDrawing:
    """What a drawing of one plan needs: made from a :class:`PlanResult` or from a stored run.

    Attributes
    ----------
    scenario : Scenario
    method : str
    seed : int
    rrt_path : ndarray, shape (K, 2), metres
        The front-end's path: p_RRT*, or the exact shortest path (``front_end``).
    diluted_path : ndarray, shape (U, 2), metres
        The diluted path (paper) or the taut path (certified).
    dense_path : ndarray, shape (N, 2), metres
        The spline, densely sampled.
    knots : ndarray, shape (U, 2), metres
    witness : ndarray, shape (2,), or None
        A point of the curve proven in collision, if any.
    collision_free : bool
        Certified on the continuous curve.
    status : str
    length : float, metres
    cr : float
    clearance : float, metres
    clearance_shape : {"square", "disc"}
    max_penetration : float, metres
        Deepest point of the spline inside an obstacle (0: none).
    """

    scenario: Scenario
    method: str
    seed: int
    rrt_path: FloatArray
    diluted_path: FloatArray
    dense_path: FloatArray
    knots: FloatArray
    witness: FloatArray | None
    collision_free: bool
    status: str
    length: float
    cr: float
    clearance: float = 0.0
    clearance_shape: str = DEFAULT_CLEARANCE_SHAPE
    max_penetration: float = 0.0
    front_end: str = "rrt_star"

    @classmethod
    def of(cls, result: PlanResult | PlanDrawing) -> PlanDrawing:
        """The drawing of a plan (a drawing is returned as it is)."""
        if isinstance(result, PlanDrawing):
            return result
        w = result.certificate.witness
        return cls(
            scenario=result.scenario,
            method=result.method,
            seed=result.seed,
            rrt_path=np.asarray(result.rrt.path if result.rrt is not None else result.front_end.path, dtype=float),
            front_end=result.front_end.planner,
            diluted_path=np.asarray(result.diluted_path, dtype=float),
            dense_path=np.asarray(result.dense_path, dtype=float),
            knots=np.asarray(result.knots, dtype=float),
            witness=None if w is None else np.array([w[1], w[2]], dtype=float),
            collision_free=result.collision_free,
            status=result.status.value,
            length=float(result.metrics.length),
            cr=float(result.cr),
            clearance=float(result.clearance),
            clearance_shape=result.clearance_shape,
            max_penetration=float(result.metrics.max_penetration),
        )


def plot_scenario(scenario: Scenario, ax: Axes | None = None, *, title: str | None = None) -> Axes:
    """Draw the domain, obstacles (grey), start (orange) and goal (black)."""
    from matplotlib.patches import Rectangle as Patch

    if ax is None:
        ax = new_figure(1, 1, panel_size=5.0)[1][0]
    xmin, ymin, xmax, ymax = scenario.domain
    ax.add_patch(Patch((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=1.2, ec="black"))
    many = len(scenario.obstacles) > 200  # a map's cells: outlines would only stripe the picture
    for ob in scenario.obstacles:
        draw_geometry(ax, ob.to_shapely(), fc="0.55", ec="0.55" if many else "0.35", lw=0.3 if many else 0.6)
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


def plot_clearance_band(
    scenario: Scenario, clearance: float, ax: Axes, *, shape: str = DEFAULT_CLEARANCE_SHAPE
) -> None:
    """Shade the band within ``clearance`` of the obstacles and of the border (a shapely buffer).

    ``shape`` ``"square"`` grows each obstacle into a larger rectangle (mitred
    buffer), ``"disc"`` keeps a Euclidean distance (round buffer).
    """
    if clearance <= 0:
        return
    import shapely
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    join = "mitre" if shape == "square" else "round"
    xmin, ymin, xmax, ymax = scenario.domain
    domain = shapely.box(xmin, ymin, xmax, ymax)
    grown = [ob.grown_shapely(clearance, square=shape == "square") for ob in scenario.obstacles]
    border = domain.difference(domain.buffer(-clearance, join_style=join))
    band = shapely.union_all([*grown, border]).intersection(domain)
    polygons = getattr(band, "geoms", [band])
    for poly in polygons:
        if poly.is_empty or poly.geom_type != "Polygon":
            continue
        rings = [np.asarray(poly.exterior.coords), *(np.asarray(r.coords) for r in poly.interiors)]
        verts = np.concatenate(rings)
        codes = np.concatenate(
            [[MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 2) + [MplPath.CLOSEPOLY] for r in rings]
        )
        ax.add_patch(PathPatch(MplPath(verts, codes), fc=BAND_COLOR, ec="none", zorder=0.5))
    ax.plot([], [], "s", color=BAND_COLOR, ms=8, label=f"clearance band ({clearance:g} m, {shape})")


def plot_result(result: PlanResult | PlanDrawing, ax: Axes | None = None, *, legend: bool = True) -> Axes:
    """Draw a plan as in the paper's Fig. 3: p_RRT* green, diluted red, spline blue, knots blue.

    p_RRT* is drawn wide and light beneath the thin diluted path, so both
    show where they share points; the band within the clearance of the
    obstacles is shaded when the plan kept one.
    """
    d = PlanDrawing.of(result)
    if ax is None:
        ax = result_figure(d.scenario).axes[0]
    ax = plot_scenario(d.scenario, ax)
    plot_clearance_band(d.scenario, d.clearance, ax, shape=d.clearance_shape)
    rrt, dil = d.rrt_path, d.diluted_path
    if d.front_end == "visibility":
        ax.plot(rrt[:, 0], rrt[:, 1], "-", color="tab:green", lw=3.2, alpha=0.5, zorder=2, label="shortest path")
    else:
        ax.plot(rrt[:, 0], rrt[:, 1], "-o", color="tab:green", ms=5.5, lw=3.2, alpha=0.5, zorder=2,
                label=f"p_RRT* (K={len(rrt)})")
    second = "diluted" if d.method == "paper" else "seed polyline"
    ax.plot(dil[:, 0], dil[:, 1], "--o", color="tab:red", ms=2.5, lw=0.9, zorder=3,
            label=f"{second} ({len(dil)} pts)")
    p = d.dense_path
    ax.plot(p[:, 0], p[:, 1], "-", color="tab:blue", lw=1.8, zorder=4, label="spline s(p)")
    k = d.knots
    ax.plot(k[:, 0], k[:, 1], "o", color="tab:blue", ms=4, zorder=6, label=f"knots (U={len(k)})")
    if d.witness is not None:
        ax.plot(d.witness[0], d.witness[1], "x", color="crimson", ms=9, mew=2, zorder=7, label="collision")
    verdict = "certified collision-free" if d.collision_free else d.status.replace("_", " ")
    ax.set_title(
        f"{d.scenario.name} (seed {d.seed})\nL = {d.length:.4f} m, Cr = {d.cr:.4f}, {verdict}",
        fontsize=9,
    )
    if legend:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    return ax


def plot_no_path(scenario: Scenario, witness: tuple[int, ...], sealed: str, ax: Axes | None = None) -> Axes:
    """Draw the proof that no path exists: the obstacles (and the border, -1) that seal the pocket."""
    if ax is None:
        ax = result_figure(scenario).axes[0]
    ax = plot_scenario(scenario, ax)
    for i in witness:
        if i < 0:
            xmin, ymin, xmax, ymax = scenario.domain
            ax.plot([xmin, xmax, xmax, xmin, xmin], [ymin, ymin, ymax, ymax, ymin], "-", color="crimson", lw=2.5)
        else:
            draw_geometry(ax, scenario.obstacles[i].to_shapely(), fc="crimson", ec="darkred", lw=0.8, alpha=0.8)
    ax.plot([], [], "s", color="crimson", ms=8, label=f"sealing the {sealed}")
    ax.set_title(f"{scenario.name}: no path exists (proven)\nthe {sealed} lies in a pocket sealed by "
                 f"{len(witness)} obstacle(s)", fontsize=9)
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


def result_figure(scenario: Scenario, *, height: float = 6.0, legend_width: float = 2.4) -> Figure:
    """A one-panel figure shaped to the domain (no wide margins), with room for a legend beside it."""
    from matplotlib.figure import Figure

    xmin, ymin, xmax, ymax = scenario.domain
    aspect = float(np.clip((xmax - xmin) / (ymax - ymin), 0.25, 4.0))
    map_w = height * aspect if aspect <= 1.6 else 9.6
    map_h = height if aspect <= 1.6 else map_w / aspect + 0.8
    fig = Figure(figsize=(map_w + legend_width, map_h + 0.6), layout="constrained")
    fig.subplots(1, 1)
    return fig


def new_figure(rows: int, cols: int, *, panel_size: float = 4.0) -> tuple[Figure, list[Axes]]:
    """A figure of ``rows x cols`` panels, not tied to any GUI backend."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(panel_size * cols, panel_size * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    return fig, list(axes.ravel())


def save_figure(fig: Figure, path: str | Path) -> None:
    """Save a figure as PNG (:data:`DPI` dots per inch), creating folders."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=DPI)
