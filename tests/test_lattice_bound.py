"""lattice_bound.py: blocked cells hold no valid point, the bound never exceeds the exact distance,
the segment pre-filter never drops a valid segment, and the search finds the same length with it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import splinepath as sp
from splinepath.planners.exact import candidate_kernels, circle_grids, search_sides, visibility
from splinepath.planners.exact import lattice_bound as lb
from splinepath.world.collision import CollisionChecker
from splinepath.errors import SplinepathError
from splinepath.world.generate import generate
from splinepath.planners.exact.visibility import tangent_search

NO_STOPS = np.zeros(0, dtype=np.int64)

from .test_visibility import UNIT, obstacles

WORLDS = [("maze", 0), ("office", 1), ("forest", 2), ("balls_and_walls", 3), ("branching_corridors", 4)]


def _checker(kind: str, seed: int, clearance_frac: float, shape: str = "disc") -> CollisionChecker:
    sc = generate(kind, seed=seed)
    return CollisionChecker(sc, clearance=clearance_frac * sc.diagonal, clearance_shape=shape)


def _cell_points(lat: lb.Lattice, rng: np.random.Generator, per_cell: int) -> tuple[np.ndarray, np.ndarray]:
    """Points in every blocked cell: its four corners, its centre and random ones; and their cells."""
    ij = np.argwhere(lat.blocked)
    offs = np.vstack([[[0, 0], [1, 0], [0, 1], [1, 1], [0.5, 0.5]], rng.uniform(0, 1, (per_cell, 2))])
    pts = (ij[:, None, :] + offs[None]) * lat.side + np.asarray(lat.origin)
    return pts.reshape(-1, 2), np.repeat(np.arange(ij.shape[0]), offs.shape[0])


@pytest.mark.parametrize("kind,seed", WORLDS)
@pytest.mark.parametrize("clearance_frac,shape", [(0.0, "disc"), (0.004, "disc"), (0.004, "square")])
def test_blocked_cells_hold_no_valid_point(kind: str, seed: int, clearance_frac: float, shape: str) -> None:
    checker = _checker(kind, seed, clearance_frac, shape)
    lat = lb.lattice(checker, 1 << 16)
    assert lat.blocked.any(), "the test needs blocked cells"
    pts, _ = _cell_points(lat, np.random.default_rng(seed), 6)
    assert not checker.points_valid(pts).any()


@pytest.mark.parametrize("kind,seed", WORLDS)
def test_the_bound_never_exceeds_the_exact_distance(kind: str, seed: int) -> None:
    checker = _checker(kind, seed, 0.003)
    sc = checker.scenario
    goal = np.asarray(sc.goal, dtype=float)
    bound = lb.distance_bound(lb.lattice(checker, 1 << 16), goal)
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = sc.domain
    pts = np.column_stack([rng.uniform(x0, x1, 400), rng.uniform(y0, y1, 400)])
    pts = pts[checker.points_valid(pts)][:25]
    values = bound.at(pts)
    informative = 0
    for p, b in zip(pts, values):
        exact = tangent_search(checker, p, goal)
        if exact.found:
            assert b <= exact.length * (1 + 1e-12), (p, b, exact.length)
            informative += b > math.hypot(*(p - goal))
        else:
            assert True  # cut off: any bound is admissible
    assert informative > 0, "the bound never beat the straight line: the test shows nothing"


@given(obstacles(), st.floats(0.0, 0.03), st.integers(0, 10**6))
@settings(max_examples=40, deadline=None, derandomize=True)
def test_the_bound_is_admissible_on_random_worlds(obs: list, clearance: float, seed: int) -> None:
    rng = np.random.default_rng(seed)
    try:
        sc = sp.Scenario((0.0, 0.0, 1.0, 1.0), (0.02, 0.02), (0.98, 0.98), obs)
        checker = CollisionChecker(sc, clearance=clearance)
    except SplinepathError:
        assume(False)
        return
    pts = rng.uniform(0.0, 1.0, (60, 2))
    pts = pts[checker.points_valid(pts)]
    assume(pts.shape[0] >= 2)
    goal, starts = pts[0], pts[1:6]
    bound = lb.distance_bound(lb.lattice(checker, 1024), goal)
    for p, b in zip(starts, bound.at(starts)):
        exact = tangent_search(checker, p, goal)
        if exact.found:
            assert b <= exact.length * (1 + 1e-12) + 1e-12


@pytest.mark.parametrize("kind,seed", WORLDS)
def test_the_segment_filter_never_drops_a_valid_segment(kind: str, seed: int) -> None:
    checker = _checker(kind, seed, 0.003)
    lat = lb.lattice(checker, 1 << 16)
    rng = np.random.default_rng(seed)
    x0, y0, x1, y1 = checker.domain
    a = np.column_stack([rng.uniform(x0, x1, 3000), rng.uniform(y0, y1, 3000)])
    b = a + rng.normal(0.0, 0.1 * checker.diagonal, a.shape)
    flagged = np.array([
        lb.crosses_blocked(p[0], p[1], q[0], q[1], lat.origin[0], lat.origin[1], lat.side, lat.blocked)
        for p, q in zip(a, b)
    ])
    assert flagged.sum() > 100
    assert not checker.segments_valid(a[flagged], b[flagged]).any()


@pytest.mark.parametrize("kind,seed", WORLDS)
def test_the_search_with_the_lattice_finds_the_same_length(kind: str, seed: int) -> None:
    checker = _checker(kind, seed, 0.002)
    sc = checker.scenario
    plain = tangent_search(checker, sc.start, sc.goal, use_lattice=False)
    with_bound = tangent_search(checker, sc.start, sc.goal, use_lattice=True)
    assert with_bound.status == plain.status
    if plain.found:
        assert with_bound.length == pytest.approx(plain.length, rel=1e-9)


def test_the_direction_cones_skip_only_candidates_the_exact_tests_reject() -> None:
    """shell with and without its cones: the same candidates, from states on corners and discs."""
    checker = _checker("forest", 5, 0.003)
    circ = checker.tangent_circles()
    eps = visibility.RELATIVE_TOLERANCE * checker.diagonal
    centers, radii, a0s, sweeps = circ.center, circ.radius + eps, circ.a0, circ.sweep
    cells = circle_grids.circle_cells(centers, radii)
    cones = circle_grids.arrival_cones(a0s, sweeps)
    target = np.asarray(checker.scenario.goal, dtype=float)
    to_target = np.maximum(np.hypot(*(centers - target).T) - radii, 0.0)
    rng = np.random.default_rng(0)
    compared = 0
    for c in rng.choice(centers.shape[0], 60, replace=False):
        for wind in (1.0, -1.0):
            theta = a0s[c] + rng.uniform(0.0, 1.0) * sweeps[c]
            args = (centers[c], float(radii[c]), wind, 0.0, int(c), float(theta), float(a0s[c]), float(sweeps[c]),
                    centers, radii, a0s, sweeps, to_target, True, target, -math.inf, math.inf, math.inf, 1e-9, *cells,
                    np.zeros((0, 0)), 0.0, 0.0, 1.0, np.zeros((0, 0), dtype=bool), 0.0, 0.0, 1.0,
                    np.zeros(cells[1].shape[0]), np.zeros(cells[5].shape[0]), cones)
            none_settled = (np.full(2 * centers.shape[0], np.inf), np.zeros(2 * centers.shape[0]),
                            np.full(centers.shape[0], -1, dtype=np.int8), eps, np.zeros((0, 0)), 0.0, 0.0, 1.0)
            plain = candidate_kernels.shell(*args, False, *none_settled)
            pruned = candidate_kernels.shell(*args, True, *none_settled)
            assert np.array_equal(plain[2], pruned[2]) and np.allclose(plain[0], pruned[0])
            compared += plain[2].size
    assert compared > 1000
    assert (cones[:, 2] > 0.0).sum() > centers.shape[0] // 2, "most circles are corners, with an arrival cone"


def _lattice_distances(blocked: np.ndarray, i: int, j: int) -> np.ndarray:
    """The lattice's Dijkstra on unit cells from the corners of cell (i, j), each at 0."""
    masks = lb._move_masks(blocked, lb._MOVE_TABLE, lb._MOVE_CELLS)
    ny = blocked.shape[1]
    seeds = np.array([(i + a) * (ny + 1) + j + b for a in (0, 1) for b in (0, 1)], dtype=np.int64)
    return lb._dijkstra(blocked.shape[0], ny, seeds, np.zeros(4), 1.0, lb._MOVE_TABLE, lb._MOVE_LENGTH, masks,
                        NO_STOPS, 0.0, 0.0, 0.0, 0.0, 0.0, False)[0]


