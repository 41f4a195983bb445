"""Figures of motion: speed over arc length, the path coloured by speed, a GIF of the robot driving.

matplotlib (and, for the GIF, pillow) is imported inside each function. The
GIF's frames are blitted: the scene is drawn once, then only the robot.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..world.scenario import Scenario
from ..motion.trajectory import Trajectory

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle
    from matplotlib.text import Text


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


@dataclass
class DriveScene:
    """A still of the drive: the scene, the robot and the caption, which :meth:`move` updates.

    Attributes
    ----------
    figure : Figure
    axes : Axes
    body : Circle
        The robot, a disc of its radius (at least 1 % of the path's extent).
    heading : Line2D
        A mark from its centre along its heading.
    caption : Text
        Time and speed, above the panel beneath the title: inside it, it
        would cross the domain's border or the path.
    """

    figure: Figure
    axes: Axes
    body: Circle
    heading: Line2D
    caption: Text

    def move(self, x: float, y: float, yaw: float, t: float, v: float) -> None:
        """Put the robot at ``(x, y)`` heading ``yaw`` (rad) and caption it with ``t`` (s), ``v`` (m/s)."""
        self.body.center = (x, y)
        r = 1.5 * float(self.body.radius)
        self.heading.set_data([x, x + r * math.cos(yaw)], [y, y + r * math.sin(yaw)])
        self.caption.set_text(_clock(t, v))


def drive_scene(traj: Trajectory, *, scenario: Scenario | None = None) -> DriveScene:
    """The GIF's scene (:func:`animate`): ``scenario`` when given, the path, the robot at the start.

    The caption starts as its widest text (the whole duration at the top
    speed), so that a layout drawn now leaves it room.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Circle

    from .plotting import new_figure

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
    body = Circle((float(xy[0, 0]), float(xy[0, 1])), size, fc="tab:orange", ec="black", alpha=0.8, zorder=6)
    ax.add_patch(body)
    (heading,) = ax.plot([], [], "-", color="black", lw=1.5, zorder=7)
    ax.set_title(ax.get_title(), fontsize=10, pad=16)
    widest = _clock(traj.duration, float(np.max(traj.profile.v)))
    caption = ax.text(0.5, 1.012, widest, transform=ax.transAxes, ha="center", va="bottom", fontsize=8)
    return DriveScene(fig, ax, body, heading, caption)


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
    would exceed ``max_frames``), the last one at the goal; time and speed
    stand above the map (:func:`drive_scene`). Returns the number of frames
    written.
    """
    from PIL import Image

    if not (fps > 0 and speedup > 0 and max_frames >= 2):
        raise ValueError("animate needs fps > 0, speedup > 0 and max_frames >= 2")
    n = min(max_frames, max(2, math.ceil(traj.duration * fps / speedup) + 1))
    states = traj.at(np.linspace(0.0, traj.duration, n))
    scene = drive_scene(traj, scenario=scenario)
    fig, ax = scene.figure, scene.axes
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.set_dpi(dpi)
    canvas = fig.canvas
    moving = (scene.body, scene.heading, scene.caption)
    for artist in moving:
        artist.set_animated(True)
    canvas.draw()
    fig.set_layout_engine("none")  # keep the layout of the first draw
    background = canvas.copy_from_bbox(fig.bbox)  # type: ignore[attr-defined]
    frames = []
    for k in range(n):
        scene.move(float(states.xy[k, 0]), float(states.xy[k, 1]), float(states.yaw[k]),
                   float(states.t[k]), float(states.v[k]))
        canvas.restore_region(background)  # type: ignore[attr-defined]
        for artist in moving:
            ax.draw_artist(artist)
        rgba = np.asarray(canvas.buffer_rgba())  # type: ignore[attr-defined]
        frames.append(Image.fromarray(rgba[..., :3].copy()).quantize(colors=64, method=Image.Quantize.MEDIANCUT))
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=round(1000 / fps), loop=0)
    return n


def _clock(t: float, v: float) -> str:
    """The GIF's caption of one frame: time and speed."""
    return f"t = {t:.2f} s   v = {v:.2f} m/s"
