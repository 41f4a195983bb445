"""Connectivity decided before the search: components of the grown obstacles (geometry/regions.py)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import splinepath as sp
from splinepath.world.collision import CollisionChecker
from splinepath.errors import NoPathExists
from splinepath.planners.exact.optimum import free_region
from splinepath.planners.exact import answers
from splinepath.planners.exact.visibility import COMPONENTS_AFTER, RELATIVE_TOLERANCE, SearchStatus, tangent_search

from .test_visibility import UNIT, _world, coord, obstacles

EPS = RELATIVE_TOLERANCE * math.sqrt(2.0)


def _part_of(region: Any, p: tuple[float, float]) -> int:
    parts = shapely.get_parts(region)
    hits = [k for k, g in enumerate(parts) if g.intersects(shapely.Point(p))]
    return hits[0] if len(hits) == 1 else -1


@settings(max_examples=80, deadline=None)
@given(obs=obstacles(), start=st.tuples(coord, coord), goal=st.tuples(coord, coord),
       clearance=st.sampled_from([0.0, 0.01, 0.03]))
def test_the_verdict_agrees_with_the_whole_free_region(
    obs: list[Any], start: tuple[float, float], goal: tuple[float, float], clearance: float
) -> None:
    """Component by component (the checker) against all obstacles at once (shapely's free region)."""
    made = _world(obs, start, goal, clearance)
    if made is None:
        return
    sc, checker = made
    sep = checker.separation(np.array(start), np.array(goal), EPS)
    if sep.verdict == "separated":
        # Even the largest free region (obstacles grown inside their true arcs) separates them.
        region = free_region(sc, clearance=clearance)
        a, b = _part_of(region, start), _part_of(region, goal)
        assert a != b or a < 0, sep
        assert sep.sealed in ("start", "goal") and sep.witness
    elif sep.verdict == "connected":
        # Even the smallest (grown outside, one resolution step more) joins them.
        region = free_region(sc, clearance=clearance + EPS, outer=True)
        a = _part_of(region, start)
        assert a >= 0 and a == _part_of(region, goal), sep
        assert tangent_search(checker, start, goal).found


def test_a_wall_of_overlapping_discs_across_the_domain_separates_at_once() -> None:
    wall = [sp.Circle((0.5, y), 0.06) for y in np.linspace(0.0, 1.0, 11)]
    rng = np.random.default_rng(0)
    # enough obstacles for the search to decide connectivity first (more than SHELL_MIN_CIRCLES circles)
    others = [sp.Circle((float(x), float(y)), 0.004) for x, y in rng.uniform(0.05, 0.95, (700, 2))
              if abs(x - 0.5) > 0.1 and math.dist((x, y), (0.1, 0.5)) > 0.05 and math.dist((x, y), (0.9, 0.5)) > 0.05]
    sc = sp.Scenario(UNIT, (0.1, 0.5), (0.9, 0.5), others + wall)
    checker = CollisionChecker(sc)
    # no components yet: the search proves it (here its first expansion), or computes them once it
    # has run COMPONENTS_AFTER expansions without an end
    # (the shells' search: its heuristic, the lattice's bound, is infinite at the start, which no
    # expansion reaches; the kept successors' search takes the bound only once it has run long)
    first = tangent_search(checker, sc.start, sc.goal, kept=False)
    assert first.status is SearchStatus.NO_PATH and first.expansions <= COMPONENTS_AFTER + 2
    # once computed, the components decide before any expansion, the wall and the border the witness
    assert checker.separation(np.array(sc.start), np.array(sc.goal), EPS).verdict == "separated"
    assert checker.components_ready(EPS)
    assert tangent_search(checker, sc.start, sc.goal).proof == "search"  # asked again: the kept answer
    answers._ANSWERS.pop(checker)  # the kept answer set aside, the query is decided afresh
    path = tangent_search(checker, sc.start, sc.goal)
    assert path.status is SearchStatus.NO_PATH and path.expansions == 0 and path.proof == "components"
    n = len(others)
    assert -1 in path.witness and set(path.witness) - {-1} == set(range(n, n + 11))
    with pytest.raises(NoPathExists):
        sp.plan(sc, seed=0)


def test_a_ring_seals_the_goal_and_a_gap_in_it_opens_it() -> None:
    ang = np.linspace(0.0, 2 * math.pi, 16, endpoint=False)
    ring = [sp.Circle((0.7 + 0.15 * math.cos(a), 0.7 + 0.15 * math.sin(a)), 0.04) for a in ang]
    sc = sp.Scenario(UNIT, (0.1, 0.1), (0.7, 0.7), ring)
    checker = CollisionChecker(sc)
    sep = checker.separation(np.array(sc.start), np.array(sc.goal), EPS)
    assert sep.verdict == "separated" and sep.sealed == "goal" and set(sep.witness) == set(range(16))
    opened = sp.Scenario(UNIT, (0.1, 0.1), (0.7, 0.7), ring[1:])
    assert CollisionChecker(opened).separation(np.array(sc.start), np.array(sc.goal), EPS).verdict == "connected"
    # The clearance closes the gap again (the discs grown by 0.02 overlap across it).
    assert CollisionChecker(opened, clearance=0.02).separation(
        np.array(sc.start), np.array(sc.goal), EPS).verdict == "separated"


def test_a_start_sealed_in_a_bounded_pocket_far_from_the_goal() -> None:
    ring = [sp.Rectangle(0.1, 0.1, 0.3, 0.12), sp.Rectangle(0.1, 0.28, 0.3, 0.3),
            sp.Rectangle(0.1, 0.1, 0.12, 0.3), sp.Rectangle(0.28, 0.1, 0.3, 0.3)]
    sc = sp.Scenario(UNIT, (0.2, 0.2), (0.9, 0.9), ring + [sp.Circle((0.6, 0.6), 0.1)])
    sep = CollisionChecker(sc).separation(np.array(sc.start), np.array(sc.goal), EPS)
    assert sep == ("separated", (0, 1, 2, 3), "start")
