"""The paper's figures, redrawn from reproduction data (Figs. 1-3).

Each function returns a matplotlib :class:`~matplotlib.figure.Figure` (not
tied to a GUI backend) and writes nothing; save it with
:func:`splinepath.io.plotting.save_figure`. matplotlib is imported inside the
functions.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from .plotting import PlanDrawing, new_figure, plot_result, plot_scenario
from ..world.scenario import Scenario
from .._types import BoolArray, FloatArray

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ..planners.exact.optimum import OptimalPath
    from ..results import PlanResult


_PANEL_LETTERS = "abcdefghijklmnopqrstuvwxyz"


def _grid(n: int) -> tuple[int, int]:
    """Rows and columns for ``n`` panels: three a row, as the paper's six."""
    cols = min(n, 3)
    return (n + cols - 1) // cols, cols


def _number(name: str) -> str:
    """``scenario-3-serpentine`` -> ``№3 serpentine``; other names unchanged."""
    parts = name.split("-", 2)
    if len(parts) >= 2 and parts[0] == "scenario" and parts[1].isdigit():
        return f"№{parts[1]}" + (f" {parts[2]}" if len(parts) == 3 else "")
    return name


def figure_scenarios(scenarios: Sequence[Scenario]) -> Figure:
    """Fig. 1: every scenario, orange start, black goal, one panel each.

    Parameters
    ----------
    scenarios : sequence of Scenario
    """
    rows, cols = _grid(len(scenarios))
    fig, axes = new_figure(rows, cols, panel_size=3.6)
    for i, (sc, ax) in enumerate(zip(scenarios, axes)):
        plot_scenario(sc, ax, title=f"{_PANEL_LETTERS[i % 26]}) {_number(sc.name)}")
    for ax in axes[len(scenarios):]:
        ax.set_visible(False)
    _figure_legend(fig, axes[:1])
    fig.suptitle("Fig. 1: scenarios (1 m × 1 m domain)", fontsize=11)
    return fig


#: Cr above this is a penalty (a sample inside an obstacle); the whole-run panel clips there
_PENALTY_CLIP = 10.0


def _median_curve(histories: Sequence[FloatArray]) -> tuple[FloatArray, int]:
    n = max(h.size for h in histories)
    same = [h for h in histories if h.size == n]
    return np.median(np.vstack(same), axis=0), len(same)


