"""visibility.py: the exact front-end against an independent shapely visibility graph, one-sided
grid proofs of (non-)connectivity, and one regression test per failure of issue 9."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import splinepath as sp
from splinepath.verify.check import check_result
from splinepath.world.collision import CollisionChecker
from splinepath.errors import NoPathExists, NoPathFound, SplinepathError
from splinepath.io import result_to_dict
from splinepath.planners.exact.optimum import shortest_path
from splinepath.planners.exact.visibility import RELATIVE_TOLERANCE, Arc, SearchStatus, tangent_search

UNIT = (0.0, 0.0, 1.0, 1.0)
DIAG = math.sqrt(2.0)
EPS = RELATIVE_TOLERANCE * DIAG

coord = st.floats(0.0, 1.0, allow_nan=False)


@st.composite
def obstacles(draw: st.DrawFn, *, kinds: tuple[str, ...] = ("rectangle", "circle", "polygon")) -> list[Any]:
    out: list[Any] = []
    for _ in range(draw(st.integers(1, 12))):
        kind = draw(st.sampled_from(kinds))
        x, y = draw(st.floats(0.0, 0.98)), draw(st.floats(0.0, 0.98))
        if kind == "rectangle":
            w, h = draw(st.floats(0.01, 0.4)), draw(st.floats(0.01, 0.4))
            out.append(sp.Rectangle(x, y, min(x + w, 1.0), min(y + h, 1.0)))
        elif kind == "circle":
            out.append(sp.Circle((x, y), draw(st.floats(0.01, 0.2))))
        else:
            n = draw(st.integers(3, 6))
            ang = sorted(draw(st.lists(st.floats(0.0, 2 * math.pi), min_size=n, max_size=n, unique=True)))
            rad = draw(st.lists(st.floats(0.02, 0.2), min_size=n, max_size=n))
            verts = [(x + r * math.cos(a), y + r * math.sin(a)) for a, r in zip(ang, rad)]
            try:
                out.append(sp.Polygon(verts))
            except SplinepathError:  # degenerate ring (hypothesis shrinks into them)
                continue
    return out


def _world(obs: list[Any], start: tuple[float, float], goal: tuple[float, float], clearance: float
           ) -> tuple[sp.Scenario, CollisionChecker] | None:
    """The scenario and its checker, or None when an end is not valid for the clearance."""
    try:
        sc = sp.Scenario(UNIT, start, goal, obs)
        checker = CollisionChecker(sc, clearance=clearance)
    except SplinepathError:
        return None
    if not checker.points_valid(np.array([start, goal])).all():
        return None
    return sc, checker


def _degenerate(sc: sp.Scenario, clearance: float, gap: float = 1e-6) -> bool:
    """Do two grown obstacles (or one and the border) touch or nearly touch without overlapping by
    more than ``gap``? There the two algorithms' resolutions differ by design: the shapely graph
    opens gaps under 2e-9 of the diagonal, the tangent search closes gaps under 1e-9 of it."""
    import shapely

    x0, y0, x1, y1 = sc.domain
    border = shapely.box(x0 - 1, y0 - 1, x1 + 1, y1 + 1).difference(
        shapely.box(x0 + clearance, y0 + clearance, x1 - clearance, y1 - clearance))
    grown = [o.grown_shapely(clearance, square=False) for o in sc.obstacles] + [border]
    for i in range(len(grown)):
        for j in range(i + 1, len(grown)):
            a, b = grown[i], grown[j]
            try:
                if a.distance(b) < gap and a.intersection(b).buffer(-gap).is_empty:
                    return True
            except shapely.errors.GEOSException:  # GEOS cannot node them (subnormal coordinates)
                return True
    ends = CollisionChecker(sc, clearance=clearance).clearance_of_points(np.array([sc.start, sc.goal]))
    return bool((ends < clearance + gap).any())


def _turning(path: Any) -> float:
    return sum(abs(p.sweep) for p in path.pieces if isinstance(p, Arc))


def _polyline(path: Any) -> np.ndarray:
    """The path's points with every arc sampled on its circle."""
    pts = [np.asarray(path.points[0])[None]]
    for piece in path.pieces:
        if isinstance(piece, Arc):
            pts.append(piece.points(max_step=math.pi / 64))
        else:
            pts.append(np.asarray(piece))
    return np.vstack(pts)


