"""The search over kept free bitangents (planners/exact/kept_graph.py): the same answers as the
shells' search, the same with its successors kept as found afresh, bounded, dropped on a change."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import splinepath as sp
from splinepath.planners.base import PlannerStatus
from splinepath.planners.exact import kept_graph, lattice_walk
from splinepath.planners.exact.visibility import SHELL_MIN_CIRCLES, tangent_search
from splinepath.world.collision import CollisionChecker, prepare

UNIT = (0.0, 0.0, 1.0, 1.0)


def _world(seed: int, count: int, discs: float = 0.3) -> sp.Scenario:
    """``count`` small rectangles and discs (``discs`` of them) over the unit square, overlapping."""
    rng = np.random.default_rng(seed)
    obs: list[sp.Rectangle | sp.Circle] = []
    for _ in range(count):
        x, y = rng.uniform(0.05, 0.95, 2)
        if rng.random() < discs:
            obs.append(sp.Circle((float(x), float(y)), float(rng.uniform(0.005, 0.03))))
        else:
            w, h = rng.uniform(0.005, 0.05, 2)
            obs.append(sp.Rectangle(float(x), float(y), float(min(x + w, 0.99)), float(min(y + h, 0.99))))
    return sp.Scenario(UNIT, (0.01, 0.01), (0.99, 0.99), obs)


def _queries(checker: CollisionChecker, seed: int, n: int) -> list[tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    out: list[tuple[np.ndarray, np.ndarray]] = []
    while len(out) < n:
        pts = rng.uniform(0.0, 1.0, (2, 2))
        if checker.points_valid(pts).all():
            out.append((pts[0], pts[1]))
    return out


def _same(a: object, b: object) -> None:
    assert a.status == b.status  # type: ignore[attr-defined]
    if a.status is PlannerStatus.FOUND:  # type: ignore[attr-defined]
        assert a.length == pytest.approx(b.length, rel=1e-9, abs=1e-12)  # type: ignore[attr-defined]


@pytest.mark.parametrize("clearance", [0.0, 0.004])
def test_the_kept_search_gives_the_shells_lengths_in_a_large_world(clearance: float) -> None:
    checker = CollisionChecker(_world(1, 260), clearance=clearance)
    assert checker.tangent_circles().center.shape[0] > SHELL_MIN_CIRCLES  # the kept search by default
    for k, (s, g) in enumerate(_queries(checker, 2, 8)):
        kept = tangent_search(checker, s, g, max_expansions=10**6 + k)
        shells = tangent_search(checker, s, g, kept=False, max_expansions=2 * 10**6 + k)
        _same(kept, shells)
        if kept.found:  # its pieces join up and are free
            pts = np.asarray(kept.points)
            assert pts[0] == pytest.approx(s) and pts[-1] == pytest.approx(g)
            total = sum(p.length if isinstance(p, sp.curves.arcs.Arc) else math.dist(*p) for p in kept.pieces)
            assert total == pytest.approx(kept.length, rel=1e-9)


@settings(max_examples=25, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10**6), count=st.integers(3, 40), clearance=st.sampled_from([0.0, 0.01, 0.03]))
def test_the_kept_search_forced_on_small_worlds_gives_the_shells_lengths(seed: int, count: int,
                                                                           clearance: float) -> None:
    """Discs overlapping rectangles: arcs blocked by another obstacle, arrivals dominated only along
    free arcs, sealed pockets."""
    checker = CollisionChecker(_world(seed, count, discs=0.5), clearance=clearance)
    for s, g in _queries(checker, seed + 1, 3):
        _same(tangent_search(checker, s, g, kept=True), tangent_search(checker, s, g, kept=False))


def test_kept_successors_give_the_answers_of_a_fresh_checker() -> None:
    """Cached = uncached: queries on a checker whose successors earlier queries found equal the same
    queries each on a fresh checker (nothing kept), to the bit."""
    scenario = _world(3, 260)
    checker = CollisionChecker(scenario, clearance=0.002)
    queries = _queries(checker, 4, 6)
    warm = [tangent_search(checker, s, g) for s, g in queries]
    kept = kept_graph.KEPT[checker]
    assert sum(k.size for k in kept.values()) > 0
    for (s, g), a in zip(queries, warm):
        b = tangent_search(CollisionChecker(scenario, clearance=0.002), s, g)
        assert a.status == b.status and a.length == b.length and a.expansions == b.expansions


def test_the_kept_successors_stay_within_their_bound(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(kept_graph, "KEPT_MAX_EDGES", 200)
    checker = CollisionChecker(_world(5, 260), clearance=0.0)
    fresh = CollisionChecker(_world(5, 260), clearance=0.0)
    for k, (s, g) in enumerate(_queries(checker, 6, 5)):
        _same(tangent_search(checker, s, g, max_expansions=10**6 + k), tangent_search(fresh, s, g, kept=False))
        for got in kept_graph.KEPT[checker].values():
            assert got.size <= 200


def test_a_change_drops_the_kept_successors_and_a_replan_is_the_search_from_scratch() -> None:
    world = prepare(_world(7, 260))
    checker = world.checker(0.0)
    queries = _queries(checker, 8, 4)
    for s, g in queries:
        tangent_search(checker, s, g)
    assert checker in kept_graph.KEPT
    world.update(add=[sp.Rectangle(0.3, 0.2, 0.35, 0.8)], remove=list(world.ids[:30]))
    assert checker not in kept_graph.KEPT
    for k, (s, g) in enumerate(queries):
        if not checker.points_valid(np.array([s, g])).all():
            continue
        again = tangent_search(checker, s, g, max_expansions=10**6 + k)  # (not the answer kept before)
        _same(again, tangent_search(CollisionChecker(world.scenario), s, g, kept=False))


def test_the_kept_search_stops_at_its_budget_and_proves_a_sealed_goal() -> None:
    scenario = _world(9, 260)
    box = [sp.Rectangle(0.8, 0.8, 0.98, 0.81), sp.Rectangle(0.8, 0.97, 0.98, 0.98),
           sp.Rectangle(0.8, 0.8, 0.81, 0.98), sp.Rectangle(0.97, 0.8, 0.98, 0.98)]
    inside = [o for o in scenario.obstacles if not (0.78 < o.bounds[0] < 0.99 and 0.78 < o.bounds[1] < 0.99)]
    sealed = sp.Scenario(UNIT, (0.01, 0.01), (0.9, 0.9), inside + box)
    checker = CollisionChecker(sealed, clearance=0.0)
    assert checker.points_valid(np.array([[0.01, 0.01], [0.9, 0.9]])).all()
    proof = tangent_search(checker, (0.01, 0.01), (0.9, 0.9))
    assert proof.status is PlannerStatus.NO_PATH
    s, g = next((s, g) for s, g in _queries(checker, 10, 50)
                if not checker.segments_valid(s[None], g[None])[0] and math.dist(s, g) > 0.5)
    assert tangent_search(checker, s, g, max_expansions=3).status is PlannerStatus.BUDGET_EXHAUSTED
    found = tangent_search(checker, s, g)
    assert found.found and found.expansions > 3
    _same(found, tangent_search(checker, s, g, kept=False))


def test_the_free_reach_is_the_chessboard_distance_to_the_blocked_cells() -> None:
    from scipy import ndimage

    rng = np.random.default_rng(0)
    for _ in range(10):
        blocked = rng.random((int(rng.integers(1, 30)), int(rng.integers(1, 30)))) < rng.uniform(0.01, 0.3)
        blocked[0, 0] = True
        want = ndimage.distance_transform_cdt(~blocked, metric="chessboard")
        np.testing.assert_array_equal(lattice_walk._chessboard(blocked), want)
        np.testing.assert_allclose(lattice_walk.free_reach(blocked, 0.5), np.maximum(want - 1.5, 0.0) * 0.5)


def _large_with_fans(monkeypatch: pytest.MonkeyPatch, sparse_checks: int) -> None:
    """Let a small world count as a large one whose fans' ray field serves (a map's case)."""
    from splinepath.planners.exact import visibility

    monkeypatch.setattr(visibility, "KEPT_MAX_CIRCLES", 100)
    monkeypatch.setattr(visibility, "RAY_MIN_CIRCLES", 0)
    monkeypatch.setattr(kept_graph, "SPARSE_CHECKS", sparse_checks)


@pytest.mark.parametrize("clearance", [0.0, 0.004])
def test_the_kept_search_with_the_fans_gives_the_shells_lengths(monkeypatch: pytest.MonkeyPatch,
                                                                clearance: float) -> None:
    """Beyond KEPT_MAX_CIRCLES a node's successors are found among the circles its fans leave, the
    bound follows the shells' rule on its own lattice, the arcs are sampled as needed: the lengths
    are the shells' (and a checker whose sample shows many candidates a node keeps the shells)."""
    _large_with_fans(monkeypatch, 10**9)
    scenario = _world(11, 400, discs=0.2)
    checker = CollisionChecker(scenario, clearance=clearance)
    queries = _queries(checker, 12, 6)
    for k, (s, g) in enumerate(queries):
        _same(tangent_search(checker, s, g, max_expansions=10**6 + k),
              tangent_search(checker, s, g, kept=False, max_expansions=2 * 10**6 + k))
    kept = next(iter(kept_graph.KEPT[checker].values()))
    assert (kept.start >= 0).sum() > kept_graph.PROBE_NODES  # the queries' nodes, past the sample's
    _large_with_fans(monkeypatch, -1)
    other = CollisionChecker(scenario, clearance=clearance)
    for s, g in queries[:2]:
        tangent_search(other, s, g)
    probed = next(iter(kept_graph.KEPT[other].values()))
    assert (probed.start >= 0).sum() <= kept_graph.PROBE_NODES  # the sample's only: the shells searched