def _plot_convergence(ax: Axes, histories: Sequence[FloatArray], title: str, *, whole: bool) -> None:
    """One panel of Fig. 2: the whole run (log iterations, Cr clipped above the penalties) or the end."""
    n = max(h.size for h in histories)
    it = np.arange(1, n + 1)
    median, n_same = _median_curve(histories)
    first = 1 if whole else max(n // 5, 1)
    for h in histories:
        x = np.arange(1, h.size + 1)
        ax.plot(x[first - 1:], h[first - 1:], "-", color="tab:blue", lw=0.7, alpha=0.45)
        below = np.flatnonzero(h < 1.0)
        if below.size and below[0] + 1 >= first:
            k = int(below[0])
            ax.plot(k + 1, h[k], "o", color="tab:blue", ms=3.5, alpha=0.8, zorder=3)
    ax.plot(it[first - 1:], median[first - 1:], "-", color="black", lw=2.2,
            label=f"median of {n_same} seeds", zorder=4)
    ax.axhline(1.0, color="tab:red", lw=1.0, ls="--", label="Cr = 1 (as long as p_RRT*)")
    below = np.flatnonzero(median < 1.0)
    if below.size:
        k = int(below[0])
        if k + 1 >= first:
            ax.axvline(k + 1, color="0.35", lw=1.0, ls=":", label="median first below 1")
        title += f": median Cr < 1 from iteration {k + 1}"
    else:
        title += ": median Cr never below 1"
    ax.set_title(title, fontsize=9)
    if whole:
        # The penalty phase (Cr up to ~1e6 while samples lie in obstacles) is
        # clipped: the panel shows the descent towards 1, not the penalty's scale.
        ax.set_xscale("log")
        ax.set_xlim(1, n)
        ax.set_xlabel("iteration (log scale)")
        peak = float(max(h.max() for h in histories))
        low = float(min(h.min() for h in histories))
        calm = np.concatenate([h[h <= _PENALTY_CLIP] for h in histories])
        top = float(calm.max()) if calm.size else _PENALTY_CLIP
        span = max(top - min(low, 1.0), 1e-3)
        ax.set_ylim(min(low, 1.0) - 0.05 * span, top + 0.05 * span)
        clipped = sum(bool(h.max() > _PENALTY_CLIP) for h in histories)
        if clipped:
            ax.text(0.98, 0.97, f"{clipped} of {len(histories)} seed(s) start in the penalty phase\n"
                    f"(a sample inside an obstacle: Cr up to {peak:.0e}), off the scale",
                    transform=ax.transAxes, ha="right", va="top", fontsize=7, color="0.3")
        ax.set_ylabel("best Cr")
    else:
        ax.set_xlim(first, n)
        ax.set_xlabel("iteration")
        tail = np.concatenate([h[first - 1:] for h in histories])
        tail = tail[tail <= _PENALTY_CLIP]
        lo = float(min(tail.min(), 1.0)) if tail.size else 0.9
        hi = float(max(tail.max(), 1.0)) if tail.size else 1.1
        pad = 0.06 * max(hi - lo, 1e-6)
        ax.set_ylim(lo - pad, hi + pad)
        ax.set_ylabel(f"best Cr (iterations {first}–{n}, linear)")
    ax.grid(True, which="major", alpha=0.3)


def figure_convergence(histories: Mapping[str, Sequence[FloatArray]]) -> Figure:
    """Fig. 2: best Cr per iteration, every seed thin, the median bold.

    The top row shows the whole run on a log scale of iterations, its Cr axis
    fitted to the values below 10 (a note says how many seeds start above, in
    the penalty phase while samples lie in obstacles); the bottom row zooms on the last
    80 % of the iterations, its Cr axis fitted to them. A dot marks where
    each seed's Cr crosses 1, a dotted line where the median does. Panels are
    lettered a), b), ... once each.

    Parameters
    ----------
    histories : mapping of str to sequence of ndarray, shape (n_iter,)
        Scenario name to the best Cr after each iteration of each seed.
    """
    items = [(name, [np.asarray(h, dtype=float) for h in hs]) for name, hs in histories.items() if hs]
    cols = max(len(items), 1)
    fig, axes = new_figure(2, cols, panel_size=4.2)
    if not items:
        axes[0].text(0.5, 0.5, "no successful run", ha="center", va="center")
        return fig
    for i, (name, hs) in enumerate(items):
        _plot_convergence(axes[i], hs, f"{_PANEL_LETTERS[i]}) {_number(name)}", whole=True)
        _plot_convergence(axes[cols + i], hs, f"{_PANEL_LETTERS[cols + i]}) {_number(name)}, end", whole=False)
    from matplotlib.lines import Line2D

    seed = Line2D([], [], color="tab:blue", lw=0.7, alpha=0.6, marker="o", ms=3.5, markevery=[1])
    _figure_legend(fig, axes, first={"one seed (dot: its Cr first below 1)": seed})
    fig.suptitle("Fig. 2: VCT-PSO convergence", fontsize=11)
    return fig


def _figure_legend(
    fig: Figure,
    axes: Sequence[Axes],
    *,
    first: Mapping[str, Any] | None = None,
    skip: Sequence[str] = (),
    strip_counts: bool = False,
) -> None:
    """One legend below the panels: every label of every panel once.

    With ``strip_counts``, per-panel details in parentheses (``knots (U=9)``)
    are dropped so that one entry serves every panel.
    """
    entries: dict[str, Any] = dict(first or {})
    for ax in axes:
        for handle, label in zip(*ax.get_legend_handles_labels()):
            key = label.split(" (")[0] if strip_counts else label
            if key not in skip:
                entries.setdefault(key, handle)
    fig.legend(list(entries.values()), list(entries), loc="outside lower center",
               ncols=min(len(entries), 4), fontsize=9, frameon=False)


#: the inset's side, as shares of the size asked for, tried in turn
_INSET_SHRINK = (1.0, 0.85, 0.72, 0.6)
#: half the side of the box kept clear around start, goal and the witness (axes fraction: the
#: markers' radius, 4-4.5 pt, on a 3.9 in panel, and a gap)
_MARKER_CLEAR = 0.04
#: gap between the inset and the panel's frame (axes fraction)
_INSET_GAP = 0.02


def _to_axes(ax: Axes, xy: FloatArray) -> FloatArray:
    """Data coordinates to the axes' fractions (0-1 across the panel) by its limits."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    return np.column_stack([(xy[:, 0] - x0) / (x1 - x0), (xy[:, 1] - y0) / (y1 - y0)])


def _densify(xy: FloatArray, step: float) -> FloatArray:
    """The polyline ``xy`` with points at most ``step`` apart along every segment."""
    if len(xy) < 2:
        return xy
    seg = np.diff(xy, axis=0)
    n = np.maximum(np.ceil(np.hypot(seg[:, 0], seg[:, 1]) / step).astype(int), 1)
    t = np.concatenate([np.arange(k) / k for k in n])
    i = np.repeat(np.arange(len(seg)), n)
    return np.vstack([xy[i] + t[:, None] * seg[i], xy[-1:]])


def _within(xy: FloatArray, left: FloatArray, bottom: FloatArray, side: float, pad: float) -> BoolArray:
    """Squares (``left``, ``bottom``, ``side``) x points: the point within the square grown by ``pad``."""
    x, y = xy[:, 0][None, :], xy[:, 1][None, :]
    lo_x, lo_y = left[:, None] - pad, bottom[:, None] - pad
    return np.asarray((x > lo_x) & (x < lo_x + side + 2 * pad) & (y > lo_y) & (y < lo_y + side + 2 * pad))


def inset_box(
    lines: Sequence[FloatArray], markers: FloatArray, size: float
) -> tuple[float, float, float]:
    """Where an inset hides nothing that matters: (left, bottom, side), fractions of the panel.

    Candidates stand on a grid of steps of 0.02 across the panel, at
    ``size`` and then smaller (:data:`_INSET_SHRINK`). A candidate must not
    cover a marker (start, goal, the witness: ``markers``, each kept clear
    by :data:`_MARKER_CLEAR`); of those, the largest that covers no point of
    ``lines`` is taken, the one nearest a corner of the panel first; when
    every one covers some, the one covering the fewest at the given size.

    Parameters
    ----------
    lines : sequence of ndarray, shape (n, 2)
        Polylines in axes fractions (the paths drawn).
    markers : ndarray, shape (m, 2)
        Points in axes fractions.
    size : float
        The inset's side wanted, a fraction of the panel's.
    """
    pts = np.vstack([_densify(np.asarray(ln, dtype=float), 0.004) for ln in lines] or [np.zeros((0, 2))])
    marks = np.asarray(markers, dtype=float).reshape(-1, 2)
    fallback: tuple[float, float, float] | None = None
    for shrink in _INSET_SHRINK:
        side = size * shrink
        top = 1.0 - _INSET_GAP - side
        steps = np.append(np.arange(_INSET_GAP, top, 0.02), top)
        left, bottom = (g.ravel() for g in np.meshgrid(steps, steps))
        clear = ~_within(marks, left, bottom, side, _MARKER_CLEAR).any(axis=1)
        hidden = _within(pts, left, bottom, side, 0.01).sum(axis=1)
        free = np.flatnonzero(clear & (hidden == 0))
        if free.size:
            # nearest a corner: the inset's own corner's distance to the panel's nearest one
            to_corner = (np.minimum(left - _INSET_GAP, top - left) ** 2
                         + np.minimum(bottom - _INSET_GAP, top - bottom) ** 2)
            k = int(free[np.argmin(to_corner[free])])
            return (float(left[k]), float(bottom[k]), side)
        if fallback is None and clear.any():
            k = int(np.flatnonzero(clear)[np.argmin(hidden[clear])])
            fallback = (float(left[k]), float(bottom[k]), side)
    return fallback if fallback is not None else (_INSET_GAP, _INSET_GAP, size * _INSET_SHRINK[-1])


def _fitting_fontsize(ax: Axes, side: float, label: str) -> float:
    """A font size (points, 4.5-6.5) at which ``label`` fits across an inset of ``side`` (a share of
    ``ax``'s width), from the panel's width before layout (which only narrows it a little)."""
    width_in = ax.get_position().width * ax.get_figure().get_size_inches()[0]  # type: ignore[union-attr]
    room = 0.85 * side * width_in * 72.0  # points, inside the inset's margins and the layout's squeeze
    longest = max(len(line) for line in label.splitlines())
    return float(np.clip(room / (0.6 * longest), 4.5, 6.5))  # DejaVu Sans: ~0.6 em a character


def witness_inset(ax: Axes, drawing: PlanDrawing, *, size: float = 0.4) -> Axes | None:
    """An inset zoomed on the collision witness (None when there is none).

    The inset shows about 4 times the depth of the cut around the witness
    (at least 0.4 % of the domain's diagonal), linked to it by zoom lines,
    where it hides neither start, goal, the witness nor (when it can) any
    path (:func:`inset_box`); its label, two short lines, stays inside it.
    """
    w = drawing.witness
    if w is None:
        return None
    from .plotting import plot_result as _draw

    lines = [_to_axes(ax, xy) for xy in (drawing.dense_path, drawing.rrt_path, drawing.seed_path)]
    markers = _to_axes(ax, np.array([drawing.scenario.start, drawing.scenario.goal, w], dtype=float))
    left, bottom, side = inset_box(lines, markers, size)
    inset = ax.inset_axes((left, bottom, side, side))
    _draw(drawing, inset, legend=False)
    half = max(4.0 * drawing.max_penetration, 0.004 * drawing.scenario.diagonal)
    inset.set_xlim(w[0] - half, w[0] + half)
    inset.set_ylim(w[1] - half, w[1] + half)
    inset.set_title("")
    label = f"zoom ±{1000 * half:.0f} mm\ncut {1000 * drawing.max_penetration:.1f} mm deep"
    inset.text(0.04, 0.04, label, transform=inset.transAxes, fontsize=_fitting_fontsize(ax, side, label), ha="left", va="bottom", linespacing=1.1,
               zorder=10, bbox={"fc": "white", "ec": "none", "alpha": 0.85, "pad": 1})  # above the lines
    inset.set_xlabel("")
    inset.set_ylabel("")
    inset.tick_params(labelbottom=False, labelleft=False, length=0)
    for line in inset.get_lines():
        line.set_label("_inset")
    ax.indicate_inset_zoom(inset, edgecolor="crimson", alpha=0.8)
    return inset


def figure_paths(results: Sequence[PlanResult | PlanDrawing]) -> Figure:
    """Fig. 3: one panel per plan, p_RRT* green, diluted red, spline blue, knots blue points.

    A panel whose curve is in collision gets an inset zoomed on the witness.

    Parameters
    ----------
    results : sequence of PlanResult or PlanDrawing
        One representative run per scenario.
    """
    rows, cols = _grid(len(results))
    fig, axes = new_figure(rows, cols, panel_size=3.9)
    for i, (res, ax) in enumerate(zip(results, axes)):
        drawing = PlanDrawing.of(res)
        plot_result(drawing, ax, legend=False)
        ax.set_title(f"{_PANEL_LETTERS[i % 26]}) {ax.get_title()}", fontsize=8)
        witness_inset(ax, drawing)
    for ax in axes[len(results):]:
        ax.set_visible(False)
    _figure_legend(fig, axes, strip_counts=True)
    fig.suptitle("Fig. 3: paths (a representative seed per scenario)", fontsize=11)
    return fig


def figure_path(result: PlanResult | PlanDrawing, *, optimum: OptimalPath | FloatArray | None = None) -> Figure:
    """One plan, larger, with the exact shortest path (dashed) and the legend beside the map.

    Parameters
    ----------
    result : PlanResult or PlanDrawing
    optimum : OptimalPath or ndarray of shape (M, 2), optional
        Drawn as a dashed black polyline when given, unless the plan's
        front-end is exact (its path, drawn already, is that one); its length
        is the title's optimum when the plan does not know it.
    """
    from ..planners.registry import PLANNERS
    from .plotting import result_figure

    drawing = PlanDrawing.of(result)
    p = None if optimum is None else np.asarray(getattr(optimum, "path", optimum), dtype=float)
    length = None if p is None else float(np.hypot(*np.diff(p, axis=0).T).sum())
    if drawing.optimum is None and length is not None:
        drawing = replace(drawing, optimum=length)
    fig = result_figure(drawing.scenario, height=6.5)
    ax = fig.axes[0]
    plot_result(drawing, ax, legend=False)
    info = PLANNERS.get(drawing.front_end)
    if p is not None and (info is None or info.family != "exact"):
        ax.plot(p[:, 0], p[:, 1], "--", color="black", lw=0.9, zorder=4,
                label=f"exact shortest ({length:.4f} m)")
    witness_inset(ax, drawing, size=0.34)
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    return fig


def figure_boxplots(
    groups: Mapping[str, Mapping[str, Sequence[float]]], *, ylabel: str, title: str, log: bool = False,
    reference: float | None = None,
) -> Figure:
    """Box plots like Planner Arena's: one group of boxes per world family, one box per planner.

    Parameters
    ----------
    groups : mapping of family to mapping of planner to values
    ylabel, title : str
    log : bool
        Log scale for the values (times).
    reference : float, optional
        A dashed horizontal line (1 for length ratios).
    """
    families = list(groups)
    planners = list(dict.fromkeys(p for g in groups.values() for p in g))
    width = 0.8 / max(len(planners), 1)
    fig, (ax,) = new_figure(1, 1, panel_size=4.0)
    fig.set_size_inches(min(max(6.0, 0.75 * len(families) * max(len(planners), 1) + 2.0), 14.0), 4.2)
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    for j, planner in enumerate(planners):
        data, pos = [], []
        for i, fam in enumerate(families):
            values = [v for v in groups[fam].get(planner, []) if v is not None and np.isfinite(v)]
            if values:
                data.append(values)
                pos.append(i + (j - (len(planners) - 1) / 2) * width)
        if not data:
            continue
        color = colors[j % len(colors)]
        ax.boxplot(data, positions=pos, widths=0.9 * width, patch_artist=True, manage_ticks=False,
                   boxprops={"facecolor": color, "alpha": 0.55}, medianprops={"color": "black"},
                   flierprops={"marker": ".", "markersize": 3})
        ax.plot([], [], "s", color=color, alpha=0.55, ms=9, label=planner)
    ax.set_xticks(range(len(families)), [_number(f) for f in families], rotation=20, fontsize=8)
    if log:
        ax.set_yscale("log")
        _label_log_axis(ax)
    if reference is not None:
        ax.axhline(reference, color="0.4", lw=0.8, ls="--")
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, frameon=False)
    return fig


#: mantissas of a log axis's labelled ticks, coarse to fine: the first giving enough ticks is used
_LOG_MANTISSAS = ((1.0,), (1.0, 2.0, 5.0), (1.0, 2.0, 3.0, 5.0), tuple(float(m) for m in range(1, 10)))
#: at least this many labelled ticks on a log axis
_LOG_MIN_TICKS = 3
#: no stretch without a label longer than this share of the log axis
_LOG_MAX_GAP = 0.3


def _widest_gap(ticks: FloatArray, lo: float, hi: float) -> float:
    """The longest stretch of the log axis ``lo``-``hi`` without a tick, a share of the axis."""
    edges = np.log10(np.concatenate([[lo], np.sort(ticks), [hi]]))
    return float(np.diff(edges).max() / (edges[-1] - edges[0]))


def log_ticks(lo: float, hi: float) -> FloatArray:
    """Labelled ticks of a log axis from ``lo`` to ``hi`` (> 0): spread over the whole range.

    Decades where the range spans several; else 1-2-5, 1-2-3-5 or every
    mantissa 1-9 of each decade: the coarsest giving :data:`_LOG_MIN_TICKS`
    and leaving no stretch over :data:`_LOG_MAX_GAP` of the axis unlabelled.
    A range narrower still (under a decade or so) gets evenly spaced round
    values, which a log axis shows just as well.
    """
    from matplotlib.ticker import MaxNLocator

    if not (0 < lo < hi and np.isfinite(hi)):
        raise ValueError(f"a log axis needs 0 < lo < hi, got {lo!r}, {hi!r}")
    decades = np.arange(math.floor(math.log10(lo)), math.ceil(math.log10(hi)) + 1)
    for mantissas in _LOG_MANTISSAS:
        every: FloatArray = (np.asarray(mantissas)[None, :] * 10.0 ** decades[:, None]).ravel()
        ticks = every[(every >= lo * (1 - 1e-9)) & (every <= hi * (1 + 1e-9))]
        if ticks.size >= _LOG_MIN_TICKS and _widest_gap(ticks, lo, hi) <= _LOG_MAX_GAP:
            return ticks
    for nbins in (5, 7, 10):  # evenly spaced, as finely as it takes
        even = np.asarray(MaxNLocator(nbins=nbins, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi), dtype=np.float64)
        even = even[(even >= lo) & (even <= hi)]
        if even.size >= _LOG_MIN_TICKS and _widest_gap(even, lo, hi) <= _LOG_MAX_GAP:
            break
    return even


def _label_log_axis(ax: Axes) -> None:
    """Label the y log axis of ``ax`` over its whole range (:func:`log_ticks`), plain numbers, one
    size; unlabelled minor ticks at every mantissa."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, NullFormatter

    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi)  # the ticks are fixed: so are the limits they were chosen for
    ax.yaxis.set_major_locator(FixedLocator(log_ticks(lo, hi).tolist()))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))
    ax.yaxis.set_minor_locator(LogLocator(subs="all"))
    ax.yaxis.set_minor_formatter(NullFormatter())