# -- the shapely oracle --------------------------------------------------------------------------

@settings(max_examples=25)
@given(obs=obstacles(), start=st.tuples(coord, coord), goal=st.tuples(coord, coord),
       clearance=st.sampled_from([0.0, 0.0, 0.01, 0.03]))
def test_length_and_reachability_agree_with_the_shapely_visibility_graph(
    obs: list[Any], start: tuple[float, float], goal: tuple[float, float], clearance: float
) -> None:
    made = _world(obs, start, goal, clearance)
    if made is None:
        return
    sc, checker = made
    assume(not _degenerate(sc, clearance))
    path = tangent_search(checker, start, goal)
    try:
        best = shortest_path(sc, clearance=clearance, shape="disc")
    except NoPathFound:
        assert path.status is SearchStatus.NO_PATH, "the oracle proves the goal unreachable"
        return
    assert path.found, f"the oracle found a path of length {best.length}"
    # The circles are grown by eps beyond the clearance: the length is the true one to eps x turning.
    slack = 1e-12 + EPS * (_turning(path) + 1.0)
    assert best.length - slack <= path.length <= best.length_upper + slack
    if clearance == 0.0 and not any(isinstance(o, sp.Circle) for o in obs):
        assert path.length == pytest.approx(best.length, rel=1e-8, abs=slack)
    # The polyline (arcs sampled on their circles) keeps the clearance: segments exactly.
    poly = _polyline(path)
    segs = [(np.asarray(p[0]), np.asarray(p[1])) for p in path.pieces if not isinstance(p, Arc)]
    a = np.array([s[0] for s in segs])
    b = np.array([s[1] for s in segs])
    assert (checker.clearance_of_segments(a, b) >= clearance - 1e-9 * DIAG).all()
    assert (checker.clearance_of_points(poly) >= clearance - 1e-9 * DIAG).all()
    assert path.length >= float(np.hypot(*np.diff(poly, axis=0).T).sum()) - 1e-9


@settings(max_examples=15)
@given(obs=obstacles(kinds=("rectangle", "polygon")), start=st.tuples(coord, coord),
       goal=st.tuples(coord, coord))
def test_polygonal_worlds_without_clearance_give_the_oracles_exact_length(
    obs: list[Any], start: tuple[float, float], goal: tuple[float, float]
) -> None:
    made = _world(obs, start, goal, 0.0)
    if made is None:
        return
    sc, checker = made
    assume(not _degenerate(sc, 0.0))
    path = tangent_search(checker, start, goal)
    try:
        best = shortest_path(sc)
    except NoPathFound:
        assert not path.found
        return
    assert path.found
    assert abs(path.length - best.length) <= 1e-12 + EPS * (_turning(path) + 1.0)


# -- one-sided grid proofs -----------------------------------------------------------------------

GRID = 48


def _grid(checker: CollisionChecker) -> tuple[np.ndarray, np.ndarray]:
    """(proven free, proven blocked) cells, shape (GRID, GRID), index [ix, iy]."""
    h = 1.0 / GRID
    c = (np.arange(GRID) + 0.5) * h
    xx, yy = np.meshgrid(c, c, indexing="ij")
    sd, _ = checker.signed_distance(np.column_stack([xx.ravel(), yy.ravel()]))
    sd = sd.reshape(GRID, GRID)
    half = 0.5 * h * math.sqrt(2.0)
    return sd > checker.clearance + half, sd < checker.clearance - half


def _cell(p: tuple[float, float]) -> tuple[int, int]:
    return min(int(p[0] * GRID), GRID - 1), min(int(p[1] * GRID), GRID - 1)


def _flood(passable: np.ndarray, seed: tuple[int, int]) -> np.ndarray:
    seen = np.zeros_like(passable)
    if not passable[seed]:
        return seen
    stack = [seed]
    seen[seed] = True
    while stack:
        i, j = stack.pop()
        for a, b in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if 0 <= a < GRID and 0 <= b < GRID and passable[a, b] and not seen[a, b]:
                seen[a, b] = True
                stack.append((a, b))
    return seen