def _kept_cells_geodesics(blocked: np.ndarray, sources: np.ndarray, extra: np.ndarray) -> np.ndarray:
    """The exact shortest paths through the kept closed unit cells (and the lattice's inside) between
    every lattice point and the points ``extra``, from each of ``sources`` (indices into the lattice
    points, then ``extra``): a visibility graph, a segment allowed when it meets no blocked cell's
    interior nor the outside."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra
    import shapely
    from shapely.geometry import LineString, box
    from shapely.ops import unary_union

    n, m = blocked.shape
    pts = np.vstack([np.array([(a, b) for a in range(n + 1) for b in range(m + 1)], dtype=float), extra])
    # one union: the side between two blocked cells is inside it
    outside = box(-1, -1, n + 1, m + 1).difference(box(0, 0, n, m))
    walls = unary_union([outside] + [box(a, b, a + 1, b + 1) for a, b in np.argwhere(blocked)])
    shapely.prepare(walls)
    rows, cols, w = [], [], []
    for p in range(len(pts)):
        for q in range(p + 1, len(pts)):
            seg = LineString([pts[p], pts[q]])
            if not seg.relate_pattern(walls, "T********"):
                rows.append(p), cols.append(q), w.append(float(np.hypot(*(pts[q] - pts[p]))))
    graph = csr_matrix((w, (rows, cols)), shape=(len(pts), len(pts)))
    return dijkstra(graph, directed=False, indices=sources)


def test_the_lattice_ratio_is_alpha_in_the_open() -> None:
    """With no cell blocked, the lattice distance from a corner is at most ALPHA times the straight
    line everywhere, and reaches it (the constant is neither too small nor loose)."""
    n = 60
    dist = _lattice_distances(np.zeros((n, n), dtype=bool), 0, 0)
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    # from the nearest of the four seeded corners of cell (0, 0)
    straight = np.min([np.hypot(i - a, j - b) for a in (0, 1) for b in (0, 1)], axis=0)
    far = straight > 20
    ratio = dist[far] / straight[far]
    assert ratio.max() <= lb.ALPHA * (1 + 1e-12)
    assert ratio.max() > lb.ALPHA - 2e-3


@given(st.integers(0, 10**6), st.floats(0.0, 0.5))
@settings(max_examples=25, deadline=None, derandomize=True)
def test_the_buckets_give_the_graphs_shortest_distances(seed: int, share: float) -> None:
    """_dijkstra (Dial's buckets) against scipy's Dijkstra on the same graph: the masks' moves, and
    a source joined to each seed by its starting distance (a goal anywhere in a cell)."""
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import dijkstra

    rng = np.random.default_rng(seed)
    nx, ny = (int(v) for v in rng.integers(3, 14, 2))
    blocked = rng.uniform(size=(nx, ny)) < share
    kept = np.argwhere(~blocked)
    assume(kept.shape[0] > 0)
    side = float(rng.uniform(0.01, 3.0))
    lat = lb.Lattice((float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5))), side, blocked)
    cell = kept[rng.integers(0, kept.shape[0])]
    goal = np.asarray(lat.origin) + (cell + rng.uniform(0.0, 1.0, 2)) * side
    seeds, keys = lb.goal_seeds(lat, goal)
    masks = lb._move_masks(blocked, lb._MOVE_TABLE, lb._MOVE_CELLS)
    got = lb._dijkstra(nx, ny, seeds, keys, side, lb._MOVE_TABLE, lb._MOVE_LENGTH, masks, NO_STOPS, 0.0,
                       0.0, 0.0, 0.0, 0.0, False)[0].reshape(-1)
    total = (nx + 1) * (ny + 1)
    rows, cols, w = list(np.full(seeds.size, total)), list(seeds), list(keys + 1e-300)  # node `total`: the source
    for v in range(total):
        for m, (di, dj) in enumerate(lb._MOVE_TABLE):
            if (int(masks[v]) >> m) & 1:
                rows.append(v), cols.append(v + di * (ny + 1) + dj), w.append(side * lb._MOVE_LENGTH[m])
    want = dijkstra(csr_matrix((w, (rows, cols)), shape=(total + 1, total + 1)), indices=total)[:total]
    assert np.array_equal(np.isinf(got), np.isinf(want))
    fin = np.isfinite(want)
    assert np.allclose(got[fin], want[fin], rtol=1e-12, atol=1e-12 * side)


@given(st.integers(0, 10**6), st.floats(0.1, 0.45))
@settings(max_examples=12, deadline=None, derandomize=True)
def test_the_lattice_distance_is_within_alpha_of_the_kept_cells_geodesic(seed: int, share: float) -> None:
    """The module's claim on its own: between lattice points, the lattice distance is at most ALPHA
    times the shortest path through the kept closed cells (exact: a visibility graph of every lattice
    point, a segment allowed when it meets no blocked cell's interior)."""
    pytest.importorskip("shapely")
    rng = np.random.default_rng(seed)
    n = 9
    blocked = rng.uniform(size=(n, n)) < share
    gi, gj = (int(v) for v in rng.integers(0, n, 2))
    blocked[gi, gj] = False
    dist = _lattice_distances(blocked, gi, gj)
    seeds = [(gi + a) * (n + 1) + gj + b for a in (0, 1) for b in (0, 1)]
    exact = _kept_cells_geodesics(blocked, np.array(seeds), np.zeros((0, 2))).min(axis=0)
    lattice_d = dist.reshape(-1)
    reach = np.isfinite(exact)
    assert np.all(lattice_d[reach] <= lb.ALPHA * exact[reach] + 1e-9), "a lattice distance beyond ALPHA x the geodesic"
    assert np.all(np.isinf(lattice_d[~reach])), "the lattice reached a point the kept cells do not"


def test_the_bound_at_any_point_is_within_its_slack_of_the_kept_cells_geodesic() -> None:
    """The module's claim with its ends: from points anywhere in kept cells (on and near their sides
    too) to a goal anywhere in one, ``(D - SLACK h) / ALPHA`` never exceeds the exact shortest path
    through the kept closed cells, on random lattices; and some slack is needed (none fails)."""
    pytest.importorskip("shapely")
    needed = -math.inf  # the largest D - ALPHA x geodesic seen, in cells
    for seed in range(10):
        rng = np.random.default_rng(seed)
        n = 10
        blocked = rng.uniform(size=(n, n)) < rng.uniform(0.0, 0.3)
        kept = np.argwhere(~blocked)
        cells = kept[rng.integers(0, kept.shape[0], 60)]
        pts = cells + rng.uniform(0.0, 1.0, cells.shape)
        pts[:20] = cells[:20] + rng.choice([0.0, 1e-9, 0.01, 0.5, 0.99, 1.0 - 1e-9], (20, 2))
        goal = pts[-1]
        bound = lb.distance_bound(lb.Lattice((0.0, 0.0), 1.0, blocked), goal)
        exact = _kept_cells_geodesics(blocked, np.array([(n + 1) ** 2 + pts.shape[0] - 1]), pts)[0, (n + 1) ** 2:]
        reach = np.isfinite(exact)
        assert np.all(bound.at(pts)[reach] <= exact[reach] * (1 + 1e-12) + 1e-12), "the bound exceeds a geodesic"
        ij = np.floor(pts).astype(int)
        d = np.min([bound.dist[ij[:, 0] + a, ij[:, 1] + b] for a in (0, 1) for b in (0, 1)], axis=0)
        needed = max(needed, float(np.max(d[reach] - lb.ALPHA * exact[reach])))
    assert 0.4 < needed <= lb.SLACK, needed


@pytest.mark.parametrize("kind,seed", [("maze", 0), ("office", 1), ("forest", 2)])
def test_a_fan_proven_blocked_is_blocked_on_every_ray(kind: str, seed: int) -> None:
    """ray_blocked_at: where it proves a fan of departures blocked at t, the point at t on every ray of
    the fan (tangent to the circle in its winding, any direction in the bin) is invalid; and so where
    ray_proven_at proves the next fans blocked at that t (as shell tries first)."""
    from splinepath.planners.exact.lattice_bound import fan_of_bin, ray_blocked_at, ray_field, ray_proven_at

    checker = _checker(kind, seed, 0.004)
    circles = checker.tangent_circles()
    lat = lb.lattice(checker, 1 << 16)
    rho = ray_field(checker, 1 << 16)
    rng = np.random.default_rng(seed)
    bins, proven, by_neighbour = 256, 0, 0
    for c in rng.choice(circles.center.shape[0], 40, replace=False):
        c1, r1 = circles.center[c], float(circles.radius[c])
        for wind in (1.0, -1.0):
            for k in rng.choice(bins, 24, replace=False):
                mid, half = fan_of_bin(int(k), bins)
                ux, uy = math.cos(mid), math.sin(mid)
                t, _ = ray_blocked_at(c1[0] + r1 * wind * uy, c1[1] - r1 * wind * ux, ux, uy, half * r1, half, 0.0,
                                      math.inf, rho, lat.origin[0], lat.origin[1], lat.side)
                if not math.isfinite(t):
                    continue
                proven += 1
                for kk in (int(k), int(k) + 1, int(k) - 2):
                    mid, half = fan_of_bin(kk % bins, bins)
                    ux, uy = math.cos(mid), math.sin(mid)
                    if kk != k:
                        if not ray_proven_at(c1[0] + r1 * wind * uy, c1[1] - r1 * wind * ux, ux, uy, half * r1, half,
                                             t, rho, lat.origin[0], lat.origin[1], lat.side):
                            continue
                        by_neighbour += 1
                    phi = mid + half * rng.uniform(-1.0, 1.0, 16)
                    pts = np.column_stack([c1[0] + r1 * wind * np.sin(phi) + t * np.cos(phi),
                                           c1[1] - r1 * wind * np.cos(phi) + t * np.sin(phi)])
                    assert not checker.points_valid(pts).any(), (c, wind, kk, t)
    assert proven > 50 and by_neighbour > 20, ("few fans proven blocked: the test shows little", proven, by_neighbour)


def _shelves_and_speckles(seed: int) -> sp.Scenario:
    """A warehouse in small: rows of thick shelves with gaps, and speckle squares between them
    (over 512 circles once grown, so that the search works in shells)."""
    rng = np.random.default_rng(seed)
    obs: list[sp.Rectangle] = []
    for row in range(6):
        y = 1.0 + 1.4 * row
        for x0 in (0.6, 3.8, 7.0):
            obs.append(sp.Rectangle(x0, y, x0 + 2.6, y + 0.35))
    while len(obs) < 18 + 220:
        x, y = rng.uniform(0.2, 9.7, 2)
        obs.append(sp.Rectangle(x, y, x + 0.04, y + 0.04))
    return sp.Scenario((0.0, 0.0, 10.0, 10.0), (0.3, 0.3), (9.6, 9.6), obs)


@settings(max_examples=80, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([(1, 1), (1, 23), (17, 1), (31, 40)]), st.floats(0.0, 1.0))
def test_the_chamfer_distances_are_scipys(seed: int, shape: tuple[int, int], density: float) -> None:
    """lb.chamfer gives scipy.ndimage.distance_transform_cdt's chessboard and taxicab distances
    (all cells set, none set, and everything between)."""
    ndimage = pytest.importorskip("scipy.ndimage")
    cells = np.random.default_rng(seed).uniform(size=shape) < density
    board, taxi = lb.chamfer(cells)
    np.testing.assert_array_equal(board, ndimage.distance_transform_cdt(cells, metric="chessboard"))
    np.testing.assert_array_equal(taxi, ndimage.distance_transform_cdt(cells, metric="taxicab"))


def test_the_fan_cull_drops_only_invalid_candidates(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every candidate a settled state's shell drops by its fans (alone, and with its blocked-cell
    filter; every state of either side, as the search ends) is invalid by the exact check, and the
    search's length is the same without them."""
    sc = _shelves_and_speckles(3)
    checker = CollisionChecker(sc, clearance=0.06)
    assume_valid = checker.points_valid(np.array([sc.start, sc.goal]))
    assert assume_valid.all()
    strict = checker.with_clearance(checker.clearance + 0.5 * visibility.RELATIVE_TOLERANCE * checker.diagonal)
    monkeypatch.setattr(visibility, "RAY_MIN_CIRCLES", 0)
    sides: list[search_sides.Side] = []
    init = search_sides.Side.__init__

    def keep_side(self: search_sides.Side, *args: object, **kw: object) -> None:
        init(self, *args, **kw)  # type: ignore[arg-type]
        sides.append(self)

    monkeypatch.setattr(search_sides.Side, "__init__", keep_side)
    with_fans = tangent_search(checker, sc.start, sc.goal, use_lattice=True, kept=False)  # (the shells' search)
    monkeypatch.setattr(search_sides.Side, "__init__", init)
    monkeypatch.setattr(visibility, "RAY_MIN_CIRCLES", 10**9)
    without = tangent_search(checker, sc.start, sc.goal, use_lattice=True, kept=False)
    assert with_fans.found and with_fans.length == pytest.approx(without.length, rel=1e-12)
    assert sides[0].graph.rays[0].size > 0
    no_filter = (np.zeros((0, 0), dtype=bool), 0.0, 0.0, 1.0)
    no_rays = (np.zeros((0, 0)), 0.0, 0.0, 1.0)
    by_fans = kept = 0
    for side in sides:  # the start's side and the goal's
        for k in range(side.n_states):
            out = side.shell(k)
            fans_only = side.shell(k, filtered=no_filter)
            every = side.shell(k, filtered=no_filter, rays=no_rays)
            for got in (out, fans_only):
                lost = ~np.isin(every[2], got[2])
                if lost.any():
                    assert not strict.segments_valid(every[0][lost, 3:5], every[0][lost, 5:7]).any()
            by_fans += every[2].size - fans_only[2].size
            kept += out[2].size
    assert by_fans > 0 and kept > 0, (by_fans, kept)


def test_a_goals_bound_is_kept_for_the_next_plans_to_it() -> None:
    """goal_bound: a second query to the same goal reuses the Dijkstra (a robot replanning as it
    moves); another goal, even in the same cell, gets its own (the sources' distances are to the
    goal itself); past KEPT_GOALS other goals it is computed again, to the same values."""
    checker = _checker("maze", 0, 0.003)
    goal = np.asarray(checker.scenario.goal, dtype=float)
    first = lb.goal_bound(checker, 1 << 12, goal)
    assert lb.goal_bound(checker, 1 << 12, goal.copy()) is first
    near = lb.goal_bound(checker, 1 << 12, goal + 1e-6)
    assert near is not first and not np.array_equal(near.dist, first.dist)
    x0, y0, x1, y1 = checker.domain
    for k in range(lb.KEPT_GOALS):
        lb.goal_bound(checker, 1 << 12, np.array([x0 + (k + 0.5) * (x1 - x0) / 8, y0 + 0.37 * (y1 - y0)]))
    again = lb.goal_bound(checker, 1 << 12, goal)
    assert again is not first and np.array_equal(again.dist, first.dist)



def test_a_bound_for_a_start_stops_early_and_stays_below_the_full_one() -> None:
    rng = np.random.default_rng(2)
    boxes = [sp.Rectangle(float(x), float(y), float(x) + 0.04, float(y) + 0.3) for x, y in rng.uniform(0.05, 0.9, (40, 2))]
    sc = sp.Scenario(UNIT, (0.02, 0.02), (0.98, 0.98), boxes)
    checker = CollisionChecker(sc, clearance=0.005)
    lat = lb.lattice(checker, 1 << 14)
    goal, start = np.array([0.5, 0.55]), np.array([0.45, 0.5])
    full = lb.distance_bound(lat, goal)
    near = lb.distance_bound(lat, goal, start=start)
    assert math.isinf(full.reach) and math.isfinite(near.reach)
    # where the near one went (keys D + |v - start| below its reach), the same distances; beyond,
    # reach - |v - start|, never above the full one
    assert (near.dist <= full.dist + 1e-12).all()
    nx, ny = lat.shape
    i, j = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    to_start = np.hypot(lat.origin[0] + i * lat.side - start[0], lat.origin[1] + j * lat.side - start[1])
    settled = near.dist + to_start < near.reach - 1e-9
    np.testing.assert_array_equal(near.dist[settled], full.dist[settled])
    assert settled.mean() < 0.2  # it stopped early: an ellipse about the two ends
    d_start = float(full.at(start[None])[0]) * lb.ALPHA
    assert near.reach >= lb.BOUND_REACH * d_start - 2 * lat.side
    # the search is the same with it
    path = tangent_search(checker, tuple(start), tuple(goal), use_lattice=True)
    plain = tangent_search(checker, tuple(start), tuple(goal), use_lattice=False)
    assert path.length == pytest.approx(plain.length, rel=1e-12)


def _masks_one_by_one(blocked: np.ndarray) -> np.ndarray:
    """The moves' masks point by point, move by move (the definition, as the compiled loop was)."""
    nx, ny = blocked.shape
    out = np.zeros((nx + 1) * (ny + 1), dtype=np.int64)

    def free(i: int, j: int) -> bool:
        return 0 <= i < nx and 0 <= j < ny and not blocked[i, j]

    for i in range(nx + 1):
        for j in range(ny + 1):
            bits = 0
            for m, (di, dj) in enumerate(lb._MOVE_TABLE):
                a, b = i + di, j + dj
                if not (0 <= a <= nx and 0 <= b <= ny):
                    continue
                if dj == 0:
                    ok = free(min(i, a), j) or free(min(i, a), j - 1)
                elif di == 0:
                    ok = free(i, min(j, b)) or free(i - 1, min(j, b))
                else:
                    ok = all(free(i + ci, j + cj) for ci, cj in lb._MOVE_CELLS[m] if ci != lb._NO_CELL)
                bits |= int(ok) << m
            out[i * (ny + 1) + j] = bits
    return out


@pytest.mark.parametrize("shape", [(7, 5), (13, 17), (1, 9)])
def test_the_moves_masks_are_their_definition(shape: tuple[int, int]) -> None:
    blocked = np.random.default_rng(sum(shape)).random(shape) < 0.3
    np.testing.assert_array_equal(lb._move_masks(blocked, lb._MOVE_TABLE, lb._MOVE_CELLS), _masks_one_by_one(blocked))


@given(st.integers(0, 10**6), st.floats(0.0, 0.4))
@settings(max_examples=25, deadline=None, derandomize=True)
def test_an_aimed_bound_is_exact_on_its_ellipse_and_below_the_full_one_beyond(seed: int, share: float) -> None:
    """The A* toward a start: every lattice point whose key D(v) + |v - start| is below the reach
    has its exact distance (the full Dijkstra's), every other point at most it (a lower bound)."""
    rng = np.random.default_rng(seed)
    nx, ny = (int(v) for v in rng.integers(4, 40, 2))
    blocked = rng.uniform(size=(nx, ny)) < share
    kept = np.argwhere(~blocked)
    assume(kept.shape[0] > 1)
    side = float(rng.uniform(0.01, 3.0))
    lat = lb.Lattice((float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5))), side, blocked)
    a, b = kept[rng.choice(kept.shape[0], 2, replace=False)]
    goal = np.asarray(lat.origin) + (a + rng.uniform(0.0, 1.0, 2)) * side
    start = np.asarray(lat.origin) + (b + rng.uniform(0.0, 1.0, 2)) * side
    full = lb.distance_bound(lat, goal)
    near = lb.distance_bound(lat, goal, start=start)
    i, j = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    to_start = np.hypot(lat.origin[0] + i * side - start[0], lat.origin[1] + j * side - start[1])
    fin = np.isfinite(full.dist)
    assert (near.dist[fin] <= full.dist[fin] * (1 + 1e-12) + 1e-12 * side).all()
    if math.isfinite(near.reach):
        settled = near.dist + to_start < near.reach - 1e-9 * side
        np.testing.assert_allclose(near.dist[settled], full.dist[settled], rtol=1e-12)
    else:  # it settled all it reached: the full one
        np.testing.assert_allclose(near.dist[fin], full.dist[fin], rtol=1e-12)


