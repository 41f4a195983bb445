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

SWEPT_COLOR = "#9ecae1"
BODY_COLOR = "tab:blue"
PATH_COLOR = "tab:red"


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
    turning = np.concatenate([[False], np.hypot(*np.diff(p[:, :2], axis=0).T) == 0.0])
    turns = np.flatnonzero(turning)
    picks = np.unique(np.concatenate([marks, turns[:: max(1, len(turns) // 6 or 1)], [0, len(p) - 1]]))
    for k, pose in enumerate(p[picks]):
        outline = fp.posed(pose[0], pose[1], pose[2])[0]
        ring = np.vstack([outline, outline[:1]])
        ax.plot(ring[:, 0], ring[:, 1], color=BODY_COLOR, lw=0.8, zorder=3, label="footprint" if k == 0 else None)
        nose = pose[:2] + 0.6 * fp.radius * np.array([np.cos(pose[2]), np.sin(pose[2])])
        ax.plot([pose[0], nose[0]], [pose[1], nose[1]], color=BODY_COLOR, lw=0.6, zorder=3)
    ax.plot(p[:, 0], p[:, 1], color=PATH_COLOR, lw=1.2, zorder=4, label=label)
    return ax