@st.composite
def sealing_worlds(draw: st.DrawFn, *, box: bool) -> list[Any]:
    """Random obstacles away from the goal (0.8, 0.8) and, with ``box``, a box of walls around it,
    closed or with a gap."""
    obs = [o for o in draw(obstacles()) if not _near_goal(o)]
    if box:
        x0, y0 = draw(st.floats(0.5, 0.6)), draw(st.floats(0.5, 0.6))
        t = draw(st.floats(0.05, 0.08))  # thick enough for a ring of proven-blocked cells
        gap = draw(st.sampled_from([0.0, 0.0, 0.15, 0.3]))
        obs += [sp.Rectangle(x0, y0, 0.95, y0 + t), sp.Rectangle(x0, 0.95 - t, 0.95, 0.95),
                sp.Rectangle(x0, y0, x0 + t, 0.95), sp.Rectangle(0.95 - t, y0 + gap, 0.95, 0.95)]
    return obs


def _near_goal(o: Any) -> bool:
    x0, y0, x1, y1 = o.bounds
    return x1 > 0.7 and y1 > 0.7 and x0 < 0.9 and y0 < 0.9


def _grid_agrees(obs: list[Any], start: tuple[float, float], clearance: float) -> str:
    """Check the search against the grid proofs; returns which proof applied ("" for none)."""
    goal = (0.8, 0.8)
    made = _world(obs, start, goal, clearance)
    if made is None:
        return ""
    _, checker = made
    path = tangent_search(checker, start, goal)
    free, blocked = _grid(checker)
    if free[_cell(start)] and free[_cell(goal)] and _flood(free, _cell(goal))[_cell(start)]:
        assert path.found, "proven-free cells join start and goal"
        return "free"
    if not _flood(~blocked, _cell(goal))[_cell(start)]:
        assert path.status is SearchStatus.NO_PATH, "proven-blocked cells seal the goal"
        assert path.witness
        return "blocked"
    return ""


PROOFS: dict[str, int] = {"free": 0, "blocked": 0}


@settings(max_examples=80)
@given(obs=sealing_worlds(box=False), start=st.tuples(coord, coord), clearance=st.sampled_from([0.0, 0.01, 0.02]))
def test_proven_free_cells_joining_the_ends_mean_a_path_is_found(
    obs: list[Any], start: tuple[float, float], clearance: float
) -> None:
    kind = _grid_agrees(obs, start, clearance) or "none"
    PROOFS[kind] = PROOFS.get(kind, 0) + 1


@settings(max_examples=40)
@given(obs=sealing_worlds(box=True), start=st.tuples(st.floats(0.0, 0.45), coord),
       clearance=st.sampled_from([0.0, 0.01, 0.02]))
def test_proven_blocked_cells_sealing_the_goal_mean_no_path(
    obs: list[Any], start: tuple[float, float], clearance: float
) -> None:
    kind = _grid_agrees(obs, start, clearance) or "none"
    PROOFS[kind] = PROOFS.get(kind, 0) + 1


def test_the_grid_proofs_were_exercised() -> None:
    # Runs after the two property tests (file order): both one-sided proofs must have applied.
    if PROOFS["free"] + PROOFS["blocked"] == 0:
        pytest.skip("run with the two grid tests")
    # (how many of each hypothesis draws varies with the other tests run before: at least one each)
    assert PROOFS["free"] >= 1 and PROOFS["blocked"] >= 1, PROOFS


# -- regressions: issue 9's failures -----------------------------------------------------------

def _box(x0: float, y0: float, x1: float, y1: float, t: float) -> list[sp.Rectangle]:
    return [sp.Rectangle(x0, y0, x1, y0 + t), sp.Rectangle(x0, y1 - t, x1, y1),
            sp.Rectangle(x0, y0, x0 + t, y1), sp.Rectangle(x1 - t, y0, x1, y1)]


def test_a_goal_sealed_in_a_box_is_proven_at_once_with_the_walls_as_witness() -> None:
    walls = _box(0.6, 0.6, 0.9, 0.9, 0.02)
    others = [sp.Circle((0.3, 0.3), 0.1), sp.Rectangle(0.1, 0.6, 0.3, 0.7)]
    sc = sp.Scenario(UNIT, (0.1, 0.1), (0.75, 0.75), others + walls)
    path = tangent_search(CollisionChecker(sc), sc.start, sc.goal)
    assert path.status is SearchStatus.NO_PATH and path.sealed == "goal"
    assert set(path.witness) == {2, 3, 4, 5}
    assert path.expansions < 100  # the pocket holds a few states, not the whole world
    with pytest.raises(NoPathExists) as err:
        sp.plan(sc, seed=1)
    assert err.value.sealed == "goal" and set(err.value.witness) == {2, 3, 4, 5}