@given(st.integers(0, 10**6), st.floats(0.0, 0.4), st.floats(1.0, 1.3), st.floats(1.0, 3.0))
@settings(max_examples=25, deadline=None, derandomize=True)
def test_an_aimed_bound_gone_on_is_the_one_computed_that_far(seed: int, share: float, first: float,
                                                             grow: float) -> None:
    """A bound stopped at a small reach and extended in place: exact on its wider ellipse, below the
    full Dijkstra everywhere, its values only grown, the same array (a search reading it sees them)."""
    rng = np.random.default_rng(seed)
    nx, ny = (int(v) for v in rng.integers(4, 40, 2))
    blocked = rng.uniform(size=(nx, ny)) < share
    kept = np.argwhere(~blocked)
    assume(kept.shape[0] > 1)
    side = float(rng.uniform(0.01, 3.0))
    lat = lb.Lattice((float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5))), side, blocked)
    a, b = kept[rng.choice(kept.shape[0], 2, replace=False)]
    goal = np.asarray(lat.origin) + (a + rng.uniform(0.0, 1.0, 2)) * side
    start = np.asarray(lat.origin) + (b + rng.uniform(0.0, 1.0, 2)) * side
    full = lb.distance_bound(lat, goal)
    old = lb.BOUND_REACH
    try:
        lb.BOUND_REACH = first
        near = lb.distance_bound(lat, goal, start=start)
    finally:
        lb.BOUND_REACH = old
    before = near.dist.copy()
    wider = near.extend(near.reach * grow) if math.isfinite(near.reach) else near
    assert wider.dist is near.dist
    assert (wider.dist >= before - 1e-12 * side).all()
    i, j = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    to_start = np.hypot(lat.origin[0] + i * side - start[0], lat.origin[1] + j * side - start[1])
    fin = np.isfinite(full.dist)
    assert (wider.dist[fin] <= full.dist[fin] * (1 + 1e-12) + 1e-12 * side).all()
    if math.isfinite(wider.reach):
        assert wider.reach >= near.reach * grow * (1 - 1e-12)
        settled = wider.dist + to_start < wider.reach - 1e-9 * side
        np.testing.assert_allclose(wider.dist[settled], full.dist[settled], rtol=1e-12)
    else:
        np.testing.assert_allclose(wider.dist[fin], full.dist[fin], rtol=1e-12)


