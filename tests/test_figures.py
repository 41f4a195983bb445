"""Figures show what they say: the clearance band, the witness inset, legends, Fig. 2's panels."""

from __future__ import annotations

import pathlib

import numpy as np

from splinepath import bundled
from splinepath.io.figures import figure_convergence, figure_path, figure_paths
from splinepath.io.plotting import MAP_OCCUPIED, MAP_UNKNOWN, MAP_UNKNOWN_FREE, PlanDrawing, plot_result, result_figure


def drawing(*, clearance: float = 0.0, witness: bool = True) -> PlanDrawing:
    sc = bundled(6)
    line = np.linspace(sc.start, sc.goal, 50)
    return PlanDrawing(
        scenario=sc, method="paper", seed=1, rrt_path=line[::10], seed_path=line[::25], dense_path=line,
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


def _map_drawing(*, allow_unknown: bool = False, clearance: float = 0.1) -> PlanDrawing:
    """A 6 x 10 map at 0.5 m (origin (-1, 2)): an unknown ring, a wall, a corner pixel at the top
    left of the free part, and a circle added to the map."""
    from splinepath.world.maps import OccupancyMap, scenario_from_map
    from splinepath.world.shapes import Circle

    image = np.zeros((6, 10), dtype=np.int8)  # image orientation, row 0 at the top: 0 free
    image[0, :] = image[-1, :] = image[:, 0] = image[:, -1] = 2  # unknown ring
    image[1, 1] = 1  # an occupied pixel at the top left of the free part
    image[2:5, 5] = 1  # a wall
    grid = np.flipud(image)  # stored orientation: row 0 at the bottom
    unknown = grid == 2
    m = OccupancyMap(occupied=(grid == 1) | (unknown & (not allow_unknown)), unknown=unknown,
                     resolution=0.5, origin=(-1.0, 2.0), allow_unknown=allow_unknown)
    sc = scenario_from_map(m, (0.0, 3.0), (3.25, 3.0), obstacles=(Circle((1.25, 3.75), 0.2),))
    line = np.linspace(sc.start, sc.goal, 20)
    return PlanDrawing(
        scenario=sc, method="certified", seed=0, rrt_path=line[::5], seed_path=line[::5], dense_path=line,
        knots=line[::5], witness=None, collision_free=True, status="collision_free", length=3.25, cr=1.0,
        clearance=clearance, front_end="visibility",
    )


def test_a_map_scenario_is_drawn_as_its_image_under_the_path() -> None:
    from matplotlib.image import AxesImage
    from matplotlib.patches import PathPatch

    d = _map_drawing()
    ax = plot_result(d, result_figure(d.scenario).axes[0])
    images = [im for im in ax.get_images() if isinstance(im, AxesImage)]
    assert len(images) == 1
    image = images[0]
    # the map's extent from origin and resolution; row 0 of the raster is the map's top
    assert image.get_extent() == [-1.0, 4.0, 2.0, 5.0]
    assert image.origin == "upper"
    px = np.asarray(image.get_array())
    assert px.shape == (6, 10, 4)
    assert tuple(px[1, 1, :3]) == MAP_OCCUPIED and px[1, 1, 3] == 255  # the top-left pixel, at the top
    assert tuple(px[4, 1, :3]) != MAP_OCCUPIED
    assert tuple(px[0, 4, :3]) == MAP_UNKNOWN
    assert px[3, 3, 3] == 0  # free cells are transparent: the band beneath shows through
    # under the path, above the band: the band is shaded where the grown cells reach free space
    band = [p for p in ax.patches if isinstance(p, PathPatch) and p.get_zorder() == 0.5]
    assert band and all(p.get_zorder() < image.get_zorder() for p in band)
    assert all(line.get_zorder() > image.get_zorder() for line in ax.get_lines() if len(line.get_xdata()))
    # the map's cells are pixels, not shapes: only the added circle is drawn as a shape
    shapes = [p for p in ax.patches if isinstance(p, PathPatch) and p.get_zorder() != 0.5]
    assert len(shapes) == 1
    np.testing.assert_allclose(shapes[0].get_path().vertices.mean(axis=0), [1.25, 3.75], atol=0.02)
    labels = ax.get_legend_handles_labels()[1]
    for needle in ("occupied", "unknown (an obstacle)", "start", "goal", "clearance band (0.1 m"):
        assert any(t.startswith(needle) for t in labels), (needle, labels)
    # no margin: the view is the map's free part (the unknown ring cut to a sliver), within the domain
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    assert -1.0 <= x0 < -0.5 and 3.5 < x1 <= 4.0 and 2.0 <= y0 < 2.5 and 4.5 < y1 <= 5.0


def test_unknown_cells_made_free_are_drawn_apart_and_keep_the_whole_map_in_view() -> None:
    d = _map_drawing(allow_unknown=True, clearance=0.0)
    ax = plot_result(d, result_figure(d.scenario).axes[0])
    px = np.asarray(ax.get_images()[0].get_array())
    assert tuple(px[0, 4, :3]) == MAP_UNKNOWN_FREE
    assert "unknown (free)" in ax.get_legend_handles_labels()[1]
    assert ax.get_xlim() == (-1.0, 4.0) and ax.get_ylim() == (2.0, 5.0)  # free up to the edge: all of it


def test_a_wide_map_is_saved_without_white_margins(tmp_path: pathlib.Path) -> None:
    from matplotlib.image import imread

    from splinepath.world.maps import OccupancyMap, scenario_from_map
    from splinepath.io.plotting import plot_scenario, save_figure

    occ = np.zeros((20, 120), dtype=bool)
    occ[:, 0] = occ[:, -1] = occ[0] = occ[-1] = True
    m = OccupancyMap(occupied=occ, unknown=np.zeros_like(occ), resolution=0.1, origin=(0.0, 0.0))
    sc = scenario_from_map(m, (1.0, 1.0), (11.0, 1.0))
    fig = result_figure(sc)
    ax = plot_scenario(sc, fig.axes[0])
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, frameon=False)
    save_figure(fig, tmp_path / "wide.png")
    png = imread(tmp_path / "wide.png")[..., :3]
    ink_rows = np.flatnonzero((png < 0.9).any(axis=(1, 2)))
    ink_cols = np.flatnonzero((png < 0.9).any(axis=(0, 2)))
    # at most the thin saving margin (0.05 in at 160 dpi = 8 px, and the anti-aliased edge of the
    # title's glyphs) is blank on every side
    assert ink_rows[0] <= 16 and ink_rows[-1] >= png.shape[0] - 17
    assert ink_cols[0] <= 16 and ink_cols[-1] >= png.shape[1] - 17
    assert ax.get_xlim() == (0.0, 12.0) and ax.get_ylim() == (0.0, 2.0)  # the map itself, no pad