def test_a_passage_of_free_width_1e_4_of_the_diagonal_is_found() -> None:
    r = 0.01
    free = 1e-4 * DIAG
    lo = 0.5 - r - free / 2
    hi = 0.5 + r + free / 2
    sc = sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5), [sp.Rectangle(0.45, 0.0, 0.55, lo), sp.Rectangle(0.45, hi, 0.55, 1.0)])
    path = tangent_search(CollisionChecker(sc, clearance=r), sc.start, sc.goal)
    assert path.found and path.length == pytest.approx(0.8, abs=1e-9)
    # Closed just under the resolution: the same slit narrower than 2 r.
    shut = sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5),
                       [sp.Rectangle(0.45, 0.0, 0.55, 0.5 - r + 1e-6), sp.Rectangle(0.45, 0.5 + r - 1e-6, 0.55, 1.0)])
    assert tangent_search(CollisionChecker(shut, clearance=r), shut.start, shut.goal).status is SearchStatus.NO_PATH


def _certified_and_close(sc: sp.Scenario, ratio: float, **kw: Any) -> sp.PlanResult:
    result = sp.plan(sc, seed=3, **kw)
    assert result.collision_free
    report = check_result(json.loads(json.dumps(sc.to_dict())), json.loads(json.dumps(result_to_dict(result))))
    assert report.ok, report.problems
    best = tangent_search(result.checker, sc.start, sc.goal)
    assert result.front_end.length == pytest.approx(best.length, rel=1e-12)
    assert result.metrics.length <= ratio * best.length
    return result


def test_a_start_1e_4_from_a_box_corner_plans_close_to_the_optimum() -> None:
    box = sp.Rectangle(0.3, 0.3, 0.6, 0.6)
    d = 1e-4 / math.sqrt(2.0)
    sc = sp.Scenario(UNIT, (0.6 + d, 0.3 - d), (0.1, 0.9), [box, sp.Rectangle(0.0, 0.7, 0.25, 0.75)])
    _certified_and_close(sc, 1.01)


def test_walls_1_mm_thick_in_a_1_m_world_plan_certified() -> None:
    walls = [sp.Rectangle(0.25, 0.0, 0.251, 0.7), sp.Rectangle(0.5, 0.3, 0.501, 1.0),
             sp.Rectangle(0.75, 0.0, 0.751, 0.7)]
    sc = sp.Scenario(UNIT, (0.1, 0.1), (0.9, 0.1), walls)
    # The default turn radius (4.2 mm) rounds three hairpins: 1.0027 x the optimum (the fit alone
    # gave 1.0122 x). The curvature allowance bounds what they must add from below (round a wall
    # 1 mm thick the legs of each corner are 0.5 mm, so the bound is weak there: 0.3 of 5.9 mm).
    result = _certified_and_close(sc, 1.005)
    allowance = result.front_end.info["allowance"]
    assert 0 < allowance <= result.metrics.length - result.front_end.length


def test_walls_1_mm_thick_plan_certified_with_no_turn_radius() -> None:
    walls = [sp.Rectangle(0.25, 0.0, 0.251, 0.7), sp.Rectangle(0.5, 0.3, 0.501, 1.0),
             sp.Rectangle(0.75, 0.0, 0.751, 0.7)]
    sc = sp.Scenario(UNIT, (0.1, 0.1), (0.9, 0.1), walls)
    # The fit alone blew up here (an 8.23 m curve for a 2.18 m optimum, in collision).
    _certified_and_close(sc, 1.001, fit_turn_radius=0.0)