def test_a_search_whose_bound_stops_short_widens_it_and_stays_exact(monkeypatch: pytest.MonkeyPatch) -> None:
    """The goal's bound stopped at the start's key and gone on only as the search nears it: the
    same shortest path as without the lattice, and the bound went on."""
    rng = np.random.default_rng(5)
    boxes = [sp.Rectangle(float(x), float(y), float(x) + 0.3, float(y) + 0.02) for x, y in rng.uniform(0.05, 0.7, (60, 2))]
    sc = sp.Scenario(UNIT, (0.02, 0.02), (0.97, 0.97), boxes)
    checker = CollisionChecker(sc, clearance=0.004)
    monkeypatch.setattr(lb, "BOUND_REACH", 1.0)
    grown: list[float] = []
    widen = lb.widened_bound

    def spy(*args: object) -> lb.DistanceBound | None:
        out = widen(*args)  # type: ignore[arg-type]
        if out is not None:
            grown.append(out.reach)
        return out

    monkeypatch.setattr(visibility, "widened_bound", spy)
    path = tangent_search(checker, sc.start, sc.goal, use_lattice=True)
    plain = tangent_search(CollisionChecker(sc, clearance=0.004), sc.start, sc.goal, use_lattice=False)
    assert path.length == pytest.approx(plain.length, rel=1e-12)
    assert grown, "the bound went on"


