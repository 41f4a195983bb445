"""ROS map_server maps: reading every format and mode, the conventions, merged rectangles, bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from numpy.typing import NDArray
from PIL import Image

from splinepath import CollisionChecker
from splinepath.errors import GoalInCollision, MapError, ScenarioError, StartInCollision
from splinepath.world.maps import MAX_CELLS, MapMode, OccupancyMap, classify, load_map, scenario_from_map
from splinepath.world.scenario import Rectangle

#: A 3 x 4 image (row 0 at the top): 0 occupied, 254 free, 205 unknown.
PIXELS = np.array(
    [
        [0, 254, 254, 205],
        [254, 0, 254, 254],
        [254, 254, 254, 0],
    ],
    dtype=np.uint8,
)


def write_pgm(path: Path, img: NDArray[np.integer], *, maxval: int = 255, plain: bool = False) -> None:
    h, w = img.shape
    if plain:
        body = "\n".join(" ".join(str(int(v)) for v in row) for row in img)
        path.write_bytes(f"P2\n# plain\n{w} {h}\n{maxval}\n{body}\n".encode())
        return
    dtype = ">u2" if maxval > 255 else np.uint8
    path.write_bytes(f"P5\n# test\n{w} {h}\n{maxval}\n".encode() + np.asarray(img).astype(dtype).tobytes())


def write_yaml(folder: Path, image: str, *, name: str = "map.yaml", **keys: object) -> Path:
    meta: dict[str, object] = {"image": image, "resolution": 0.5, "origin": [1.0, -2.0, 0.0],
                               "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196}
    meta.update(keys)
    lines = [f"{k}: {v}" for k, v in meta.items() if v is not None]
    path = folder / name
    path.write_text("\n".join(lines) + "\n")
    return path


def reference(img: NDArray[np.floating], negate: bool = False, allow_unknown: bool = False,
              occ_t: float = 0.65, free_t: float = 0.196) -> NDArray[np.bool_]:
    """The obstacle cells, image orientation, pixel by pixel as check_path.py reads a trinary map."""
    out = np.zeros(img.shape, dtype=bool)
    for r in range(img.shape[0]):
        for c in range(img.shape[1]):
            v = float(img[r, c])
            p = v / 255.0 if negate else (255.0 - v) / 255.0
            occupied = p > occ_t
            unknown = not occupied and p >= free_t
            out[r, c] = occupied or (unknown and not allow_unknown)
    return out


# -- formats -----------------------------------------------------------------
@pytest.mark.parametrize("fmt", ["pgm8", "pgm16", "pgm_plain", "png8", "png16", "png_rgb", "png_rgba"])
def test_every_format_reads_the_same_cells(tmp_path: Path, fmt: str) -> None:
    img = PIXELS
    if fmt == "pgm8":
        write_pgm(tmp_path / "m.pgm", img)
        name = "m.pgm"
    elif fmt == "pgm16":
        write_pgm(tmp_path / "m.pgm", img.astype(np.int64) * 257, maxval=65535)
        name = "m.pgm"
    elif fmt == "pgm_plain":
        write_pgm(tmp_path / "m.pgm", img, plain=True)
        name = "m.pgm"
    else:
        name = "m.png"
        if fmt == "png8":
            im = Image.fromarray(img, mode="L")
        elif fmt == "png16":
            im = Image.fromarray(img.astype(np.uint16) * 257)
            assert im.mode.startswith("I")
        elif fmt == "png_rgb":
            im = Image.fromarray(np.repeat(img[:, :, None], 3, axis=2), mode="RGB")
        else:
            rgba = np.concatenate([np.repeat(img[:, :, None], 3, axis=2), np.full(img.shape + (1,), 255, np.uint8)], 2)
            im = Image.fromarray(rgba, mode="RGBA")
        im.save(tmp_path / name)
    m = load_map(write_yaml(tmp_path, name))
    assert m.shape == (3, 4)
    assert np.array_equal(m.occupied, np.flipud(reference(img)))
    assert np.array_equal(m.unknown, np.flipud(img == 205))
    allowed = load_map(write_yaml(tmp_path, name), allow_unknown=True)
    assert np.array_equal(allowed.occupied, np.flipud(img == 0))
    assert np.array_equal(allowed.unknown, m.unknown)


def test_rgb_pixel_is_the_mean_of_its_channels(tmp_path: Path) -> None:
    rgb = np.zeros((1, 2, 3), dtype=np.uint8)
    rgb[0, 0] = (0, 0, 255)  # mean 85: p = 0.667 > 0.65, occupied
    rgb[0, 1] = (255, 255, 0)  # mean 170: p = 0.333, unknown
    Image.fromarray(rgb, mode="RGB").save(tmp_path / "c.png")
    m = load_map(write_yaml(tmp_path, "c.png"), allow_unknown=True)
    assert m.occupied.tolist() == [[True, False]]
    assert m.unknown.tolist() == [[False, True]]


def test_negate_swaps_black_and_white(tmp_path: Path) -> None:
    write_pgm(tmp_path / "m.pgm", PIXELS)
    m = load_map(write_yaml(tmp_path, "m.pgm", negate=1))
    assert np.array_equal(m.occupied, np.flipud(reference(PIXELS, negate=True)))
    # 254 is occupied now, 0 free, 205 (p = 0.80) occupied
    assert not m.occupied[2, 0] and m.occupied[2, 1]


def test_thresholds_are_strict_as_map_server(tmp_path: Path) -> None:
    # p = (255 - v) / 255: v = 89.25 would be exactly 0.65; 89 is just above (occupied), 90 below.
    img = np.array([[89, 90, 205, 204, 206]], dtype=np.uint8)
    write_pgm(tmp_path / "t.pgm", img)
    m = load_map(write_yaml(tmp_path, "t.pgm"), allow_unknown=True)
    assert np.array_equal(m.occupied[0], reference(img, allow_unknown=True)[0])
    assert m.occupied[0].tolist() == [True, False, False, False, False]
    assert m.unknown[0].tolist() == [False, True, True, True, False]


# -- modes -------------------------------------------------------------------
def test_scale_mode_alpha_and_middle_values_are_unknown(tmp_path: Path) -> None:
    grey = np.array([[0, 254, 150, 254]], dtype=np.uint8)
    alpha = np.array([[255, 255, 255, 0]], dtype=np.uint8)
    rgba = np.concatenate([np.repeat(grey[:, :, None], 3, axis=2), alpha[:, :, None]], axis=2)
    Image.fromarray(rgba, mode="RGBA").save(tmp_path / "s.png")
    m = load_map(write_yaml(tmp_path, "s.png", mode="scale"))
    # occupied, free, between the thresholds (obstacle), transparent (unknown -> obstacle)
    assert m.occupied[0].tolist() == [True, False, True, True]
    assert m.unknown[0].tolist() == [False, False, True, True]
    free = load_map(write_yaml(tmp_path, "s.png", mode="scale"), allow_unknown=True)
    assert free.occupied[0].tolist() == [True, False, False, False]
    # trinary ignores alpha: the transparent free pixel is free
    tri = load_map(write_yaml(tmp_path, "s.png", mode="trinary"))
    assert tri.occupied[0].tolist() == [True, False, True, False]


def test_raw_mode_reads_percent_occupancy(tmp_path: Path) -> None:
    img = np.array([[0, 10, 50, 66, 100, 101, 255]], dtype=np.uint8)
    write_pgm(tmp_path / "r.pgm", img)
    m = load_map(write_yaml(tmp_path, "r.pgm", mode="raw"))
    assert m.occupied[0].tolist() == [False, False, True, True, True, True, True]
    assert m.unknown[0].tolist() == [False, False, True, False, False, True, True]
    free = load_map(write_yaml(tmp_path, "r.pgm", mode="raw"), allow_unknown=True)
    assert free.occupied[0].tolist() == [False, False, False, True, True, False, False]


def test_classify_modes_directly() -> None:
    v = np.array([[0.0, 254.0, 205.0]])
    occ, unk = classify(v, mode=MapMode.TRINARY)
    assert occ.tolist() == [[True, False, False]] and unk.tolist() == [[False, False, True]]
    assert not np.any(occ & unk)


# -- conventions -------------------------------------------------------------
def test_pixel_cell_and_origin_round_trip(tmp_path: Path) -> None:
    img = np.full((3, 4), 254, dtype=np.uint8)
    img[0, 3] = 0  # top-right pixel
    img[2, 0] = 0  # bottom-left pixel
    write_pgm(tmp_path / "m.pgm", img)
    m = load_map(write_yaml(tmp_path, "m.pgm", resolution=0.5, origin=[1.0, -2.0, 0.0]))
    assert m.extent == (1.0, -2.0, 3.0, -0.5)
    assert m.origin == (1.0, -2.0)
    # the origin is the lower-left corner of the bottom-left pixel, i.e. cell (0, 0)
    assert m.occupied[0, 0] and m.occupied[2, 3]
    assert m.occupied.sum() == 2
    assert m.cell_of(np.array([[1.0, -2.0]])).tolist() == [[0, 0]]
    assert m.cell_of(np.array([[2.9, -0.6]])).tolist() == [[2, 3]]
    assert m.cell_of(np.array([[3.0, -0.5]])).tolist() == [[2, 3]]  # top-right corner: last cell
    assert m.cell_of(np.array([[0.9, -1.0], [2.0, -0.4]])).tolist() == [[-1, -1], [-1, -1]]
    assert m.image_pixel_of(np.array([[0, 0], [2, 3]])).tolist() == [[2, 0], [0, 3]]
    rows, cols = np.meshgrid(np.arange(3), np.arange(4), indexing="ij")
    cells = np.stack([rows.ravel(), cols.ravel()], axis=1)
    centres = m.cell_center(cells)
    assert np.array_equal(m.cell_of(centres), cells)
    assert np.allclose(m.cell_center(np.array([[0, 0]])), [[1.25, -1.75]])
    # the rectangles of the two pixels
    assert m.rectangles().tolist() == [[1.0, -2.0, 1.5, -1.5], [2.5, -1.0, 3.0, -0.5]]


def test_real_map_layout_is_read(tmp_path: Path) -> None:
    """An image like TurtleBot3's (grey border, black walls, white inside) keeps its shape."""
    img = np.full((20, 30), 205, dtype=np.uint8)
    img[2:18, 2:28] = 0
    img[3:17, 3:27] = 254
    write_pgm(tmp_path / "a.pgm", img)
    m = load_map(write_yaml(tmp_path, "a.pgm", resolution=0.05, origin=[-0.75, -0.5, 0]))
    assert int((~m.occupied).sum()) == 14 * 24
    assert int(m.unknown.sum()) == 600 - 16 * 26


