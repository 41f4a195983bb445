"""Figures of motion: speed over arc length, the path coloured by speed, a GIF of the robot driving.

matplotlib (and, for the GIF, pillow) is imported inside each function. The
GIF's frames are blitted: the scene is drawn once, then only the robot.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..world.scenario import Scenario
from ..motion.trajectory import Trajectory

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def plot_speed(traj: Trajectory, ax: Axes | None = None) -> Axes:
    """Speed (m/s) over arc length (m), with the speed-independent cap dashed."""
    if ax is None:
        from .plotting import new_figure

        ax = new_figure(1, 1, panel_size=5.0)[1][0]
    p = traj.profile
    top = float(traj.robot.v_max if traj.robot.v_max is not None else np.max(p.v_cap))  # a trajectory has v_max
    ax.plot(p.s, np.minimum(p.v_cap, 1.5 * top), "--", color="0.5", lw=1.0, label="cap (speed-independent limits)")
    ax.plot(p.s, p.v, "-", color="tab:blue", lw=1.6, label=f"v(s), {traj.duration:.3f} s")
    ax.set_xlabel("arc length s, m")
    ax.set_ylabel("speed v, m/s")
    ax.set_ylim(0.0, 1.1 * top)
    ax.legend(fontsize=7, frameon=False)
    return ax


def plot_path_by_speed(traj: Trajectory, ax: Axes | None = None, *, scenario: Scenario | None = None) -> Axes:
    """The path coloured by speed (colour bar in m/s), over ``scenario`` when given."""
    from matplotlib.collections import LineCollection

    if ax is None:
        from .plotting import new_figure

        ax = new_figure(1, 1, panel_size=6.0)[1][0]
    if scenario is not None:
        from .plotting import plot_scenario

        plot_scenario(scenario, ax)
    p = traj.profile
    xy = traj.spline.at_length(p.s).xy
    segments = np.stack([xy[:-1], xy[1:]], axis=1)
    lines = LineCollection(list(segments), cmap="viridis", linewidths=2.5, zorder=4)
    lines.set_array(0.5 * (p.v[1:] + p.v[:-1]))
    lines.set_clim(0.0, traj.robot.v_max)
    ax.add_collection(lines)
    ax.figure.colorbar(lines, ax=ax, label="speed, m/s", shrink=0.8)
    if scenario is None:
        ax.autoscale_view()
        ax.set_aspect("equal")
    return ax


def animate(
    traj: Trajectory,
    path: str | Path,
    *,
    scenario: Scenario | None = None,
    fps: int = 15,
    speedup: float = 1.0,
    max_frames: int = 300,
    dpi: int = 80,
) -> int:
    """Write a GIF of the robot, a disc of its radius with a heading mark, driving ``traj``.

    Frames are ``speedup / fps`` seconds of motion apart (fewer when that
    would exceed ``max_frames``), the last one at the goal. Returns the
    number of frames written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Circle
    from PIL import Image

    from .plotting import new_figure

    if not (fps > 0 and speedup > 0 and max_frames >= 2):
        raise ValueError("animate needs fps > 0, speedup > 0 and max_frames >= 2")
    n = min(max_frames, max(2, math.ceil(traj.duration * fps / speedup) + 1))
    states = traj.at(np.linspace(0.0, traj.duration, n))
    fig, (ax,) = new_figure(1, 1, panel_size=5.0)
    FigureCanvasAgg(fig)
    if scenario is not None:
        from .plotting import plot_scenario

        plot_scenario(scenario, ax)
    xy = traj.spline.at_length(traj.profile.s).xy
    ax.plot(xy[:, 0], xy[:, 1], "-", color="tab:blue", lw=1.0, alpha=0.6)
    if scenario is None:
        pad = max(traj.robot.radius, 0.05 * float(np.ptp(xy, axis=0).max()))
        ax.set_xlim(xy[:, 0].min() - pad, xy[:, 0].max() + pad)
        ax.set_ylim(xy[:, 1].min() - pad, xy[:, 1].max() + pad)
        ax.set_aspect("equal")
    size = max(traj.robot.radius, 0.01 * float(np.ptp(xy, axis=0).max()))
    body = Circle((float(states.xy[0, 0]), float(states.xy[0, 1])), size, fc="tab:orange", ec="black", alpha=0.8, zorder=6)
    ax.add_patch(body)
    (heading,) = ax.plot([], [], "-", color="black", lw=1.5, zorder=7)
    label = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=8)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.set_dpi(dpi)
    canvas = fig.canvas
    body.set_animated(True)
    heading.set_animated(True)
    label.set_animated(True)
    canvas.draw()
    fig.set_layout_engine("none")  # keep the layout of the first draw
    background = canvas.copy_from_bbox(fig.bbox)  # type: ignore[attr-defined]
    frames = []
    for k in range(n):
        x, y, w = float(states.xy[k, 0]), float(states.xy[k, 1]), float(states.yaw[k])
        body.center = (x, y)
        heading.set_data([x, x + 1.5 * size * math.cos(w)], [y, y + 1.5 * size * math.sin(w)])
        label.set_text(f"t = {states.t[k]:.2f} s   v = {states.v[k]:.2f} m/s")
        canvas.restore_region(background)  # type: ignore[attr-defined]
        for artist in (body, heading, label):
            ax.draw_artist(artist)
        rgba = np.asarray(canvas.buffer_rgba())  # type: ignore[attr-defined]
        frames.append(Image.fromarray(rgba[..., :3].copy()).quantize(colors=64, method=Image.Quantize.MEDIANCUT))
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=round(1000 / fps), loop=0)
    return n