def test_the_bound_joins_late_where_no_wall_lies_between_and_the_path_is_the_same(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """Where a coarse lattice sees no wall between the ends (its bound under the straight line),
    the search starts on the straight line alone and takes the goal's bound once it has run
    BOUND_AFTER expansions: the same shortest path as without the lattice."""
    rng = np.random.default_rng(0)
    centres = rng.uniform(0.05, 0.95, (200, 2))
    boxes = [sp.Rectangle(float(x) - 0.01, float(y) - 0.01, float(x) + 0.01, float(y) + 0.01) for x, y in centres]
    sc = sp.Scenario(UNIT, (0.01, 0.01), (0.99, 0.99), boxes)
    checker = CollisionChecker(sc, clearance=0.002)
    start, goal = np.array(sc.start), np.array(sc.goal)
    assert lb.detour_ratio(checker, visibility.PROBE_CELLS, goal, start) < 1.0
    monkeypatch.setattr(visibility, "BOUND_AFTER", 5)
    joined: list[int] = []
    use = search_sides.Side.use_bound

    def spy(self: search_sides.Side, bound: lb.DistanceBound | None) -> None:
        if bound is not None:
            joined.append(self.expansions)
        use(self, bound)

    monkeypatch.setattr(search_sides.Side, "use_bound", spy)
    path = tangent_search(checker, sc.start, sc.goal, use_lattice=True, kept=False)  # (the shells' search)
    plain = tangent_search(CollisionChecker(sc, clearance=0.002), sc.start, sc.goal, use_lattice=False)
    assert path.length == pytest.approx(plain.length, rel=1e-12)
    assert path.expansions > 5 and joined and min(joined) >= 5, joined


def test_a_wall_between_the_ends_lifts_the_coarse_bound_over_the_straight_line() -> None:
    sc = sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5), [sp.Rectangle(0.45, 0.02, 0.55, 0.98)])
    checker = CollisionChecker(sc, clearance=0.005)
    assert lb.detour_ratio(checker, visibility.PROBE_CELLS, np.array(sc.goal), np.array(sc.start)) > 1.0