def rasterize(rects: NDArray[np.float64], m: OccupancyMap) -> NDArray[np.int64]:
    """How many rectangles cover each cell (rectangles snapped to the grid)."""
    out = np.zeros(m.shape, dtype=np.int64)
    ox, oy = m.origin
    for x0, y0, x1, y1 in rects:
        c0, c1 = round((x0 - ox) / m.resolution), round((x1 - ox) / m.resolution)
        r0, r1 = round((y0 - oy) / m.resolution), round((y1 - oy) / m.resolution)
        assert c1 > c0 and r1 > r0
        out[r0:r1, c0:c1] += 1
    return out


@pytest.mark.parametrize("density", [0.0, 0.05, 0.5, 0.95, 1.0])
def test_rectangles_cover_exactly_the_obstacle_cells(density: float) -> None:
    rng = np.random.default_rng(3)
    occ = rng.random((37, 53)) < density
    occ[10:20, 5:40] = density > 0  # some big blocks to merge
    m = OccupancyMap(occupied=occ, unknown=np.zeros_like(occ), resolution=0.1, origin=(-2.0, 3.0))
    rects = m.rectangles()
    assert rects.shape[1] == 4
    cover = rasterize(rects, m)
    assert np.array_equal(cover > 0, m.occupied)
    assert cover.max(initial=0) <= 1  # disjoint
    if density in (0.0, 1.0):
        assert len(rects) == (0 if density == 0.0 else 1)
    assert len(rects) <= int(occ.sum())
    assert len(m.obstacles()) == len(rects)
    assert m.rectangles() is rects  # cached