def test_the_visibility_front_end_is_not_blind_to_the_best_corridor() -> None:
    # A 2 mm slit near the straight line and a wide gap far from it: RRT*'s corridor takes the wide
    # gap (1.12 x the optimum), the exact front-end the slit.
    sc = sp.Scenario(UNIT, (0.05, 0.5), (0.95, 0.5), [
        sp.Rectangle(0.48, 0.0, 0.52, 0.35), sp.Rectangle(0.48, 0.352, 0.52, 0.78), sp.Rectangle(0.48, 0.86, 0.52, 1.0),
    ])
    best = shortest_path(sc).length
    result = sp.plan(sc, seed=0)
    assert result.collision_free and result.front_end.planner == "visibility"
    assert result.front_end.length == pytest.approx(best, abs=1e-8)
    assert result.metrics.length <= 1.001 * best
    rrt = sp.plan(sc, seed=0, planner="rrt_star")
    assert rrt.front_end.planner == "rrt_star"
    assert _length(rrt.diluted_path) >= 1.05 * best  # the RRT* corridor this front-end replaces


def _length(p: np.ndarray) -> float:
    return float(np.hypot(*np.diff(p, axis=0).T).sum())


def test_an_arrival_on_a_disc_is_not_dominated_through_an_arc_another_obstacle_blocks() -> None:
    # The disc's arc from its left-side tangent down to its bottom is covered by the rectangle:
    # the cheaper-looking earlier arrival must not prune the one coming under the rectangle.
    sc = sp.Scenario(UNIT, (0.38, 0.62), (0.71, 0.286),
                     [sp.Circle((0.624, 0.4557), 0.1876), sp.Rectangle(0.4734, 0.2935, 0.6448, 0.328)])
    best = shortest_path(sc)
    path = tangent_search(CollisionChecker(sc), sc.start, sc.goal)
    assert best.length - 1e-9 <= path.length <= best.length_upper + 1e-9  # was 0.7468 against 0.5808


def _shell_of(centers: np.ndarray, radii: np.ndarray, target: np.ndarray, state: tuple[int, float, float],
              lo: float, hi: float) -> tuple[set[tuple[int, float]], bool]:
    """The candidates (id, rounded g) of ``shell`` for a state on circle ``state[0]`` (winding
    ``state[1]``, arrival angle ``state[2]``, g 0) with ``f`` in ``(lo, hi]``, and its "everything"."""
    from splinepath.planners.exact import candidate_kernels, circle_grids

    n = centers.shape[0]
    a0s, sweeps = np.zeros(n), np.full(n, 2 * math.pi)
    cells = circle_grids.circle_cells(centers, radii)
    to_target = np.maximum(np.hypot(*(centers - target).T) - radii, 0.0)
    c, wind, angle = state
    rows, _, ids, everything = candidate_kernels.shell(
        centers[c], float(radii[c]), wind, 0.0, c, angle, 0.0, 2 * math.pi, centers, radii, a0s, sweeps,
        to_target, True, target, lo, hi, math.inf, 1e-9, *cells, np.zeros((0, 0)), 0.0, 0.0, 1.0,
        np.zeros((0, 0), dtype=bool), 0.0, 0.0, 1.0, np.zeros(cells[1].shape[0]),
        np.zeros(cells[5].shape[0]), circle_grids.arrival_cones(a0s, sweeps),
        True, np.full(2 * n, np.inf), np.zeros(2 * n), np.full(n, -1, dtype=np.int8), 1e-12, np.zeros((0, 0)), 0.0,
        0.0, 1.0,
    )
    return {(int(i), round(float(g), 9)) for i, g in zip(ids, rows[:, 0])}, bool(everything)


@given(st.integers(0, 10**6), st.floats(0.05, 3.0))
@settings(max_examples=60, deadline=None, derandomize=True)
def test_a_shell_that_says_everything_left_no_candidate_beyond_it(seed: int, span: float) -> None:
    """Regression: a batch was closed when every circle passed the shell's bound, though candidates
    of those circles (a long arc around a large disc) lay beyond it; they were never generated."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 9))
    centers = rng.uniform(0.0, 10.0, (n, 2))
    radii = rng.uniform(0.0, 1.5, n)
    target = rng.uniform(0.0, 10.0, 2)
    state = (0, float(rng.choice([1.0, -1.0])), float(rng.uniform(0, 2 * math.pi)))
    f0 = float(np.hypot(*(centers[0] - target)))  # about the state's own f
    first, everything = _shell_of(centers, radii, target, state, -math.inf, f0 + span)
    rest, _ = _shell_of(centers, radii, target, state, f0 + span, math.inf)
    every, _ = _shell_of(centers, radii, target, state, -math.inf, math.inf)
    assert first | rest == every and not first & rest
    if everything:
        assert not rest, "the shell said nothing was left beyond it"