def test_the_fans_broad_phase_keeps_every_free_successor(monkeypatch: pytest.MonkeyPatch) -> None:
    """A node's successors found among the circles its fans leave (candidate_kernels.sector_picks)
    are those found among every circle, to the bit, for every node of the world."""
    import dataclasses

    from splinepath.planners.exact import visibility

    monkeypatch.setattr(visibility, "RAY_MIN_CIRCLES", 0)
    checker = CollisionChecker(_world(13, 400, discs=0.2), clearance=0.003)
    graph, _ = visibility._prepare(checker, np.array([0.5, 0.5]), None, np.array([0.1, 0.1]))
    assert graph.rays[0].size  # the fans serve
    plain = dataclasses.replace(graph, rays=(np.zeros((0, 0)), 0.0, 0.0, 1.0))
    fans, every = kept_graph.KeptSuccessors(graph), kept_graph.KeptSuccessors(plain)
    for u in range(2 * graph.circles.n):
        fans.fill(graph, u)
        every.fill(plain, u)
        a, b = slice(fans.start[u], fans.start[u] + fans.count[u]), slice(every.start[u], every.start[u] + every.count[u])
        np.testing.assert_array_equal(fans.to[a], every.to[b])
        np.testing.assert_array_equal(fans.rows[a], every.rows[b])
    circles = graph.circles
    picked = [fans.picks(graph, float(circles.centers[c, 0]), float(circles.centers[c, 1]), float(circles.radii[c]),
                         1.0, c, float(circles.a0s[c]), float(circles.sweeps[c])).size for c in range(circles.n)]
    assert sum(picked) < 0.5 * circles.n ** 2  # (the fans left fewer than half the circles to look at)