def test_synthetic_maps_script(tmp_path: Path) -> None:
    """benchmarks/make_maps.py: deterministic maps of the promised sizes, read back."""
    import importlib.util

    spec = importlib.util.spec_from_file_location(
        "make_maps", Path(__file__).resolve().parents[1] / "benchmarks" / "make_maps.py")
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    paths = mod.make_maps(str(tmp_path / "a"), seed=1)
    again = mod.make_maps(str(tmp_path / "b"), seed=1)
    depot = load_map(paths["depot"])
    assert depot.shape == (300, 600) and depot.resolution == 0.05
    ware = load_map(paths["warehouse"])
    assert ware.shape == (1700, 1000) and ware.resolution == 0.03
    assert 200_000 < int(ware.occupied.sum()) < 320_000
    for name in paths:
        a = Path(paths[name]).with_suffix(".pgm").read_bytes()
        assert a == Path(again[name]).with_suffix(".pgm").read_bytes()
    assert np.array_equal(rasterize(ware.rectangles(), ware) > 0, ware.occupied)


# -- scenarios ---------------------------------------------------------------
def test_scenario_from_map(tmp_path: Path) -> None:
    img = np.full((10, 20), 254, dtype=np.uint8)
    img[0:7, 9:11] = 0  # a wall from the top down to image row 6
    img[9, 0] = 205  # unknown bottom-left pixel
    write_pgm(tmp_path / "w.pgm", img)
    m = load_map(write_yaml(tmp_path, "w.pgm", resolution=0.1, origin=[0, 0, 0]))
    sc = scenario_from_map(m, (0.5, 0.5), (1.5, 0.5), obstacles=(Rectangle(0.2, 0.6, 0.3, 0.7),))
    assert sc.domain == m.extent
    assert len(sc.obstacles) == len(m.rectangles()) + 1
    assert sc.name == "map"
    checker = CollisionChecker(sc)
    assert not checker.segments_valid(np.array([[0.5, 0.8]]), np.array([[1.5, 0.8]]))[0]
    assert checker.segments_valid(np.array([[0.5, 0.1]]), np.array([[1.5, 0.1]]))[0]
    assert not checker.points_valid(np.array([[0.05, 0.05]]))[0]  # the unknown cell is an obstacle
    with pytest.raises(StartInCollision, match=r"occupied cell \(image row 3, column 9\)"):
        scenario_from_map(m, (0.95, 0.65), (1.5, 0.5))
    with pytest.raises(GoalInCollision, match="unknown cell .*allow_unknown"):
        scenario_from_map(m, (0.5, 0.5), (0.05, 0.05))
    with pytest.raises(GoalInCollision, match="off the map"):
        scenario_from_map(m, (0.5, 0.5), (2.5, 0.5))
    with pytest.raises(StartInCollision, match="occupied"):
        scenario_from_map(m, (0.9, 0.65), (1.5, 0.5))  # on the wall's border: the closed cell holds it
    ok = scenario_from_map(load_map(tmp_path / "map.yaml", allow_unknown=True), (0.05, 0.05), (1.5, 0.5))
    assert ok.start == (0.05, 0.05)


