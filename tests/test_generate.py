"""Seeded world generators: deterministic, valid, connected (proved by the exact optimum), sealed on request."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from typer.testing import CliRunner

from splinepath import CollisionChecker, NoPathFound, ScenarioError, shortest_path
from splinepath.cli import app
from splinepath.world.generate import GENERATORS, ends_connected, generate, narrow_tunnels
from splinepath.world.generate.builders import bounds_of
from splinepath.world.generate.connectivity import grid_connected
from splinepath.io import load_scenario
from splinepath.world.shapes import Circle, Polygon, Rectangle

#: small instances, so that the exact optimum answers in milliseconds
SMALL: dict[str, dict[str, Any]] = {
    "balls_and_walls": {"n": 20},
    "narrow_tunnels": {"n": 3},
    "branching_corridors": {"n": 8},
    "forest": {"n": 30},
    "maze": {"n": 5},
    "office": {"n": 4},
}


def test_registry_lists_every_family() -> None:
    assert set(GENERATORS) == set(SMALL)


@pytest.mark.parametrize("kind", sorted(SMALL))
def test_same_seed_same_world_other_seed_other_world(kind: str) -> None:
    a = generate(kind, seed=7, **SMALL[kind])
    b = generate(kind, seed=7, **SMALL[kind])
    assert a.to_dict() == b.to_dict()
    c = generate(kind, seed=8, **SMALL[kind])
    assert c.to_dict()["obstacles"] != a.to_dict()["obstacles"]
    # a Generator is taken as it is: default_rng(7) draws what seed 7 draws
    d = generate(kind, seed=np.random.default_rng(7), **SMALL[kind])
    assert d.to_dict()["obstacles"] == a.to_dict()["obstacles"]
    assert a.name == f"{kind}-seed7" and kind in a.description and "seed=7" in a.description


@pytest.mark.parametrize("kind", sorted(SMALL))
@pytest.mark.parametrize("seed", [0, 1])
def test_valid_and_connected_by_the_exact_optimum(kind: str, seed: int) -> None:
    sc = generate(kind, seed=seed, **SMALL[kind])
    assert sc.obstacles
    assert CollisionChecker(sc).points_valid(np.array([sc.start, sc.goal])).all()
    # raises NoPathFound if the ends were not connected; a finite upper bound is a path around
    # circles drawn circumscribed (few segments a quarter keep the visibility graph small)
    best = shortest_path(sc)
    assert math.isfinite(best.length_upper)
    # far apart: the straight line is at least half the domain's side
    assert np.hypot(*np.subtract(sc.goal, sc.start)) > 0.5 * sc.extent[0]
    assert best.length >= np.hypot(*np.subtract(sc.goal, sc.start)) - 1e-12


@pytest.mark.parametrize("kind", sorted(SMALL))
def test_clearance_is_kept_by_the_ends_and_the_connection(kind: str) -> None:
    size = 1.0 if kind in ("balls_and_walls", "narrow_tunnels", "branching_corridors") else 10.0
    r = 0.01 * size
    sc = generate(kind, seed=3, clearance=r, **SMALL[kind])
    checker = CollisionChecker(sc, clearance=r)
    assert checker.points_valid(np.array([sc.start, sc.goal])).all()
    assert ends_connected(sc, clearance=r)
    assert f"clearance={r:g}" in sc.description
    # the exact optimum agrees: a path keeping r exists (proven by its circumscribed upper bound)
    assert math.isfinite(shortest_path(sc, clearance=r).length_upper)


def test_families_use_their_shapes() -> None:
    kinds = {k: {type(ob) for ob in generate(k, seed=0, **SMALL[k]).obstacles} for k in SMALL}
    assert kinds["balls_and_walls"] == {Circle, Rectangle}
    assert kinds["forest"] == {Circle, Rectangle, Polygon}
    assert kinds["branching_corridors"] == {Polygon}
    assert kinds["maze"] == {Rectangle}
    assert Circle in kinds["office"] and Rectangle in kinds["office"]
    star = [ob for ob in generate("forest", seed=0, n=200).obstacles if isinstance(ob, Polygon)]
    assert any(not ob.to_shapely().equals(ob.to_shapely().convex_hull) for ob in star)  # concave ones
    assert any(len(ob.vertices) == 4 for ob in star)  # rotated rectangles


def test_balls_and_walls_has_touching_walls() -> None:
    sc = generate("balls_and_walls", seed=0, n=60, touching=1.0)
    balls = [ob.to_shapely() for ob in sc.obstacles if isinstance(ob, Circle)]
    walls = [ob.to_shapely() for ob in sc.obstacles if isinstance(ob, Rectangle)]
    assert sum(any(w.intersects(b) for b in balls) for w in walls) >= len(walls) // 2


def test_narrow_tunnels_can_be_sealed_only_when_asked() -> None:
    sealed = []
    for seed in range(12):
        open_world = narrow_tunnels(seed=seed, n=3, closed=1.0)
        shortest_path(open_world)  # connected=True never seals
        world = narrow_tunnels(seed=seed, n=3, closed=1.0, connected=False)
        assert "connectivity not required" in world.description
        try:
            shortest_path(world)
        except NoPathFound:  # the exact optimum proves it sealed
            sealed.append(seed)
            assert not ends_connected(world)
    assert sealed, "closed=1.0 with connected=False should seal some of 12 worlds"


def test_tunnels_differ_in_width() -> None:
    sc = narrow_tunnels(seed=5, n=4, max_tunnels=3)
    walls = np.array([ob.bounds for ob in sc.obstacles])
    gaps = []
    for x in np.unique(walls[:, 0]):
        w = walls[walls[:, 0] == x]
        w = w[np.argsort(w[:, 1])]
        gaps += list(w[1:, 1] - w[:-1, 3])
    gaps_arr = np.array(gaps)
    assert gaps_arr.min() > 0 and gaps_arr.max() > 2 * gaps_arr.min()


def test_maze_is_perfect() -> None:
    # a spanning tree of n^2 cells has n^2 - 1 passages: count the open cell sides
    n = 6
    sc = generate("maze", seed=4, n=n)
    checker = CollisionChecker(sc)
    cell = sc.extent[0] / n
    centres = (np.arange(n) + 0.5) * cell
    a, b = [], []
    for i in range(n):
        for j in range(n):
            if i + 1 < n:
                a.append((centres[i], centres[j]))
                b.append((centres[i + 1], centres[j]))
            if j + 1 < n:
                a.append((centres[i], centres[j]))
                b.append((centres[i], centres[j + 1]))
    assert checker.segments_valid(np.array(a), np.array(b)).sum() == n * n - 1


def test_unknown_kind_and_bad_parameters_are_one_sentence() -> None:
    with pytest.raises(ScenarioError, match="unknown generator 'cave'; choose one of balls_and_walls"):
        generate("cave", seed=0)
    with pytest.raises(ScenarioError, match="maze has no parameter 'coverage'"):
        generate("maze", seed=0, coverage=0.3)
    with pytest.raises(ScenarioError, match="n must be a whole number >= 1"):
        generate("forest", seed=0, n=0)
    with pytest.raises(ScenarioError, match="seed must be"):
        generate("forest", seed=-1)
    with pytest.raises(ScenarioError, match="does not fit the maze"):
        generate("maze", seed=0, n=40, clearance=0.9)
    assert generate("narrow-tunnels", seed=0).name == "narrow_tunnels-seed0"


def test_too_dense_to_connect_raises_after_bounded_redraws() -> None:
    with pytest.raises(ScenarioError, match="no valid world in 10 draws"):
        generate("balls_and_walls", seed=0, n=20, coverage=0.6, wall_fraction=0.0, clearance=0.05)


def test_ten_thousand_obstacle_forest() -> None:
    sc = generate("forest", seed=0, n=10_000)
    assert len(sc.obstacles) > 9_000
    assert "start and goal connected" in sc.description
    assert CollisionChecker(sc).points_valid(np.array([sc.start, sc.goal])).all()


@pytest.mark.parametrize("suffix", [".json", ".yaml"])
def test_cli_writes_a_scenario_that_loads_back_equal(tmp_path: Path, suffix: str) -> None:
    out = tmp_path / f"w{suffix}"
    result = CliRunner().invoke(app, ["generate", "office", "--seed", "2", "-o", str(out), "--n", "4",
                                      "--clearance", "0.1"])
    assert result.exit_code == 0, result.output
    assert load_scenario(out).to_dict() == generate("office", seed=2, n=4, clearance=0.1).to_dict()
    if suffix == ".json":
        assert json.loads(out.read_text())["name"] == "office-seed2"


def test_cli_unknown_kind_is_one_line() -> None:
    result = CliRunner().invoke(app, ["generate", "cave", "--seed", "0", "-o", "x.json"])
    assert result.exit_code == 1
    assert result.output.strip().count("\n") == 0 and "unknown generator 'cave'" in result.output


def test_grid_test_proves_only_real_connections() -> None:
    # a sealed world: the grid never claims a path the exact optimum denies
    for seed in range(12):
        world = narrow_tunnels(seed=seed, n=3, closed=1.0, connected=False)
        grid = grid_connected(world.domain, world.start, world.goal, bounds_of(world.obstacles), 0.0)
        try:
            shortest_path(world)
        except NoPathFound:
            assert not grid
    # a wide-open world: it proves the path, also with a clearance, but not with one too large
    sc = generate("forest", seed=0, n=1000, coverage=0.1)
    bounds = bounds_of(sc.obstacles)
    assert grid_connected(sc.domain, sc.start, sc.goal, bounds, 0.0)
    assert grid_connected(sc.domain, sc.start, sc.goal, bounds, 0.02)
    assert not grid_connected(sc.domain, sc.start, sc.goal, bounds, 0.5)


def _naive_connected(sc: Any, c: float) -> bool:
    """Start and goal in one part of the domain minus the union of *every* grown obstacle."""
    import shapely

    from splinepath.world.generate.connectivity import grown_outer

    x0, y0, x1, y1 = sc.domain
    region = shapely.difference(shapely.box(x0 + c, y0 + c, x1 - c, y1 - c),
                                shapely.union_all(grown_outer(sc.obstacles, c)))
    parts = shapely.get_parts(region)
    return bool(np.any(shapely.contains_xy(parts, *sc.start) & shapely.contains_xy(parts, *sc.goal)))


@pytest.mark.parametrize("kind", ["balls_and_walls", "forest", "office"])
def test_exact_test_unions_only_what_can_separate(kind: str) -> None:
    # dense worlds, many sealed: the pruned union must agree with the full one
    size = 1.0 if kind == "balls_and_walls" else 10.0
    answers = []
    for seed in range(8):
        params: dict[str, Any] = {"furniture": 6} if kind == "office" else {
            "n": 60 if kind == "balls_and_walls" else 200, "coverage": 0.45 if kind == "balls_and_walls" else 0.5}
        sc = generate(kind, seed=seed, connected=False, clearance=0.01 * size, **params)
        mine = ends_connected(sc, clearance=0.01 * size)
        assert mine == _naive_connected(sc, 0.01 * size)
        answers.append(mine)
    if kind != "office":
        assert not all(answers)


@pytest.mark.parametrize("size", [1e-3, 1e3])
def test_worlds_scale_with_size(size: float) -> None:
    for kind in SMALL:
        sc = generate(kind, seed=1, size=size, **SMALL[kind])
        assert sc.domain == (0.0, 0.0, size, size)
        assert ends_connected(sc)
    with pytest.raises(ScenarioError, match="size must be between"):
        generate("maze", seed=0, size=1e308)


def test_grid_test_never_contradicts_the_exact_region() -> None:
    proven = 0
    for seed in range(6):
        sc = generate("balls_and_walls", seed=seed, n=400, coverage=0.35, connected=False)
        for c in (0.0, 0.004):
            if grid_connected(sc.domain, sc.start, sc.goal, bounds_of(sc.obstacles), c):
                proven += 1
                assert _naive_connected(sc, c)
    assert proven  # the test saw the grid prove something
