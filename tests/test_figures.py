"""Figures show what they say: the clearance band, the witness inset, legends, Fig. 2's panels."""

from __future__ import annotations

import numpy as np

from splinepath import bundled
from splinepath.figures import figure_convergence, figure_path, figure_paths
from splinepath.plotting import PlanDrawing, plot_result, result_figure


def drawing(*, clearance: float = 0.0, witness: bool = True) -> PlanDrawing:
    sc = bundled(6)
    line = np.linspace(sc.start, sc.goal, 50)
    return PlanDrawing(
        scenario=sc, method="paper", seed=1, rrt_path=line[::10], diluted_path=line[::25], dense_path=line,
        knots=line[::10], witness=np.array([0.5, 0.5]) if witness else None, collision_free=not witness,
        status="in_collision" if witness else "collision_free", length=1.3, cr=1.0,
        clearance=clearance, max_penetration=0.004 if witness else 0.0,
    )


def test_the_clearance_band_is_drawn_only_when_kept() -> None:
    from matplotlib.patches import PathPatch

    def bands(ax: object) -> list[object]:  # the band is drawn beneath the obstacles
        return [p for p in ax.patches if isinstance(p, PathPatch) and p.get_zorder() == 0.5]  # type: ignore[attr-defined]

    with_band = plot_result(drawing(clearance=0.03, witness=False))
    assert bands(with_band)
    assert any("clearance band (0.03 m" in t for t in with_band.get_legend_handles_labels()[1])
    without = plot_result(drawing(witness=False))
    assert not bands(without)


def test_a_collision_gets_an_inset_on_its_witness_and_the_legend_names_start_and_goal() -> None:
    fig = figure_paths([drawing(), drawing(witness=False)])
    first, second = fig.axes[:2]
    insets = [c for c in first.child_axes]
    assert len(insets) == 1 and not second.child_axes
    x0, x1 = insets[0].get_xlim()
    assert x0 < 0.5 < x1 and x1 - x0 < 0.05  # zoomed on the witness
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "start" in labels and "goal" in labels
    assert figure_path(drawing()).axes[0].child_axes


def test_wide_worlds_get_a_wide_figure() -> None:
    from splinepath import Scenario

    wide = Scenario((0, 0, 4, 1), (0.1, 0.5), (3.9, 0.5), (), name="wide")
    w, h = result_figure(wide).get_size_inches()
    assert w > 2.5 * h
    w, h = result_figure(bundled(1)).get_size_inches()
    assert 1.0 < w / h < 1.6


def test_fig2_letters_once_each_and_axes_not_scaled_by_the_penalty() -> None:
    start = np.array([2e6, 1.2, 1.1])
    hs = [np.concatenate([start, np.linspace(1.05, 0.99, 97)]), np.linspace(1.1, 0.98, 100)]
    fig = figure_convergence({"scenario-1-bent": hs, "scenario-6-gap": hs})
    titles = [ax.get_title() for ax in fig.axes[:4]]
    assert [t[:2] for t in titles] == ["a)", "b)", "c)", "d)"]
    top = fig.axes[0].get_ylim()
    assert top[1] < 1.5  # the 2e6 penalty start is off the scale, not the scale
    low, high = fig.axes[2].get_ylim()
    assert 0.97 < low < 0.98 and 1.077 < high < 1.09  # the end zoom fits the last 80 % of the iterations