@pytest.mark.parametrize(("kind", "seed"), WORLDS)
@pytest.mark.parametrize("clearance_frac", [0.0, 0.004, 0.02])
def test_blocked_and_free_cells_coarse_to_fine_are_the_cells_one_by_one(
        kind: str, seed: int, clearance_frac: float, monkeypatch: pytest.MonkeyPatch) -> None:
    """Blocks decided at once by their centre's clearance (blocked_cells, the free cells) give the
    same cells as every cell's own test, on lattices coarse and fine, square clearance too."""
    from splinepath.planners.exact import free_cells
    from splinepath.world import collision

    for shape in ("disc", "square"):
        checker = _checker(kind, seed, clearance_frac, shape)
        req = checker.clearance + 1e-9 * checker.diagonal
        for cells in (1 << 10, 1 << 14):
            origin, side, dims = lb.lattice_grid(checker.domain, cells)
            blocked = checker.blocked_cells(origin, side, dims)
            free = free_cells._free_flags(checker, req, origin, side, dims)
            with monkeypatch.context() as m:
                m.setattr(collision, "BLOCKED_LEVELS", (1,))
                m.setattr(free_cells, "FREE_LEVELS", (1,))
                np.testing.assert_array_equal(blocked, checker.blocked_cells(origin, side, dims))
                np.testing.assert_array_equal(free, free_cells._free_flags(checker, req, origin, side, dims))
            if clearance_frac > 0 and cells > 1024:
                assert blocked.any() and not free.all()
                assert free.any() or clearance_frac > 0.01  # (narrow corridors hold none at 0.02)


