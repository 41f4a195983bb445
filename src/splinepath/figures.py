"""The paper's figures, redrawn from reproduction data (Figs. 1-3).

Each function returns a matplotlib :class:`~matplotlib.figure.Figure` (not
tied to a GUI backend) and writes nothing; save it with
:func:`splinepath.plotting.save_figure`. matplotlib is imported inside the
functions.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .plotting import new_figure, plot_result, plot_scenario
from .scenario import Scenario

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from .optimum import OptimalPath
    from .pipeline import PlanResult

FloatArray = NDArray[np.float64]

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


def _plot_convergence(ax: Axes, histories: Sequence[FloatArray], title: str, *, log: bool) -> None:
    n = max(h.size for h in histories)
    it = np.arange(1, n + 1)
    for h in histories:
        ax.plot(np.arange(1, h.size + 1), h, "-", color="tab:blue", lw=0.7, alpha=0.45)
        below = np.flatnonzero(h < 1.0)
        if below.size:
            k = int(below[0])
            ax.plot(k + 1, h[k], "o", color="tab:blue", ms=3.5, alpha=0.8, zorder=3)
    same = [h for h in histories if h.size == n]
    median = np.median(np.vstack(same), axis=0)
    ax.plot(it, median, "-", color="black", lw=2.2, label=f"median of {len(same)} seeds", zorder=4)
    ax.axhline(1.0, color="tab:red", lw=1.0, ls="--", label="Cr = 1 (as long as p_RRT*)")
    below = np.flatnonzero(median < 1.0)
    if below.size:
        k = int(below[0])
        ax.axvline(k + 1, color="0.35", lw=1.0, ls=":", label="median first below 1")
        title += f": median Cr < 1 from iteration {k + 1}"
    else:
        title += ": median Cr never below 1"
    ax.set_xlim(1, n)
    ax.set_title(title, fontsize=9)
    if log:
        # Both axes logarithmic: the first iterations, where penalties act, spread out.
        ax.set_xscale("log")
        ax.set_xlabel("iteration (log scale)")
        ax.set_yscale("log")
        top = max(float(max(h.max() for h in histories)) * 2.0, 10.0)
        bottom = 0.9 * float(min(h.min() for h in histories))
        ax.set_ylim(bottom, top)
        ax.set_ylabel("best Cr (log scale)")
    else:
        ax.set_xlabel("iteration")
        finals = np.array([h[-1] for h in histories])
        lo = float(min(finals.min(), 1.0))
        hi = 1.0 + 2.5 * (1.0 - lo) if lo < 1.0 else lo * 1.05
        pad = 0.1 * (hi - lo)
        ax.set_ylim(lo - pad, hi + pad)
        ax.set_ylabel("best Cr (zoom near 1, linear)")
    ax.grid(True, which="major", alpha=0.3)


def figure_convergence(histories: Mapping[str, Sequence[FloatArray]]) -> Figure:
    """Fig. 2: best Cr per iteration, every seed thin, the median bold.

    The top row uses log scales on both axes, so that the penalty phase
    (Cr ~ 1e7 and more while samples lie in obstacles), which lasts only the
    first iterations, shows; the bottom row zooms on Cr near 1, where the
    length is optimized (linear axes). A dot marks where each seed's
    Cr crosses 1, a dotted line where the median does.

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
        letter = _PANEL_LETTERS[i]
        _plot_convergence(axes[i], hs, f"{letter}) {_number(name)}", log=True)
        _plot_convergence(axes[cols + i], hs, f"{letter}) {_number(name)}, zoom", log=False)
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


def figure_paths(results: Sequence[PlanResult]) -> Figure:
    """Fig. 3: one panel per plan, p_RRT* green, diluted red, spline blue, knots blue points.

    Parameters
    ----------
    results : sequence of PlanResult
        One representative run per scenario.
    """
    rows, cols = _grid(len(results))
    fig, axes = new_figure(rows, cols, panel_size=3.9)
    for i, (res, ax) in enumerate(zip(results, axes)):
        plot_result(res, ax, legend=False)
        ax.set_title(f"{_PANEL_LETTERS[i % 26]}) {ax.get_title()}", fontsize=8)
    for ax in axes[len(results):]:
        ax.set_visible(False)
    _figure_legend(fig, axes, skip=("start", "goal"), strip_counts=True)
    fig.suptitle("Fig. 3: paths (a representative seed per scenario)", fontsize=11)
    return fig


def figure_path(result: PlanResult, *, optimum: OptimalPath | None = None) -> Figure:
    """One plan, larger, with the exact shortest path (dashed) and the legend beside the map.

    Parameters
    ----------
    result : PlanResult
    optimum : OptimalPath, optional
        Drawn as a dashed black polyline when given.
    """
    fig, (ax,) = new_figure(1, 1, panel_size=6.5)
    plot_result(result, ax, legend=False)
    if optimum is not None:
        p = optimum.path
        ax.plot(p[:, 0], p[:, 1], "--", color="black", lw=0.9, zorder=4,
                label=f"exact shortest ({optimum.length:.4f} m)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, frameon=False)
    fig.set_size_inches(8.8, 6.5)
    return fig