def test_a_map_scenario_carries_its_grid(tmp_path: Path) -> None:
    write_pgm(tmp_path / "w.pgm", PIXELS)
    m = load_map(write_yaml(tmp_path, "w.pgm"))
    sc = scenario_from_map(m, (1.25, -1.75), (2.25, -0.75))
    assert sc.occupancy is m  # the raster for figures, no file read again
    assert sc.replace(goal=(1.75, -1.75)).occupancy is m
    assert sc == sc.replace(occupancy=None)  # not part of the world's identity
    assert "occupancy" not in sc.to_dict() and sc.to_dict()["obstacles"]  # files keep the shapes only
    with pytest.raises(TypeError, match="occupancy must be an OccupancyMap"):
        sc.replace(occupancy=np.zeros((3, 4), dtype=bool))


def test_covers_tells_the_maps_own_blocks_from_added_obstacles() -> None:
    occ = np.zeros((4, 6), dtype=bool)
    occ[1:3, 2:5] = True  # stored orientation: row 0 at the bottom
    m = OccupancyMap(occupied=occ, unknown=np.zeros_like(occ), resolution=0.5, origin=(-1.0, 2.0))
    assert m.covers(m.rectangles()).all()
    boxes = np.array([
        [0.0, 2.5, 1.5, 3.5],  # exactly the block
        [0.0, 2.5, 1.0, 3.0],  # part of it, on cell borders
        [0.0, 2.5, 2.0, 3.5],  # one column too far: free cells
        [0.1, 2.5, 1.5, 3.5],  # not on cell borders
        [-2.0, 2.0, 0.0, 3.0],  # off the map
        [0.0, 2.5, 0.0, 3.5],  # empty
    ])
    np.testing.assert_array_equal(m.covers(boxes), [True, True, False, False, False, False])


