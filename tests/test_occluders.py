"""occluders.py: every segment a bin's length proves invalid is invalid by the exact check, every
candidate the search's shells drop by the occluders is invalid, and the exact length is the same
with and without them."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import splinepath as sp
from splinepath.planners.exact import search_sides, visibility
from splinepath.planners.exact import occluders as oc
from splinepath.planners.exact.lattice_bound import pseudo_angle
from splinepath.planners.exact.visibility import tangent_search
from splinepath.world.collision import CollisionChecker


def _speckled(seed: int, n: int = 260) -> sp.Scenario:
    """Small squares, discs and triangles in a unit square (dense enough to hide most circles)."""
    rng = np.random.default_rng(seed)
    obs: list[object] = []
    for _ in range(n):
        x, y = rng.uniform(0.03, 0.95, 2)
        s = float(rng.uniform(0.004, 0.02))
        kind = rng.integers(3)
        if kind == 0:
            obs.append(sp.Rectangle(x, y, x + s, y + s * float(rng.uniform(0.3, 3.0))))
        elif kind == 1:
            obs.append(sp.Circle((x, y), s / 2))
        else:
            obs.append(sp.Polygon([(x, y), (x + s, y + 0.3 * s), (x + 0.2 * s, y + s)]))
    return sp.Scenario((0.0, 0.0, 1.0, 1.0), (0.01, 0.01), (0.99, 0.99), obs)


@given(st.integers(0, 10**6), st.sampled_from([0.0, 0.002, 0.01]), st.sampled_from(["disc", "square"]))
@settings(max_examples=25, deadline=None, derandomize=True)
def test_a_bins_length_proves_its_segments_invalid(seed: int, clearance: float, shape: str) -> None:
    """From a random circle (the state's, radius r1) outside the pieces, a segment leaving it
    tangentially in either winding, in a bin of finite length and longer than it, is invalid."""
    rng = np.random.default_rng(seed)
    sc = _speckled(seed % 7, 200)
    checker = CollisionChecker(sc, clearance=clearance, clearance_shape=shape)
    strict = checker.with_clearance(clearance + 1e-9)
    occ_args = oc.occluders(checker)
    tried = 0
    for _ in range(6):
        c = rng.uniform(0.05, 0.95, 2)
        r1 = float(rng.choice([0.0, 1e-9, clearance + 1e-9, 0.004]))
        fans = oc.occluded_fans(float(c[0]), float(c[1]), r1, math.inf, *occ_args)
        if not checker.points_valid(c[None])[0] or not np.isfinite(fans).any():
            continue
        phi = rng.uniform(0.0, 2 * math.pi, 400)
        wind = rng.choice([1.0, -1.0], 400)
        u = np.column_stack([np.cos(phi), np.sin(phi)])
        a = c + r1 * wind[:, None] * np.column_stack([u[:, 1], -u[:, 0]])  # the tangent departure point
        bins = np.array([min(int(pseudo_angle(x, y) * (oc.BINS / 4)), oc.BINS - 1) for x, y in u])
        t = fans[bins]
        hit = np.isfinite(t)
        if not hit.any():
            continue
        length = t[hit] * rng.uniform(1.0 + 1e-9, 1.5, int(hit.sum()))
        b = a[hit] + length[:, None] * u[hit]
        assert not strict.segments_valid(a[hit], b).any()
        tried += int(hit.sum())
    assert tried > 0


def test_the_shells_drop_only_invalid_candidates_and_the_length_stays(monkeypatch: pytest.MonkeyPatch) -> None:
    """In a world below OCCLUDER_MIN_CIRCLES, forced on: every candidate a state's shell drops by
    the occluders (against the same shell without them, for every state either side settled, as
    the search ends) is invalid by the exact check, some are dropped, and the search's length is
    the same as without them; with a clearance too (there the cones and the grown circles leave
    few to drop)."""
    dropped_all = 0
    for seed, clearance in ((2, 0.0), (1, 0.003)):
        sc = _speckled(seed, 800)
        checker = CollisionChecker(sc, clearance=clearance)
        assert checker.points_valid(np.array([sc.start, sc.goal])).all()
        strict = checker.with_clearance(clearance + 0.5 * visibility.RELATIVE_TOLERANCE * checker.diagonal)
        sides: list[search_sides.Side] = []
        init = search_sides.Side.__init__

        def keep_side(self: search_sides.Side, *args: object, **kw: object) -> None:
            init(self, *args, **kw)  # type: ignore[arg-type]
            sides.append(self)

        monkeypatch.setattr(visibility, "OCCLUDER_MIN_CIRCLES", 0)
        monkeypatch.setattr(search_sides.Side, "__init__", keep_side)
        with_occ = tangent_search(checker, sc.start, sc.goal)
        monkeypatch.setattr(search_sides.Side, "__init__", init)
        monkeypatch.setattr(visibility, "OCCLUDER_MIN_CIRCLES", 10**9)
        without = tangent_search(CollisionChecker(sc, clearance=clearance), sc.start, sc.goal)
        assert with_occ.found and without.found
        assert with_occ.length == pytest.approx(without.length, rel=1e-12)
        assert sides[0].graph.occluders[0].size > 0
        dropped = kept = 0
        for side in sides:  # the start's side and the goal's
            for k in range(side.n_states):
                _, _, ids_o = side.shell(k)
                every, _, ids = side.shell(k, occluders=oc.no_occluders())
                lost = ~np.isin(ids, ids_o)
                if lost.any():
                    assert not strict.segments_valid(every[lost, 3:5], every[lost, 5:7]).any()
                dropped += int(lost.sum())
                kept += ids_o.size
        assert kept > 0
        dropped_all += dropped
    assert dropped_all > 0


def test_no_pieces_no_bins() -> None:
    """A world without obstacles has no occluders: the kernels get none and prove nothing."""
    checker = CollisionChecker(sp.Scenario((0.0, 0.0, 1.0, 1.0), (0.1, 0.1), (0.9, 0.9), []))
    args = oc.occluders(checker)
    assert oc.occluded_fans(0.5, 0.5, 0.0, math.inf, *args).size == 0