def test_the_view_is_cut_to_the_free_part_when_only_obstacle_cells_lie_outside() -> None:
    from splinepath.world.maps import OccupancyMap, scenario_from_map
    from splinepath.io.plotting import view_box

    unknown = np.ones((40, 40), dtype=bool)
    unknown[15:25, 10:30] = False  # a free room in unknown surroundings, as a scanned building
    m = OccupancyMap(occupied=unknown, unknown=unknown, resolution=0.1, origin=(0.0, 0.0))
    sc = scenario_from_map(m, (1.5, 2.0), (2.5, 2.0))
    pad = 0.03 * 2.0 + 2 * 0.1  # 3 % of the room's longer side and two cells
    np.testing.assert_allclose(view_box(sc), (1.0 - pad, 1.5 - pad, 3.0 + pad, 2.5 + pad))
    free = OccupancyMap(occupied=np.zeros((40, 40), dtype=bool), unknown=unknown, resolution=0.1,
                        origin=(0.0, 0.0), allow_unknown=True)
    assert view_box(scenario_from_map(free, (1.5, 2.0), (2.5, 2.0))) == (0.0, 0.0, 4.0, 4.0)


# -- issue 23: what a reader of the figures would have been misled by ----------------------------
def _render(fig: object) -> np.ndarray:
    """The figure drawn by Agg: its pixels, RGB 0-1, row 0 at the top."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)  # type: ignore[arg-type]
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3] / 255.0


def _pixel(ax: object, png: np.ndarray, xy: tuple[float, float]) -> np.ndarray:
    x, y = ax.transData.transform(xy)  # type: ignore[attr-defined]
    return png[int(round(png.shape[0] - y)), int(round(x))]


def test_a_polygon_hole_is_drawn_as_free_space_and_what_lies_in_it_shows() -> None:
    from splinepath import Scenario
    from splinepath.io.plotting import new_figure, plot_scenario
    from splinepath.world.shapes import Circle, Polygon

    outer = [(0.05, 0.05), (0.95, 0.05), (0.95, 0.95), (0.05, 0.95)]
    hole = [(0.15, 0.15), (0.85, 0.15), (0.85, 0.85), (0.15, 0.85)]  # counter-clockwise, as the outer ring
    for ring in (hole, hole[::-1]):  # either orientation is a hole
        sc = Scenario((0, 0, 1, 1), (0.25, 0.3), (0.75, 0.7),
                      (Polygon(outer, (ring,)), Circle((0.5, 0.5), 0.1)), name="hole")
        fig, (ax,) = new_figure(1, 1, panel_size=4.0)
        plot_scenario(sc, ax)
        png = _render(fig)
        np.testing.assert_allclose(_pixel(ax, png, (0.3, 0.6)), 1.0)  # inside the hole: white, free
        assert _pixel(ax, png, (0.5, 0.5)).max() < 0.7  # the circle in the hole shows
        assert _pixel(ax, png, (0.1, 0.5)).max() < 0.7  # the ring itself is an obstacle


def test_the_witness_inset_hides_neither_start_goal_nor_the_path_and_its_label_stays_inside() -> None:
    sc = bundled(6)  # goal at the top right: the corner farthest from a central witness
    d = drawing()
    fig = figure_paths([d])
    _render(fig)
    ax = fig.axes[0]
    (inset,) = ax.child_axes
    box = inset.get_window_extent()
    for point in (sc.start, sc.goal, d.witness):
        assert not box.contains(*ax.transData.transform(point)), point
    path = ax.transData.transform(d.dense_path)
    assert not any(box.contains(x, y) for x, y in path)  # a free spot exists: nothing of the path is under it
    (label,) = inset.texts
    text = label.get_window_extent()
    assert box.x0 <= text.x0 and text.x1 <= box.x1 and box.y0 <= text.y0 and text.y1 <= box.y1


def test_the_inset_goes_where_nothing_is_or_shrinks_to_fit_there() -> None:
    from splinepath.io.figures import inset_box

    # a path along the top and down the right edge, the witness in the middle: the bottom left is free
    bend = np.array([[0.0, 0.9], [0.9, 0.9], [0.9, 0.0]])
    left, bottom, side = inset_box([bend], np.array([[0.5, 0.5]]), 0.4)
    assert side == 0.4 and left + side < 0.9 - 0.01 and bottom + side < 0.5
    # a goal in the free corner too: the inset moves on, still off the path
    left, bottom, side = inset_box([bend], np.array([[0.5, 0.5], [0.1, 0.1]]), 0.4)
    assert not (left < 0.1 < left + side and bottom < 0.1 < bottom + side)
    assert left + side < 0.9 - 0.01 and bottom + side < 0.9 - 0.01
    # a path crossing the panel both ways leaves only quarters of 0.45: a smaller inset fits there
    cross = [np.array([[0.5, 0.0], [0.5, 1.0]]), np.array([[0.0, 0.5], [1.0, 0.5]])]
    left, bottom, side = inset_box(cross, np.zeros((0, 2)), 0.5)
    assert side < 0.45 and (left + side < 0.5 or left > 0.5) and (bottom + side < 0.5 or bottom > 0.5)


def test_certified_titles_say_length_over_optimum_and_never_cr() -> None:
    from dataclasses import replace

    from splinepath.io.plotting import plan_title

    certified = replace(drawing(witness=False), method="certified", cr=0.9955, optimum=1.25, length=1.3)
    title = plot_result(certified).get_title()
    assert "Cr" not in title and "1.04000 × optimum" in title and "certified collision-free" in title
    assert "Cr" not in plan_title(replace(certified, optimum=None))
    assert "Cr = 1.0000" in plot_result(drawing(witness=False)).get_title()  # the paper's method: its objective


def test_certified_knots_are_small_and_the_seed_polyline_shows_above_the_curve() -> None:
    from dataclasses import replace

    sc = bundled(6)
    line = np.linspace(sc.start, sc.goal, 168)  # as many knots as the certified fit puts on scenario 3
    d = replace(drawing(witness=False), method="certified", knots=line, front_end="visibility", cr=None)
    ax = plot_result(d)
    lines = {ln.get_label().split(" (")[0]: ln for ln in ax.get_lines()}
    knots, seed, spline = lines["knots"], lines["seed polyline"], lines["spline s(p)"]
    assert knots.get_markersize() <= 2.5 and knots.get_markeredgewidth() <= 0.6
    assert seed.get_zorder() > spline.get_zorder() and seed.get_linestyle() == "--"
    assert seed.get_color() != spline.get_color()
    handles, labels = ax.get_legend_handles_labels()
    assert handles[labels.index("seed polyline (2 pts)")] is seed  # the legend shows the line drawn
    assert "knots (U=168)" not in plot_result(d, knots=False).get_legend_handles_labels()[1]


def test_the_log_axis_of_a_box_plot_is_labelled_over_its_whole_range() -> None:
    from splinepath.io.figures import figure_boxplots, log_ticks

    for lo, hi in ((0.07, 0.25), (0.071, 0.114), (0.11, 0.19), (0.05, 3.0), (2e-4, 0.3), (0.9, 100.0)):
        ticks = log_ticks(lo, hi)
        edges = np.log10(np.concatenate([[lo], ticks, [hi]]))
        assert len(ticks) >= 3 and np.diff(edges).max() <= 0.3 * (edges[-1] - edges[0]), (lo, hi, ticks)
    fig = figure_boxplots({"a": {"p": [0.072, 0.08, 0.09]}, "b": {"p": [0.1, 0.12, 0.25]}},
                          ylabel="time, s", title="t", log=True)
    _render(fig)
    ax = fig.axes[0]
    lo, hi = ax.get_ylim()
    labelled = [t for t in ax.yaxis.get_major_ticks() if t.label1.get_visible() and t.label1.get_text()
                and lo <= t.get_loc() <= hi]
    upper = [t for t in labelled if t.get_loc() > np.sqrt(lo * hi)]
    assert len(upper) >= 2, [t.label1.get_text() for t in labelled]  # the upper half of the log range


def test_the_gif_caption_stands_clear_of_the_domain() -> None:
    from splinepath import PathSpline
    from splinepath.io.motion_plots import drive_scene
    from splinepath.motion import RobotModel, trajectory_of

    sc = bundled(3)
    spline = PathSpline(np.array([sc.start, [0.25, 0.85], [0.5, 0.15], [0.75, 0.85], sc.goal]))
    traj = trajectory_of(spline, RobotModel(v_max=1.0, a_max=0.5, radius=0.01), ds=0.01)
    scene = drive_scene(traj, scenario=sc)
    _render(scene.figure)
    ax = scene.axes
    text = scene.caption.get_window_extent()
    x0, y0, x1, y1 = sc.domain
    (dx0, dy0), (dx1, dy1) = ax.transData.transform([(x0, y0), (x1, y1)])
    assert text.y0 > dy1 or text.x1 < dx0 or text.x0 > dx1 or text.y1 < dy0  # outside the domain's border
    assert not text.overlaps(ax.title.get_window_extent())
    fig_box = scene.figure.bbox
    assert fig_box.x0 <= text.x0 and text.x1 <= fig_box.x1 and text.y1 <= fig_box.y1