# -- bad input ---------------------------------------------------------------
def bad_cases(tmp_path: Path) -> list[tuple[Path, str]]:
    write_pgm(tmp_path / "ok.pgm", PIXELS)
    (tmp_path / "garbage.png").write_bytes(b"this is not an image at all")
    Image.fromarray(PIXELS, mode="L").save(tmp_path / "m.jpg")
    (tmp_path / "trunc.pgm").write_bytes(b"P5\n4 3\n255\n\x00\x00")
    (tmp_path / "huge.pgm").write_bytes(b"P5\n20000 20000\n255\n\x00")
    (tmp_path / "list.yaml").write_text("- 1\n- 2\n")
    (tmp_path / "broken.yaml").write_text("image: [unclosed\n")
    (tmp_path / "folder.pgm").mkdir()
    cases = [
        (write_yaml(tmp_path, "missing.pgm", name="a.yaml"), "does not exist"),
        (write_yaml(tmp_path, "garbage.png", name="b.yaml"), "unsupported format"),
        (write_yaml(tmp_path, "folder.pgm", name="b2.yaml"), "cannot read image"),
        (write_yaml(tmp_path, "m.jpg", name="c.yaml"), "unsupported format"),
        (write_yaml(tmp_path, "trunc.pgm", name="d.yaml"), "truncated"),
        (write_yaml(tmp_path, "huge.pgm", name="e.yaml"), f"limit of {MAX_CELLS}"),
        (write_yaml(tmp_path, None, name="f.yaml"), "no 'image'"),  # type: ignore[arg-type]
        (write_yaml(tmp_path, "ok.pgm", name="g.yaml", resolution=None), "no 'resolution'"),
        (write_yaml(tmp_path, "ok.pgm", name="h.yaml", origin=None), "no 'origin'"),
        (write_yaml(tmp_path, "ok.pgm", name="i.yaml", resolution=0), "resolution must be > 0"),
        (write_yaml(tmp_path, "ok.pgm", name="j.yaml", resolution=-0.05), "resolution must be > 0"),
        (write_yaml(tmp_path, "ok.pgm", name="k.yaml", occupied_thresh=1.5), r"occupied_thresh must lie in \[0, 1\]"),
        (write_yaml(tmp_path, "ok.pgm", name="l.yaml", free_thresh=-0.1), r"free_thresh must lie in \[0, 1\]"),
        (write_yaml(tmp_path, "ok.pgm", name="m.yaml", free_thresh=0.7), "must be below occupied_thresh"),
        (write_yaml(tmp_path, "ok.pgm", name="n.yaml", free_thresh=0.65), "must be below occupied_thresh"),
        (write_yaml(tmp_path, "ok.pgm", name="o.yaml", origin=[0, 0, 0.5]), "yaw 0.5 rad is not supported"),
        (write_yaml(tmp_path, "ok.pgm", name="p.yaml", origin="[0, zero]"), "origin must be"),
        (write_yaml(tmp_path, "ok.pgm", name="q.yaml", mode="fancy"), "not one of trinary, scale, raw"),
        (write_yaml(tmp_path, "ok.pgm", name="r.yaml", resolution="fine"), "must be a number"),
        (write_yaml(tmp_path, "ok.pgm", name="s.yaml", negate=2), "negate must be 0 or 1"),
        (tmp_path / "nothere.yaml", "cannot read map file"),
        (tmp_path / "list.yaml", "must be a YAML mapping"),
        (tmp_path / "broken.yaml", "not valid YAML"),
        (tmp_path / "ok.pgm", "is not text"),
    ]
    return cases


def test_every_bad_input_is_one_clear_sentence(tmp_path: Path) -> None:
    for path, pattern in bad_cases(tmp_path):
        with pytest.raises(MapError, match=pattern) as info:
            load_map(path)
        assert "\n" not in str(info.value), str(info.value)
        assert isinstance(info.value, ScenarioError)


def test_bad_grid_in_memory() -> None:
    with pytest.raises(MapError, match="resolution must be"):
        OccupancyMap(occupied=np.zeros((2, 2), bool), unknown=np.zeros((2, 2), bool), resolution=0.0, origin=(0, 0))
    with pytest.raises(MapError, match="non-empty 2-D"):
        OccupancyMap(occupied=np.zeros((0, 2), bool), unknown=np.zeros((0, 2), bool), resolution=1.0, origin=(0, 0))