def test_a_coarser_lattice_takes_its_blocked_cells_from_a_finer_one_and_keeps_them_through_a_change() -> None:
    """A lattice 2^k times coarser than one already made takes its cells from it (each blocked when
    its fine cells all are): every cell proven directly is among them, none holds a valid point,
    and after a change they are the cells a fresh world derives."""
    import splinepath as sp
    from splinepath.planners.exact import lattice_bound as lb
    from splinepath.world.collision import prepare

    rng = np.random.default_rng(3)
    obstacles = [sp.Rectangle(float(x), float(y), float(x + w), float(y + h))
                 for x, y, w, h in zip(rng.uniform(0, 9, 60), rng.uniform(0, 9, 60), rng.uniform(0.1, 1.5, 60),
                                       rng.uniform(0.1, 1.5, 60))]
    world = prepare(sp.Scenario((0.0, 0.0, 10.0, 10.0), (0.05, 0.05), (9.95, 9.95), obstacles))
    checker = world.checker(0.15)
    fine = lb.lattice(checker, 1 << 16)
    for cells in (1 << 14, 1 << 12):
        coarse = lb.lattice(checker, cells)
        assert coarse.side == fine.side * (2 if cells == 1 << 14 else 4)
        direct = checker.blocked_cells(coarse.origin, coarse.side, coarse.shape)
        assert (direct <= coarse.blocked).all() and (coarse.blocked & ~direct).any()
        i, j = np.nonzero(coarse.blocked)
        pts = np.asarray(coarse.origin) + coarse.side * (np.column_stack([i, j]) + rng.random((i.size, 2)))
        assert not checker.points_valid(pts).any()
    world.update(add=[sp.Rectangle(4.0, 4.0, 4.6, 4.6)], remove=list(world.ids[:10]))
    fresh = prepare(world.scenario).checker(0.15)
    lb.lattice(fresh, 1 << 16)
    for cells in (1 << 16, 1 << 14, 1 << 12):
        np.testing.assert_array_equal(lb.lattice(checker, cells).blocked, lb.lattice(fresh, cells).blocked)
